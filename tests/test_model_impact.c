/* test_model_impact.c - the impact map (7)-(8) against the extended-coordinate solve, momentum, energy, impulse */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <cmocka.h>

#include "model/model.h"
#include "tests/testutil.h"

static uint64_t rng_state = 0x2545f4914f6cdd1du;
static double urand(double lo, double hi) { return test_urand_xorshift(&rng_state, lo, hi); }

/* A pre-impact state: swing foot on the ground in front (theta2 = -theta1, theta1 > 0),
 * any torso angle and any velocities. */
static void random_pre_impact(double q[3], double dq[3])
{
    q[0] = urand(0.02, 1.2);
    q[1] = -q[0];
    q[2] = urand(-1.2, 1.2);
    for (int i = 0; i < 3; i++) dq[i] = urand(-4.0, 4.0);
}

static const model_params_t *params_set(int k)
{
    static const model_params_t odd = {.r_m = 0.8, .l_m = 0.3, .m_kg = 2.0, .mh_kg = 7.0, .mt_kg = 12.0, .g_m_s2 = 9.8};
    return k == 0 ? &MODEL_PARAMS_DEFAULT : &odd;
}

/* Reference linear momentum of the point masses (geometry of docs/model.md "Conventions" written out
 * here, velocities by differentiating by hand), stance foot fixed. */
static void ref_momentum(const model_params_t *p, const double q[3], const double dq[3], double P[2])
{
    const double r = p->r_m, l = p->l_m;
    const double hv[2] = {r * cos(q[0]) * dq[0], -r * sin(q[0]) * dq[0]};
    const double tv[2] = {hv[0] + l * cos(q[2]) * dq[2], hv[1] - l * sin(q[2]) * dq[2]};
    const double sv[2] = {hv[0] - 0.5 * r * cos(q[1]) * dq[1], hv[1] + 0.5 * r * sin(q[1]) * dq[1]};
    for (int k = 0; k < 2; k++) P[k] = p->m_kg * 0.5 * hv[k] + p->mh_kg * hv[k] + p->mt_kg * tv[k] + p->m_kg * sv[k];
}

/* Eq (8) (closed form) equals the extended-coordinate solve to 1e-12 rad/s: two
 * independent derivations; both round at ~1e-15 relative on |dq| <= 4 with cond <= 1e2. */
static void test_eq8_equals_extended_solve(void **state)
{
    (void)state;
    double worst = 0.0;
    for (int k = 0; k < 2; k++) {
        const model_params_t *p = params_set(k);
        for (int n = 0; n < 2000; n++) {
            double q[3], dq[3], delta[3][3], dq_ext[3], F[2];
            random_pre_impact(q, dq);
            if (n % 2) q[1] = urand(-1.5, 1.5); /* eq (8) holds off the ground too */
            model_impact_matrix(p, q, delta);
            assert_int_equal(model_impact_extended(p, q, dq, dq_ext, F), MODEL_OK);
            assert_true(delta[0][2] == 0.0 && delta[1][2] == 0.0 && delta[2][2] == 1.0);
            for (int i = 0; i < 3; i++) {
                const double v = delta[i][0] * dq[0] + delta[i][1] * dq[1] + delta[i][2] * dq[2];
                assert_near(v, dq_ext[i], 1e-12);
                worst = fmax(worst, fabs(v - dq_ext[i]));
            }
        }
    }
    printf("max |eq (8) - extended| = %.3e rad/s over 4000 states\n", worst);
}

/* The impulse equals the jump of the total linear momentum (the only external impulse
 * acts at the landing foot; the old stance foot leaves without force), with momenta from
 * reference kinematics written in this test. The post-impact state is read with the new
 * stance foot as the fixed pivot. Tolerance 1e-11 N s (momenta ~1e2 N s, rounding ~1e-14). */
