/* QEMU's mps2-an386 (Arm MPS2 with the AN386 Cortex-M4 image): code in ZBT SSRAM1 at 0
   (4 MB, where the vector table is fetched at reset), data in ZBT SSRAM2/3 at 0x20000000
   (4 MB). The stack is 16 KB at the top of a 64 KB RAM budget, so that the size report
   speaks of what an ESP32-class part would need, not of the board's 4 MB. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 64K
}
STACK_SIZE = 16K;

SECTIONS
{
  .vectors : { KEEP(*(.vectors)) } > FLASH
  .text : { *(.text*) *(.rodata*) KEEP(*(.init)) KEEP(*(.fini)) } > FLASH
  .ARM.exidx : { *(.ARM.exidx*) } > FLASH
  .init_array : { __init_array_start = .; KEEP(*(SORT(.init_array.*))) KEEP(*(.init_array)) __init_array_end = .; } > FLASH
  __data_load = LOADADDR(.data);
  .data : { __data_start = .; *(.data*) __data_end = .; } > RAM AT > FLASH
  .bss (NOLOAD) : { __bss_start = .; *(.bss*) *(COMMON) __bss_end = .; } > RAM
  .stack (NOLOAD) : { . = ALIGN(8); __stack_bottom = .; . += STACK_SIZE; __stack_top = .; } > RAM
}
