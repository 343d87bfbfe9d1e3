/* testutil.h - what the cmocka tests share: assert_near in double, fixed-seed PRNGs, the singular decoupling zero */
/* SPDX-License-Identifier: MIT */
#ifndef TESTUTIL_H
#define TESTUTIL_H

/* Header only (static inline), included after <cmocka.h> (assert_near uses fail_msg). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "model/model.h"

/* |a - b| <= tol in double (cmocka's assert_float_equal works in float). */
#define assert_near(a, b, tol)                                                                        \
    do {                                                                                              \
        const double a_ = (a), b_ = (b), t_ = (tol);                                                  \
        if (!(fabs(a_ - b_) <= t_)) fail_msg("%s = %.17g, %s = %.17g: differ by %.3g > %.3g", #a, a_, #b, b_, \
                                             fabs(a_ - b_), t_);                                     \
    } while (0)

/* xorshift64 (13, 7, 17) on *state, then uniform in [lo, hi) from the top 53 bits. */
static inline double test_urand_xorshift(uint64_t *state, double lo, double hi)
{
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    return lo + (hi - lo) * (double)(*state >> 11) * 0x1.0p-53;
}

/* splitmix64 on *state: small, fixed-seed, so every run tests the same values. */
static inline uint64_t test_splitmix64(uint64_t *state)
{
    uint64_t z = (*state += 0x9e3779b97f4a7c15u);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
    return z ^ (z >> 31);
}

/* Uniform in [lo, hi] from libc rand() (seed it with srand). */
static inline double test_urand_libc(double lo, double hi)
{
    return lo + (hi - lo) * ((double)rand() / (double)RAND_MAX);
}

/* det Lg Lf h with H = [[h0, 0, 1], [h1, 1, 0]] and rows r_i of D^-1 B (the double model at q,
 * MODEL_PARAMS_DEFAULT) is h0 det(r1, r2) + h1 det(r3, r1) + det(r3, r2): linear in (h0, h1).
 * h: the minimum-norm (h0, h1) that makes it 0. */
static inline void test_singular_h(const double q[3], double h[2])
{
    double r[3][2];
    for (int j = 0; j < 2; j++) {
        double b[3] = {j == 0 ? -1.0 : 0.0, j == 1 ? -1.0 : 0.0, 1.0}, x[3];
        model_solve_D(&MODEL_PARAMS_DEFAULT, q, b, x);
        for (int i = 0; i < 3; i++) r[i][j] = x[i];
    }
    double A = r[0][0] * r[1][1] - r[0][1] * r[1][0];
    double B = r[2][0] * r[0][1] - r[2][1] * r[0][0];
    double C = r[2][0] * r[1][1] - r[2][1] * r[1][0];
    h[0] = -C * A / (A * A + B * B), h[1] = -C * B / (A * A + B * B);
}

#endif /* TESTUTIL_H */
