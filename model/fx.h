/* fx.h - fixed-point core: Q formats, saturating arithmetic, reciprocal, division, sin/cos */
/* SPDX-License-Identifier: MIT */
#ifndef FX_H
#define FX_H

#include <stdint.h>

/*
 * Notation. Every value is a signed 32-bit integer x read as x * 2^-f ("Qi.f"):
 * i integer bits, f fraction bits, i + f = 31, plus the sign bit. So q2_29_t spans
 * [-4, 4 - 2^-29] with an LSB of 2^-29 = 1.86e-9. (The notation of docs/model.md "Fixed-point ranges";
 * libfixmath's Q16.16 counts the sign among the integer bits, ours does not.) The same
 * notation names every intermediate in the comments: a signed 64-bit value with f fraction
 * bits is Qi.f with i + f = 63 (a Q1.30 x Q1.30 product is Q3.60), an unsigned one has no
 * sign bit (i + f = 32 or 64: Q0.32, Q0.64).
 *
 * Rules for every function in this header (each one restates what it adds):
 *  - intermediates are 64-bit; nothing here can overflow an int64;
 *  - rounding is to nearest, ties away from zero, unless a function says otherwise;
 *  - results that do not fit saturate to INT32_MIN / INT32_MAX; nothing ever wraps.
 *
 * The C types are all int32_t, so the compiler cannot tell formats apart: the format
 * lives in the type name and in every variable's name or comment, and the shift
 * arguments of the generic operations below say how formats combine.
 *
 * | type     | range          | LSB        | used for                              |
 * |----------|----------------|------------|---------------------------------------|
 * | q1_30_t  | [-2, 2)        | 9.31e-10   | sin, cos, phase s, entries of D^-1    |
 * | q2_29_t  | [-4, 4)        | 1.86e-9    | angles (rad, wrapped to +-pi), y      |
 * | q3_28_t  | [-8, 8)        | 3.73e-9    | angle differences, Lg Lf h            |
 * | q4_27_t  | [-16, 16)      | 7.45e-9    | model_fx's solve coefficients, 1/D22  |
 * | q5_26_t  | [-32, 32)      | 1.49e-8    | angular rates (rad/s), (LgLfh)^-1     |
 * | q6_25_t  | [-64, 64)      | 2.98e-8    | entries of D (kg m^2)                 |
 * | q7_24_t  | [-128, 128)    | 5.96e-8    | det D                                 |
 * | q8_23_t  | [-256, 256)    | 1.19e-7    | angular accelerations (rad/s^2), Lf^2h|
 * | q9_22_t  | [-512, 512)    | 2.38e-7    | torques (N m), C qdot, G              |
 * | q10_21_t | [-1024, 1024)  | 4.77e-7    | energy (J)                            |
 * | q16_15_t | [-65536, 65536)| 3.05e-5    | gains, wide intermediates             |
 */
typedef int32_t q1_30_t;
typedef int32_t q2_29_t;
typedef int32_t q3_28_t;
typedef int32_t q4_27_t;
typedef int32_t q5_26_t;
typedef int32_t q6_25_t;
typedef int32_t q7_24_t;
typedef int32_t q8_23_t;
typedef int32_t q9_22_t;
typedef int32_t q10_21_t;
typedef int32_t q16_15_t;

/* Fraction bits of each format, for the shift arguments below. */
#define FX_F_Q1_30 30
#define FX_F_Q2_29 29
#define FX_F_Q3_28 28
#define FX_F_Q4_27 27
#define FX_F_Q5_26 26
#define FX_F_Q6_25 25
#define FX_F_Q7_24 24
#define FX_F_Q8_23 23
#define FX_F_Q9_22 22
#define FX_F_Q10_21 21
#define FX_F_Q16_15 15

/*
 * FX_CONST(x, f): the compile-time constant x (a double literal or constant
 * expression) in a format with f fraction bits, rounded to nearest. For use in
 * initialisers and constant expressions only: the floating arithmetic is done by the
 * compiler, never at run time (the no-float build proves it). Out-of-range x is a
 * constraint violation the compiler reports (overflow in conversion).
 */
#define FX_CONST(x, f) ((int32_t)((x) * (double)(1LL << (f)) + ((x) >= 0 ? 0.5 : -0.5)))

#define FX_Q1_30(x) FX_CONST(x, FX_F_Q1_30)
#define FX_Q2_29(x) FX_CONST(x, FX_F_Q2_29)
#define FX_Q3_28(x) FX_CONST(x, FX_F_Q3_28)
#define FX_Q4_27(x) FX_CONST(x, FX_F_Q4_27)
#define FX_Q5_26(x) FX_CONST(x, FX_F_Q5_26)
#define FX_Q6_25(x) FX_CONST(x, FX_F_Q6_25)
#define FX_Q7_24(x) FX_CONST(x, FX_F_Q7_24)
#define FX_Q8_23(x) FX_CONST(x, FX_F_Q8_23)
#define FX_Q9_22(x) FX_CONST(x, FX_F_Q9_22)
#define FX_Q10_21(x) FX_CONST(x, FX_F_Q10_21)
#define FX_Q16_15(x) FX_CONST(x, FX_F_Q16_15)

#define FX_ONE_Q1_30 ((q1_30_t)(1L << 30))
#define FX_PI_Q2_29 ((q2_29_t)1686629713L) /* pi * 2^29 = 1686629713.06 */
#define FX_PI_Q3_28 ((q3_28_t)843314857L)  /* pi * 2^28 = 843314856.53 */

/* Declarations of the arithmetic; fx.c and fx_trig.c implement them. */
#include "model/fx_ops.h"

#endif /* FX_H */
