/* fx_trig.c - angle wrapping and sin/cos in fixed point: 32-bit reduction by pi/256, quarter-wave table, angle addition */
/* SPDX-License-Identifier: MIT */
#include <stdint.h>

#include "model/fx.h"
#include "model/fx_mulh.h"

/*
 * Method (no floating point, no division, no table but SIN_TAB; every multiply a 32x32
 * one: the reduction's MLS, the rest fx_mulh.h's rounded high words, one SMMULR / SMMLAR /
 * SMMLSR each on the M4F), for x = X 2^-29 rad, h = pi/256 (128 steps per quadrant):
 *  1. j, an integer near x/h: for a Q2.29 angle a (X = a) j = mulhr(a, 652), i.e.
 *     round(a 652 / 2^32), one instruction; 652 = 2^11/pi (1 + 1.6e-4), so |x/h - j| <=
 *     0.5 + 326 * 1.6e-4 = 0.5507 and |j| <= 326. For Q3.28 angles and differences (X up
 *     to 33 bits) j = round(x/h) to within 2^-18 from X's Q3.28 copy (|j| <= 652).
 *  2. d = x - j h, |d| <= 0.5507 h = 0.006758 rad, as D38 = X 2^9 + 32 - j H (mod 2^32)
 *     with H = floor(h 2^38) = floor(pi 2^30): one shift-add and one MLS. |D38| < 1.86e9
 *     < 2^31, so the wrapped difference is exact: D38 = (d + j e) 2^38 + 32 with
 *     e = (h 2^38 - H) 2^-38 = 0.1305 2^-38 rad (H's truncation, times j).
 *     D32 = D38 >> 6 = d in Q0.32 rounded (the +32), D31 = D38 >> 7 (d/2 in Q0.32),
 *     D3 = mulhr(D32, 2^32/3) (d/3 in Q0.32).
 *  3. the table T[k] = sin(k h), Q1.30, k = 0..128, gives for i = j mod 128 (S, C) =
 *     (T[i], T[128 - i]) = (sin i h, cos i h); the quadrant q = (j >> 7) & 3 rotates that
 *     pair to (sin j h, cos j h) = (S, C), (C, -S), (-S, -C), (-C, S) before the
 *     polynomial, so its results are the outputs. Then, Horner in d (angle addition with
 *     cos d = 1 - d^2/2, sin d = d - d^3/6):
 *        sin(j h + d) = S + d (C - (d/2) (S + (d/3) C))
 *        cos(j h + d) = C - d (S + (d/2) (C - (d/3) S))
 *     U = S + C D3 (resp. C - S D3) and V = C - D31 U (resp. S + D31 U) in Q1.30, the
 *     result S + D32 V (resp. C - D32 V) rounded once to Q1.30 by the last SMMLAR /
 *     SMMLSR. Ranges: |U|, |V| <= 2^30 (1 + |d|) < 2^31, so no accumulation wraps.
 *
 * Error bound, in LSB of Q1.30 (2^-30 = 9.3e-10), each term stated:
 *   table entries (nearest, max 0.486 measured by the generator) times |cos d| + |sin d|:  <= 0.490
 *   the final rounding (last SMMLAR / SMMLSR):                                       <= 0.5
 *   D32's rounding (<= 2^-33 rad) times |V| <= 1.0034:                                <= 0.126
 *   H's truncation j e (|j| <= 326 for Q2.29, 652 for Q3.28 / differences), times |V|: <= 0.167 / 0.334
 *   dropped terms: S (cos d - 1 + d^2/2) <= d^4/24 and C (sin d - d + d^3/6) <= d^5/120
 *     (|d| <= 0.5507 h for Q2.29, 0.5 h + 2^-18 h otherwise):                         <= 0.094 / 0.064
 *   U's and V's roundings (0.5 LSB each), D3's (2^-33 rad) and D31's floor (< 2^-32 rad
 *     times |U|), all multiplied by at least one factor d:                           <= 0.005
 *   total: <= 1.39 (fx_sincos_q2_29, fx_sincos3_q2_29), <= 1.52 (fx_sincos, fx_sin,
 *   fx_cos, fx_sincos_diff_q2_29); stated FX_TRIG_MAX_ERR_LSB = 2, asserted by
 *   tests/test_fx.c against long double sinl/cosl (10^6 Q3.28 angles, and the Q2.29 and
 *   difference entry points), which prints the measured maxima.
 * Outputs lie in [-2^30, 2^30] without saturation: for i != 0, |sin|, |cos| <= cos(0.449 h)
 * = 1 - 1.5e-5, far inside; for i = 0 one of the rotated (S, C) is 0 and the other +-2^30,
 * and the correction it receives (-D32 V with V of D31's sign, resp. +D32 V with V of
 * the opposite sign, D31 and D32 of one sign) points towards zero, with the roundings of
 * SMMLAR (ties up) / SMMLSR (ties down) keeping a zero product at zero.
 */

