/* fx_ops.h - prototypes of the fixed-point operations (included by fx.h) */
/* SPDX-License-Identifier: MIT */
#ifndef FX_OPS_H
#define FX_OPS_H

#include <stdint.h>

/* Saturate a 64-bit value to int32. Scaling: none. Never wraps. */
int32_t fx_sat32(int64_t x);

/* a + b, a - b in the same format; saturating. */
int32_t fx_add(int32_t a, int32_t b);
int32_t fx_sub(int32_t a, int32_t b);
/* -a; saturating (-INT32_MIN gives INT32_MAX). */
int32_t fx_neg(int32_t a);
/* |a|; saturating. */
int32_t fx_abs(int32_t a);

/*
 * fx_mul(a, b, shift): round(a * b / 2^shift), saturated. With a in Qx.fa and b in
 * Qy.fb the result has fa + fb - shift fraction bits. 64-bit product, round to
 * nearest (ties away from zero), shift in [0, 62].
 */
int32_t fx_mul(int32_t a, int32_t b, unsigned shift);

/* Sum of products sum_i a[i]*b[i] kept in 64 bits, then rounded by 2^shift and
 * saturated once at the end (n <= 8). Used for dot products. */
int32_t fx_dot(const int32_t *a, const int32_t *b, unsigned n, unsigned shift);

/*
 * fx_shift(x, from_f, to_f): change format from from_f to to_f fraction bits.
 * Rounds to nearest when bits are dropped, saturates when bits are added.
 */
int32_t fx_convert(int32_t x, unsigned from_f, unsigned to_f);

/*
 * fx_div(num, den, shift): round(num * 2^shift / den), saturated. With num in fn and
 * den in fd fraction bits the result has fn - fd + shift. den == 0 returns
 * INT32_MAX, INT32_MIN or 0 by the sign of num and sets *err to FX_EDIV0 when err is
 * non-NULL. Overflow saturates and sets *err to FX_EOVERFLOW. shift in [0, 31].
 */
#define FX_OK 0
#define FX_EDIV0 (-2)
#define FX_EOVERFLOW (-3)
int32_t fx_div(int32_t num, int32_t den, unsigned shift, int *err);

/* fx_recip(den, fd, fr): 1/den with den in fd and the result in fr fraction bits.
 * Same zero and overflow rules as fx_div. */
int32_t fx_recip(int32_t den, unsigned fd, unsigned fr, int *err);

/* Wrap an angle in Q3.28 (any value in [-8, 8)) to [-pi, pi) in Q2.29... see fx_trig.c */
int32_t fx_wrap_pi_q3_28(int32_t angle_q3_28);

/*
 * sin and cos of an angle in Q3.28 rad (any representable angle; wrapped to [-pi, pi)
 * first), result in Q1.30. Maximum error stated in fx_trig.c and asserted by
 * tests/test_fx.c.
 */
int32_t fx_sin(int32_t angle_q3_28);
int32_t fx_cos(int32_t angle_q3_28);
void fx_sincos(int32_t angle_q3_28, int32_t *sin_q1_30, int32_t *cos_q1_30);

#endif /* FX_OPS_H */
