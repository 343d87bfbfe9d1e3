/* tick_systick.c - the control tick on Cortex-M: SysTick from the core clock, interrupt per period, the counted-down part of the period */
/* SPDX-License-Identifier: MIT */
#include "hal/mcu/mcu_board.h"
#include "hal/mcu/mcu_regs.h"
#include "hal/mcu/mcu_tick.h"

void SysTick_Handler(void); /* vector table, startup.c */

static uint32_t s_reload;        /* SysTick RVR: cycles per tick - 1 */
static uint32_t s_cycles_per_us;

void SysTick_Handler(void)
{
    hal_mcu_on_tick();
}

bool mcu_tick_period_ok(uint32_t period_us)
{
    const uint32_t hz = mcu_board_cpu_hz();
    /* the reload (cycles per period - 1) must fit the 24-bit SysTick */
    return hz >= 1000000u && (uint64_t)(hz / 1000000u) * period_us - 1u <= MCU_SYST_MAX;
}

void mcu_tick_start(uint32_t period_us)
{
    const uint32_t cyc_us = mcu_board_cpu_hz() / 1000000u;
    MCU_SYST_CSR = 0u;
    s_cycles_per_us = cyc_us;
    s_reload = cyc_us * period_us - 1u;
    MCU_SCB_SHPR3 = (MCU_SCB_SHPR3 & 0x00FFFFFFu) | (0x80u << 24); /* SysTick mid priority */
    MCU_SYST_RVR = s_reload;
    MCU_SYST_CVR = 0u; /* any write clears it; the count starts at RVR */
    MCU_SYST_CSR = MCU_SYST_CSR_CLKSOURCE | MCU_SYST_CSR_TICKINT | MCU_SYST_CSR_ENABLE;
}

/* SysTick counts down from RVR; a wrap whose interrupt is still pending (read with
 * interrupts masked) shows in ICSR.PENDSTSET. */
uint32_t mcu_tick_phase_us(bool *pending)
{
    uint32_t cvr = MCU_SYST_CVR;
    *pending = (MCU_SCB_ICSR & MCU_SCB_ICSR_PENDSTSET) != 0u;
    if (cvr > s_reload)
        cvr = s_reload; /* the first read after enabling returns 0 .. guard anyway */
    return (s_reload - cvr) / s_cycles_per_us;
}
