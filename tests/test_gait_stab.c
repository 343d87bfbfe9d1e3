/* test_gait_stab.c - closed-loop Poincare map: eigenvalues, the default gait is stable, the book gait's published fixed points */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "host_sim/gait_io.h"
#include "host_sim/gait_stab.h"
#include "host_sim/gait_textbook.h"
#include "host_sim/gait_zd.h"

/* Companion matrix of prod (l - r_i) for known roots: its spectrum is exactly the roots. */
static void test_eigenvalues_of_known_spectrum(void **state)
{
    (void)state;
    const double rr[5] = {0.5, -0.3, 0.1, 0.2, 0.2}, ri[5] = {0, 0, 0, 0.4, -0.4};
    double pr[6] = {1, 0, 0, 0, 0, 0}, pi_[6] = {0}; /* coefficients, highest first, complex */
    for (int k = 0; k < 5; k++) /* multiply by (l - r_k) */
        for (int j = k + 1; j >= 1; j--) {
            const double ar = pr[j] - (rr[k] * pr[j - 1] - ri[k] * pi_[j - 1]);
            const double ai = pi_[j] - (rr[k] * pi_[j - 1] + ri[k] * pr[j - 1]);
            pr[j] = ar, pi_[j] = ai;
        }
    double A[5][5] = {{0}}, re[5], im[5];
    for (int j = 0; j < 5; j++) A[0][j] = -pr[j + 1];
    for (int i = 1; i < 5; i++) A[i][i - 1] = 1.0;
    assert_int_equal(gait_stab_eigenvalues(A, re, im), 0);
    for (int k = 0; k < 5; k++) { /* each known root is found (1e-9: well-separated simple roots) */
        double best = 1e9;
        for (int i = 0; i < 5; i++) best = fmin(best, hypot(re[i] - rr[k], im[i] - ri[k]));
        assert_true(best < 1e-9);
    }
}

static double spectral_radius(double J[GAIT_STAB_N][GAIT_STAB_N])
{
    double re[GAIT_STAB_N], im[GAIT_STAB_N], rho = 0.0;
    assert_int_equal(gait_stab_eigenvalues(J, re, im), 0);
    for (int i = 0; i < GAIT_STAB_N; i++) rho = fmax(rho, hypot(re[i], im[i]));
    return rho;
}

/* The committed default gait, contact rule, PD: the full closed loop has a fixed point at
 * the designed orbit and is stable; its dominant eigenvalue is the restricted map's
 * delta^2 (the transverse dynamics converge within the step), computed independently by
 * quadrature in gait_zd. */
static void test_default_gait_is_stable(void **state)
{
    (void)state;
    gait_t g;
    gait_zd_t z;
    gait_stab_cfg_t cfg;
    char err[256];
    if (gait_read("host_sim/gaits/default.gait", &g, err, sizeof err) != 0) fail_msg("%s", err);
    assert_int_equal(gait_zd_analyse(&g, &MODEL_PARAMS_DEFAULT, 400, &z), 0);
    gait_stab_cfg_default(&cfg);
    cfg.ctl.u_max_nm = 0.0;
    gait_to_ref(&g, &cfg.gait);
    double sp, bt[3], bs[3], q[3], dq[3], x[GAIT_STAB_N], J[GAIT_STAB_N][GAIT_STAB_N], res;
    (void)ref_phase(&cfg.gait, 0.0, &sp);
    ref_bezier(cfg.gait.alpha_rad[0], g.degree, 1.0, bt);
    ref_bezier(cfg.gait.alpha_rad[1], g.degree, 1.0, bs);
    const double w = 1.05 * z.dtheta1_minus_rad_s; /* start 5 % off */
    q[0] = g.theta1_minus_rad, q[1] = bs[0], q[2] = bt[0];
    dq[0] = w, dq[1] = bs[1] * sp * w, dq[2] = bt[1] * sp * w;
    gait_stab_to_section(&cfg, q, dq, x);
    assert_true(gait_stab_fixed_point(&cfg, x, J, 10, &res) > 0);
    /* the fixed point is the designed orbit (RK4 1e-4 s, torque held 1e-4 s: 1e-3) */
    assert_true(fabs(x[2] - z.dtheta1_minus_rad_s) < 1e-3 * z.dtheta1_minus_rad_s);
    const double rho = spectral_radius(J);
    assert_true(rho < 1.0);
    assert_true(fabs(rho - z.delta2) < 0.02);
}

/* Published (docs/model.md reference gaits, g = 9.8, theta rule at pi/8, continuous-time control). */
static void book_fixed_point(ref_fb_t fb, double dth1_pub, double period_pub)
{
    gait_t g;
    gait_stab_cfg_t cfg;
    gait_stab_step_t info;
    gait_book(&g);
    gait_stab_cfg_default(&cfg);
    cfg.ctl.fb = fb;
    cfg.ctl.u_max_nm = 0.0;
    cfg.ctl.p.g_m_s2 = 9.8;
    cfg.plant.model.g_m_s2 = 9.8;
    cfg.plant.rule = PLANT_RULE_THETA;
    cfg.plant.theta1d_rad = GAIT_BOOK_THETA1D_RAD;
    gait_to_ref(&g, &cfg.gait);
    /* start from the published finite-time pre-impact state, 3 % slow */
    double x[GAIT_STAB_N] = {-GAIT_BOOK_THETA1D_RAD, 0.49647, 0.97 * 1.5499, -2.03162, -0.43151}, xn[GAIT_STAB_N];
    double J[GAIT_STAB_N][GAIT_STAB_N], res;
    assert_true(gait_stab_fixed_point(&cfg, x, J, 10, &res) > 0);
    assert_int_equal(gait_stab_map(&cfg, x, xn, &info), 0);
    /* brief: within 0.5 % of the published figures */
    if (fabs(x[2] - dth1_pub) > 0.005 * dth1_pub || fabs(info.period_s - period_pub) > 0.005 * period_pub)
        fail_msg("fixed point dtheta1- %.5f (published %.4f), period %.5f (published %.4f)", x[2], dth1_pub, info.period_s,
                 period_pub);
    assert_true(spectral_radius(J) < 1.0);
    assert_int_equal(info.invalid, 0);
}

static void test_book_gait_pd_fixed_point(void **state)
{
    (void)state;
    book_fixed_point(REF_FB_PD, 1.5525, 1.1085);
}

static void test_book_gait_finite_time_fixed_point(void **state)
{
    (void)state;
    book_fixed_point(REF_FB_FINITE_TIME, 1.5499, 1.122);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_eigenvalues_of_known_spectrum),
        cmocka_unit_test(test_default_gait_is_stable),
        cmocka_unit_test(test_book_gait_pd_fixed_point),
        cmocka_unit_test(test_book_gait_finite_time_fixed_point),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
