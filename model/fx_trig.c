/* fx_trig.c - angle wrapping and sin/cos in fixed point: reduction in 64 bits, quarter-wave table, angle addition */
/* SPDX-License-Identifier: MIT */
#include <stdint.h>

#include "fx.h"

/*
 * Method (no floating point, no division, 32x32->64 multiplies only, one table):
 *  1. j = round(x / h), h = pi/256 (128 steps per quadrant), from a Q3.28 copy of x;
 *     |j| <= 652.
 *  2. d = x - j h in 64 bits with 59 fraction bits (h rounded to 2^-60: <= 652 2^-60
 *     rad), then Q.38 (|d| <= h/2 + 2^-20 < 2^-7, error 2^-39 rad).
 *  3. quadrant (j >> 7) & 3, i = j & 127; from the quarter-wave table T[k] = sin(k h)
 *     (Q1.30, k = 0..128, rounded to nearest: 0.5 LSB), S = T[i], C = T[128 - i] =
 *     cos(i h), and the angle-addition formulas
 *        sin(i h + d) = S + (S (cos d - 1) + C sin d),  cos(i h + d) = C + (C (cos d - 1) - S sin d)
 *     with cos d - 1 = -d^2/2 (dropped d^4/24 < 6e-11 = 0.07 LSB) and sin d = d - d^3/6
 *     (dropped d^5/120 < 1e-13), the corrections summed with 68 fraction bits and rounded
 *     once.
 *  4. the quadrant picks (+-sin, +-cos).
 *
 * Error bound (stated, and asserted by tests/test_fx.c against long double sinl/cosl
 * over 10^6 angles spanning all of Q3.28): |error| <= FX_TRIG_MAX_ERR_LSB = 2 LSB of
 * Q1.30 (1.86e-9). Budget: table entry 0.5 LSB, final rounding 0.5 LSB, dropped terms
 * 0.07, d's rounding and the correction's products < 0.02; total < 1.1 LSB. The measured
 * maximum is printed by the test. Outputs lie in [-2^30, 2^30]; nothing saturates.
 */

/* sin(k pi / 256) in Q1.30, k = 0..128 (rounded to nearest from the double sin). */
static const int32_t SIN_TAB[129] = {
    0, 13176464, 26350943, 39521455, 52686014, 65842639, 78989349, 92124163,
    105245103, 118350194, 131437462, 144504935, 157550647, 170572633, 183568930, 196537583,
    209476638, 222384147, 235258165, 248096755, 260897982, 273659918, 286380643, 299058239,
    311690799, 324276419, 336813204, 349299266, 361732726, 374111709, 386434353, 398698801,
    410903207, 423045732, 435124548, 447137835, 459083786, 470960600, 482766489, 494499676,
    506158392, 517740883, 529245404, 540670223, 552013618, 563273883, 574449320, 585538248,
    596538995, 607449906, 618269338, 628995660, 639627258, 650162530, 660599890, 670937767,
    681174602, 691308855, 701339000, 711263525, 721080937, 730789757, 740388522, 749875788,
    759250125, 768510122, 777654384, 786681534, 795590213, 804379079, 813046808, 821592095,
    830013654, 838310216, 846480531, 854523370, 862437520, 870221790, 877875009, 885396022,
    892783698, 900036924, 907154608, 914135678, 920979082, 927683790, 934248793, 940673101,
    946955747, 953095785, 959092290, 964944360, 970651112, 976211688, 981625251, 986890984,
    992008094, 996975812, 1001793390, 1006460100, 1010975242, 1015338134, 1019548121, 1023604567,
    1027506862, 1031254418, 1034846671, 1038283080, 1041563127, 1044686319, 1047652185, 1050460278,
    1053110176, 1055601479, 1057933813, 1060106826, 1062120190, 1063973603, 1065666786, 1067199483,
    1068571464, 1069782521, 1070832474, 1071721163, 1072448455, 1073014240, 1073418433, 1073660973,
    1073741824,
};

#define H_Q59 INT64_C(7074237752028440)          /* pi/256 * 2^59 = 7074237752028440.28 */
#define H_HI29 6588397u                           /* H_Q59 = H_HI29 2^30 + H_LO30 exactly */
#define H_LO30 ((int32_t)340012312)               /* < 2^30 */
#define INV_H_Q24 ((int32_t)1367130551)          /* 256/pi * 2^24 (int32: one SMULL) */
#define TWO_PI_Q29 INT64_C(3373259426)           /* 2 pi * 2^29 = 3373259426.13 */

/* round(p / 2^s) (arithmetic >> as in fx.c), ties toward +inf: the internal roundings of the core (a tie moves the
 * result by half an LSB of an intermediate at most, inside the budget below); s >= 1. */
static inline int64_t rhu(int64_t p, unsigned s) { return (p + ((int64_t)1 << (s - 1u))) >> s; }

/* rhu(p, s) known to fit an int32, taken as the low word through uint32_t: a plain int32
 * for the next SMULL (from "(int32_t)(p >> s)" GCC 12 derives a wider operand and emits
 * umull + mla: the 64x64 pitfall) */
