/* test_sim_start.c - biped-sim's initial state: the orbit start's checks (hybrid invariance, the file's dtheta1_minus fact), the closed-loop fixed point, a given rate */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "host_sim/gait_zd.h"
#include "model/model.h"
#include "host_sim/sim_init.h"

static void load(const char *name, sim_gait_t *g)
{
    char err[300];
    if (sim_gait_load(name, g, err, sizeof err) != 0) fail_msg("%s", err);
}

/* The orbit start of sim_init_start is sim_init_state's, bit for bit, and never uses the
 * file's fact: a fact off by 0.05 % (inside the tolerance) gives the same state. */
static void test_orbit_start_is_the_orbit_not_the_fact(void **st)
{
    (void)st;
    sim_gait_t g;
    load("host_sim/gaits/default.gait", &g);
    char err[300];
    sim_start_t s;
    sim_start_default(&s);
    plant_state_t a, b;
    sim_start_info_t info;
    double dth = 0.0;
    assert_int_equal(sim_init_start(&g, &MODEL_PARAMS_DEFAULT, &s, &a, NULL, NULL, &info, err, sizeof err), 0);
    assert_int_equal(sim_init_state(&g, &MODEL_PARAMS_DEFAULT, &b, &dth, err, sizeof err), 0);
    assert_memory_equal(&a, &b, sizeof a);
    assert_true(dth == info.dtheta1_minus_rad_s && fabs(dth - 1.8413025229130846) < 1e-12);
    assert_true(info.invariance_residual < 1e-12);
    g.g.dtheta1_minus_rad_s *= 1.0005;
    assert_int_equal(sim_init_start(&g, &MODEL_PARAMS_DEFAULT, &s, &b, NULL, NULL, NULL, err, sizeof err), 0);
    assert_memory_equal(&a, &b, sizeof a);
}

/* A fact beyond 0.1 % is refused by name; so is one for a gait with no orbit. Facts of
 * another g, or none, are not checked. */
static void test_fact_check(void **st)
{
    (void)st;
    sim_gait_t g;
    load("host_sim/gaits/default.gait", &g);
    gait_zd_t z;
    char why[300];
    assert_int_equal(gait_zd_analyse(&g.g, &MODEL_PARAMS_DEFAULT, 400, &z), 0);
    assert_int_equal(gait_zd_check_fact(&g.g, &z, 9.81, why, sizeof why), 0);
    assert_string_equal(why, "");
    g.g.dtheta1_minus_rad_s = 100.0;
    assert_int_equal(gait_zd_check_fact(&g.g, &z, 9.81, why, sizeof why), -1);
    assert_non_null(strstr(why, "dtheta1_minus 100 rad/s is not the rate of its periodic orbit, 1.8413 rad/s"));
    assert_int_equal(gait_zd_check_fact(&g.g, &z, 9.8, why, sizeof why), 0); /* the fact is for 9.81 */
    g.g.dtheta1_minus_rad_s = 1.8413025 * (1.0 + 1.5e-3);
    assert_int_equal(gait_zd_check_fact(&g.g, &z, 9.81, why, sizeof why), -1);
    g.g.dtheta1_minus_rad_s = 0.0;
    assert_int_equal(gait_zd_check_fact(&g.g, &z, 9.81, why, sizeof why), 0);
    g.g.dtheta1_minus_rad_s = 1.8;
    z.ok = 0;
    snprintf(z.why, sizeof z.why, "no orbit here");
    assert_int_equal(gait_zd_check_fact(&g.g, &z, 9.81, why, sizeof why), -1);
    assert_non_null(strstr(why, "belongs to no orbit"));
    /* through the start */
    load("host_sim/gaits/default.gait", &g);
    g.g.dtheta1_minus_rad_s = 100.0;
    plant_state_t s0;
    assert_int_equal(sim_init_state(&g, &MODEL_PARAMS_DEFAULT, &s0, NULL, why, sizeof why), -1);
    assert_non_null(strstr(why, "is not the rate of its periodic orbit"));
}

/* The book gait's coefficients under another name are not hybrid invariant: the orbit start
 * refuses and says why; its closed-loop fixed point is the published one within 0.3 % (g 9.81
 * against the published 9.8) and a fixed point: Newton's residual below 1e-10. */
