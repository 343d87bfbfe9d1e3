/* mcu_regs_rv32.h - the RISC-V machine-mode CSRs and instructions the MCU backend uses (mstatus, mie, mcause, wfi), as inline asm */
/* SPDX-License-Identifier: MIT */
#ifndef MCU_REGS_RV32_H
#define MCU_REGS_RV32_H

#include <stdint.h>

/*
 * Included by mcu_regs.h when __riscv is defined. Machine mode only (no S/U mode, no PMP
 * set-up). CSR instructions need Zicsr: linker/mcu.mk builds with -march=rv32imac
 * -misa-spec=2.2, which implies it and keeps GCC's rv32imac/ilp32 multilib.
 */
#define MCU_MSTATUS_MIE (1u << 3)  /* global machine interrupt enable */
#define MCU_MIE_MTIE (1u << 7)     /* machine timer interrupt enable */
#define MCU_MCAUSE_INTERRUPT (1u << 31)
#define MCU_MCAUSE_CODE_MASK 0x7FFFFFFFu
#define MCU_IRQ_M_TIMER 7u         /* mcause code of the machine timer interrupt */

static inline uint32_t mcu_csr_mcause(void)
{
    uint32_t v;
    __asm__ volatile("csrr %0, mcause" : "=r"(v));
    return v;
}
static inline uint32_t mcu_csr_mepc(void)
{
    uint32_t v;
    __asm__ volatile("csrr %0, mepc" : "=r"(v));
    return v;
}
static inline uint32_t mcu_csr_mtval(void)
{
    uint32_t v;
    __asm__ volatile("csrr %0, mtval" : "=r"(v));
    return v;
}
static inline void mcu_csr_mie_set(uint32_t bits)
{
    __asm__ volatile("csrs mie, %0" ::"r"(bits) : "memory");
}
static inline void mcu_csr_mie_clear(uint32_t bits)
{
    __asm__ volatile("csrc mie, %0" ::"r"(bits) : "memory");
}
/* Completion of earlier memory and I/O accesses; the interrupt enable itself takes effect at
 * the next instruction (the Cortex-M dsb + isb counterpart). */
static inline void mcu_dsb_isb(void)
{
    __asm__ volatile("fence iorw, iorw" ::: "memory");
}
static inline void mcu_irq_disable(void)
{
    __asm__ volatile("csrci mstatus, 8" ::: "memory"); /* MIE */
}
static inline void mcu_irq_enable(void)
{
    __asm__ volatile("csrsi mstatus, 8" ::: "memory");
}
/* Sleeps until an interrupt enabled in mie is pending, also while mstatus.MIE is 0. */
static inline void mcu_wfi(void)
{
    __asm__ volatile("wfi" ::: "memory");
}

#endif /* MCU_REGS_RV32_H */
