/* test_ctl_bezier.c - fixed-point Bezier value and derivatives against a double Bernstein reference */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "firmware/ctl.h"
#include "firmware/gaits.h"
#include "tests/testutil.h"

#define P29 (1.0 / 536870912.0) /* 2^-29 */
#define P28 (2.0 * P29)
#define P26 (8.0 * P29)
#define P23 (64.0 * P29)
#define P22 (128.0 * P29)

static double binom(int n, int k)
{
    double r = 1.0;
    for (int i = 1; i <= k; i++) r = r * (double)(n - k + i) / (double)i;
    return r;
}

/* Reference: the Bernstein sums of docs/controller.md written out directly (not de
 * Casteljau), derivatives from differentiating each basis polynomial term by term. */
static void ref_bezier(const double *a, int m, double s, double *b, double *db, double *d2b)
{
    *b = *db = *d2b = 0.0;
    for (int i = 0; i <= m; i++) {
        double c = a[i] * binom(m, i);
        double si = pow(s, i), ti = pow(1.0 - s, m - i);
        *b += c * si * ti;
        /* d/ds s^i (1-s)^(m-i) */
        double dsi = i > 0 ? i * pow(s, i - 1) : 0.0;
        double dti = (m - i) > 0 ? -(m - i) * pow(1.0 - s, m - i - 1) : 0.0;
        double d2si = i > 1 ? i * (i - 1) * pow(s, i - 2) : 0.0;
        double d2ti = (m - i) > 1 ? (m - i) * (m - i - 1) * pow(1.0 - s, m - i - 2) : 0.0;
        *db += c * (dsi * ti + si * dti);
        *d2b += c * (d2si * ti + 2.0 * dsi * dti + si * d2ti);
    }
}

static double urand(double lo, double hi) { return test_urand_libc(lo, hi); }

/*
 * Error bounds from the arithmetic (each rounding at most 1/2 LSB; a lerp is a convex
 * combination, so it passes earlier errors on without growing them):
 *   b:   M levels of rounding in Q2.29                       -> M/2 LSB(2^-29)
 *   b':  difference to Q3.28 (1/2) + (M-1)/2 levels, times M, + 1/2 LSB of Q5.26
 *   b'': difference to Q5.26 (1/2) + (M-2)/2 levels, times M(M-1), + 1/2 LSB of Q8.23
 * plus 1e-12 for the double reference itself.
 */
static double bound_b(int m) { return 0.5 * m * P29 + 1e-12; }
static double bound_db(int m) { return m * 0.5 * m * P28 + 0.5 * P26 + 1e-12; }
static double bound_d2b(int m) { return m * (m - 1) * 0.5 * (m - 1) * P26 + 0.5 * P23 + 1e-11; }

static void test_bezier_matches_bernstein_reference_within_lsb_bound(void **state)
{
    (void)state;
    srand(12345);
    double worst[3] = {0, 0, 0};
    for (int trial = 0; trial < 4000; trial++) {
        int m = 3 + trial % 4;
        q2_29_t a_fx[GAIT_MAX_DEGREE + 1] = {0};
        double a[GAIT_MAX_DEGREE + 1] = {0};
        /* a common offset up to 2.5 rad plus spreads up to 1.2 rad: the values span most
         * of Q2.29 while b' (<= 6 * 2.4) and b'' (<= 30 * 4.8) stay inside Q5.26 and Q8.23 */
        double c = urand(-2.5, 2.5);
        for (int i = 0; i <= m; i++) {
            a[i] = c + urand(-1.2, 1.2);
            a_fx[i] = (q2_29_t)lround(a[i] / P29);
            a[i] = a_fx[i] * P29; /* the reference sees exactly the quantised alphas */
        }
        double s = (trial % 50 == 0) ? (trial % 100 == 0 ? 0.0 : 1.0) : urand(0.0, 1.0);
        q1_30_t s_fx = (q1_30_t)lround(s * 1073741824.0);
        s = s_fx / 1073741824.0;
        ctl_bezier_t out;
        ctl_bezier_eval(a_fx, m, s_fx, &out);
        double b, db, d2b;
        ref_bezier(a, m, s, &b, &db, &d2b);
        double e0 = fabs(out.b_rad * P29 - b), e1 = fabs(out.db_ds_rad * P26 - db), e2 = fabs(out.d2b_ds2_rad * P23 - d2b);
        assert_true(e0 <= bound_b(m));
        assert_true(e1 <= bound_db(m));
        assert_true(e2 <= bound_d2b(m));
        worst[0] = fmax(worst[0], e0 / P29);
        worst[1] = fmax(worst[1], e1 / P26);
        worst[2] = fmax(worst[2], e2 / P23);
    }
    print_message("worst errors: b %.2f LSB(Q2.29), b' %.2f LSB(Q5.26), b'' %.2f LSB(Q8.23)\n", worst[0], worst[1],
                  worst[2]);
}

