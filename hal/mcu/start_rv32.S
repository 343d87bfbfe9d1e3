/* start_rv32.S - RISC-V reset entry: gp, sp, mtvec, then Reset_Handler (startup_rv32.c); linked first, at the start of FLASH */
/* SPDX-License-Identifier: MIT */
/*
 * QEMU virt with -bios none jumps here (0x80000000, linker/virt_rv32.ld) in machine mode with
 * a0 = hart id, a1 = the device tree; neither is used (one hart). Interrupts are off at reset
 * (mstatus.MIE = 0, mie = 0); mtvec is set before anything can trap. Without an FPU
 * (rv32imac) there is no mstatus.FS to turn on.
 */
    .section .text.start, "ax", @progbits
    .globl _start
    .type _start, @function
_start:
    /* gp must not be relaxed into a gp-relative load of itself */
    .option push
    .option norelax
    la      gp, __global_pointer$
    .option pop
    la      sp, _estack
    la      t0, mcu_trap_handler   /* direct mode: the handler is 4-byte aligned */
    csrw    mtvec, t0
    csrw    mie, zero
    j       Reset_Handler
    .size _start, . - _start
