/* test_plant.c - the plant: located impacts, graze rule, theta rule, falls, energy, invalid impacts */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "model/model.h"
#include "host_sim/world/plant.h"

static const double PI = 3.14159265358979323846;

/* ---- an independent reference: RK4 written here, fine step, bisection ------------- */

static void ref_rhs(const double y[6], double dy[6])
{
    const double u[2] = {0.0, 0.0};
    model_qddot(&MODEL_PARAMS_DEFAULT, y, y + 3, u, dy + 3);
    for (int i = 0; i < 3; i++) dy[i] = y[3 + i];
}

static void ref_rk4(const double y0[6], double h, double y1[6])
{
    double k[4][6], t[6];
    ref_rhs(y0, k[0]);
    for (int i = 0; i < 6; i++) t[i] = y0[i] + 0.5 * h * k[0][i];
    ref_rhs(t, k[1]);
    for (int i = 0; i < 6; i++) t[i] = y0[i] + 0.5 * h * k[1][i];
    ref_rhs(t, k[2]);
    for (int i = 0; i < 6; i++) t[i] = y0[i] + h * k[2][i];
    ref_rhs(t, k[3]);
    for (int i = 0; i < 6; i++) y1[i] = y0[i] + h / 6.0 * (k[0][i] + 2 * k[1][i] + 2 * k[2][i] + k[3][i]);
}

/* g(y): foot height (which = 0) or theta1d - theta1 (which = 1). */
static double ref_g(int which, const double y[6], double theta1d)
{
    return which == 0 ? cos(y[0]) - cos(y[1]) : theta1d - y[0];
}

/* First time g goes from > 0 to <= 0 (with x > 0.02 m for the foot), RK4 at h = 1e-6 s,
 * then bisection inside the crossing step to 1e-13 s. */
static double ref_event_time(int which, const double y_init[6], double theta1d, double t_max)
{
    const double h = 1e-6;
    double y[6], y1[6];
    memcpy(y, y_init, sizeof y);
    for (long n = 0; n < (long)(t_max / h); n++) {
        ref_rk4(y, h, y1);
        bool front = which == 1 || sin(y1[0]) - sin(y1[1]) > 0.02;
        if (ref_g(which, y, theta1d) > 0 && ref_g(which, y1, theta1d) <= 0 && front) {
            double lo = 0, hi = h, ym[6];
            while (hi - lo > 1e-13) {
                double mid = 0.5 * (lo + hi);
                ref_rk4(y, mid, ym);
                if (ref_g(which, ym, theta1d) > 0) lo = mid; else hi = mid;
            }
            return (double)n * h + hi;
        }
        memcpy(y, y1, sizeof y);
    }
    return -1.0;
}

static plant_state_t state(double t1, double t2, double t3, double d1, double d2, double d3)
{
    plant_state_t s;
    memset(&s, 0, sizeof s);
    s.q_rad[0] = t1, s.q_rad[1] = t2, s.q_rad[2] = t3;
    s.dq_rad_s[0] = d1, s.dq_rad_s[1] = d2, s.dq_rad_s[2] = d3;
    s.stance_leg = PLANT_LEG_A;
    return s;
}

static plant_t P; /* large: keep it off the stack */

/* Step P with zero torque in 1 ms ticks until an impact, a fall or t_max. */
static void run_until_impact(double t_max)
{
    const double tau[2] = {0.0, 0.0};
    while (P.s.t_s < t_max && plant_impact_count(&P) == 0 && plant_step(&P, 1e-3, tau) == PLANT_OK) {
    }
}

/* ---- tests ------------------------------------------------------------------------ */

/* Hand-built: stance leg at 0.2 rad moving forward, swing foot 4.5 cm up in front and
 * descending. The swing foot meets the ground at theta2 = -theta1. */
