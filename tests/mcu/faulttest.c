/* faulttest.c - MCU image that faults on purpose: the fault handler must report it and exit 100 + exception number */
/* SPDX-License-Identifier: MIT */
#include "semihost.h"

int main(void)
{
    semihost_puts("faulttest: executing a permanently undefined instruction\n");
    /* UDF: UsageFault (6), which escalates to HardFault (3) while UsageFault is disabled */
    __asm__ volatile("udf #0" ::: "memory");
    semihost_puts("faulttest: FAIL: execution continued past udf\n");
    return 1;
}
