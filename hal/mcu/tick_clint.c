/* tick_clint.c - the control tick on RISC-V: the CLINT machine timer (mtime/mtimecmp), re-armed each period, standing in for SysTick */
/* SPDX-License-Identifier: MIT */
#include "hal/mcu/mcu_board.h"
#include "hal/mcu/mcu_regs.h"
#include "hal/mcu/mcu_tick.h"

/*
 * The CLINT (SiFive core-local interruptor, ACLINT MTIMER in QEMU) has a free-running 64-bit
 * mtime at MCU_BOARD_MTIME_HZ and one 64-bit mtimecmp per hart; the machine timer interrupt
 * is pending while mtime >= mtimecmp. A period ends at s_next_mtime; the interrupt moves the
 * compare value on by exactly one period (s_next_mtime += period), so the ticks keep the
 * grid mtime_0 + k * period however late the interrupt is taken (no drift). Hart 0 only.
 */
#define CLINT_MTIMECMP_LO MCU_REG32(MCU_BOARD_CLINT_BASE + 0x4000u) /* hart 0 */
#define CLINT_MTIMECMP_HI MCU_REG32(MCU_BOARD_CLINT_BASE + 0x4004u)
#define CLINT_MTIME_LO MCU_REG32(MCU_BOARD_CLINT_BASE + 0xBFF8u)
#define CLINT_MTIME_HI MCU_REG32(MCU_BOARD_CLINT_BASE + 0xBFFCu)
#define CLINT_MTIME_PER_US (MCU_BOARD_MTIME_HZ / 1000000u)

_Static_assert(MCU_BOARD_MTIME_HZ % 1000000u == 0u && CLINT_MTIME_PER_US > 0u,
               "the tick needs a whole number of mtime counts per microsecond");

static uint64_t s_next_mtime;     /* mtimecmp: the end of the current period, in mtime counts */
static uint32_t s_period_mtime;   /* mtime counts per period */

/* 64-bit mtime on a 32-bit hart: high, low, high again until the high word held still. */
static uint64_t clint_mtime(void)
{
    uint32_t hi, lo;
    do {
        hi = CLINT_MTIME_HI;
        lo = CLINT_MTIME_LO;
    } while (CLINT_MTIME_HI != hi);
    return ((uint64_t)hi << 32) | lo;
}

/* Low word to all ones first, so no intermediate value lies in the past (spurious interrupt). */
static void clint_set_mtimecmp(uint64_t t)
{
    CLINT_MTIMECMP_LO = 0xFFFFFFFFu;
    CLINT_MTIMECMP_HI = (uint32_t)(t >> 32);
    CLINT_MTIMECMP_LO = (uint32_t)t;
}

bool mcu_tick_period_ok(uint32_t period_us)
{
    /* two periods must fit 32 bits of mtime counts (mcu_tick_phase_us) */
    return period_us > 0u && (uint64_t)CLINT_MTIME_PER_US * period_us <= 0x7FFFFFFFu;
}

void mcu_tick_start(uint32_t period_us)
{
    mcu_csr_mie_clear(MCU_MIE_MTIE);
    s_period_mtime = CLINT_MTIME_PER_US * period_us;
    s_next_mtime = clint_mtime() + s_period_mtime;
    clint_set_mtimecmp(s_next_mtime);
    mcu_csr_mie_set(MCU_MIE_MTIE);
}

void mcu_tick_isr(void)
{
    s_next_mtime += s_period_mtime;
    clint_set_mtimecmp(s_next_mtime);
    hal_mcu_on_tick();
}

/* The compare value first, then mtime: an interrupt between the two makes hal_time_now_us
 * read the tick count again. */
uint32_t mcu_tick_phase_us(bool *pending)
{
    const uint64_t start = s_next_mtime - s_period_mtime;
    const uint64_t now = clint_mtime();
    uint64_t into = now > start ? now - start : 0u;
    if (into >= 2u * (uint64_t)s_period_mtime)
        into = 2u * (uint64_t)s_period_mtime - 1u;
    *pending = into >= s_period_mtime;
    uint32_t in_period = (uint32_t)into;
    if (*pending)
        in_period -= s_period_mtime;
    return in_period / CLINT_MTIME_PER_US;
}
