/* fx.c - fixed-point core: saturation, add/sub/neg/abs, rounding multiply, dot product, format change, division */
/* SPDX-License-Identifier: MIT */
#include <stddef.h>
#include <stdint.h>

#include "model/fx.h"

/*
 * Portability: the rounding shifts below use >> on negative int64_t values, which C11
 * leaves implementation-defined. GCC and Clang define it as an arithmetic (floor)
 * shift on every target we build for; the check below stops a compiler that does not.
 * Left shifts of negative values (undefined) are never used: scaling up multiplies.
 */
#if (-1 >> 1) != -1
#error "fx.c needs an arithmetic right shift of negative integers"
#endif

int32_t fx_sat32(int64_t x)
{
    if (x > INT32_MAX) return INT32_MAX;
    if (x < INT32_MIN) return INT32_MIN;
    return (int32_t)x;
}

/* Scaling and overflow: 64-bit sum, exact, then saturated. */
int32_t fx_add(int32_t a, int32_t b) { return fx_sat32((int64_t)a + (int64_t)b); }
int32_t fx_sub(int32_t a, int32_t b) { return fx_sat32((int64_t)a - (int64_t)b); }
int32_t fx_neg(int32_t a) { return fx_sat32(-(int64_t)a); }
int32_t fx_abs(int32_t a) { return fx_sat32(a < 0 ? -(int64_t)a : (int64_t)a); }

/*
 * round(p / 2^s), ties away from zero, for |p| <= 2^62 and s <= 62.
 * floor((p + 2^(s-1) - [p < 0]) / 2^s): for p >= 0 this is floor(p/2^s + 1/2); for
 * p < 0 it is floor(p/2^s + 1/2 - 2^-s), which rounds a tie x.5 down (away from zero).
 */
static int64_t rshift_round(int64_t p, unsigned s)
{
    if (s == 0u) return p;
    const int64_t half = (int64_t)1 << (s - 1u);
    return (p + half - (p < 0 ? 1 : 0)) >> s;
}

/*
 * Scaling and overflow: the product is formed in 64 bits ((int64_t)a * (int64_t)b, a
 * single SMULL on Cortex-M; |a*b| <= 2^62 so it is exact), rounded to nearest with
 * ties away from zero by 2^shift, then saturated to int32. shift > 62 is treated as 62.
 */
int32_t fx_mul(int32_t a, int32_t b, unsigned shift)
{
    const int64_t p = (int64_t)a * (int64_t)b;
    return fx_sat32(rshift_round(p, shift > 62u ? 62u : shift));
}

/*
 * Scaling and overflow: exact sum of n <= 8 products, each up to 2^62 in magnitude, so
 * the sum needs 66 bits. Each product p is split as p = 8 q + r (q = floor(p / 8),
 * 0 <= r < 8); sum q fits an int64 (<= 2^62) and sum r is tiny; the total 8 Q + R is
 * then rounded by 2^shift (ties away from zero) exactly, and saturated once.
 * n > 8 uses the first 8 terms; shift > 62 is treated as 62. NULL or n == 0 gives 0.
 */
int32_t fx_dot(const int32_t *a, const int32_t *b, unsigned n, unsigned shift)
{
    if (a == NULL || b == NULL) return 0;
    const unsigned nn = n > 8u ? 8u : n;
    const unsigned s = shift > 62u ? 62u : shift;
    int64_t q_sum = 0;
    int64_t r_sum = 0;
    for (unsigned i = 0; i < nn; i++) {
        const int64_t p = (int64_t)a[i] * (int64_t)b[i];
        q_sum += p >> 3;
        r_sum += (int64_t)((uint64_t)p & 7u);
    }
    q_sum += r_sum >> 3; /* now total = 8 q_sum + r_sum with 0 <= r_sum < 8 */
    r_sum &= 7;
    const int64_t small = ((int64_t)1 << 59) - 1;
    if (q_sum < small && q_sum > -small) return fx_sat32(rshift_round(q_sum * 8 + r_sum, s));
    /* |total| >= 2^62 - 8: any shift up to 31 leaves at least 2^31, i.e. saturation */
    if (s <= 31u) return q_sum > 0 ? INT32_MAX : INT32_MIN;
    /* s >= 32: floor((8Q + R + 2^(s-1) - neg) / 2^s) = floor(A / 2^(s-3)) with
     * A = Q + 2^(s-4) - [R == 0 and neg] (see docs/fixed-point.md for the derivation) */
    const int64_t a_q = q_sum + ((int64_t)1 << (s - 4u)) - ((r_sum == 0 && q_sum < 0) ? 1 : 0);
    return fx_sat32(a_q >> (s - 3u));
}

