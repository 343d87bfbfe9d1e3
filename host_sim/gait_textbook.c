/* gait_textbook.c - the textbook example gait: polynomial outputs in theta1 rewritten exactly as Bezier polynomials */
/* SPDX-License-Identifier: MIT */
#include "host_sim/gait_textbook.h"

#include <string.h>

const double GAIT_BOOK_A[8] = {0.512, 0.073, 0.035, -0.819, -2.27, 3.26, 3.11, 1.89};

static double binom(int n, int k)
{
    double b = 1.0;
    for (int i = 1; i <= k; i++) b = b * (double)(n - k + i) / (double)i;
    return b;
}

int gait_poly_to_bezier(const double *c, int n_coef, double th_plus, double th_minus, int M, double *alpha)
{
    if (M < 1 || M > GAIT_D_MAX_DEGREE || n_coef < 1 || n_coef - 1 > M) return -1;
    const double d = th_minus - th_plus;
    double cs[GAIT_D_MAX_DEGREE + 1] = {0};
    /* (th_plus + d s)^j = sum_k C(j,k) th_plus^(j-k) d^k s^k */
    for (int j = 0; j < n_coef; j++) {
        for (int k = 0; k <= j; k++) {
            double t = c[j] * binom(j, k);
            for (int e = 0; e < j - k; e++) t *= th_plus;
            for (int e = 0; e < k; e++) t *= d;
            cs[k] += t;
        }
    }
    for (int i = 0; i <= M; i++) {
        double a = 0.0;
        for (int j = 0; j <= i; j++) a += binom(i, j) / binom(M, j) * cs[j];
        alpha[i] = a;
    }
    return 0;
}

void gait_book(gait_t *g)
{
    const double *a = GAIT_BOOK_A;
    const double t1d2 = GAIT_BOOK_THETA1D_RAD * GAIT_BOOK_THETA1D_RAD;
    /* theta2 = -t + (a02 + a12 t + a22 t^2 + a32 t^3)(t^2 - t1d^2): expand to degree 5 */
    const double sw[6] = {
        -a[4] * t1d2, -1.0 - a[5] * t1d2, a[4] - a[6] * t1d2, a[5] - a[7] * t1d2, a[6], a[7],
    };
    memset(g, 0, sizeof *g);
    g->degree = 5;
    g->theta1_plus_rad = -GAIT_BOOK_THETA1D_RAD;
    g->theta1_minus_rad = GAIT_BOOK_THETA1D_RAD;
    (void)gait_poly_to_bezier(a, 4, g->theta1_plus_rad, g->theta1_minus_rad, 5, g->alpha_rad[0]);
    (void)gait_poly_to_bezier(sw, 6, g->theta1_plus_rad, g->theta1_minus_rad, 5, g->alpha_rad[1]);
    memcpy(g->name, "book", 5);
}