/* sin(k pi / 256) in Q1.30, k = 0..128 (rounded to nearest: |error| <= 0.486 LSB). */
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

#define KJ_Q2_29 ((int32_t)652)            /* 2^11 / pi = 651.899 rounded: j = mulhr(a, 652) */
#define KJ_Q3_28 ((int32_t)683565276)      /* 2^31 / pi = 683565275.576 rounded */
#define H_Q38 3373259426u                  /* h 2^38 = pi 2^30 = 3373259426.1305 (rounded down) */
#define THIRD_Q32 ((int32_t)1431655765)    /* 1/3 in Q0.32: 2^32 / 3 = 1431655765.33 */
/* An empty asm that hides a value from the optimiser (no instruction). */
#define OPAQUE(x) __asm__("" : "+r"(x))
#define TWO_PI_Q29 INT64_C(3373259426)     /* 2 pi * 2^29 = 3373259426.13 */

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

/* fx_mlshr(acc, a, b), given na = -a: one SMMLSR on the M4F; elsewhere the same value as
 * fx_mlahr(acc, -a, b) (acc + floor((2^31 - a b) / 2^32) both), which is cheaper there in C
 * (fx_mlshr's C form needs a compare for its tie) */
static inline __attribute__((always_inline)) int32_t mlshr_n(int32_t acc, int32_t a, int32_t na, int32_t b)
{
#ifdef FX_MULH_ASM
    (void)na;
    return fx_mlshr(acc, a, b);
#else
    (void)a;
    return fx_mlahr(acc, na, b);
#endif
}

/*
 * The shared core, for an angle x = X 2^-29 rad (|X| < 2^32) given as X's low word x_lo
 * and j (|x/h - j| <= 0.551, |j| <= 652; the callers form it). Only X mod 2^23 enters
 * D38 (the wrapping above), so x_lo is enough. h38 = H_Q38, third = THIRD_Q32,
 * bias = 32: parameters so that the three-angle caller can hold them in registers.
 * Formats as at the top of the file.
 */
static inline __attribute__((always_inline)) void sincos_core(uint32_t x_lo, int32_t j, uint32_t h38, int32_t third,
                                                               uint32_t bias, int32_t *sin_q1_30, int32_t *cos_q1_30)
{
    int32_t d38 = (int32_t)((x_lo << 9) + bias - (uint32_t)j * h38);
    const uint32_t i = (uint32_t)j & 127u;
    /* (sin, cos) of j h: (T[i], T[128 - i]) for i = j mod 128, rotated by the quadrant
     * q = (j >> 7) & 3 (branches: q = 0 costs two tests, q = 3, the small negative angles
     * of a walk, two tests and three moves) */
    int32_t sv = SIN_TAB[i], cv = SIN_TAB[128u - i];
    if ((uint32_t)j & 128u) {
        const int32_t t = sv;
        if ((uint32_t)j & 256u) { /* q = 3: (-cos, sin) */
            sv = -cv;
            cv = t;
        } else { /* q = 1: (cos, -sin) */
            sv = cv;
            cv = -t;
        }
    } else if ((uint32_t)j & 256u) { /* q = 2: (-sin, -cos) */
        sv = -sv;
        cv = -cv;
        OPAQUE(sv); /* no instruction: keeps this a branch (GCC would predicate it, IT + 2) */
    }
    /* no instruction: orders the quadrant before the D's (fewer registers live at once) */
    __asm__("" : "+r"(d38) : "r"(sv), "r"(cv));
    const int32_t d32 = d38 >> 6, d31 = d32 >> 1;
    const int32_t d3 = fx_mulhr(d32, third);
    const int32_t so = fx_mlahr(sv, d32, mlshr_n(cv, d31, -d31, fx_mlahr(sv, cv, d3)));
    const int32_t co = mlshr_n(cv, d32, -d32, fx_mlahr(sv, d31, mlshr_n(cv, d3, -d3, sv)));
    *sin_q1_30 = so;
    *cos_q1_30 = co;
}

