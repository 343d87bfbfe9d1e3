/* fx_mulh.h - rounded high-word products round(a b / 2^32) and their accumulations: one instruction each on Armv7E-M (SMMULR, SMMLAR, SMMLSR), the same values in C elsewhere */
/* SPDX-License-Identifier: MIT */
#ifndef FX_MULH_H
#define FX_MULH_H

#include <stdint.h>

/*
 * For int32 a, b with p = a b (exact, |p| <= 2^62):
 *   fx_mulhr(a, b)       = floor((p + 2^31) / 2^32)            round(p / 2^32), ties up
 *   fx_mlahr(acc, a, b)  = acc + floor((p + 2^31) / 2^32)      acc + fx_mulhr(a, b)
 *   fx_mlshr(acc, a, b)  = acc + floor((2^31 - p) / 2^32)      acc - round(p / 2^32), ties down
 * Range: |fx_mulhr| <= 2^30, so it always fits int32 and never saturates. The sums are
 * taken modulo 2^32 (they wrap, as the instructions do): a caller proves |result| < 2^31
 * from its operands' formats (each use states the bound) or must not use them.
 * Rounding error: 1/2 LSB of the result format (2^-32 of the product's scale).
 * Formats: a in Q.fa, b in Q.fb gives Q.(fa + fb - 32).
 * On Armv7E-M (Cortex-M4F: __ARM_FEATURE_DSP) each is one instruction (SMMULR, SMMLAR,
 * SMMLSR compute exactly these); elsewhere (Cortex-M3, RV32, the host) the C below. Both
 * forms run on a target: the M4F images the asm, the M3 and RV32 images the C, and the PIL
 * (tests/check_pil.sh, check_mcu_rv32.sh) holds each image to the host's C bit for bit;
 * tests/test_fx.c checks the C against the definitions above. GCC emits SMULL + ADD (lsr #31)
 * for fx_mulhr from the C.
 */
#if defined(__GNUC__) && defined(__thumb2__) && defined(__ARM_FEATURE_DSP)
#define FX_MULH_ASM 1
static inline int32_t fx_mulhr(int32_t a, int32_t b)
{
    int32_t r;
    __asm__("smmulr %0, %1, %2" : "=r"(r) : "r"(a), "r"(b));
    return r;
}
static inline int32_t fx_mlahr(int32_t acc, int32_t a, int32_t b)
{
    int32_t r;
    __asm__("smmlar %0, %1, %2, %3" : "=r"(r) : "r"(a), "r"(b), "r"(acc));
    return r;
}
static inline int32_t fx_mlshr(int32_t acc, int32_t a, int32_t b)
{
    int32_t r;
    __asm__("smmlsr %0, %1, %2, %3" : "=r"(r) : "r"(a), "r"(b), "r"(acc));
    return r;
}
#else
/* high word plus the low word's top bit: floor((p + 2^31) / 2^32) = hi + (lo >= 2^31) */
static inline int32_t fx_mulhr(int32_t a, int32_t b)
{
    const uint64_t p = (uint64_t)((int64_t)a * (int64_t)b);
    return (int32_t)((uint32_t)(p >> 32) + ((uint32_t)p >> 31));
}
static inline int32_t fx_mlahr(int32_t acc, int32_t a, int32_t b)
{
    return (int32_t)((uint32_t)acc + (uint32_t)fx_mulhr(a, b));
}
/* floor((2^31 - p) / 2^32) = -(hi + (lo > 2^31)) for p = hi 2^32 + lo */
static inline int32_t fx_mlshr(int32_t acc, int32_t a, int32_t b)
{
    const uint64_t p = (uint64_t)((int64_t)a * (int64_t)b);
    const uint32_t hd = (uint32_t)(p >> 32) + ((uint32_t)p > 0x80000000u ? 1u : 0u);
    return (int32_t)((uint32_t)acc - hd);
}
#endif

#endif /* FX_MULH_H */
