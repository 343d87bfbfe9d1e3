/* test_ref_ctl.c - reference controller: its model copy vs model/, decoupling yddot = v, CTC residual, hybrid invariance */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "host_sim/gait_textbook.h"
#include "host_sim/gait_io.h"
#include "host_sim/gait_zd.h"
#include "model/model.h"
#include "host_sim/ref_ctl.h"

static double urand(unsigned *seed, double lo, double hi)
{
    *seed = *seed * 1103515245u + 12345u;
    return lo + (hi - lo) * (double)((*seed >> 8) & 0xffffu) / 65535.0;
}

static void cfg_for(ref_ctl_cfg_t *c) { gait_zd_ref_cfg(&MODEL_PARAMS_DEFAULT, c); }

static void test_model_copy_matches_model(void **state)
{
    (void)state;
    ref_ctl_cfg_t c;
    cfg_for(&c);
    unsigned seed = 7;
    for (int n = 0; n < 500; n++) {
        double q[3], dq[3], b[3], D1[3][3], D2[3][3], c1[3], c2[3], g1[3], g2[3], x1[3], x2[3];
        for (int i = 0; i < 3; i++) {
            q[i] = urand(&seed, -3.0, 3.0);
            dq[i] = urand(&seed, -5.0, 5.0);
            b[i] = urand(&seed, -100.0, 100.0);
        }
        ref_dyn_D(&c.p, q, D1);
        model_D(&MODEL_PARAMS_DEFAULT, q, D2);
        ref_dyn_Cdq(&c.p, q, dq, c1);
        model_Cdq(&MODEL_PARAMS_DEFAULT, q, dq, c2);
        ref_dyn_G(&c.p, q, g1);
        model_G(&MODEL_PARAMS_DEFAULT, q, g2);
        ref_dyn_solve(D1, b, x1);
        model_solve_D(&MODEL_PARAMS_DEFAULT, q, b, x2);
        /* 1e-12 relative to magnitudes <= ~320: a few ulps of independent evaluation orders */
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) assert_true(fabs(D1[i][j] - D2[i][j]) < 1e-12);
            assert_true(fabs(c1[i] - c2[i]) < 1e-12 * 100);
            assert_true(fabs(g1[i] - g2[i]) < 1e-12 * 320);
            assert_true(fabs(x1[i] - x2[i]) < 1e-12 * 100);
        }
    }
}

/* ydot as a function of the state, from the controller's own output. */
static void ydot_of(const ref_gait_t *g, const ref_ctl_cfg_t *c, const double q[3], const double dq[3], double yd[2])
{
    double u[2];
    ref_ctl_out_t o;
    (void)ref_ctl_step(g, c, q, dq, u, &o);
    yd[0] = o.dy_rad_s[0];
    yd[1] = o.dy_rad_s[1];
}

/* yddot = d(ydot)/dq dq + d(ydot)/d(dq) ddq by central differences (h = 1e-6: truncation
 * ~h^2 * |third derivative| < 1e-9, rounding ~1e-16 * 10 / h = 1e-9). */
static void yddot_fd(const ref_gait_t *g, const ref_ctl_cfg_t *c, const double q[3], const double dq[3],
                     const double ddq[3], double ydd[2])
{
    const double h = 1e-6;
    ydd[0] = ydd[1] = 0.0;
    for (int j = 0; j < 3; j++) {
        double qp[3] = {q[0], q[1], q[2]}, qm[3] = {q[0], q[1], q[2]}, vp[3] = {dq[0], dq[1], dq[2]},
               vm[3] = {dq[0], dq[1], dq[2]}, a[2], b[2], e[2], f[2];
        qp[j] += h;
        qm[j] -= h;
        vp[j] += h;
        vm[j] -= h;
        ydot_of(g, c, qp, dq, a);
        ydot_of(g, c, qm, dq, b);
        ydot_of(g, c, q, vp, e);
        ydot_of(g, c, q, vm, f);
        for (int k = 0; k < 2; k++) ydd[k] += (a[k] - b[k]) / (2 * h) * dq[j] + (e[k] - f[k]) / (2 * h) * ddq[j];
    }
}

static void random_state(unsigned *seed, const gait_t *gt, double q[3], double dq[3])
{
    q[0] = urand(seed, gt->theta1_plus_rad + 0.02, gt->theta1_minus_rad - 0.02); /* inside: no clamp kink */
    q[1] = -q[0] + urand(seed, -0.2, 0.2);
    q[2] = urand(seed, 0.2, 0.7);
    dq[0] = urand(seed, 0.5, 2.0);
    dq[1] = urand(seed, -3.0, 3.0);
    dq[2] = urand(seed, -1.5, 1.5);
}

