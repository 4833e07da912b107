/* BBC micro:bit v1 (Nordic nRF51822, Cortex-M0), as QEMU's -M microbit models it: 256 KiB of flash at 0,
   16 KiB of RAM at 0x20000000 (TESTRIGS §1). The stack gets 2 KiB: every byte of RAM counts here. */
MEMORY
{
  FLASH (rx) : ORIGIN = 0x00000000, LENGTH = 256K
  RAM (rwx)  : ORIGIN = 0x20000000, LENGTH = 16K
}
__stack_size = 2K;
INCLUDE sections.ld
