/* faulttest.c - MCU image that faults on purpose: the fault handler must report it and exit 100 + exception number (mcause on RISC-V) */
/* SPDX-License-Identifier: MIT */
#include "hal/mcu/semihost.h"

int main(void)
{
    semihost_puts("faulttest: executing a permanently undefined instruction\n");
#if defined(__riscv)
    /* unimp (csrrw x0, cycle, x0: a write to a read-only CSR): illegal instruction, mcause 2 */
    __asm__ volatile(".option push\n.option norvc\nunimp\n.option pop" ::: "memory");
#else
    /* UDF: UsageFault (6), which escalates to HardFault (3) while UsageFault is disabled */
    __asm__ volatile("udf #0" ::: "memory");
#endif
    semihost_puts("faulttest: FAIL: execution continued past udf\n");
    return 1;
}