static void test_decoupling_gives_yddot_equal_v(void **state)
{
    (void)state;
    gait_t gt;
    ref_gait_t g;
    ref_ctl_cfg_t c;
    gait_book(&gt);
    gait_to_ref(&gt, &g);
    unsigned seed = 11;
    for (int law = 0; law < 3; law++) {
        cfg_for(&c);
        c.law = law == 1 ? REF_LAW_CTC : REF_LAW_HZD;
        c.fb = law == 2 ? REF_FB_FINITE_TIME : REF_FB_PD;
        for (int n = 0; n < 40; n++) {
            double q[3], dq[3], u[2], ddq[3], ydd[2], w[3];
            ref_ctl_out_t o;
            random_state(&seed, &gt, q, dq);
            assert_int_equal(ref_ctl_step(&g, &c, q, dq, u, &o), 0);
            model_qddot(&MODEL_PARAMS_DEFAULT, q, dq, u, ddq);
            yddot_fd(&g, &c, q, dq, ddq, ydd);
            /* the expected v, written out from the formulas of docs/controller.md and docs/model.md */
            double v[2];
            for (int k = 0; k < 2; k++) {
                const double y = o.y_rad[k], yd = o.dy_rad_s[k];
                if (law == 2) {
                    const double x2 = 0.1 * yd, a = 0.9;
                    const double phi = y + copysign(pow(fabs(x2), 2 - a), x2) / (2 - a);
                    const double psi = -copysign(pow(fabs(x2), a), x2) - copysign(pow(fabs(phi), a / (2 - a)), phi);
                    v[k] = psi / 0.01;
                } else {
                    v[k] = -100.0 * y - 20.0 * yd;
                }
            }
            /* CTC leaves out C dq: yddot - v = -H D^-1 C dq exactly (H row k: dy_k/d(dq)) */
            double resid[2] = {0, 0};
            if (law == 1) {
                double cdq[3];
                model_Cdq(&MODEL_PARAMS_DEFAULT, q, dq, cdq);
                model_solve_D(&MODEL_PARAMS_DEFAULT, q, cdq, w);
                double sp, bt[3], bs[3];
                const double s = ref_phase(&g, q[0], &sp);
                ref_bezier(g.alpha_rad[0], g.degree, s, bt);
                ref_bezier(g.alpha_rad[1], g.degree, s, bs);
                resid[0] = -(-bt[1] * sp * w[0] + w[2]);
                resid[1] = -(-bs[1] * sp * w[0] + w[1]);
            }
            for (int k = 0; k < 2; k++) {
                if (fabs(ydd[k] - v[k] - resid[k]) > 1e-5 * (1 + fabs(v[k])))
                    fail_msg("law %d case %d out %d: yddot %.9g, v %.9g, resid %.9g", law, n, k, ydd[k], v[k], resid[k]);
            }
            assert_true(o.det_lglfh < -0.3 && o.det_lglfh > -0.8); /* notes: gait range [-0.66, -0.37] */
        }
    }
}

static void test_saturation_and_singular_flag(void **state)
{
    (void)state;
    gait_t gt;
    ref_gait_t g;
    ref_ctl_cfg_t c;
    gait_book(&gt);
    gait_to_ref(&gt, &g);
    cfg_for(&c);
    c.u_max_nm = 65.0;
    c.kp_per_s2 = 1e4;
    const double q[3] = {0.0, 0.5, 0.3}, dq[3] = {1.0, 0.0, 0.0};
    double u[2];
    ref_ctl_out_t o;
    (void)ref_ctl_step(&g, &c, q, dq, u, &o);
    /* y_swing = 0.5 - b_swing(s) with Kp = 1e4: a torque far beyond 65 before the clip */
    assert_true(fabs(o.u_unsat_nm[0]) > 65.0 || fabs(o.u_unsat_nm[1]) > 65.0);
    assert_int_equal(o.saturated, 1);
    assert_true(fabs(u[0]) <= 65.0 && fabs(u[1]) <= 65.0);
    c.det_min = 10.0; /* above any |det|: flagged singular, u = 0 */
    assert_int_equal(ref_ctl_step(&g, &c, q, dq, u, &o), 1);
    assert_true(u[0] == 0.0 && u[1] == 0.0);
}

/* Hybrid invariance of the committed generated gait, checked with the extended-coordinate
 * impact (independent of eq 8) and finite-difference Bezier slopes. */
