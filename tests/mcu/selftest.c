/* selftest.c - MCU image that checks the startup and the HAL backend on the emulator: .data/.bss, FPU, control ticks (SysTick or CLINT), time */
/* SPDX-License-Identifier: MIT */
#include <stdint.h>

#include "model/fx_mulh.h"
#include "hal/mcu/hal_mcu.h"
#include "hal/mcu/mcu_regs.h"
#include "hal/mcu/semihost.h"

/* Reset_Handler must have copied this from flash and zeroed that. */
static volatile uint32_t s_data_word = 0xC0FFEE11u;
static volatile uint32_t s_bss_words[4];

static int fail(const char *what, uint32_t got)
{
    semihost_puts("selftest: FAIL: ");
    semihost_puts(what);
    semihost_puts(" (got ");
    semihost_put_u32(got);
    semihost_puts(")\n");
    return 1;
}

#ifdef __ARM_FP
/* One single-precision operation: faults (NOCP, exit 103) unless startup enabled the FPU. */
static uint32_t fpu_probe(uint32_t x)
{
    volatile float f = (float)x;
    f = f * 0.5f;
    return (uint32_t)f;
}
#endif

/* fx_mulh.h on this core (SMMULR / SMMLAR / SMMLSR on the M4F, the C elsewhere) against
 * its definition written with 64-bit arithmetic shifts (floor): 4096 operand triples from
 * an LCG plus the ends of int32 and exact ties. Returns the failing index + 1, or 0. */
static uint32_t mulh_check(void)
{
    uint32_t x = 12345u;
    for (uint32_t k = 0; k < 4096u + 6u; k++) {
        int32_t a, b, c;
        if (k < 6u) {
            static const int32_t ea[6] = {INT32_MIN, INT32_MIN, INT32_MAX, 32768, -32768, 3 * 32768};
            static const int32_t eb[6] = {INT32_MIN, INT32_MAX, INT32_MAX, 65536, 65536, -65536};
            a = ea[k];
            b = eb[k];
            c = (int32_t)k - 3;
        } else {
            x = x * 1664525u + 1013904223u;
            a = (int32_t)x >> (k % 13u);
            x = x * 1664525u + 1013904223u;
            b = (int32_t)x;
            x = x * 1664525u + 1013904223u;
            c = (int32_t)x >> (k % 3u);
        }
        const int64_t p = (int64_t)a * (int64_t)b, h = (int64_t)1 << 31;
        const int32_t up = (int32_t)((p + h) >> 32), dn = (int32_t)((h - p) >> 32);
        if (fx_mulhr(a, b) != up || fx_mlahr(c, a, b) != (int32_t)((uint32_t)c + (uint32_t)up) ||
            fx_mlshr(c, a, b) != (int32_t)((uint32_t)c + (uint32_t)dn))
            return k + 1u;
    }
    return 0u;
}

#define SELFTEST_TICKS 50u
#define SELFTEST_PERIOD_US 1000u

