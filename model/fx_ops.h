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

/* Sum of products sum_i a[i]*b[i], exact (66 bits, see fx.c), then rounded by
 * 2^shift (ties away from zero) and saturated once at the end; n <= 8 (more are
 * ignored), shift in [0, 62]. NULL a or b gives 0. Used for dot products. */
int32_t fx_dot(const int32_t *a, const int32_t *b, unsigned n, unsigned shift);

/*
 * fx_convert(x, from_f, to_f): change format from from_f to to_f fraction bits.
 * Rounds to nearest (ties away from zero) when bits are dropped, saturates when bits
 * are added. Never wraps.
 */
int32_t fx_convert(int32_t x, unsigned from_f, unsigned to_f);

/*
 * fx_div(num, den, shift): round(num * 2^shift / den), saturated. With num in fn and
 * den in fd fraction bits the result has fn - fd + shift. den == 0 returns
 * INT32_MAX, INT32_MIN or 0 by the sign of num and sets *err to FX_EDIV0 when err is
 * non-NULL. Overflow saturates and sets *err to FX_EOVERFLOW. shift in [0, 31]; a
 * larger shift returns 0 and sets FX_EARG. *err is written only on an error (never
 * reset to FX_OK), so one variable initialised to FX_OK collects a chain of calls.
 */
#define FX_OK 0
#define FX_EDIV0 (-2)
#define FX_EOVERFLOW (-3)
#define FX_EARG (-4)
int32_t fx_div(int32_t num, int32_t den, unsigned shift, int *err);

/* fx_recip(den, fd, fr): round(2^(fd+fr) / den) = 1/den with den in fd and the
 * result in fr fraction bits. Same zero (INT32_MAX), overflow and *err rules as
 * fx_div; fd + fr > 62 returns 0 and sets FX_EARG. */
int32_t fx_recip(int32_t den, unsigned fd, unsigned fr, int *err);

/* Wrap an angle in Q3.28 (any value in [-8, 8)) to [-pi, pi) in Q2.29. Exact but
 * for the rounding of 2 pi (0.13 LSB); never saturates. */
int32_t fx_wrap_pi_q3_28(int32_t angle_q3_28);

/*
 * sin and cos of an angle in Q3.28 rad (any representable angle; reduced modulo
 * pi/256 in 32-bit arithmetic first), result in Q1.30 in [-1, 1]. Maximum error
 * FX_TRIG_MAX_ERR_LSB LSB of Q1.30, derived in fx_trig.c and asserted by
 * tests/test_fx.c. NULL outputs of fx_sincos are skipped.
 */
#define FX_TRIG_MAX_ERR_LSB 2
int32_t fx_sin(int32_t angle_q3_28);
int32_t fx_cos(int32_t angle_q3_28);
void fx_sincos(int32_t angle_q3_28, int32_t *sin_q1_30, int32_t *cos_q1_30);
/* The same for an angle in Q2.29, and for the difference a - b of two Q2.29 angles
 * (formed exactly, up to 8 rad): same error bound. */
void fx_sincos_q2_29(int32_t angle_q2_29, int32_t *sin_q1_30, int32_t *cos_q1_30);
void fx_sincos_diff_q2_29(int32_t a_q2_29, int32_t b_q2_29, int32_t *sin_q1_30, int32_t *cos_q1_30);
/* fx_sincos_q2_29 of angle[i], i = 0..2, into sin[i], cos[i] (bit-identical; no NULLs; the
 * three arrays must not overlap). */
void fx_sincos3_q2_29(const int32_t angle_q2_29[3], int32_t sin_q1_30[3], int32_t cos_q1_30[3]);

#endif /* FX_OPS_H */
