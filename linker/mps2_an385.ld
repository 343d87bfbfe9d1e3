/* mps2_an385.ld - memory of the Arm MPS2 AN385 (Cortex-M3, no FPU) as QEMU models it */
/* SPDX-License-Identifier: MIT */
/*
 * Code in SSRAM1 at 0x0 (4 MiB; it is RAM on the board, treated as flash here), data in
 * SSRAM2/3 at 0x20000000 (4 MiB). We link for 256 KiB + 64 KiB: a typical M3 part's size,
 * so an image that links here would fit a real Cortex-M3 MCU.
 */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 256K
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 64K
}
INCLUDE sections.ld