static inline int32_t rhu32(int64_t p, unsigned s) { return (int32_t)(uint32_t)((uint64_t)rhu(p, s)); }

/* An empty asm that hides a value's range from the optimiser (no instruction): GCC 12
 * knows d^2 >= 0 and then multiplies by it with umull + mla instead of one smull. */
#define OPAQUE(x) __asm__("" : "+r"(x))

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

/*
 * The shared core, for an angle x = X 2^-29 rad (X an integer, |X| < 2^32: |x| < 8 rad),
 * given as X's low word x_lo and x_q28 = floor(X / 2), its Q3.28 copy (error < 2^-28 rad,
 * i.e. < 3e-7 of a step), from which j: so |d| <= h/2 + 2^-20. The callers form both
 * (for a Q2.29 angle a: X = a).
 */
static inline __attribute__((always_inline)) void sincos_core(uint32_t x_lo, int32_t x_q28, int32_t *sin_q1_30,
                                                               int32_t *cos_q1_30)
{
    const int32_t j = rhu32((int64_t)x_q28 * (int64_t)INV_H_Q24, 52u); /* |j| <= 652 */
    /* d = x - j h in Q.59, exactly: X 2^30 - j H_Q59 = (X - j H_HI29) 2^30 - j H_LO30. The
     * first factor r is |x - j h| 2^29 + |j| (H_HI29 - h 2^29) < 2^22, so it is exact in
     * 32-bit wrapping arithmetic whatever X's high word; then one SMULL for j H_LO30 and
     * no 64x64 multiply (the earlier j * H_Q59 was umull + 2 mla). */
    int32_t r = (int32_t)(x_lo - (uint32_t)j * H_HI29), jj = j;
    OPAQUE(r);
    OPAQUE(jj);
    const int64_t d_q59 = (int64_t)r * INT64_C(1073741824) - (int64_t)jj * H_LO30;
    const int32_t d = rhu32(d_q59, 21u);             /* Q.38, |d| < 2^31 */
    const uint32_t i = (uint32_t)j & 127u;
    const int32_t sv = SIN_TAB[i], cv = SIN_TAB[128u - i];
    int32_t d2 = rhu32((int64_t)d * (int64_t)d, 38u);                  /* d^2, Q.38, < 2^24 */
    OPAQUE(d2);
    int32_t d3 = rhu32((int64_t)d * (int64_t)d2, 38u);                 /* d^3, Q.38, < 2^17 */
    OPAQUE(d3);
    const int32_t sd = d - (int32_t)rhu((int64_t)d3 * 715827883, 32u); /* sin d (1/6 = 715827883 2^-32) */
    const int32_t cm = -(d2 >> 1);                                     /* cos d - 1 (the halving floors: < 2^-38) */
    /* Q1.30 x Q.38 = Q.68; each product < 2^61, each sum < 2^62 */
    const int32_t s30 = sv + (int32_t)rhu((int64_t)sv * cm + (int64_t)cv * sd, 38u);
    const int32_t c30 = cv + (int32_t)rhu((int64_t)cv * cm - (int64_t)sv * sd, 38u);
    int32_t so = s30;
    int32_t co = c30;
    switch (((uint32_t)j >> 7) & 3u) {
    case 1u: so = c30; co = -s30; break;
    case 2u: so = -s30; co = -c30; break;
    case 3u: so = -c30; co = s30; break;
    default: break;
    }
    *sin_q1_30 = so;
    *cos_q1_30 = co;
}

/* the core out of line, for the single-angle entry points (NULL outputs skipped) */
static void sincos_q59(int64_t x_q59, int32_t *sin_q1_30, int32_t *cos_q1_30)
{
    /* low word of (x >> 31) taken through uint32_t: a plain int32 for the SMULL in the core
     * (from "(int32_t)(x >> 31)" GCC 12 derives the high word from x and emits
     * umull + mla: the 64x64 pitfall) */
    const int32_t x_q28 = (int32_t)(uint32_t)((uint64_t)x_q59 >> 31);
    int32_t so, co;
    sincos_core((uint32_t)((uint64_t)x_q59 >> 30), x_q28, &so, &co);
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

/* Scaling and overflow: as fx_sincos_q2_29 for three angles (the same values bit for bit),
 * the core inlined: the control step's one trig call (no per-angle call overhead). */
void fx_sincos3_q2_29(const int32_t angle_q2_29[3], int32_t sin_q1_30[3], int32_t cos_q1_30[3])
{
    const int32_t a0 = angle_q2_29[0], a1 = angle_q2_29[1], a2 = angle_q2_29[2];
    sincos_core((uint32_t)a0, a0 >> 1, &sin_q1_30[0], &cos_q1_30[0]);
    sincos_core((uint32_t)a1, a1 >> 1, &sin_q1_30[1], &cos_q1_30[1]);
    sincos_core((uint32_t)a2, a2 >> 1, &sin_q1_30[2], &cos_q1_30[2]);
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
