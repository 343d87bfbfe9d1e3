/* mcu_tick.h - the control-rate timer under hal_mcu.c, one per core: SysTick (Cortex-M, tick_systick.c) or the CLINT machine timer (RISC-V, tick_clint.c) */
/* SPDX-License-Identifier: MIT */
#ifndef MCU_TICK_H
#define MCU_TICK_H

#include <stdbool.h>
#include <stdint.h>

/*
 * hal_mcu.c counts ticks and builds hal_time_now_us() from them; the timer backend only
 * interrupts once per period and says how far into the period it is:
 *   tick_systick.c  Cortex-M SysTick from the core clock (mcu_board_cpu_hz), 24-bit reload;
 *                   its interrupt handler is SysTick_Handler (vector table, startup.c).
 *   tick_clint.c    RISC-V CLINT machine timer (mtime/mtimecmp, 64 bit, from the board's
 *                   timebase MCU_BOARD_MTIME_HZ); the trap handler (startup_rv32.c) calls
 *                   mcu_tick_isr() on the machine timer interrupt.
 */

/* Whether the timer can interrupt every period_us (SysTick: the reload fits 24 bits). */
bool mcu_tick_period_ok(uint32_t period_us);
/* Program the periodic interrupt (a period mcu_tick_period_ok accepted) and enable it at the
 * timer; the core's global interrupt enable is left to hal_init(). */
void mcu_tick_start(uint32_t period_us);
/* Microseconds elapsed in the current period (0 .. period_us - 1), and *pending = true when
 * the period has ended but its interrupt has not been taken yet (the value then counts from
 * the new period). Read consistently with the tick count by hal_time_now_us(). */
uint32_t mcu_tick_phase_us(bool *pending);
/* The timer's interrupt, once per period: hal_mcu.c counts it. */
void hal_mcu_on_tick(void);
#if defined(__riscv)
/* RISC-V: the machine timer interrupt (called by the trap handler): rearm, then count. */
void mcu_tick_isr(void);
#endif

#endif /* MCU_TICK_H */
