/* semihost.c - semihosting calls (ARM bkpt, RISC-V ebreak sequence) and our own integer formatting (no printf, no C library) */
/* SPDX-License-Identifier: MIT */
#include "hal/mcu/semihost.h"

#include <stddef.h>

#include "hal/mcu/mcu_regs.h"

#define SH_SYS_WRITE0 0x04
#define SH_SYS_EXIT_EXTENDED 0x20
#define SH_ADP_STOPPED_APPLICATION_EXIT 0x20026u

#if defined(MCU_SEMIHOST) && defined(__riscv)
/*
 * RISC-V semihosting (RISC-V semihosting spec 1.0, as QEMU implements it): a0 = operation,
 * a1 = argument block, and the three uncompressed instructions slli x0,x0,0x1f; ebreak;
 * srai x0,x0,7 - QEMU only treats the ebreak as a call when both neighbours are on its page,
 * so the sequence starts a 16-byte aligned function of its own (never split by a page).
 */
int32_t mcu_semihost_trap(int32_t op, const void *arg);
__asm__(".pushsection .text.mcu_semihost_trap, \"ax\", @progbits\n"
        ".balign 16\n"
        ".globl mcu_semihost_trap\n"
        ".type mcu_semihost_trap, @function\n"
        "mcu_semihost_trap:\n"
        ".option push\n"
        ".option norvc\n"
        "slli x0, x0, 0x1f\n"
        "ebreak\n"
        "srai x0, x0, 7\n"
        "ret\n"
        ".option pop\n"
        ".size mcu_semihost_trap, . - mcu_semihost_trap\n"
        ".popsection\n");
static int32_t sh_call(int32_t op, const void *arg)
{
    return mcu_semihost_trap(op, arg);
}
#elif defined(MCU_SEMIHOST)
/* r0 = operation, r1 = argument block; `bkpt 0xab` in Thumb state. */
static int32_t sh_call(int32_t op, const void *arg)
{
    register int32_t r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}
#endif

void semihost_puts(const char *s)
{
#ifdef MCU_SEMIHOST
    (void)sh_call(SH_SYS_WRITE0, s);
#else
    (void)s;
#endif
}

void semihost_put_u64(uint64_t v)
{
    char buf[21]; /* 2^64 - 1 has 20 digits */
    size_t i = sizeof buf - 1;
    buf[i] = '\0';
    do {
        buf[--i] = (char)('0' + (int)(v % 10u));
        v /= 10u;
    } while (v != 0u && i > 0u);
    semihost_puts(&buf[i]);
}

void semihost_put_u32(uint32_t v)
{
    char buf[11];
    size_t i = sizeof buf - 1;
    buf[i] = '\0';
    do {
        buf[--i] = (char)('0' + (int)(v % 10u));
        v /= 10u;
    } while (v != 0u && i > 0u);
    semihost_puts(&buf[i]);
}

void semihost_put_i32(int32_t v)
{
    if (v < 0) {
        semihost_puts("-");
        semihost_put_u32(0u - (uint32_t)v); /* also right for INT32_MIN */
    } else {
        semihost_put_u32((uint32_t)v);
    }
}

void semihost_put_hex32(uint32_t v)
{
    static const char digits[] = "0123456789abcdef";
    char buf[11];
    buf[0] = '0';
    buf[1] = 'x';
    for (unsigned k = 0; k < 8u; k++)
        buf[2u + k] = digits[(v >> (28u - 4u * k)) & 0xFu];
    buf[10] = '\0';
    semihost_puts(buf);
}

void semihost_exit(int32_t status)
{
#ifdef MCU_SEMIHOST
    const uint32_t block[2] = {SH_ADP_STOPPED_APPLICATION_EXIT, (uint32_t)status};
    (void)sh_call(SH_SYS_EXIT_EXTENDED, block);
#else
    (void)status;
#endif
    for (;;) /* no debugger, or it ignored the exit: park the core */
        mcu_wfi();
}