/*
 * Scaling and overflow: from_f -> to_f fraction bits. Dropping bits rounds to nearest,
 * ties away from zero; adding bits multiplies (exact) and saturates.
 */
int32_t fx_convert(int32_t x, unsigned from_f, unsigned to_f)
{
    if (to_f >= from_f) {
        const unsigned k = to_f - from_f;
        if (k > 31u) return x == 0 ? 0 : (x > 0 ? INT32_MAX : INT32_MIN);
        return fx_sat32((int64_t)x * ((int64_t)1 << k));
    }
    const unsigned k = from_f - to_f;
    if (k > 62u) return 0;
    return fx_sat32(rshift_round((int64_t)x, k));
}

static void set_err(int *err, int code)
{
    if (err != NULL) *err = code;
}

/*
 * round(n / d) for n, d > 0 given as magnitudes, ties away from zero:
 * floor((2n + d) / 2d). Needs 2n + d < 2^64: callers keep n <= 2^62.
 */
static uint64_t udiv_round(uint64_t n, uint64_t d) { return (2u * n + d) / (2u * d); }

/* Apply the sign and saturate a rounded magnitude; flag overflow. */
static int32_t signed_sat(uint64_t mag, int negative, int *err)
{
    if (negative) {
        if (mag > (uint64_t)1 << 31) {
            set_err(err, FX_EOVERFLOW);
            return INT32_MIN;
        }
        return (int32_t)(-(int64_t)mag);
    }
    if (mag > (uint64_t)INT32_MAX) {
        set_err(err, FX_EOVERFLOW);
        return INT32_MAX;
    }
    return (int32_t)mag;
}

/*
 * Scaling and overflow: |num| * 2^shift (<= 2^62) divided by |den| in unsigned 64-bit
 * arithmetic (one __aeabi_uldivmod on Cortex-M3), rounded to nearest with ties away
 * from zero, sign applied, saturated. Error codes are written to *err only when
 * something goes wrong (so one err can collect a chain of calls):
 * den == 0 -> FX_EDIV0 and INT32_MAX / 0 / INT32_MIN by the sign of num;
 * overflow -> FX_EOVERFLOW and the saturated value; shift > 31 -> FX_EARG and 0.
 */
int32_t fx_div(int32_t num, int32_t den, unsigned shift, int *err)
{
    if (shift > 31u) {
        set_err(err, FX_EARG);
        return 0;
    }
    if (den == 0) {
        set_err(err, FX_EDIV0);
        return num > 0 ? INT32_MAX : (num < 0 ? INT32_MIN : 0);
    }
    const int negative = (num < 0) != (den < 0);
    const uint64_t n = (uint64_t)(num < 0 ? -(int64_t)num : (int64_t)num) << shift;
    const uint64_t d = (uint64_t)(den < 0 ? -(int64_t)den : (int64_t)den);
    return signed_sat(udiv_round(n, d), negative, err);
}

/*
 * Scaling and overflow: round(2^(fd + fr) / den), i.e. 1/den with den in fd and the
 * result in fr fraction bits; same rounding, zero and overflow rules as fx_div.
 * fd + fr > 62 -> FX_EARG and 0. den == 0 -> FX_EDIV0 and INT32_MAX.
 */
int32_t fx_recip(int32_t den, unsigned fd, unsigned fr, int *err)
{
    if (fd > 62u || fr > 62u || fd + fr > 62u) {
        set_err(err, FX_EARG);
        return 0;
    }
    if (den == 0) {
        set_err(err, FX_EDIV0);
        return INT32_MAX;
    }
    const uint64_t n = (uint64_t)1 << (fd + fr);
    const uint64_t d = (uint64_t)(den < 0 ? -(int64_t)den : (int64_t)den);
    return signed_sat(udiv_round(n, d), den < 0, err);
}
