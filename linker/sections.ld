/* sections.ld - the section layout shared by every ARM Cortex-M image (INCLUDEd by the board scripts) */
/* SPDX-License-Identifier: MIT */
/*
 * The board script defines MEMORY { FLASH, RAM } and then includes this file.
 * Layout of RAM, low to high:  .data | .bss | (free) | stack (STACK_SIZE bytes, at the top).
 * The stack is an explicit region: _sstack .. _estack. The ASSERTs below fail the link when
 * .data + .bss + stack do not fit, or when the vector table is not first.
 */
ENTRY(Reset_Handler)

STACK_SIZE = DEFINED(STACK_SIZE) ? STACK_SIZE : 0x800;  /* 2 KiB; override with --defsym */

SECTIONS
{
    .isr_vector : ALIGN(4)
    {
        KEEP(*(.isr_vector))
    } > FLASH

    .text : ALIGN(4)
    {
        *(.text .text.*)
        *(.rodata .rodata.*)
        . = ALIGN(4);
    } > FLASH

    .ARM.exidx : ALIGN(4)
    {
        *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    } > FLASH

    .data : ALIGN(4)
    {
        _sdata = .;
        *(.data .data.*)
        . = ALIGN(4);
        _edata = .;
    } > RAM AT > FLASH
    _sidata = LOADADDR(.data);

    .bss (NOLOAD) : ALIGN(4)
    {
        _sbss = .;
        *(.bss .bss.* COMMON)
        . = ALIGN(4);
        _ebss = .;
    } > RAM

    /* the stack: an explicit, fixed-size region at the top of RAM (full descending) */
    .stack ORIGIN(RAM) + LENGTH(RAM) - STACK_SIZE (NOLOAD) : ALIGN(8)
    {
        _sstack = .;
        . = . + STACK_SIZE;
        _estack = .;
    } > RAM

    /DISCARD/ : { *(.ARM.extab* .init_array* .fini_array* .preinit_array* .comment) }
}

ASSERT(ADDR(.isr_vector) == ORIGIN(FLASH), "vector table is not at the start of FLASH")
ASSERT(_ebss <= _sstack, "RAM overflow: .data + .bss + STACK_SIZE do not fit in RAM")
ASSERT(_estack == ORIGIN(RAM) + LENGTH(RAM), "stack is not at the top of RAM")