static void test_bezier_interpolates_endpoints(void **state)
{
    (void)state;
    srand(777);
    for (int trial = 0; trial < 200; trial++) {
        int m = 3 + trial % 4;
        q2_29_t a[GAIT_MAX_DEGREE + 1] = {0};
        double c = urand(-2.5, 2.5);
        for (int i = 0; i <= m; i++) a[i] = (q2_29_t)lround((c + urand(-1.2, 1.2)) / P29);
        ctl_bezier_t b0, b1;
        ctl_bezier_eval(a, m, 0, &b0);
        ctl_bezier_eval(a, m, FX_ONE_Q1_30, &b1);
        /* b(0) = alpha_0 and b(1) = alpha_M exactly (every lerp at s = 0 or 1 is exact) */
        assert_int_equal(b0.b_rad, a[0]);
        assert_int_equal(b1.b_rad, a[m]);
        /* b'(0) = M (alpha_1 - alpha_0), b'(1) = M (alpha_M - alpha_{M-1}): two roundings */
        double d0 = m * ((double)a[1] - a[0]) * P29, d1 = m * ((double)a[m] - a[m - 1]) * P29;
        assert_true(fabs(b0.db_ds_rad * P26 - d0) <= m * 0.5 * P28 + 0.5 * P26);
        assert_true(fabs(b1.db_ds_rad * P26 - d1) <= m * 0.5 * P28 + 0.5 * P26);
        /* b''(0) = M (M-1) (alpha_2 - 2 alpha_1 + alpha_0) */
        double dd0 = m * (m - 1) * ((double)a[2] - 2.0 * a[1] + a[0]) * P29;
        assert_true(fabs(b0.d2b_ds2_rad * P23 - dd0) <= m * (m - 1) * 0.5 * P26 + 0.5 * P23);
    }
}

static void test_bezier_clamps_phase_and_rejects_bad_degree(void **state)
{
    (void)state;
    q2_29_t a[GAIT_MAX_DEGREE + 1] = {FX_Q2_29(0.1), FX_Q2_29(-0.3), FX_Q2_29(0.7), FX_Q2_29(0.2), 0, 0, 0};
    ctl_bezier_t lo, at0, hi, at1, bad;
    ctl_bezier_eval(a, 3, -FX_Q1_30(0.2), &lo);
    ctl_bezier_eval(a, 3, 0, &at0);
    ctl_bezier_eval(a, 3, FX_Q1_30(1.5), &hi);
    ctl_bezier_eval(a, 3, FX_ONE_Q1_30, &at1);
    assert_int_equal(lo.b_rad, at0.b_rad);
    assert_int_equal(lo.db_ds_rad, at0.db_ds_rad);
    assert_int_equal(lo.d2b_ds2_rad, at0.d2b_ds2_rad);
    assert_int_equal(hi.b_rad, at1.b_rad);
    assert_int_equal(hi.d2b_ds2_rad, at1.d2b_ds2_rad);
    /* derivatives are not zeroed at the clamp (docs/controller.md) */
    assert_true(at1.db_ds_rad != 0);
    for (int m = -1; m <= 8; m++) {
        if (m >= 3 && m <= GAIT_MAX_DEGREE) continue;
        ctl_bezier_eval(a, m, FX_Q1_30(0.5), &bad);
        assert_int_equal(bad.b_rad, 0);
        assert_int_equal(bad.db_ds_rad, 0);
        assert_int_equal(bad.d2b_ds2_rad, 0);
    }
}