static void test_not_invariant_starts_from_the_fixed_point(void **st)
{
    (void)st;
    sim_gait_t g;
    load("host_sim/gaits/book.gait", &g);
    g.is_book = false;
    snprintf(g.label, sizeof g.label, "bookcopy");
    char err[400];
    sim_start_t s;
    sim_start_default(&s);
    plant_state_t out;
    sim_start_info_t info;
    assert_int_equal(sim_init_start(&g, &MODEL_PARAMS_DEFAULT, &s, &out, NULL, NULL, &info, err, sizeof err), -1);
    assert_non_null(strstr(err, "gait 'bookcopy' is not hybrid invariant (residual 1.93 > 0.001)"));
    assert_null(strstr(err, "zeta"));
    s.kind = SIM_START_FIXED_POINT;
    s.plant.rule = PLANT_RULE_THETA;
    s.plant.theta1d_rad = g.g.theta1_minus_rad;
    double q[3], dq[3];
    assert_int_equal(sim_init_start(&g, &MODEL_PARAMS_DEFAULT, &s, &out, q, dq, &info, err, sizeof err), 0);
    assert_true(info.newton_iterations >= 1 && info.fixed_point_residual < 1e-10);
    assert_true(fabs(info.dtheta1_minus_rad_s - 1.5499) < 0.003 * 1.5499);
    assert_true(fabs(q[0] - g.g.theta1_minus_rad) < 1e-12); /* theta rule: on theta1 = theta1d */
    assert_true(out.q_rad[0] < 0.0 && out.dq_rad_s[0] > 0.0); /* after the impact: the new stance leg behind */
}

/* An invariant gait's closed-loop fixed point is its zero-dynamics orbit (continuous-time
 * control keeps y = 0): the two starts agree to 5e-4 rad/s (measured 1.6e-4: the plant's
 * located touchdown is at theta1 0.320595 against the design's 0.320579). */
static void test_invariant_fixed_point_is_the_orbit(void **st)
{
    (void)st;
    sim_gait_t g;
    load("default", &g);
    char err[400];
    sim_start_t s;
    sim_start_default(&s);
    plant_state_t out;
    sim_start_info_t orbit, fp;
    assert_int_equal(sim_init_start(&g, &MODEL_PARAMS_DEFAULT, &s, &out, NULL, NULL, &orbit, err, sizeof err), 0);
    s.kind = SIM_START_FIXED_POINT;
    assert_int_equal(sim_init_start(&g, &MODEL_PARAMS_DEFAULT, &s, &out, NULL, NULL, &fp, err, sizeof err), 0);
    assert_true(fabs(fp.dtheta1_minus_rad_s - orbit.dtheta1_minus_rad_s) < 5e-4);
}

/* A given rate: the surface state at s = 1 with that dtheta1-, times vel_scale; bad rates refused. */
static void test_given_rate(void **st)
{
    (void)st;
    sim_gait_t g;
    load("default", &g);
    char err[300];
    sim_start_t s;
    sim_start_default(&s);
    s.kind = SIM_START_DTHETA1;
    s.dtheta1_rad_s = 1.7;
    s.vel_scale = 1.1;
    plant_state_t out;
    double q[3], dq[3], q0[3], dq0[3];
    assert_int_equal(sim_init_start(&g, &MODEL_PARAMS_DEFAULT, &s, &out, q, dq, NULL, err, sizeof err), 0);
    assert_true(fabs(dq[0] - 1.87) < 1e-12);
    assert_int_equal(sim_init_pre_impact(&g, &MODEL_PARAMS_DEFAULT, q0, dq0, err, sizeof err), 0);
    for (int i = 0; i < 3; i++) {
        assert_true(q[i] == q0[i]);
        assert_true(fabs(dq[i] / 1.87 - dq0[i] / dq0[0]) < 1e-12); /* the same direction c(theta1-) */
    }
    s.dtheta1_rad_s = 0.0;
    assert_int_equal(sim_init_start(&g, &MODEL_PARAMS_DEFAULT, &s, &out, NULL, NULL, NULL, err, sizeof err), -1);
    s.dtheta1_rad_s = (double)NAN;
    assert_int_equal(sim_init_start(&g, &MODEL_PARAMS_DEFAULT, &s, &out, NULL, NULL, NULL, err, sizeof err), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_orbit_start_is_the_orbit_not_the_fact),
        cmocka_unit_test(test_fact_check),
        cmocka_unit_test(test_not_invariant_starts_from_the_fixed_point),
        cmocka_unit_test(test_invariant_fixed_point_is_the_orbit),
        cmocka_unit_test(test_given_rate),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