/* j for a Q2.29 angle a: round(a 652 / 2^32) (one SMMULR), within 0.5507 of x/h (652 is
 * 2^11/pi (1 + 1.6e-4): 0.0507 at |x/h| <= 326); |j| <= 326. */
static inline __attribute__((always_inline)) int32_t j_q2_29(int32_t a, int32_t kj) { return fx_mulhr(a, kj); }

/* the core out of line, for the single-angle entry points (NULL outputs skipped) */
static void sincos_j(uint32_t x_lo, int32_t j, int32_t *sin_q1_30, int32_t *cos_q1_30)
{
    int32_t so, co;
    sincos_core(x_lo, j, H_Q38, THIRD_Q32, 32u, &so, &co);
    if (sin_q1_30 != 0) *sin_q1_30 = so;
    if (cos_q1_30 != 0) *cos_q1_30 = co;
}

/* j for X 2^-29 rad given x_q28 = floor(X / 2) (|X| < 2^32): round(x/h) to within
 * 2^-18 (x/h 2^19 = mulhr(x_q28, 2^31/pi) with error < 1, then rounded); |j| <= 652. */
static int32_t j_q3_28(int32_t x_q28) { return fx_mlahr(1 << 18, x_q28, KJ_Q3_28) >> 19; }

/*
 * Scaling and overflow: Q3.28 rad in (any value), Q1.30 out, |error| <= 2 LSB (see
 * top of file). Outputs within [-1, 1], never saturate.
 */
void fx_sincos(int32_t angle_q3_28, int32_t *sin_q1_30, int32_t *cos_q1_30)
{
    sincos_j((uint32_t)angle_q3_28 << 1, j_q3_28(angle_q3_28), sin_q1_30, cos_q1_30);
}

/* Scaling and overflow: as fx_sincos, for a Q2.29 angle (exact, no rounding to Q3.28). */
void fx_sincos_q2_29(int32_t angle_q2_29, int32_t *sin_q1_30, int32_t *cos_q1_30)
{
    sincos_j((uint32_t)angle_q2_29, j_q2_29(angle_q2_29, KJ_Q2_29), sin_q1_30, cos_q1_30);
}

/* Scaling and overflow: as fx_sincos_q2_29 for three angles (the same values bit for bit),
 * the core inlined: the control step's one trig call (no per-angle call overhead). Each
 * angle is read after the previous one's outputs are stored (fewer registers live), so
 * the arrays must not overlap. */
void fx_sincos3_q2_29(const int32_t angle_q2_29[3], int32_t sin_q1_30[3], int32_t cos_q1_30[3])
{
    /* the constants held in registers across the three (the asm, no instruction, hides
     * their values, so GCC does not rematerialise them per angle; on the M3 it would
     * spill instead: there GCC's choice is the cheaper) */
    int32_t kj = KJ_Q2_29, third = THIRD_Q32;
    uint32_t h38 = H_Q38, bias = 32u;
#if defined(FX_MULH_ASM) || defined(__riscv)
    __asm__("" : "+r"(kj), "+r"(third), "+r"(h38), "+r"(bias));
#endif
    int32_t a = angle_q2_29[0];
    sincos_core((uint32_t)a, j_q2_29(a, kj), h38, third, bias, &sin_q1_30[0], &cos_q1_30[0]);
    a = angle_q2_29[1];
    sincos_core((uint32_t)a, j_q2_29(a, kj), h38, third, bias, &sin_q1_30[1], &cos_q1_30[1]);
    a = angle_q2_29[2];
    sincos_core((uint32_t)a, j_q2_29(a, kj), h38, third, bias, &sin_q1_30[2], &cos_q1_30[2]);
}

/* Scaling and overflow: sin and cos of a - b, both Q2.29; the difference X = a - b (up to
 * 8 rad, 33 bits) enters as its low word and floor(X / 2) (exact in int32: a1 - b1 - borrow
 * for a = 2 a1 + a0, b = 2 b1 + b0); same error bound, never saturates. */
void fx_sincos_diff_q2_29(int32_t a_q2_29, int32_t b_q2_29, int32_t *sin_q1_30, int32_t *cos_q1_30)
{
    const int32_t half = (a_q2_29 >> 1) - (b_q2_29 >> 1) - (int32_t)(~(uint32_t)a_q2_29 & (uint32_t)b_q2_29 & 1u);
    sincos_j((uint32_t)a_q2_29 - (uint32_t)b_q2_29, j_q3_28(half), sin_q1_30, cos_q1_30);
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