/* Coefficients whose derivatives exceed Q5.26 / Q8.23 saturate, never wrap. */
static void test_bezier_derivatives_saturate_out_of_range(void **state)
{
    (void)state;
    /* alternating +-3.9: b'(0) = 6 * (-7.8) = -46.8 < -32, b''(0) = 30 * 15.6 = 468 > 256 */
    q2_29_t a[GAIT_MAX_DEGREE + 1];
    for (int i = 0; i <= 6; i++) a[i] = (i % 2 == 0) ? FX_Q2_29(3.9) : FX_Q2_29(-3.9);
    ctl_bezier_t b;
    ctl_bezier_eval(a, 6, 0, &b);
    assert_int_equal(b.b_rad, a[0]);
    assert_int_equal(b.db_ds_rad, INT32_MIN);
    assert_int_equal(b.d2b_ds2_rad, INT32_MAX);
}

/* The book gait's Bezier header against the polynomials of docs/model.md, evaluated
 * here in theta1 directly (an independent derivation of the same curve). Tolerance: 13
 * coefficients each rounded to 1/2 LSB of Q2.29 plus the evaluation bounds above. */
static void test_book_gait_header_equals_book_polynomials(void **state)
{
    (void)state;
    const double a[8] = {0.512, 0.073, 0.035, -0.819, -2.27, 3.26, 3.11, 1.89};
    const double t1d = M_PI / 8.0, span = 2.0 * t1d;
    assert_int_equal(GAIT_BOOK.degree, 5);
    assert_true(fabs(GAIT_BOOK.theta1_plus_rad * P29 + t1d) <= P29);
    assert_true(fabs(GAIT_BOOK.theta1_minus_rad * P29 - t1d) <= P29);
    for (int j = 0; j <= 100; j++) {
        double s = j / 100.0, t = -t1d + span * s;
        double p = a[4] + a[5] * t + a[6] * t * t + a[7] * t * t * t, dp = a[5] + 2 * a[6] * t + 3 * a[7] * t * t;
        double d2p = 2 * a[6] + 6 * a[7] * t, w = t * t - t1d * t1d;
        double th3 = a[0] + a[1] * t + a[2] * t * t + a[3] * t * t * t;
        double dth3 = (a[1] + 2 * a[2] * t + 3 * a[3] * t * t) * span, d2th3 = (2 * a[2] + 6 * a[3] * t) * span * span;
        double th2 = -t + p * w, dth2 = (-1.0 + dp * w + p * 2 * t) * span;
        double d2th2 = (d2p * w + 4 * dp * t + 2 * p) * span * span;
        q1_30_t s_fx = (q1_30_t)lround(s * 1073741824.0);
        ctl_bezier_t b0, b1;
        ctl_bezier_eval(GAIT_BOOK.alpha_rad[0], 5, s_fx, &b0);
        ctl_bezier_eval(GAIT_BOOK.alpha_rad[1], 5, s_fx, &b1);
        double tol_b = 8 * P29, tol_db = 5 * 6 * P29 + bound_db(5) + 1e-9, tol_d2b = 20 * 12 * P29 + bound_d2b(5) + 1e-8;
        /* s_fx itself is s rounded to 2^-31: its effect |b'| 2^-31 < 1e-9 is in the slack */
        assert_true(fabs(b0.b_rad * P29 - th3) <= tol_b + 1e-9);
        assert_true(fabs(b1.b_rad * P29 - th2) <= tol_b + 1e-8);
        assert_true(fabs(b0.db_ds_rad * P26 - dth3) <= tol_db);
        assert_true(fabs(b1.db_ds_rad * P26 - dth2) <= tol_db);
        assert_true(fabs(b0.d2b_ds2_rad * P23 - d2th3) <= tol_d2b);
        assert_true(fabs(b1.d2b_ds2_rad * P23 - d2th2) <= tol_d2b);
    }
}

