/* firmware/boards/common/sections.ld — where code and data go, for every board.

   A board's linker script defines only its memory map and the stack it reserves, then includes this file
   (the board image's link line puts firmware/boards/common on the search path):

     MEMORY { FLASH (rx) : ORIGIN = ..., LENGTH = ...   RAM (rwx) : ORIGIN = ..., LENGTH = ... }
     __stack_size = 2K;
     INCLUDE sections.ld

   The vector table (common/startup.cpp: .isr_vector, then a board's device interrupts in .isr_vector.irq)
   comes first in flash, where Cortex-M cores fetch it at reset. The stack is the top of RAM, growing down
   towards .bss; the link fails when .data + .bss leave less than __stack_size for it. No heap. */
ENTRY(Reset_Handler)
SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) KEEP(*(.isr_vector.irq*)) } > FLASH
  .text : { *(.text*) } > FLASH
  .rodata : { . = ALIGN(4); *(.rodata*) } > FLASH
  .ARM.exidx : { *(.ARM.exidx*) } > FLASH
  .preinit_array : { . = ALIGN(4); __preinit_array_start = .; KEEP(*(.preinit_array*)) __preinit_array_end = .; } > FLASH
  .init_array : { . = ALIGN(4); __init_array_start = .; KEEP(*(SORT(.init_array.*))) KEEP(*(.init_array*)) __init_array_end = .; } > FLASH
  __data_load = LOADADDR(.data);
  .data : ALIGN(4) { __data_start = .; *(.data*) . = ALIGN(4); __data_end = .; } > RAM AT > FLASH
  .bss (NOLOAD) : ALIGN(4) { __bss_start = .; *(.bss*) *(COMMON) . = ALIGN(4); __bss_end = .; } > RAM
  __stack_top = ORIGIN(RAM) + LENGTH(RAM);
  __stack_limit = __stack_top - __stack_size;
  ASSERT(__bss_end <= __stack_limit, "RAM overflow: .data + .bss leave less than __stack_size for the stack")
}
