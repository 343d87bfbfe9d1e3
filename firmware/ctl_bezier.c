/* ctl_bezier.c - Bezier virtual constraints: value, first and second derivative in s, fixed point */
/* SPDX-License-Identifier: MIT */
#include "firmware/ctl.h"

/*
 * With b(s) = sum_{i=0..M} alpha_i B_{i,M}(s):
 *   b'(s)  = M        sum_{i=0..M-1} (alpha_{i+1} - alpha_i) B_{i,M-1}(s)
 *   b''(s) = M (M-1)  sum_{i=0..M-2} (alpha_{i+2} - 2 alpha_{i+1} + alpha_i) B_{i,M-2}(s)
 * Each sum is evaluated by de Casteljau: the points are lerped towards each other
 * level by level. A lerp a + s (b - a) with s in [0, 1] stays between a and b, so no
 * level can overflow the format of its inputs.
 */

#define CTL_NPTS (GAIT_MAX_DEGREE + 1)

/* a + round(s (b - a)), s in Q1.30 [0, 1], any common format. */
static int32_t lerp(int32_t a, int32_t b, q1_30_t s)
{
    int64_t d = (int64_t)b - (int64_t)a;      /* |d| < 2^32 */
    int64_t step = ctl_round_shift64(d * (int64_t)s, 30u); /* |d s| < 2^62 */
    return (int32_t)((int64_t)a + step);      /* between a and b: fits */
}

/* round(x * k / 2^shift) saturated to int32, k a small integer (M or M (M-1)). */
static int32_t scale_int(int32_t x, int32_t k, unsigned shift)
{
    int64_t r = ctl_round_shift64((int64_t)x * (int64_t)k, shift);
    if (r > INT32_MAX) return INT32_MAX;
    if (r < INT32_MIN) return INT32_MIN;
    return (int32_t)r;
}

/* de Casteljau over pts[0..n] (n <= GAIT_MAX_DEGREE), constant loop bounds. */
static int32_t casteljau(int32_t pts[CTL_NPTS], int32_t n, q1_30_t s)
{
    for (int32_t level = 0; level < GAIT_MAX_DEGREE; level++) {
        if (level >= n) break;
        for (int32_t i = 0; i < GAIT_MAX_DEGREE; i++) {
            if (i >= n - level) break;
            pts[i] = lerp(pts[i], pts[i + 1], s);
        }
    }
    return pts[0];
}

void ctl_bezier_eval(const q2_29_t alpha_rad[GAIT_MAX_DEGREE + 1], int32_t degree, q1_30_t s,
                     ctl_bezier_t *out)
{
    out->b_rad = 0;
    out->db_ds_rad = 0;
    out->d2b_ds2_rad = 0;
    if (degree < 3 || degree > GAIT_MAX_DEGREE) return;
    if (s < 0) s = 0;
    if (s > FX_ONE_Q1_30) s = FX_ONE_Q1_30;

    int32_t p0[CTL_NPTS] = {0}; /* alpha, Q2.29 */
    int32_t p1[CTL_NPTS] = {0}; /* first differences, Q3.28 (|.| < 8) */
    int32_t p2[CTL_NPTS] = {0}; /* second differences, Q5.26 (|.| < 16) */
    for (int32_t i = 0; i < CTL_NPTS; i++) {
        if (i > degree) break;
        p0[i] = alpha_rad[i];
        if (i < degree) {
            int64_t d1 = (int64_t)alpha_rad[i + 1] - (int64_t)alpha_rad[i]; /* Q2.29 */
            p1[i] = (int32_t)ctl_round_shift64(d1, 1u);
        }
        if (i < degree - 1) {
            int64_t d2 = (int64_t)alpha_rad[i + 2] - 2 * (int64_t)alpha_rad[i + 1] + (int64_t)alpha_rad[i];
            p2[i] = (int32_t)ctl_round_shift64(d2, 3u);
        }
    }
    int32_t m = degree;
    out->b_rad = casteljau(p0, m, s);
    /* M * (Q3.28) -> Q5.26: multiply by M, drop 2 bits */
    out->db_ds_rad = scale_int(casteljau(p1, m - 1, s), m, 2u);
    /* M (M-1) * (Q5.26) -> Q8.23: drop 3 bits */
    out->d2b_ds2_rad = scale_int(casteljau(p2, m - 2, s), m * (m - 1), 3u);
}

q1_30_t ctl_phase(const gait_fx_t *gait, q2_29_t theta1_rad)
{
    /* s = (theta1 - theta1_plus) * ds_dtheta1: Q2.29 * Q5.26 = 55 fraction bits -> Q1.30 */
    int64_t d = (int64_t)theta1_rad - (int64_t)gait->theta1_plus_rad; /* |d| < 2^32 */
    int64_t prod = d * (int64_t)gait->ds_dtheta1_per_rad;              /* |.| < 2^63 */
    if (prod <= 0) return 0;
    int64_t s = ctl_round_shift64(prod, 25u);
    if (s > (int64_t)FX_ONE_Q1_30) return FX_ONE_Q1_30;
    return (q1_30_t)s;
}
