/* board_mps2.c - board support for the Arm MPS2 AN385 (Cortex-M3, no FPU) as QEMU models it */
/* SPDX-License-Identifier: MIT */
#include "hal/mcu/mcu_board.h"
#include "hal/mcu/mcu_regs.h"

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

/* CMSDK APB watchdog (Arm DDI 0479, the AN385 has it at 0x40008000, its interrupt on NMI):
 * counts WDOGCLK (= SYSCLK here) down from LOAD; at 0 it raises the interrupt and reloads; at
 * the next 0 with the interrupt still raised it resets. Writing INTCLR clears the interrupt
 * and reloads the counter: the kick. The registers are locked unless LOCK holds the key. */
#define WDOG_BASE 0x40008000u
#define WDOG_LOAD MCU_REG32(WDOG_BASE + 0x000u)
#define WDOG_CTRL MCU_REG32(WDOG_BASE + 0x008u)
#define WDOG_INTCLR MCU_REG32(WDOG_BASE + 0x00Cu)
#define WDOG_MIS MCU_REG32(WDOG_BASE + 0x014u)
#define WDOG_LOCK MCU_REG32(WDOG_BASE + 0xC00u)
#define WDOG_KEY 0x1ACCE551u
#define WDOG_CTRL_INTEN 0x1u
#define WDOG_CTRL_RESEN 0x2u

void mcu_board_wdt_start(uint32_t timeout_us)
{
    WDOG_LOCK = WDOG_KEY;
    WDOG_LOAD = (BOARD_MPS2_CPU_HZ / 1000000u) * timeout_us;
    WDOG_CTRL = WDOG_CTRL_INTEN | WDOG_CTRL_RESEN;
    WDOG_LOCK = 0u;
}

void mcu_board_wdt_kick(void)
{
    WDOG_LOCK = WDOG_KEY;
    WDOG_INTCLR = 1u;
    WDOG_LOCK = 0u;
}

bool mcu_board_wdt_fired(void) { return (WDOG_MIS & 1u) != 0u; }
