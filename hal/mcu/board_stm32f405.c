/* board_stm32f405.c - board support for the STM32F405 (Cortex-M4F): 168 MHz from an 8 MHz HSE, flash wait states, CAN1 */
/* SPDX-License-Identifier: MIT */
#include "hal/mcu/mcu_board.h"

#include "hal/mcu/bxcan.h"
#include "hal/can/can_config.h"
#include "hal/mcu/mcu_regs.h"

/*
 * Clock tree (RM0090 section 6): HSE 8 MHz crystal -> PLL M=8, N=336, P=2 -> SYSCLK 168 MHz,
 * Q=7 -> 48 MHz; AHB /1 = 168 MHz, APB1 /4 = 42 MHz (CAN1, max 42), APB2 /2 = 84 MHz.
 * Flash: 5 wait states at 168 MHz and 3.3 V, prefetch + caches on.
 *
 * MCU_EMULATED: QEMU's netduinoplus2 models RCC, flash interface and CAN as stubs that read
 * 0, so the HSERDY/PLLRDY waits below would never finish. Emulated images skip the clock
 * setup and CAN init; the CPU clock QEMU gives SysTick is 168 MHz either way.
 */
#define RCC_BASE 0x40023800u
#define RCC_CR MCU_REG32(RCC_BASE + 0x00u)
#define RCC_PLLCFGR MCU_REG32(RCC_BASE + 0x04u)
#define RCC_CFGR MCU_REG32(RCC_BASE + 0x08u)
#define FLASH_ACR MCU_REG32(0x40023C00u)

#define RCC_CR_HSEON (1u << 16)
#define RCC_CR_HSERDY (1u << 17)
#define RCC_CR_PLLON (1u << 24)
#define RCC_CR_PLLRDY (1u << 25)
#define RCC_PLLCFGR_SRC_HSE (1u << 22)
#define RCC_CFGR_SW_PLL 0x2u
#define RCC_CFGR_SWS_MASK (0x3u << 2)
#define RCC_CFGR_SWS_PLL (0x2u << 2)
#define FLASH_ACR_5WS_PRFT_IC_DC (5u | (1u << 8) | (1u << 9) | (1u << 10))

#define BOARD_HZ 168000000u
#define BOARD_WAIT_LIMIT 1000000u /* bounded waits: about 6 ms at 168 MHz, ample for HSE */

static uint32_t s_cpu_hz = 16000000u; /* HSI after reset */

#ifndef MCU_EMULATED
static int board_wait_set(volatile uint32_t *reg, uint32_t mask, uint32_t value)
{
    for (uint32_t i = 0; i < BOARD_WAIT_LIMIT; i++)
        if ((*reg & mask) == value)
            return 0;
    return -1;
}

/* HSE + PLL to 168 MHz; stays on the 16 MHz HSI when the crystal does not start. */
static void board_clock_init(void)
{
    RCC_CR |= RCC_CR_HSEON;
    if (board_wait_set(&RCC_CR, RCC_CR_HSERDY, RCC_CR_HSERDY) != 0)
        return;
    /* PLLM=8 [5:0], PLLN=336 [14:6], PLLP=2 -> 0 [17:16], PLLQ=7 [27:24], source HSE */
    RCC_PLLCFGR = 8u | (336u << 6) | (0u << 16) | RCC_PLLCFGR_SRC_HSE | (7u << 24);
    RCC_CR |= RCC_CR_PLLON;
    if (board_wait_set(&RCC_CR, RCC_CR_PLLRDY, RCC_CR_PLLRDY) != 0)
        return;
    FLASH_ACR = FLASH_ACR_5WS_PRFT_IC_DC; /* before raising the clock */
    /* HPRE /1 [7:4]=0, PPRE1 /4 [12:10]=0b101, PPRE2 /2 [15:13]=0b100, SW=PLL */
    RCC_CFGR = (0x5u << 10) | (0x4u << 13) | RCC_CFGR_SW_PLL;
    if (board_wait_set(&RCC_CFGR, RCC_CFGR_SWS_MASK, RCC_CFGR_SWS_PLL) != 0)
        return;
    s_cpu_hz = BOARD_HZ;
}
#endif

uint32_t mcu_board_cpu_hz(void)
{
    return s_cpu_hz;
}

void mcu_board_init(void)
{
#ifdef MCU_EMULATED
    s_cpu_hz = BOARD_HZ; /* QEMU's netduinoplus2 SYSCLK */
#else
    board_clock_init();
    /* early, so that the fault handlers can reach the drives; the drive link (can_bxcan.c)
     * reads what came of it. The IDs the link reads: replies, IMU, operator commands, and our
     * own command IDs (only another node can send those: spoofs, counted); the rest repeat. */
    static const uint32_t ids[BXCAN_NFILTER_IDS] = {CAN_CFG_ID_MASTER, CAN_CFG_ID_IMU,     CAN_CFG_ID_OPERATOR,
                                                    CAN_CFG_ID_DRIVE_A, CAN_CFG_ID_DRIVE_B, CAN_CFG_ID_MASTER,
                                                    CAN_CFG_ID_MASTER, CAN_CFG_ID_MASTER};
    (void)bxcan_init(ids);
#endif
}

/* Torque off: tell both drives to leave motor mode. Non-blocking (bxcan_send_exit_motor_mode
 * only queues into a free mailbox). Under emulation there is no CAN. */
void mcu_board_drives_off(void)
{
#ifndef MCU_EMULATED
    bxcan_send_exit_motor_mode(CAN_CFG_ID_DRIVE_A);
    bxcan_send_exit_motor_mode(CAN_CFG_ID_DRIVE_B);
#endif
}

/* IWDG (RM0090 21): counts the ~32 kHz LSI down from RLR through the prescaler; at 0 it resets
 * the chip; KR = 0xAAAA reloads (the kick). Prescaler /4 (PR = 0): 8 counts per ms, RLR <= 4095
 * (512 ms). LSI is 17..47 kHz over temperature and parts, so the timeout is that loose: 10 ms
 * nominal is 6.8..18.8 ms. Hardware only: netduinoplus2's IWDG is a stub, skipped emulated. */
#define IWDG_KR MCU_REG32(0x40003000u)
#define IWDG_PR MCU_REG32(0x40003004u)
#define IWDG_RLR MCU_REG32(0x40003008u)
#define IWDG_SR MCU_REG32(0x4000300Cu)

void mcu_board_wdt_start(uint32_t timeout_us)
{
#ifdef MCU_EMULATED
    (void)timeout_us;
#else
    uint32_t rl = timeout_us / 125u; /* 8 counts per ms */
    if (rl < 1u)
        rl = 1u;
    if (rl > 0xFFFu)
        rl = 0xFFFu;
    IWDG_KR = 0xCCCCu; /* start (also starts the LSI) */
    IWDG_KR = 0x5555u; /* unlock PR, RLR */
    IWDG_PR = 0u;
    IWDG_RLR = rl;
    for (uint32_t i = 0; i < 100000u && IWDG_SR != 0u; i++) {
    }
    IWDG_KR = 0xAAAAu;
#endif
}

void mcu_board_wdt_kick(void)
{
#ifndef MCU_EMULATED
    IWDG_KR = 0xAAAAu;
#endif
}

bool mcu_board_wdt_fired(void) { return false; /* the IWDG resets, it raises no interrupt */ }
