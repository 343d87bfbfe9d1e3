/* semihost.h - ARM and RISC-V semihosting: text output (SYS_WRITE0), exit with a status (SYS_EXIT_EXTENDED), number formatting */
/* SPDX-License-Identifier: MIT */
#ifndef SEMIHOST_H
#define SEMIHOST_H

#include <stdint.h>

/*
 * Semihosting traps to the debugger (QEMU with -semihosting-config enable=on, or openocd with
 * `arm semihosting enable`) through `bkpt 0xab` on Cortex-M, or the `slli; ebreak; srai`
 * sequence on RISC-V (same operation numbers and argument blocks). Without a debugger attached
 * the bkpt is a HardFault (the ebreak a breakpoint trap): on a free-running real board, build
 * without MCU_SEMIHOST (the calls compile to nothing and semihost_exit() parks the core in a
 * wfi loop).
 *
 * No C library: the number formatting is ours, no printf. Every function is bounded.
 */

/* Write a NUL-terminated string (SYS_WRITE0). */
void semihost_puts(const char *s);
/* Decimal, signed and unsigned; 64-bit unsigned; 8-digit hexadecimal with 0x. */
void semihost_put_u32(uint32_t v);
void semihost_put_i32(int32_t v);
void semihost_put_u64(uint64_t v);
void semihost_put_hex32(uint32_t v);
/* End the program with an exit status (SYS_EXIT_EXTENDED, ADP_Stopped_ApplicationExit).
 * QEMU exits with status & 0xff. Never returns. */
void semihost_exit(int32_t status) __attribute__((noreturn));

#endif /* SEMIHOST_H */