static void test_impulse_is_momentum_jump(void **state)
{
    (void)state;
    for (int k = 0; k < 2; k++) {
        const model_params_t *p = params_set(k);
        for (int n = 0; n < 2000; n++) {
            double q[3], dq[3], qp[3], dqp[3], F[2], Pm[2], Pp[2];
            random_pre_impact(q, dq);
            assert_int_equal(model_impact(p, q, dq, qp, dqp, F), MODEL_OK);
            ref_momentum(p, q, dq, Pm);
            ref_momentum(p, qp, dqp, Pp);
            assert_near(Pp[0] - Pm[0], F[0], 1e-11);
            assert_near(Pp[1] - Pm[1], F[1], 1e-11);
        }
    }
}

/* Angular momentum about the landing foot is conserved (the impulse acts there):
 * H(about swing foot, pre) = H(about stance foot, post), to 1e-12 relative. */
static void test_angular_momentum_about_new_stance_foot_conserved(void **state)
{
    (void)state;
    for (int k = 0; k < 2; k++) {
        const model_params_t *p = params_set(k);
        for (int n = 0; n < 2000; n++) {
            double q[3], dq[3], qp[3], dqp[3], F[2];
            random_pre_impact(q, dq);
            assert_int_equal(model_impact(p, q, dq, qp, dqp, F), MODEL_OK);
            const double hm = model_ang_mom_swing_foot(p, q, dq), hp = model_ang_mom_stance(p, qp, dqp);
            assert_near(hp, hm, 1e-12 * (1.0 + fabs(hm)));
        }
    }
}

/* A rigid, plastic impact never adds kinetic energy: T+ <= T- (+1e-12 J rounding), for
 * many random pre-impact states; and q+ = R q- exactly (eq 7), V unchanged (both feet on
 * the ground, theta2 = -theta1). */
static void test_kinetic_energy_never_increases_and_q_relabelled(void **state)
{
    (void)state;
    double min_ratio = 1.0, max_ratio = 0.0;
    for (int k = 0; k < 2; k++) {
        const model_params_t *p = params_set(k);
        for (int n = 0; n < 5000; n++) {
            double q[3], dq[3], qp[3], dqp[3], F[2];
            random_pre_impact(q, dq);
            assert_int_equal(model_impact(p, q, dq, qp, dqp, F), MODEL_OK);
            const double tm = model_kinetic_j(p, q, dq), tp = model_kinetic_j(p, qp, dqp);
            assert_true(tp <= tm + 1e-12);
            if (tm > 1e-6) {
                min_ratio = fmin(min_ratio, tp / tm);
                max_ratio = fmax(max_ratio, tp / tm);
            }
            assert_true(qp[0] == q[1] && qp[1] == q[0] && qp[2] == q[2]);
            assert_near(model_potential_j(p, qp), model_potential_j(p, q), 1e-9);
        }
    }
    printf("T+/T- over 10000 random impacts: [%.4f, %.4f]\n", min_ratio, max_ratio);
}

/* The book gait's pre-impact state (docs/model.md reference gait 1, g0 = 9.8): theta1 = pi/8 = -theta2,
 * (theta3, dtheta1, dtheta2, dtheta3) = (0.49647, 1.5499, -2.03162, -0.43151).
 * Plausible means: the ground pushes (Fz > 0) inside a friction cone of mu = 1, the new
 * swing foot moves up, the walker keeps moving forward (dtheta1+ > 0, hip vx > 0),
 * kinetic energy drops but not to zero, and the energy lost equals T- - T+ (V is
 * continuous). The figures are printed for docs/model.md. */
