/* Texas Instruments (Luminary Micro) LM3S6965 evaluation board, as QEMU's -M lm3s6965evb models it:
   Cortex-M3, 256 KiB of flash at 0 and 64 KiB of SRAM at 0x20000000 (TESTRIGS §1, DISPLAYS §9). */
MEMORY
{
  FLASH (rx) : ORIGIN = 0x00000000, LENGTH = 256K
  RAM (rwx)  : ORIGIN = 0x20000000, LENGTH = 64K
}
__stack_size = 4K;
INCLUDE sections.ld
