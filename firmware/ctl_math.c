/* ctl_math.c - 64-bit rounding shift and rounding division used by the control law */
/* SPDX-License-Identifier: MIT */
#include "firmware/ctl.h"

/* round(x / 2^n), ties away from zero. Works on magnitudes, so no right shift of a
 * negative number. |x| <= INT64_MAX assumed for x = INT64_MIN (then saturates). */
int64_t ctl_round_shift64(int64_t x, unsigned n)
{
    if (n == 0u) return x;
    if (n > 62u) n = 62u;
    uint64_t mag = (x < 0) ? (uint64_t)0 - (uint64_t)x : (uint64_t)x;
    uint64_t r = (mag + ((uint64_t)1 << (n - 1u))) >> n;
    return (x < 0) ? -(int64_t)r : (int64_t)r;
}

/* round(num / den), ties away from zero, saturated to int32; den == 0 gives 0. */
int32_t ctl_div_round_sat(int64_t num, int64_t den)
{
    if (den == 0) return 0;
    bool neg = (num < 0) != (den < 0);
    uint64_t n = (num < 0) ? (uint64_t)0 - (uint64_t)num : (uint64_t)num;
    uint64_t d = (den < 0) ? (uint64_t)0 - (uint64_t)den : (uint64_t)den;
    uint64_t q = n / d;
    uint64_t rem = n - q * d;
    if (rem >= d - rem) q++; /* rem >= d/2 without overflow: round half away from zero */
    if (!neg && q > (uint64_t)INT32_MAX) return INT32_MAX;
    if (neg && q > (uint64_t)INT32_MAX + 1u) return INT32_MIN;
    return neg ? (int32_t)(-(int64_t)q) : (int32_t)q;
}