int main(void)
{
    if (s_data_word != 0xC0FFEE11u)
        return fail(".data not copied", s_data_word);
    for (unsigned i = 0; i < 4u; i++)
        if (s_bss_words[i] != 0u)
            return fail(".bss not zeroed", s_bss_words[i]);
#ifdef __ARM_FP
    if (fpu_probe(84u) != 42u)
        return fail("FPU result", fpu_probe(84u));
#endif
    const uint32_t mk = mulh_check();
    if (mk != 0u)
        return fail("fx_mulh.h differs from its definition at operand set", mk - 1u);
    if (hal_init(50u) != HAL_ERR_ARG || hal_init(200000u) != HAL_ERR_ARG)
        return fail("hal_init accepted a period out of 100..100000 us", 0u);
    if (hal_init(SELFTEST_PERIOD_US) != HAL_OK)
        return fail("hal_init(1000)", 0u);
    hal_mcu_set_tick_limit(SELFTEST_TICKS);
    uint64_t prev_us = hal_time_now_us();
    uint32_t waits = 0;
    hal_err_t rc;
    while ((rc = hal_wait_next_tick()) == HAL_OK || rc == HAL_ERR_TIMEOUT) {
        const uint64_t now_us = hal_time_now_us();
        if (now_us < prev_us)
            return fail("time went backwards at wait", waits);
        /* right after a tick the time is within one period of ticks * period */
        const uint64_t tick_us = (uint64_t)hal_mcu_ticks() * SELFTEST_PERIOD_US;
        if (now_us < tick_us || now_us >= tick_us + SELFTEST_PERIOD_US)
            return fail("time does not match the tick count, wait", waits);
        prev_us = now_us;
        waits++;
        if (waits > 2u * SELFTEST_TICKS)
            return fail("tick limit not honoured", waits);
    }
    if (rc != HAL_ERR_STOP)
        return fail("wait ended without HAL_ERR_STOP", (uint32_t)-rc);
    if (waits != SELFTEST_TICKS)
        return fail("number of ticks waited", waits);
    /* A tick boundary crossed with interrupts masked (as inside a critical section): the
     * handler cannot count it, so hal_time_now_us must (the timer's pending flag: SysTick's
     * ICSR.PENDSTSET, the CLINT's mtime >= mtimecmp), and once unmasked the count catches up
     * without the time going back. */
    mcu_irq_disable();
    const uint32_t t0 = hal_mcu_ticks();
    const uint64_t boundary_us = (uint64_t)(t0 + 1u) * SELFTEST_PERIOD_US, past_us = boundary_us + SELFTEST_PERIOD_US / 4u;
    uint64_t masked_us = hal_time_now_us();
    for (uint32_t i = 0; i < 10000000u && masked_us < past_us; i++)
        masked_us = hal_time_now_us();
    const uint32_t t_masked = hal_mcu_ticks();
    mcu_irq_enable();
    mcu_dsb_isb();
    const uint64_t after_us = hal_time_now_us();
    if (masked_us < past_us)
        return fail("masked: time did not pass the tick boundary (us into the tick)", (uint32_t)(masked_us % SELFTEST_PERIOD_US));
    if (t_masked != t0)
        return fail("masked: the tick handler ran with interrupts masked, ticks", t_masked - t0);
    if (masked_us >= boundary_us + SELFTEST_PERIOD_US / 2u)
        return fail("masked: time beyond the pending tick's first half (us)", (uint32_t)(masked_us - boundary_us));
    if (hal_mcu_ticks() != t0 + 1u)
        return fail("unmasked: the pending tick was not counted, ticks", hal_mcu_ticks() - t0);
    if (after_us < masked_us || after_us >= masked_us + SELFTEST_PERIOD_US)
        return fail("unmasked: time jumped (us)", (uint32_t)(after_us - masked_us));
    const q9_22_t t_nm[2] = {FX_Q9_22(1.5), FX_Q9_22(-2.0)};
    if (hal_write_torques(t_nm) != HAL_ERR_STATE)
        return fail("torques accepted while disabled", 0u);
    (void)hal_drives_enable(true);
    q9_22_t got[2];
    if (hal_write_torques(t_nm) != HAL_OK)
        return fail("torques refused while enabled", 0u);
    hal_mcu_get_torques(got);
    if (got[0] != t_nm[0] || got[1] != t_nm[1])
        return fail("torque latch", (uint32_t)got[0]);
    (void)hal_drives_enable(false);
    hal_mcu_get_torques(got);
    if (got[0] != 0 || got[1] != 0)
        return fail("torque not zeroed on disable", (uint32_t)got[0]);
    semihost_puts("selftest: ok ticks=");
    semihost_put_u32(waits);
    semihost_puts(" time_us=");
    semihost_put_u64(prev_us);
    semihost_puts(" missed=");
    semihost_put_u32(hal_mcu_missed_ticks());
    semihost_puts("\n");
    return 0;
}