static void test_generated_gait_is_hybrid_invariant(void **state)
{
    (void)state;
    gait_t gt;
    ref_gait_t g;
    char err[256];
    if (gait_read("host_sim/gaits/default.gait", &gt, err, sizeof err) != 0) fail_msg("%s", err);
    gait_to_ref(&gt, &g);
    const double h = 1e-6;
    double b0[3], b1[3], bh[3], sp;
    (void)ref_phase(&g, 0.0, &sp);
    /* s = 1: on the ground in front; post-impact configuration = R q- */
    ref_bezier(g.alpha_rad[1], g.degree, 1.0, b1);
    ref_bezier(g.alpha_rad[0], g.degree, 1.0, b0);
    const double qm[3] = {g.theta1_minus_rad, b1[0], b0[0]};
    assert_true(fabs(cos(qm[0]) - cos(qm[1])) < 1e-12 && sin(qm[0]) - sin(qm[1]) > 0.3);
    /* pre-impact velocity along the surface: finite difference of q(theta1) */
    double bt_m[3], bs_m[3];
    ref_bezier(g.alpha_rad[0], g.degree, 1.0 - h * sp, bt_m);
    ref_bezier(g.alpha_rad[1], g.degree, 1.0 - h * sp, bs_m);
    const double dqm[3] = {1.0, (b1[0] - bs_m[0]) / h, (b0[0] - bt_m[0]) / h};
    double dqp[3], imp[2];
    assert_int_equal(model_impact_extended(&MODEL_PARAMS_DEFAULT, qm, dqm, dqp, imp), MODEL_OK);
    ref_bezier(g.alpha_rad[0], g.degree, 0.0, b0);
    ref_bezier(g.alpha_rad[1], g.degree, 0.0, b1);
    assert_true(fabs(g.theta1_plus_rad - qm[1]) < 1e-12 && fabs(b1[0] - qm[0]) < 1e-12 && fabs(b0[0] - qm[2]) < 1e-12);
    ref_bezier(g.alpha_rad[0], g.degree, h * sp, bh);
    const double c_torso = (bh[0] - b0[0]) / h;
    ref_bezier(g.alpha_rad[1], g.degree, h * sp, bh);
    const double c_swing = (bh[0] - b1[0]) / h;
    /* one-sided differences: error ~h * |q''| ~ 1e-5 */
    assert_true(dqp[0] > 0);
    assert_true(fabs(dqp[1] / dqp[0] - c_swing) < 1e-4);
    assert_true(fabs(dqp[2] / dqp[0] - c_torso) < 1e-4);
    assert_true(gait_zd_invariance_residual(&gt, &MODEL_PARAMS_DEFAULT) < 1e-9);
    /* the book gait is not invariant (its torso polynomial differs at +-pi/8) */
    gait_book(&gt);
    assert_true(gait_zd_invariance_residual(&gt, &MODEL_PARAMS_DEFAULT) > 1e-2);
}

/* delta of the restricted map = ratio of angular momenta about the stance foot across the
 * impact, computed from model_ang_mom_* (point-mass sums, independent of D). */
static void test_delta_from_angular_momentum(void **state)
{
    (void)state;
    gait_t gt;
    ref_gait_t g;
    gait_zd_t z;
    char err[256];
    if (gait_read("host_sim/gaits/default.gait", &gt, err, sizeof err) != 0) fail_msg("%s", err);
    gait_to_ref(&gt, &g);
    assert_int_equal(gait_zd_analyse(&gt, &MODEL_PARAMS_DEFAULT, 200, &z), 0);
    double bt[3], bs[3], sp, qp[3], dqp[3], imp[2];
    (void)ref_phase(&g, 0.0, &sp);
    ref_bezier(g.alpha_rad[0], g.degree, 1.0, bt);
    ref_bezier(g.alpha_rad[1], g.degree, 1.0, bs);
    const double qm[3] = {g.theta1_minus_rad, bs[0], bt[0]}, dqm[3] = {1.0, bs[1] * sp, bt[1] * sp};
    assert_int_equal(model_impact(&MODEL_PARAMS_DEFAULT, qm, dqm, qp, dqp, imp), MODEL_OK);
    const double sm = model_ang_mom_stance(&MODEL_PARAMS_DEFAULT, qm, dqm);
    const double sp2 = model_ang_mom_stance(&MODEL_PARAMS_DEFAULT, qp, dqp);
    const double d2 = (sp2 / sm) * (sp2 / sm);
    assert_true(fabs(d2 - z.delta2) < 1e-9);
    /* and conservation about the landing foot (a property of the impact) */
    assert_true(fabs(model_ang_mom_swing_foot(&MODEL_PARAMS_DEFAULT, qm, dqm) - sp2) < 1e-9 * fabs(sp2));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_model_copy_matches_model),
        cmocka_unit_test(test_decoupling_gives_yddot_equal_v),
        cmocka_unit_test(test_saturation_and_singular_flag),
        cmocka_unit_test(test_generated_gait_is_hybrid_invariant),
        cmocka_unit_test(test_delta_from_angular_momentum),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
