/* BBC micro:bit v1 (Nordic nRF51822, Cortex-M0), as QEMU's -M microbit models it: 256 KiB of flash at 0,
   16 KiB of RAM at 0x20000000 (TESTRIGS §1). The stack gets 3 KiB: glint's Phong path measured 2028 bytes
   at -Os on ARMv6-M (firmware/apps/microbit_checksum.cpp prints its peak), and every byte of RAM counts. */
MEMORY
{
  FLASH (rx) : ORIGIN = 0x00000000, LENGTH = 256K
  RAM (rwx)  : ORIGIN = 0x20000000, LENGTH = 16K
}
__stack_size = 3K;
INCLUDE sections.ld
