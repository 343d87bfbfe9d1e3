/* ctl_fast_ops.h - the fixed-point helpers the fast law (ctl_fast.c) and its preparation (ctl_prep.c) share: rounded products, one-SMULL multiplies, int32 saturation, the reciprocal */
/* SPDX-License-Identifier: MIT */
#ifndef CTL_FAST_OPS_H
#define CTL_FAST_OPS_H

#include <stdint.h>

#include "model/fx_mulh.h"

#if (-1 >> 1) != -1
#error "the fast law needs an arithmetic right shift of negative integers"
#endif

#define ONE30 ((int32_t)1 << 30)

/* An empty asm that hides a value's range from the optimiser (no instruction): GCC 12
 * knows the basis values are >= 0 and multiplies by them with umull + mla (plus the
 * sign fix-ups) instead of one smlal. */
#define OPAQUE(x) __asm__("" : "+r"(x))

/* round(p / 2^n) (half up), n >= 1 */
static inline int64_t rs(int64_t p, unsigned n) { return (p + ((int64_t)1 << (n - 1u))) >> n; }
/* a * b as int64 (one SMULL) and acc + a * b (one SMLAL). On Thumb-2 (M3, M4F) as inline
 * asm: the asm hides the operands' ranges from GCC (no 64x64 widening, see OPAQUE) without
 * OPAQUE's copy of an operand that is still live (a MOV per product otherwise), and the
 * accumulation is always the one SMLAL. Elsewhere the C, with OPAQUE. The same values. */
#if defined(__GNUC__) && defined(__thumb2__)
static inline int64_t mul(int32_t a, int32_t b)
{
    int64_t p;
    __asm__("smull %Q0, %R0, %1, %2" : "=r"(p) : "r"(a), "r"(b));
    return p;
}
static inline int64_t mac(int64_t acc, int32_t a, int32_t b)
{
    __asm__("smlal %Q0, %R0, %1, %2" : "+r"(acc) : "r"(a), "r"(b));
    return acc;
}
#else
static inline int64_t mul(int32_t a, int32_t b)
{
    OPAQUE(a);
    OPAQUE(b);
    return (int64_t)a * (int64_t)b;
}
static inline int64_t mac(int64_t acc, int32_t a, int32_t b) { return acc + mul(a, b); }
#endif

/* a * b / 2^n rounded, as int64 */
static inline int64_t mr(int32_t a, int32_t b, unsigned n) { return rs(mul(a, b), n); }

/* x saturated to int32 (*bad set when it does not fit). The fit test compares the high
 * word with the low word's sign (asr, cmp, branch) instead of two 64-bit compares. */
static inline int32_t sat(int64_t x, int *bad)
{
    const int32_t lo = (int32_t)(uint32_t)(uint64_t)x, hi = (int32_t)(x >> 32);
    if (__builtin_expect(hi != (lo >> 31), 0)) {
        *bad = 1;
        return hi < 0 ? INT32_MIN : INT32_MAX;
    }
    return lo;
}

/*
 * 1/x for 0 < x < 2^31: returns R in (2^30 - 8, 2^31) and *e with 1/x = R 2^-*e, relative
 * error < 7e-9 (always below). xh = x normalised to [2^30, 2^31); seed R0 = ((2^32 - 1) /
 * (xh >> 15)) 2^14 = (2^61 / xh) (1 - delta), |delta| <= 2^-15 (one UDIV); one Newton step
 * R0 (1 + d), d = 1 - xh R0 / 2^61 = delta, in rounded high-word products (fx_mulh.h):
 * t = round(xh R0 / 2^32) = 2^29 (1 - delta) + e1 (|e1| <= 1/2), d8 = 8 (2^29 - t), and
 * R = R0 + round(R0 d8 / 2^32) - 3 = (2^61 / xh) (1 - delta^2) - R0 e1 / 2^29 + e2 - 3:
 * the terms are <= 2, <= 2 and <= 1/2 LSB, so R lies in [2^61 / xh - 7.5, 2^61 / xh - 0.5]
 * (below 2^31 for every xh; the - 3 keeps it there).
 */
static inline int32_t ctl_recip(uint32_t x, unsigned *e)
{
    const unsigned n = (unsigned)__builtin_clz(x); /* x > 0: n in [1, 31] */
    const int32_t xh = (int32_t)(x << (n - 1u));   /* [2^30, 2^31) */
    const int32_t r0 = (int32_t)(0xFFFFFFFFu / ((uint32_t)xh >> 15)); /* (2^16, 2^17) */
    const int32_t R0 = r0 * 16384;                 /* (2^30, 2^31) */
    const int32_t t = fx_mulhr(xh, R0);            /* 2^29 (1 - delta) + e1 */
    const int32_t d8 = ((1 << 29) - t) * 8;        /* |.| <= 2^17 + 4 */
    *e = 62u - n;
    /* R0 + round(R0 d8 / 2^32) may reach 2^31 + 2 (it wraps in fx_mlahr); the sum - 3 is
     * below 2^31 (the bound above), so modulo 2^32 it is the right value */
    return (int32_t)((uint32_t)fx_mlahr(R0, R0, d8) - 3u);
}

#endif /* CTL_FAST_OPS_H */