static void test_phase_is_zero_one_at_the_ends_and_clamped(void **state)
{
    (void)state;
    const gait_fx_t *g = &GAIT_BOOK;
    assert_int_equal(ctl_phase(g, g->theta1_plus_rad), 0);
    /* at theta1_minus: 1 within the Q5.26 rounding of ds/dtheta1 (2^-27 relative to 1.27 * 0.785) */
    assert_true(labs((long)ctl_phase(g, g->theta1_minus_rad) - (long)FX_ONE_Q1_30) <= 16);
    assert_int_equal(ctl_phase(g, g->theta1_plus_rad - FX_Q2_29(0.1)), 0);
    assert_int_equal(ctl_phase(g, g->theta1_minus_rad + FX_Q2_29(0.1)), FX_ONE_Q1_30);
    assert_true(labs((long)ctl_phase(g, 0) - (long)FX_Q1_30(0.5)) <= 16);
}

/*
 * The fused law's Bezier (ctl_prepare_hzd / _ctc: gait elevated to degree 6, derivative weights
 * differenced, scaled by s', s'^2 and elevated to degree 6, each weight set stored minus
 * its middle weight c; ctl_law_fast: all but B_3 of the degree-6 Bernstein basis from 12
 * rounded products and three six-term dot products per output) against the double Bernstein
 * sums. Read through the law: with q = 0, y_k = -b_k(s), h1_k = -b_k'(s) s'; the curvature -b_k'' s'^2 dtheta1^2
 * is lf2h_k(dtheta1 = 1) - lf2h_k(dtheta1 = 0) for the law without Coriolis (the rest of
 * Lf^2 h does not depend on dtheta1; at dtheta1 = 1 the product with dtheta1^2 = 2^23 is
 * exact).
 * Bounds. Basis: each B_i = C(6, i) x (a product of two factors rounded once), the
 * factors s^2, t^2 (0.5 LSB of Q1.30), s^4, t^4 (1.5), u = s t (Q0.32: 0.125), u^2 (LSB 2^-34:
 * 0.094): |err B_i| <= 2.5, 6.0, 9.4, -, 9.4, 6.0, 2.5 LSB for i != 3, sum E = 35.8 LSB of
 * Q1.30 (B_3 is not computed). A sum c + sum_{i != 3} w_i B_i then errs by <= max_i |w_i| E
 * 2^-30 (|w_i| = distance to the middle weight c) + the weights' own rounding (0.5 LSB of
 * their format; w1 and w2 are scaled by s' from a value rounded to 0.5 LSB: + 0.5 s', + 0.5 s'^2 LSB) + 0.5 LSB final
 * rounding (the degree elevation in Q18.45 adds < 2^-40 rad). The spreads below keep b'
 * inside Q5.26 and b'' s'^2 inside Q9.22.
 */
