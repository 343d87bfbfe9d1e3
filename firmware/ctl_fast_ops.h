/* ctl_fast_ops.h - the fixed-point helpers the fast law (ctl_fast.c) and its preparation (ctl_prep.c) share: rounded products, one-SMULL multiplies, int32 saturation */
/* SPDX-License-Identifier: MIT */
#ifndef CTL_FAST_OPS_H
#define CTL_FAST_OPS_H

#include <stdint.h>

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

#endif /* CTL_FAST_OPS_H */
