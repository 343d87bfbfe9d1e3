/* fx_trig.c - angle wrapping and sin/cos in fixed point: quadrant reduction in 64 bits plus Taylor polynomials */
/* SPDX-License-Identifier: MIT */
#include <stdint.h>

#include "fx.h"

/*
 * Method (no floating point, no division, 32x32->64 multiplies only):
 *  1. k = round(x * 2/pi) from a Q3.28 copy of x; k is in [-5, 5].
 *  2. r = x - k pi/2 in 64 bits with 59 fraction bits (pi/2 rounded to 2^-60): exact
 *     apart from that rounding (<= 5 * 2^-60 rad). |r| <= pi/4 (+ 2^-26 when k is
 *     off by one right at a boundary, which the polynomials tolerate). Angles in
 *     Q3.28, Q2.29 and differences of two Q2.29 angles all enter this core exactly.
 *  3. r rounded to Q0.31 (error <= 2^-32 rad), z = r^2 in Q0.31.
 *  4. sin r = r - r z P(z), P = 1/6 - z/120 + z^2/5040 - z^3/362880 + z^4/39916800;
 *     1 - cos r = z Q(z), Q = 1/2 - z/24 + z^2/720 - z^3/40320 + z^4/3628800 - z^5/479001600.
 *     Truncation error at |r| = pi/4: sin 1.5e-11, cos 6e-13 (next Taylor terms).
 *     Horner in Q0.31 with round-to-nearest products; the small corrections are
 *     carried with 62 fraction bits before the final rounding to Q1.30.
 *  5. the quadrant k mod 4 picks (+-sin r, +-cos r).
 *
 * Error bound (stated, and asserted by tests/test_fx.c against long double sinl/cosl
 * over 10^6 angles spanning all of Q3.28): |error| <= FX_TRIG_MAX_ERR_LSB = 2 LSB of
 * Q1.30 (1.86e-9). Budget: final rounding 0.5 LSB, r rounding 0.25 LSB, Horner and
 * coefficient rounding < 0.1 LSB. The measured maximum is printed by the test.
 * Outputs lie in [-2^30, 2^30] (+-1.0 is exact); nothing saturates.
 */

#define HALF_PI_Q59 INT64_C(905502432259640355) /* pi/2 * 2^59 */
#define TWO_OVER_PI_Q31 ((int32_t)1367130551)    /* 2/pi * 2^31 (int32: one SMULL) */
#define TWO_PI_Q29 INT64_C(3373259426)           /* 2 pi * 2^29 = 3373259426.13 */

/* round(p / 2^s), ties away from zero (arithmetic >> as in fx.c); s >= 1. */
static int64_t rsh(int64_t p, unsigned s)
{
    return (p + ((int64_t)1 << (s - 1u)) - (p < 0 ? 1 : 0)) >> s;
}

/* a * b with 31 fraction bits each, result with 31: one SMULL plus the rounding. */
static int32_t mul31(int32_t a, int32_t b) { return (int32_t)rsh((int64_t)a * (int64_t)b, 31u); }

/*
 * Scaling and overflow: Q3.28 in, Q2.29 out in [-pi, pi). The input is doubled (exact)
 * and 2 pi (rounded to 2^-29, error 0.13 LSB) added or subtracted at most once, since
 * |x| < 8 < 3 pi. The result is exact apart from that 0.13 LSB; never saturates.
 */
int32_t fx_wrap_pi_q3_28(int32_t angle_q3_28)
{
    int64_t a = (int64_t)angle_q3_28 * 2;
    if (a >= (int64_t)FX_PI_Q2_29) a -= TWO_PI_Q29;
    else if (a < -(int64_t)FX_PI_Q2_29) a += TWO_PI_Q29;
    if (a >= (int64_t)FX_PI_Q2_29) a = (int64_t)FX_PI_Q2_29 - 1; /* keep [-pi, pi) */
    return (int32_t)a;
}