static void test_fast_law_bezier_matches_bernstein_reference(void **state)
{
    (void)state;
    srand(4711);
    const ctl_gains_t gains = {FX_Q16_15(100.0), FX_Q16_15(20.0)};
    double worst[3] = {0, 0, 0};
    for (int trial = 0; trial < 2000; trial++) {
        const int m = 3 + trial % 4;
        gait_fx_t g = {0};
        g.degree = m;
        g.theta1_plus_rad = FX_Q2_29(-0.4);
        g.theta1_minus_rad = FX_Q2_29(0.4);
        g.ds_dtheta1_per_rad = FX_Q5_26(1.25);
        const double sp = g.ds_dtheta1_per_rad * P26;
        double a[2][GAIT_MAX_DEGREE + 1] = {{0}};
        for (int k = 0; k < 2; k++) {
            const double c = urand(-2.0, 2.0), spread = (trial % 3 == 0) ? 0.5 : 0.15;
            for (int i = 0; i <= m; i++) {
                g.alpha_rad[k][i] = (q2_29_t)lround((c + urand(-spread, spread)) / P29);
                a[k][i] = g.alpha_rad[k][i] * P29;
            }
        }
        ctl_prep_t prep;
        ctl_prepare_ctc(&g, &MODEL_FX_PARAMS_DEFAULT, &gains, &prep);
        assert_false(prep.bad);
        /* the ends, one LSB inside them (where the law's scaled operands 4 s, 4 t are
         * largest) and random phases */
        const q1_30_t s_fx = (trial % 50 == 0)    ? (trial % 100 == 0 ? 0 : FX_ONE_Q1_30)
                             : (trial % 50 == 25) ? (trial % 100 == 25 ? 1 : FX_ONE_Q1_30 - 1)
                                                  : (q1_30_t)lround(urand(0.0, 1.0) * 1073741824.0);
        const double s = s_fx / 1073741824.0;
        const q2_29_t q[3] = {0, 0, 0};
        const q5_26_t dq0[3] = {0, 0, 0}, dq1[3] = {FX_Q5_26(1.0), 0, 0};
        ctl_trig_t t;
        ctl_trig(q, &t);
        ctl_out_t o0, o1;
        const ctl_state_t x0 = ctl_state(q, dq0, s_fx), x1 = ctl_state(q, dq1, s_fx);
        (void)ctl_law_fast(&prep, &x0, &t, &o0);
        (void)ctl_law_fast(&prep, &x1, &t, &o1);
        for (int k = 0; k < 2; k++) {
            double b, db, d2b, lo = a[k][0], hi = a[k][0];
            ref_bezier(a[k], m, s, &b, &db, &d2b);
            for (int i = 1; i <= m; i++) {
                lo = fmin(lo, a[k][i]);
                hi = fmax(hi, a[k][i]);
            }
            /* largest |w_i - c| (c = the middle weight) of the three sets: the elevated points
             * stay in the hull of the old ones, so the spread of alpha (hi - lo), twice the
             * largest of M times its differences (|.| <= M (hi - lo) s') and twice the largest
             * of M (M - 1) times its second differences (|.| <= 2 M (M - 1) (hi - lo) s'^2) */
            const double r0 = hi - lo, r1 = 2.0 * GAIT_MAX_DEGREE * r0 * sp;
            const double r2 = 4.0 * GAIT_MAX_DEGREE * (GAIT_MAX_DEGREE - 1) * r0 * sp * sp, e = 35.8 / 1073741824.0;
            const double tol_b = r0 * e + 1.0 * P29 + 1e-12;
            const double tol_h = r1 * e + (1.0 + 0.5 * sp) * P26 + 1e-12;
            const double tol_c = r2 * e + (1.0 + 0.5 * sp * sp) * P22 + 1e-11;
            const double eb = fabs(-o0.y_rad[k] * P29 - b), eh = fabs(o0.h1_rad[k] * P26 + db * sp);
            const double ec = fabs((double)(o1.lf2h_rad_s2[k] - o0.lf2h_rad_s2[k]) * P23 + d2b * sp * sp);
            assert_true(eb <= tol_b);
            assert_true(eh <= tol_h);
            assert_true(ec <= tol_c);
            worst[0] = fmax(worst[0], eb / P29);
            worst[1] = fmax(worst[1], eh / P26);
            worst[2] = fmax(worst[2], ec / P22);
        }
    }
    print_message("fast law: worst errors b %.2f LSB(Q2.29), b' s' %.2f LSB(Q5.26), b'' s'^2 %.2f LSB(Q9.22)\n",
                  worst[0], worst[1], worst[2]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bezier_matches_bernstein_reference_within_lsb_bound),
        cmocka_unit_test(test_bezier_interpolates_endpoints),
        cmocka_unit_test(test_bezier_clamps_phase_and_rejects_bad_degree),
        cmocka_unit_test(test_bezier_derivatives_saturate_out_of_range),
        cmocka_unit_test(test_book_gait_header_equals_book_polynomials),
        cmocka_unit_test(test_phase_is_zero_one_at_the_ends_and_clamped),
        cmocka_unit_test(test_fast_law_bezier_matches_bernstein_reference),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
