/* mcu_board.h - what each board file provides: its clock, its init, its emergency stop of the drives */
/* SPDX-License-Identifier: MIT */
#ifndef MCU_BOARD_H
#define MCU_BOARD_H

#include <stdbool.h>
#include <stdint.h>

/*
 * One board file is linked per image (hal/mcu/board_<board>.c):
 *   board_stm32f405.c  STM32F405 (Cortex-M4F), QEMU netduinoplus2 and the real chip;
 *   board_mps2.c       Arm MPS2 AN385 (Cortex-M3, no FPU), QEMU mps2-an385;
 *   board_virt.c       QEMU's RISC-V `virt` machine (rv32imac, no FPU), CLINT machine timer.
 * MCU_EMULATED (set by linker/mcu.mk for the QEMU images) skips what QEMU does not model:
 * netduinoplus2's RCC is a stub that reads 0, so waiting for HSERDY/PLLRDY would never end.
 */

/* Core clock after mcu_board_init() (Hz); SysTick runs from it (Cortex-M). */
uint32_t mcu_board_cpu_hz(void);
/* Clocks, flash wait states, pins. Called by Reset_Handler before main(). */
void mcu_board_init(void);
/* Torque off now: called from fault handlers, so it must not block, wait or fault. */
void mcu_board_drives_off(void);
/* The board's independent watchdog, once started never stopped: it trips when it is not
 * kicked for timeout_us (hal_mcu.c kicks it once a control tick, from the loop, not from the
 * tick interrupt). MPS2 AN385: the CMSDK APB watchdog, first expiry an NMI (the fault handler:
 * drives off, report), the second a reset. STM32F405: the IWDG from the 32 kHz LSI, a reset
 * (hardware only: QEMU's netduinoplus2 IWDG is a stub, so the emulated image skips it).
 * QEMU virt (RV32): none, no-ops. */
void mcu_board_wdt_start(uint32_t timeout_us);
void mcu_board_wdt_kick(void);
/* The watchdog has expired (its interrupt is pending): how the fault handler names an NMI. */
bool mcu_board_wdt_fired(void);
/* Cortex-M: number of external interrupt lines of the part (size of the vector table).
 * RISC-V: where the CLINT is and the rate its mtime counts at (tick_clint.c). */
#if defined(MCU_BOARD_STM32F405)
#define MCU_BOARD_NUM_IRQ 82
#elif defined(MCU_BOARD_MPS2)
#define MCU_BOARD_NUM_IRQ 32
#elif defined(MCU_BOARD_VIRT)
#define MCU_BOARD_CLINT_BASE 0x02000000u /* QEMU virt: hw/riscv/virt.c VIRT_CLINT */
#define MCU_BOARD_MTIME_HZ 10000000u     /* RISCV_ACLINT_DEFAULT_TIMEBASE_FREQ */
#else
#error "define MCU_BOARD_STM32F405, MCU_BOARD_MPS2 or MCU_BOARD_VIRT (linker/mcu.mk does)"
#endif

#endif /* MCU_BOARD_H */