static void test_contact_impact_time_matches_fine_reference(void **st)
{
    (void)st;
    plant_state_t s0 = state(0.2, -0.3, 0.1, 1.0, 0.5, 0.0);
    double y0[6] = {0.2, -0.3, 0.1, 1.0, 0.5, 0.0};
    double t_ref = ref_event_time(0, y0, 0.0, 0.5);
    assert_true(t_ref > 0.0);
    for (int adaptive = 0; adaptive <= 1; adaptive++) {
        plant_config_t c;
        plant_config_default(&c);
        c.adaptive = adaptive != 0;
        c.stop_on_invalid = false;
        assert_int_equal(plant_init(&P, &c, &s0), PLANT_OK);
        run_until_impact(0.5);
        assert_int_equal(plant_impact_count(&P), 1);
        const plant_impact_t *im = plant_impact_get(&P, 0);
        /* the brief's bound: 1e-9 s. RK4 at 1e-4 s differs from the 1e-6 s reference by
         * O(h^4) ~ 1e-13 in the state; bisection brackets are 1e-11 and 1e-13 s. */
        assert_true(fabs(im->t_s - t_ref) <= 1e-9);
        /* pre-impact: foot on the ground at theta2 = -theta1, in front */
        assert_true(fabs(cos(im->q_minus_rad[0]) - cos(im->q_minus_rad[1])) < 1e-9);
        assert_true(fabs(im->q_minus_rad[0] + im->q_minus_rad[1]) < 1e-8);
        double len = sin(im->q_minus_rad[0]) - sin(im->q_minus_rad[1]);
        assert_true(fabs(im->step_length_m - len) < 1e-12 && len > 0.3);
        /* relabelled: stance leg B, world stance foot advanced by the step length */
        assert_int_equal(P.s.stance_leg, PLANT_LEG_B);
        assert_true(fabs(P.s.stance_x_m - len) < 1e-12);
        assert_true(im->ke_minus_j - im->ke_plus_j > 0.0); /* an impact loses energy */
    }
}

/* Stance leg just past vertical, swing leg behind and swinging through fast: the legs
 * cross at theta ~ +0.02 rad, where the foot meets the ground at x = 0 (legs coincide),
 * dips below ground and comes up again in front. That is the graze, not an impact. */
static void test_midstance_graze_is_not_an_impact(void **st)
{
    (void)st;
    plant_config_t c;
    plant_config_default(&c);
    plant_state_t s0 = state(0.01, 0.05, 0.0, 1.0, -2.0, 0.0);
    assert_int_equal(plant_init(&P, &c, &s0), PLANT_OK);
    const double tau[2] = {0.0, 0.0};
    for (int k = 0; k < 80; k++) assert_int_equal(plant_step(&P, 1e-3, tau), PLANT_OK);
    assert_int_equal(plant_impact_count(&P), 0);
    /* by now the foot is above ground in front (the up-crossing at theta2 = -theta1) */
    double xz[2];
    plant_swing_foot(&P, xz);
    assert_true(xz[0] > 0.05 && xz[1] > 0.0);
    bool graze = false, pen = false;
    for (uint32_t k = 0; k < plant_event_count(&P); k++) {
        const plant_event_t *e = plant_event_get(&P, k);
        if (e->kind == PLANT_EV_GRAZE) graze = fabs(e->x_m) <= c.graze_x_m && e->t_s > 0.0 && e->t_s < 0.03;
        if (e->kind == PLANT_EV_PENETRATION) pen = e->depth_m > 0.0 && e->depth_m < 0.01;
    }
    assert_true(graze);
    assert_true(pen);
}

/* THETA rule: fires where theta1 = theta1d, at the reference time, even with the foot
 * in the air. */