/* sin r and cos r for r in Q0.31, |r| <= pi/4 + 2^-28; results in Q2.62 (int64). */
static void sincos_octant(int32_t r_q31, int64_t *s_q62, int64_t *c_q62)
{
    const int32_t z = mul31(r_q31, r_q31); /* r^2, Q0.31, <= 0.62 */
    int32_t p = 54;                        /* 1/39916800 */
    p = 5918 - mul31(z, p);                /* 1/362880 */
    p = 426088 - mul31(z, p);              /* 1/5040 */
    p = 17895697 - mul31(z, p);            /* 1/120 */
    p = 357913941 - mul31(z, p);           /* 1/6; p in (0.16, 0.167] */
    int32_t q = 4;                         /* 1/479001600 */
    q = 592 - mul31(z, q);                 /* 1/3628800 */
    q = 53261 - mul31(z, q);               /* 1/40320 */
    q = 2982616 - mul31(z, q);             /* 1/720 */
    q = 89478485 - mul31(z, q);            /* 1/24 */
    q = 1073741824 - mul31(z, q);          /* 1/2; q in (0.47, 0.5] */
    /* z P in Q0.34 (<= 0.103), then r z P with 62 fraction bits */
    const int32_t zp_q34 = (int32_t)rsh((int64_t)z * (int64_t)p, 28u);
    const int64_t rzp_q62 = rsh((int64_t)r_q31 * (int64_t)zp_q34, 3u);
    *s_q62 = (int64_t)r_q31 * INT64_C(2147483648) - rzp_q62;
    /* 1 - cos = z Q with 62 fraction bits */
    *c_q62 = (INT64_C(1) << 62) - (int64_t)z * (int64_t)q;
}

/*
 * The shared core: x in 59 fraction bits, |x| < 8 rad (so |x| < 2^62).
 * k from a Q3.28 copy of x (floor, error < 2^-28; k may then be off by one only
 * within 2^-27 of a quadrant boundary, where |r| is still < pi/4 + 2^-26).
 */
static void sincos_q59(int64_t x_q59, int32_t *sin_q1_30, int32_t *cos_q1_30)
{
    /* low word of (x >> 31) taken through uint32_t: a plain int32 for the SMULL below
     * (from "(int32_t)(x >> 31)" GCC 12 derives the high word from x and emits
     * umull + mla: the 64x64 pitfall) */
    const int32_t x_q28 = (int32_t)(uint32_t)((uint64_t)x_q59 >> 31);
    const int64_t kx = (int64_t)x_q28 * (int64_t)TWO_OVER_PI_Q31; /* Q.59 */
    const int32_t k = (int32_t)rsh(kx, 59u);            /* in [-5, 5] */
    const int64_t r_q59 = x_q59 - (int64_t)k * HALF_PI_Q59;
    const int32_t r_q31 = (int32_t)rsh(r_q59, 28u);
    int64_t s = 0;
    int64_t c = 0;
    sincos_octant(r_q31, &s, &c);
    const int32_t s30 = (int32_t)rsh(s, 32u);
    const int32_t c30 = (int32_t)rsh(c, 32u);
    int32_t so = s30;
    int32_t co = c30;
    switch ((uint32_t)k & 3u) {
    case 1u: so = c30; co = -s30; break;
    case 2u: so = -s30; co = -c30; break;
    case 3u: so = -c30; co = s30; break;
    default: break;
    }
    if (sin_q1_30 != 0) *sin_q1_30 = so;
    if (cos_q1_30 != 0) *cos_q1_30 = co;
}

/*
 * Scaling and overflow: Q3.28 rad in (any value), Q1.30 out, |error| <= 2 LSB (see
 * top of file). Intermediates 64-bit; outputs within [-1, 1], never saturate.
 */
void fx_sincos(int32_t angle_q3_28, int32_t *sin_q1_30, int32_t *cos_q1_30)
{
    sincos_q59((int64_t)angle_q3_28 * INT64_C(2147483648), sin_q1_30, cos_q1_30);
}

/* Scaling and overflow: as fx_sincos, for a Q2.29 angle (exact, no rounding to Q3.28). */
void fx_sincos_q2_29(int32_t angle_q2_29, int32_t *sin_q1_30, int32_t *cos_q1_30)
{
    sincos_q59((int64_t)angle_q2_29 * INT64_C(1073741824), sin_q1_30, cos_q1_30);
}

/* Scaling and overflow: sin and cos of a - b, both Q2.29; the difference (up to 8 rad,
 * 33 bits) is formed exactly in 64 bits; same error bound, never saturates. */
void fx_sincos_diff_q2_29(int32_t a_q2_29, int32_t b_q2_29, int32_t *sin_q1_30, int32_t *cos_q1_30)
{
    const int64_t d = (int64_t)a_q2_29 - (int64_t)b_q2_29;
    sincos_q59(d * INT64_C(1073741824), sin_q1_30, cos_q1_30);
}

int32_t fx_sin(int32_t angle_q3_28)
{
    int32_t s = 0;
    fx_sincos(angle_q3_28, &s, 0);
    return s;
}

int32_t fx_cos(int32_t angle_q3_28)
{
    int32_t c = 0;
    fx_sincos(angle_q3_28, 0, &c);
    return c;
}
