/* board_mps2.c - board support for the Arm MPS2 AN385 (Cortex-M3, no FPU) as QEMU models it */
/* SPDX-License-Identifier: MIT */
#include "mcu_board.h"

/* The FPGA image runs the core at a fixed 25 MHz (QEMU's mps2 SYSCLK); nothing to set up. */
#define BOARD_MPS2_CPU_HZ 25000000u

uint32_t mcu_board_cpu_hz(void)
{
    return BOARD_MPS2_CPU_HZ;
}

void mcu_board_init(void)
{
}

/* No drives on this board: it exists to run the control step on a core without an FPU. */
void mcu_board_drives_off(void)
{
}