static void test_book_gait_impact_is_plausible(void **state)
{
    (void)state;
    model_params_t p = MODEL_PARAMS_DEFAULT;
    p.g_m_s2 = 9.8;
    const double q[3] = {M_PI / 8, -M_PI / 8, 0.49647}, dq[3] = {1.5499, -2.03162, -0.43151};
    double qp[3], dqp[3], F[2], foot_v[2], hip_v[2];
    assert_int_equal(model_impact(&p, q, dq, qp, dqp, F), MODEL_OK);
    model_swing_foot_vel(&p, qp, dqp, foot_v);
    model_hip_vel(&p, qp, dqp, hip_v);
    const double tm = model_kinetic_j(&p, q, dq), tp = model_kinetic_j(&p, qp, dqp);
    printf("book gait impact: dq+ = (%.5f, %.5f, %.5f) rad/s, impulse (%.4f, %.4f) N s, T %.3f -> %.3f J,"
           " new swing foot v = (%.4f, %.4f) m/s\n",
           dqp[0], dqp[1], dqp[2], F[0], F[1], tm, tp, foot_v[0], foot_v[1]);
    assert_true(F[1] > 0.0);
    assert_true(fabs(F[0]) < F[1]);
    assert_true(foot_v[1] > 0.0);
    assert_true(dqp[0] > 0.0 && hip_v[0] > 0.0);
    assert_true(tp < tm && tp > 0.1 * tm);
    /* the collision slows the hip's forward motion but does not reverse it */
    const double hip_pre[2] = {p.r_m * cos(q[0]) * dq[0], -p.r_m * sin(q[0]) * dq[0]};
    assert_true(hip_pre[0] > hip_v[0]);
}

/* Normal walking states (torso leaning forward a little, stance leg rotating forward,
 * swing leg swinging forward): the ground always pushes up. */
static void test_fz_positive_on_walking_states(void **state)
{
    (void)state;
    const model_params_t *p = params_set(0);
    for (int n = 0; n < 1000; n++) {
        const double t1 = urand(0.25, 0.5);
        const double q[3] = {t1, -t1, urand(0.0, 0.6)};
        const double dq[3] = {urand(0.8, 2.0), urand(-3.0, -1.0), urand(-0.8, 0.3)};
        double qp[3], dqp[3], F[2];
        assert_int_equal(model_impact(p, q, dq, qp, dqp, F), MODEL_OK);
        assert_true(F[1] > 0.0);
    }
}

/* Bad parameters and NULL arguments are refused with their codes, outputs untouched. */
static void test_impact_rejects_bad_arguments(void **state)
{
    (void)state;
    const double q[3] = {0.3, -0.3, 0.1}, dq[3] = {1, -1, 0};
    double qp[3] = {7, 7, 7}, dqp[3] = {7, 7, 7}, F[2] = {7, 7};
    model_params_t p = MODEL_PARAMS_DEFAULT;
    p.mt_kg = -1.0;
    assert_int_equal(model_impact(&p, q, dq, qp, dqp, F), MODEL_EPARAM_MT);
    assert_int_equal(model_impact_extended(&p, q, dq, dqp, F), MODEL_EPARAM_MT);
    p = MODEL_PARAMS_DEFAULT;
    p.r_m = (double)NAN;
    assert_int_equal(model_impact(&p, q, dq, qp, dqp, F), MODEL_EPARAM_R);
    assert_true(qp[0] == 7 && dqp[0] == 7 && F[0] == 7);
    assert_int_equal(model_impact(NULL, q, dq, qp, dqp, F), MODEL_ENULL);
    assert_int_equal(model_impact(&MODEL_PARAMS_DEFAULT, q, dq, NULL, dqp, F), MODEL_ENULL);
    assert_int_equal(model_impact(&MODEL_PARAMS_DEFAULT, q, dq, qp, NULL, F), MODEL_ENULL);
    assert_int_equal(model_impact_extended(&MODEL_PARAMS_DEFAULT, q, NULL, dqp, F), MODEL_ENULL);
    const double qbad[3] = {(double)NAN, 0.0, 0.0};
    assert_int_equal(model_impact(&MODEL_PARAMS_DEFAULT, qbad, dq, qp, dqp, F), MODEL_EIMPACT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_eq8_equals_extended_solve),
        cmocka_unit_test(test_impulse_is_momentum_jump),
        cmocka_unit_test(test_angular_momentum_about_new_stance_foot_conserved),
        cmocka_unit_test(test_kinetic_energy_never_increases_and_q_relabelled),
        cmocka_unit_test(test_book_gait_impact_is_plausible),
        cmocka_unit_test(test_fz_positive_on_walking_states),
        cmocka_unit_test(test_impact_rejects_bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
