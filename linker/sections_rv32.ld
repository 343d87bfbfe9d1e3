/* sections_rv32.ld - the section layout of the RISC-V (rv32imac) images (INCLUDEd by the board script, e.g. virt_rv32.ld) */
/* SPDX-License-Identifier: MIT */
/*
 * The board script defines MEMORY { FLASH, RAM } and then includes this file.
 * FLASH: .text.start (_start, hal/mcu/start_rv32.S: first, where the hart starts) | .text |
 *        .rodata + .srodata | .data load image.
 * RAM, low to high: .data | .sdata | .sbss | .bss | (free) | stack (STACK_SIZE, at the top).
 * __global_pointer$ sits 2 KiB into the small data, so gp-relative accesses (linker
 * relaxation) reach .sdata and .sbss. The stack is an explicit region: _sstack .. _estack.
 * The ASSERTs below fail the link when .data + .bss + stack do not fit, or when _start is
 * not first.
 */
OUTPUT_ARCH(riscv)
ENTRY(_start)

STACK_SIZE = DEFINED(STACK_SIZE) ? STACK_SIZE : 0x800;  /* 2 KiB; override with --defsym */

SECTIONS
{
    .text : ALIGN(4)
    {
        KEEP(*(.text.start))
        *(.text .text.*)
        . = ALIGN(4);
    } > FLASH

    .rodata : ALIGN(8)
    {
        *(.rodata .rodata.*)
        *(.srodata .srodata.*)
        . = ALIGN(8);
    } > FLASH

    .data : ALIGN(8)
    {
        _sdata = .;
        *(.data .data.*)
        . = ALIGN(8);
        __global_pointer$ = . + 0x800;
        *(.sdata .sdata.* .sdata2 .sdata2.*)
        . = ALIGN(8);
        _edata = .;
    } > RAM AT > FLASH
    _sidata = LOADADDR(.data);

    .bss (NOLOAD) : ALIGN(8)
    {
        _sbss = .;
        *(.sbss .sbss.* .scommon)
        *(.bss .bss.* COMMON)
        . = ALIGN(8);
        _ebss = .;
    } > RAM

    /* the stack: an explicit, fixed-size region at the top of RAM (full descending, 16-byte
     * aligned as the RISC-V psABI wants) */
    .stack ORIGIN(RAM) + LENGTH(RAM) - STACK_SIZE (NOLOAD) : ALIGN(16)
    {
        _sstack = .;
        . = . + STACK_SIZE;
        _estack = .;
    } > RAM

    /DISCARD/ : { *(.eh_frame* .init_array* .fini_array* .preinit_array* .comment) }
}

ASSERT(_start == ORIGIN(FLASH), "_start is not at the start of FLASH (the hart starts there)")
ASSERT(_ebss <= _sstack, "RAM overflow: .data + .bss + STACK_SIZE do not fit in RAM")
ASSERT(_estack == ORIGIN(RAM) + LENGTH(RAM), "stack is not at the top of RAM")
ASSERT((_estack & 15) == 0, "stack top is not 16-byte aligned")
