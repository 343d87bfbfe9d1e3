/* stm32f405.ld - memory of the STM32F405RG (Cortex-M4F): 1 MiB flash, 128 KiB SRAM1+SRAM2 */
/* SPDX-License-Identifier: MIT */
/*
 * Real silicon: flash at 0x08000000 (aliased at 0 when booting from flash), SRAM1 112 KiB +
 * SRAM2 16 KiB contiguous at 0x20000000. The 64 KiB CCM at 0x10000000 is not used (QEMU's
 * netduinoplus2 does not map it, and DMA cannot reach it). QEMU maps 192 KiB of SRAM; we
 * link for 128 KiB so the same image runs on the real chip.
 */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 1024K
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}
INCLUDE sections.ld
