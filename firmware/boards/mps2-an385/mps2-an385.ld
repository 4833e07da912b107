/* Arm MPS2 with the AN385 FPGA image (Cortex-M3), as QEMU's -M mps2-an385 models it: 4 MiB of code memory at 0
   and 4 MiB of SRAM at 0x20000000 (TESTRIGS §1). Room for whole 240 x 240 frames with their depth buffers:
   the benchmark board. SysTick runs at 25 MHz (40 ns per tick). */
MEMORY
{
  FLASH (rx) : ORIGIN = 0x00000000, LENGTH = 4M
  RAM (rwx)  : ORIGIN = 0x20000000, LENGTH = 4M
}
__stack_size = 16K;
INCLUDE sections.ld