static void test_theta_rule_fires_at_theta1d(void **st)
{
    (void)st;
    plant_config_t c;
    plant_config_default(&c);
    c.rule = PLANT_RULE_THETA;
    c.theta1d_rad = 0.25;
    c.stop_on_invalid = false;
    plant_state_t s0 = state(0.1, -0.4, 0.1, 1.2, 0.0, 0.0);
    double y0[6] = {0.1, -0.4, 0.1, 1.2, 0.0, 0.0};
    double t_ref = ref_event_time(1, y0, 0.25, 0.5);
    assert_int_equal(plant_init(&P, &c, &s0), PLANT_OK);
    run_until_impact(0.5);
    assert_int_equal(plant_impact_count(&P), 1);
    const plant_impact_t *im = plant_impact_get(&P, 0);
    assert_true(fabs(im->t_s - t_ref) <= 1e-9);
    /* theta1 rate ~1.2 rad/s times the 1e-11 s bracket: far below 1e-9 rad */
    assert_true(fabs(im->q_minus_rad[0] - 0.25) < 1e-9);
    assert_true(fabs(im->q_plus_rad[1] - 0.25) < 1e-9); /* relabelled: q+ = R q- (eq 7) */
}

/* Leaning forward at rest with zero torque: the walker falls, and says how. */
static void test_passive_fall_from_lean_is_reported(void **st)
{
    (void)st;
    plant_config_t c;
    plant_config_default(&c);
    plant_state_t s0 = state(0.4, 0.45, 0.6, 0.0, 0.0, 0.0); /* swing leg just behind */
    assert_int_equal(plant_init(&P, &c, &s0), PLANT_OK);
    const double tau[2] = {0.0, 0.0};
    plant_status_t rc = PLANT_OK;
    plant_state_t before = P.s;
    for (int k = 0; k < 5000 && rc == PLANT_OK; k++) {
        before = P.s;
        rc = plant_step(&P, 1e-3, tau);
    }
    assert_int_equal(rc, PLANT_FALLEN);
    plant_fall_t f = plant_fall(&P);
    assert_true(f == PLANT_FALL_HIP_LOW || f == PLANT_FALL_TORSO || f == PLANT_FALL_FOOT_DEEP);
    print_message("%s\n", plant_fall_message(&P));
    assert_true(strlen(plant_fall_message(&P)) > 10);
    /* the condition holds at the fall and did not hold a tick earlier */
    bool now = cos(P.s.q_rad[0]) < 0.5 || fabs(P.s.q_rad[2]) > PI / 2 || cos(P.s.q_rad[0]) - cos(P.s.q_rad[1]) < -0.05;
    bool prev = cos(before.q_rad[0]) < 0.5 || fabs(before.q_rad[2]) > PI / 2;
    assert_true(now && !prev);
    /* frozen: further steps report the fall and do not move the state */
    plant_state_t s_fall = P.s;
    assert_int_equal(plant_step(&P, 1e-3, tau), PLANT_FALLEN);
    assert_memory_equal(&s_fall.q_rad, &P.s.q_rad, sizeof s_fall.q_rad);
}

/* u = 0 and no impact (theta rule with an unreachable theta1d, falls disabled): total
 * energy is conserved by the exact flow; RK4 at 1e-4 s must keep it within 1e-9 J over
 * 0.5 s (E ~ 370 J, i.e. 3e-12 relative). Measured: 4e-13 J. A wrong term in the
 * integrator (or a torque leaking in) would show up as a drift of order 1e-3 J or more. */
static void test_energy_conserved_over_a_swing(void **st)
{
    (void)st;
    plant_config_t c;
    plant_config_default(&c);
    c.rule = PLANT_RULE_THETA;
    c.theta1d_rad = 1.5;
    c.hip_min_frac = 0.0;
    c.torso_max_rad = PI;
    plant_state_t s0 = state(-0.3, 0.3, 0.2, 1.5, -2.0, -0.4);
    assert_int_equal(plant_init(&P, &c, &s0), PLANT_OK);
    double e0 = model_energy_j(&c.model, P.s.q_rad, P.s.dq_rad_s), drift = 0.0;
    const double tau[2] = {0.0, 0.0};
    for (int k = 0; k < 500; k++) {
        assert_int_equal(plant_step(&P, 1e-3, tau), PLANT_OK);
        drift = fmax(drift, fabs(model_energy_j(&c.model, P.s.q_rad, P.s.dq_rad_s) - e0));
    }
    print_message("energy drift over 0.5 s: %.3e J of %.3f J\n", drift, e0);
    assert_true(drift < 1e-9);
    assert_int_equal(plant_impact_count(&P), 0);
}

