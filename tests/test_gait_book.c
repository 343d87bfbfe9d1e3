/* test_gait_book.c - the book gait's Bezier form equals the published polynomials of docs/model.md */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "host_sim/gait_textbook.h"
#include "host_sim/ref_ctl.h"

/* The published outputs, evaluated directly from docs/model.md (independent of the
 * conversion): a = (0.512, 0.073, 0.035, -0.819, -2.27, 3.26, 3.11, 1.89). */
static double poly_torso(double t) { return 0.512 + 0.073 * t + 0.035 * t * t - 0.819 * t * t * t; }
static double poly_swing(double t)
{
    const double t1d = 3.14159265358979323846 / 8.0;
    return -t + (-2.27 + 3.26 * t + 3.11 * t * t + 1.89 * t * t * t) * (t * t - t1d * t1d);
}

static void test_book_bezier_equals_polynomials(void **state)
{
    (void)state;
    gait_t g;
    gait_book(&g);
    ref_gait_t r = {0};
    r.degree = g.degree;
    for (int k = 0; k < 2; k++)
        for (int i = 0; i <= 5; i++) r.alpha_rad[k][i] = g.alpha_rad[k][i];
    r.theta1_plus_rad = g.theta1_plus_rad;
    r.theta1_minus_rad = g.theta1_minus_rad;
    assert_int_equal(g.degree, 5);
    assert_true(fabs(g.theta1_plus_rad + 3.14159265358979323846 / 8) < 1e-15);
    double worst = 0.0;
    for (int j = 0; j <= 1000; j++) {
        const double t = -M_PI / 8 + (M_PI / 4) * j / 1000.0, h = 1e-5;
        double sp, bt[3], bs[3];
        const double s = ref_phase(&r, t, &sp);
        ref_bezier(r.alpha_rad[0], 5, s, bt);
        ref_bezier(r.alpha_rad[1], 5, s, bs);
        worst = fmax(worst, fmax(fabs(bt[0] - poly_torso(t)), fabs(bs[0] - poly_swing(t))));
        /* the s-derivative against a central difference of the polynomial in theta1
         * (truncation ~h^2 * 20 = 2e-9, rounding ~1e-16/h = 1e-11) */
        if (j > 0 && j < 1000) {
            const double dp = (poly_swing(t + h) - poly_swing(t - h)) / (2 * h);
            assert_true(fabs(bs[1] * sp - dp) < 1e-8);
            const double ddp = (poly_torso(t + h) - 2 * poly_torso(t) + poly_torso(t - h)) / (h * h);
            assert_true(fabs(bt[2] * sp * sp - ddp) < 1e-4); /* rounding 1e-16/h^2 = 1e-6 */
        }
    }
    /* brief: Bezier form against the polynomial to 1e-12 (a few ulps of values ~1) */
    assert_true(worst < 1e-12);
    /* the swing constraint puts the foot on the ground at both ends: theta2 = -theta1 */
    assert_true(fabs(g.alpha_rad[1][0] - M_PI / 8) < 1e-15 && fabs(g.alpha_rad[1][5] + M_PI / 8) < 1e-15);
}

static void test_poly_to_bezier_rejects_too_high_degree(void **state)
{
    (void)state;
    const double c[5] = {1, 2, 3, 4, 5};
    double a[7];
    assert_int_equal(gait_poly_to_bezier(c, 5, -0.3, 0.3, 3, a), -1);
    assert_int_equal(gait_poly_to_bezier(c, 5, -0.3, 0.3, 4, a), 0);
    /* Bezier endpoint property: alpha_0 = p(th+), alpha_M = p(th-) */
    const double pm = 1 + 2 * 0.3 + 3 * 0.09 + 4 * 0.027 + 5 * 0.0081;
    assert_true(fabs(a[4] - pm) < 1e-14);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_book_bezier_equals_polynomials),
        cmocka_unit_test(test_poly_to_bezier_rejects_too_high_degree),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
