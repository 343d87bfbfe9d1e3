/* hal_mcu.h - what the MCU backend adds to hal.h: sensor injection, the torque latch, a tick limit for emulation */
/* SPDX-License-Identifier: MIT */
#ifndef HAL_MCU_H
#define HAL_MCU_H

#include <stdbool.h>
#include <stdint.h>

#include "hal/hal.h"

/*
 * The MCU backend of hal.h (hal/mcu/hal_mcu.c):
 *  - The control tick (mcu_tick.h): SysTick from the core clock on Cortex-M, the CLINT machine
 *    timer (mtime/mtimecmp) on RISC-V, interrupts at the control rate; the handler counts ticks.
 *    hal_wait_next_tick() sleeps in wfi until the count moves; it returns HAL_ERR_TIMEOUT when
 *    the tick had already come before the call (the previous step overran its period).
 *  - hal_time_now_us() = ticks * period + the part of the period the timer has counted.
 *  - Sensors and torques come from the image's link (mcu_link.h, chosen at link time): a
 *    snapshot the test images fill with hal_mcu_set_sensors() and a torque latch (link_none.c;
 *    until a snapshot is set every channel reads valid = false), or the CAN drive link
 *    (link_can.c: the firmware's can_policy over bxCAN on the chip, docs/can.md).
 * The period must satisfy cpu_hz / 1e6 * period_us <= 2^24 (SysTick is 24 bits): at 168 MHz
 * the longest period is 99864 us; hal_init() returns HAL_ERR_ARG beyond. The CLINT's 64-bit
 * mtime makes any period of 100 .. 100000 us.
 */

/* link_none.c: replace the sensor snapshot hal_read_sensors() returns. */
void hal_mcu_set_sensors(const hal_sensors_t *sensors);
/* The torques last accepted by hal_write_torques() (0 while disabled). */
void hal_mcu_get_torques(q9_22_t torque_nm[HAL_NLEGS]);
#ifdef MCU_EMULATED
/* Emulation only: the stub sensor source. Installs, as the snapshot, the robot held still in
 * the pose just after a landing on leg A (hal/sim's default start: theta = (-pi/8, pi/8,
 * 0.49647) rad, so phi_A = theta3 - theta1, phi_B = theta3 - theta2), every rate 0, every
 * channel valid and fresh (age 0), both feet in contact, no drive fault. It does not move:
 * the control image shows the loop, not a walk (the walk is pil_fw's trace). */
void hal_mcu_stub_sensors(void);
#endif
/* Start the board's watchdog (mcu_board.h: it cannot be stopped): from now on every
 * hal_wait_next_tick kicks it once its tick has come, so a loop that stops coming round
 * (a step that hangs, a lost tick interrupt) trips it after timeout_us: on the MPS2 an NMI
 * whose handler turns the drives off and reports, on the STM32F405 a reset (the firmware
 * restarts in INIT, zero torque, and walks again only on the operator's command). The
 * timeout must exceed a period plus the longest step. */
#define HAL_MCU_WDT_TIMEOUT_US 10000u /* 10 ticks at 1 kHz; shorter than the drives' 25 ms */
void hal_mcu_watchdog_start(uint32_t timeout_us);
/* Emulation: hal_wait_next_tick() returns HAL_ERR_STOP after this many ticks (0 = never). */
void hal_mcu_set_tick_limit(uint32_t ticks);
#if defined(__riscv)
/* RISC-V (startup_rv32.c paints the free stack at reset): the deepest the stack has been so
 * far, in bytes from _estack - a measurement to hold against the static bound. */
uint32_t hal_mcu_stack_peak_bytes(void);
#endif
/* Ticks since hal_init(), deadline misses, faults reported so far. */
uint32_t hal_mcu_ticks(void);
uint32_t hal_mcu_missed_ticks(void);
uint32_t hal_mcu_fault_count(void);

#endif /* HAL_MCU_H */