/* Pre-impact states where the impact hypothesis fails (found by hand: stance leg still,
 * swing foot moving back and down). The plant must record each violated check with its
 * values and stop. */
static void test_invalid_impact_is_reported(void **st)
{
    (void)st;
    const double dq_cases[2][3] = {{-0.5, 1.0, 0.0}, {0.0, 1.0, 0.0}};
    for (int k = 0; k < 2; k++) {
        plant_config_t c;
        plant_config_default(&c);
        /* foot 3.8 um above ground in front, descending at ~0.2-0.6 m/s */
        plant_state_t s0 = state(PI / 8, -PI / 8 - 1e-5, 0.2, dq_cases[k][0], dq_cases[k][1], dq_cases[k][2]);
        assert_int_equal(plant_init(&P, &c, &s0), PLANT_OK);
        run_until_impact(0.01);
        assert_int_equal(plant_impact_count(&P), 1);
        const plant_impact_t *im = plant_impact_get(&P, 0);
        /* independent liftoff check: new swing foot height r(cos th1 - cos th2), differentiated */
        double vz = -sin(im->q_plus_rad[0]) * im->dq_plus_rad_s[0] + sin(im->q_plus_rad[1]) * im->dq_plus_rad_s[1];
        double fx = im->impulse_ns[0], fz = im->impulse_ns[1];
        uint32_t want = 0;
        if (fz <= 0) want |= PLANT_INV_FZ;
        else if (fabs(fx / fz) > 0.7) want |= PLANT_INV_FRICTION;
        if (vz <= 0) want |= PLANT_INV_LIFTOFF;
        assert_true(want != 0);
        assert_int_equal(im->invalid, want);
        assert_true(fabs(im->swing_vz_plus_m_s - vz) < 1e-9);
        assert_int_equal(plant_fall(&P), PLANT_FALL_INVALID_IMPACT);
        const char *msg = plant_fall_message(&P);
        assert_non_null(strstr(msg, "vz+"));
        if (want & PLANT_INV_FZ) assert_non_null(strstr(msg, "Fz"));
        if (want & PLANT_INV_FRICTION) assert_non_null(strstr(msg, "mu"));
    }
    /* case 0 was chosen with Fz < 0, case 1 with Fz > 0 outside the friction cone */
}

static void test_bad_configuration_is_rejected(void **st)
{
    (void)st;
    plant_config_t c;
    plant_config_default(&c);
    plant_state_t s0 = state(0.1, -0.1, 0, 0, 0, 0);
    c.h_s = 0.0;
    assert_int_equal(plant_init(&P, &c, &s0), PLANT_EARG);
    assert_non_null(strstr(plant_fall_message(&P), "step"));
    plant_config_default(&c);
    s0.q_rad[2] = (double)NAN;
    assert_int_equal(plant_init(&P, &c, &s0), PLANT_EARG);
    s0.q_rad[2] = 0.0;
    s0.stance_leg = 2;
    assert_int_equal(plant_init(&P, &c, &s0), PLANT_EARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_contact_impact_time_matches_fine_reference),
        cmocka_unit_test(test_midstance_graze_is_not_an_impact),
        cmocka_unit_test(test_theta_rule_fires_at_theta1d),
        cmocka_unit_test(test_passive_fall_from_lean_is_reported),
        cmocka_unit_test(test_energy_conserved_over_a_swing),
        cmocka_unit_test(test_invalid_impact_is_reported),
        cmocka_unit_test(test_bad_configuration_is_rejected),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
