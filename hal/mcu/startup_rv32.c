/* startup_rv32.c - our RISC-V startup after start_rv32.S: Reset_Handler (.data copy, .bss zero, stack paint), the machine trap handler (tick, fault reporting) */
/* SPDX-License-Identifier: MIT */
#include <stdbool.h>
#include <stdint.h>

#include "hal/mcu/hal_mcu.h"
#include "hal/mcu/mcu_board.h"
#include "hal/mcu/mcu_regs.h"
#include "hal/mcu/mcu_tick.h"
#include "hal/mcu/semihost.h"

/* Linker symbols (linker/sections_rv32.ld). Only their addresses mean anything. */
/* NOLINTNEXTLINE(bugprone-reserved-identifier,cert-dcl37-c,cert-dcl51-cpp): the names the linker script defines */
extern uint32_t _sidata[], _sdata[], _edata[], _sbss[], _ebss[], _sstack[], _estack[];

/* The free stack is filled with this at reset; the first word from the bottom that differs is
 * the deepest the stack has been (hal_mcu_stack_peak_bytes). */
#define MCU_STACK_PAINT 0x5AC3A55Cu
/* words left unpainted below the stack pointer at the time of painting (margin) */
#define MCU_STACK_PAINT_GAP_WORDS 4u

int main(void);
void Reset_Handler(void) __attribute__((noreturn));
void mcu_trap_handler(void);
void mcu_fault_handler(uint32_t mcause) __attribute__((noreturn));

static bool s_in_fault;

/* Any trap but the machine timer: torque off first, then say which one and exit 100 + mcause
 * (exceptions, mcause 0..15) or 116 + the interrupt number (an interrupt nobody enabled).
 * A second fault while reporting (e.g. semihosting missing: its ebreak is a breakpoint trap)
 * does not report again: it parks the core with every interrupt source off. */
void mcu_fault_handler(uint32_t mcause)
{
    mcu_board_drives_off();
    if (s_in_fault) {
        mcu_csr_mie_clear(0xFFFFFFFFu);
        for (;;)
            mcu_wfi();
    }
    s_in_fault = true;
    const bool irq = (mcause & MCU_MCAUSE_INTERRUPT) != 0u;
    const uint32_t code = mcause & MCU_MCAUSE_CODE_MASK;
    semihost_puts(irq ? "FAULT: interrupt " : "FAULT: mcause ");
    semihost_put_u32(code);
    semihost_puts(" mepc=");
    semihost_put_hex32(mcu_csr_mepc());
    semihost_puts(" mtval=");
    semihost_put_hex32(mcu_csr_mtval());
    semihost_puts("\n");
    semihost_exit((int32_t)((irq ? 116u : 100u) + (code & 0xFu)));
}

/* mtvec (direct mode, 4-byte aligned). The interrupt attribute saves every register the
 * handler and its callees may use and returns with mret. Interrupts stay masked inside
 * (mstatus.MIE is cleared on entry), so it does not nest; a fault inside it traps again. */
__attribute__((interrupt("machine"), aligned(4))) void mcu_trap_handler(void)
{
    const uint32_t mcause = mcu_csr_mcause();
    if (mcause == (MCU_MCAUSE_INTERRUPT | MCU_IRQ_M_TIMER)) {
        mcu_tick_isr();
        return;
    }
    mcu_fault_handler(mcause);
}

void Reset_Handler(void)
{
    /* volatile pointers: GCC must not turn these loops into memcpy/memset calls (-nostdlib) */
    volatile uint32_t *src = _sidata;
    volatile uint32_t *dst = _sdata;
    while (dst < (volatile uint32_t *)_edata)
        *dst++ = *src++;
    for (dst = _sbss; dst < (volatile uint32_t *)_ebss;)
        *dst++ = 0u;
    /* everything below the stack pointer is free: paint it (bounded by the 2 KiB region) */
    uintptr_t sp;
    __asm__ volatile("mv %0, sp" : "=r"(sp));
    const volatile uint32_t *limit = (const volatile uint32_t *)sp - MCU_STACK_PAINT_GAP_WORDS;
    for (dst = _sstack; dst < limit;)
        *dst++ = MCU_STACK_PAINT;
    mcu_board_init();
    const int status = main();
    mcu_board_drives_off();
    semihost_exit(status);
}

uint32_t hal_mcu_stack_peak_bytes(void)
{
    const volatile uint32_t *p = _sstack;
    while (p < (const volatile uint32_t *)_estack && *p == MCU_STACK_PAINT)
        p++;
    return (uint32_t)((uintptr_t)_estack - (uintptr_t)p);
}
