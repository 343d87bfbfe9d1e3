/* virt_rv32.ld - memory of QEMU's RISC-V `virt` machine as the rv32imac images use it: "flash" and RAM carved out of its DRAM */
/* SPDX-License-Identifier: MIT */
/*
 * virt has DRAM at 0x80000000 (128 MiB by default) and no flash; with -bios none QEMU loads
 * the ELF and starts the hart at 0x80000000. We link for 512 KiB of code + constants there
 * (treated as flash: read-only, .data loaded from it) and 64 KiB of RAM at 0x80080000, the
 * size of a typical RV32 microcontroller, so an image that links here would fit one.
 */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x80000000, LENGTH = 512K
    RAM   (rwx) : ORIGIN = 0x80080000, LENGTH = 64K
}
INCLUDE sections_rv32.ld
