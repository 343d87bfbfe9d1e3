/* board_virt.c - board support for QEMU's RISC-V `virt` machine (rv32imac, no FPU): nothing to clock, no drives */
/* SPDX-License-Identifier: MIT */
#include "hal/mcu/mcu_board.h"

/*
 * QEMU's virt has no defined core clock: under -icount shift=N it executes one instruction
 * per 2^N ns of virtual time. The control tick does not use the core clock on RISC-V but the
 * CLINT's mtime at MCU_BOARD_MTIME_HZ (10 MHz), so this is only reported, as the nominal
 * clock of a small RV32 MCU (e.g. 100 MHz); nothing derives from it.
 */
#define BOARD_VIRT_CPU_HZ 100000000u

uint32_t mcu_board_cpu_hz(void)
{
    return BOARD_VIRT_CPU_HZ;
}

void mcu_board_init(void)
{
}

/* No drives on this board: it exists to run the control step on a RISC-V core. */
void mcu_board_drives_off(void)
{
}

/* QEMU virt has no watchdog. */
void mcu_board_wdt_start(uint32_t timeout_us) { (void)timeout_us; }
void mcu_board_wdt_kick(void) {}
bool mcu_board_wdt_fired(void) { return false; }
