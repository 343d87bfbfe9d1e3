/* mcu_regs.h - the few core registers and instructions the MCU backend uses: Cortex-M (SysTick, SCB, NVIC) or RISC-V (mcu_regs_rv32.h) */
/* SPDX-License-Identifier: MIT */
#ifndef MCU_REGS_H
#define MCU_REGS_H

#include <stdint.h>

#define MCU_REG32(addr) (*(volatile uint32_t *)(uintptr_t)(addr))

#if defined(__riscv)
#include "hal/mcu/mcu_regs_rv32.h"
#else

/* SysTick, ARMv7-M ARM B3.3 */
#define MCU_SYST_CSR MCU_REG32(0xE000E010u) /* control and status */
#define MCU_SYST_RVR MCU_REG32(0xE000E014u) /* reload value (24 bit) */
#define MCU_SYST_CVR MCU_REG32(0xE000E018u) /* current value, counts down */
#define MCU_SYST_CSR_ENABLE (1u << 0)
#define MCU_SYST_CSR_TICKINT (1u << 1)
#define MCU_SYST_CSR_CLKSOURCE (1u << 2) /* 1 = processor clock */
#define MCU_SYST_MAX 0x00FFFFFFu

/* System control block */
#define MCU_SCB_ICSR MCU_REG32(0xE000ED04u)
#define MCU_SCB_ICSR_PENDSTSET (1u << 26)
#define MCU_SCB_SHPR3 MCU_REG32(0xE000ED20u) /* priorities of PendSV [23:16], SysTick [31:24] */
#define MCU_SCB_CFSR MCU_REG32(0xE000ED28u)  /* configurable fault status */
#define MCU_SCB_HFSR MCU_REG32(0xE000ED2Cu)
#define MCU_SCB_CPACR MCU_REG32(0xE000ED88u) /* coprocessor access: CP10/CP11 in [23:20] */

/* NVIC */
#define MCU_NVIC_ISER(n) MCU_REG32(0xE000E100u + 4u * (uint32_t)(n))
#define MCU_NVIC_ICER(n) MCU_REG32(0xE000E180u + 4u * (uint32_t)(n))

static inline void mcu_dsb_isb(void)
{
    __asm__ volatile("dsb\n\tisb" ::: "memory");
}
static inline void mcu_irq_disable(void)
{
    __asm__ volatile("cpsid i" ::: "memory");
}
static inline void mcu_irq_enable(void)
{
    __asm__ volatile("cpsie i" ::: "memory");
}
static inline void mcu_wfi(void)
{
    __asm__ volatile("wfi" ::: "memory");
}

#endif /* __riscv */

#endif /* MCU_REGS_H */
