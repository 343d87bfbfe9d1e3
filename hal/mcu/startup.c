/* startup.c - our Cortex-M startup: vector table, Reset_Handler (.data copy, .bss zero, FPU on), fault reporting */
/* SPDX-License-Identifier: MIT */
#include <stdint.h>

#include "hal/mcu/mcu_board.h"
#include "hal/mcu/mcu_regs.h"
#include "hal/mcu/semihost.h"

/* Linker symbols (linker/sections.ld). Only their addresses mean anything. */
/* NOLINTNEXTLINE(bugprone-reserved-identifier,cert-dcl37-c,cert-dcl51-cpp): the names the linker script defines */
extern uint32_t _sidata[], _sdata[], _edata[], _sbss[], _ebss[], _estack[];

int main(void);
void Reset_Handler(void);
void SysTick_Handler(void); /* hal/mcu/hal_mcu.c */
void mcu_fault_handler(void);

/* A vector is a handler or, in entry 0, the initial stack pointer. */
typedef union {
    void (*handler)(void);
    uint32_t *stack_top;
} mcu_vector_t;

#define MCU_NUM_VECTORS (16 + MCU_BOARD_NUM_IRQ)

/* ARMv7-M vector table: QEMU and the chip read SP and PC from here at reset (VTOR = 0,
 * and flash at 0x08000000 is aliased at 0 on the STM32). */
#define F_ {.handler = mcu_fault_handler}
#define F8_ F_, F_, F_, F_, F_, F_, F_, F_
__attribute__((section(".isr_vector"), used)) const mcu_vector_t mcu_vector_table[MCU_NUM_VECTORS] = {
    {.stack_top = _estack},
    {.handler = Reset_Handler},
    F_, F_, F_, F_, F_,  /* NMI, HardFault, MemManage, BusFault, UsageFault */
    F_, F_, F_, F_,      /* reserved */
    F_, F_, F_, F_,      /* SVCall, DebugMonitor, reserved, PendSV */
    {.handler = SysTick_Handler},
    /* external interrupts: none is enabled, so any of them is a bug and reports like a fault */
#if MCU_BOARD_NUM_IRQ == 82
    F8_, F8_, F8_, F8_, F8_, F8_, F8_, F8_, F8_, F8_, F_, F_,
#elif MCU_BOARD_NUM_IRQ == 32
    F8_, F8_, F8_, F8_,
#else
#error "MCU_BOARD_NUM_IRQ: extend the table"
#endif
};
#undef F8_
#undef F_

/* Any unexpected exception: torque off first, then say which one and exit 100 + number. */
void mcu_fault_handler(void)
{
    uint32_t ipsr;
    __asm__ volatile("mrs %0, ipsr" : "=r"(ipsr));
    mcu_board_drives_off();
    const uint32_t exc = ipsr & 0x1FFu;
    semihost_puts("FAULT: exception ");
    semihost_put_u32(exc);
    if (exc == 2u && mcu_board_wdt_fired())
        semihost_puts(" (watchdog)");
    semihost_puts(" CFSR=");
    semihost_put_hex32(MCU_SCB_CFSR);
    semihost_puts(" HFSR=");
    semihost_put_hex32(MCU_SCB_HFSR);
    semihost_puts("\n");
    semihost_exit((int32_t)(100u + exc));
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
#ifdef __ARM_FP
    /* CP10 and CP11 full access before the first FP instruction, else NOCP -> HardFault */
    MCU_SCB_CPACR |= 0xFu << 20;
    mcu_dsb_isb();
#endif
    mcu_board_init();
    const int status = main();
    mcu_board_drives_off();
    semihost_exit(status);
}
