/* STM32G431xB: 128 KB flash (64 pages of 2 KB; the last one holds the
 * configuration record), 32 KB SRAM (SRAM1 16 KB + SRAM2 6 KB contiguous at
 * 0x20000000, CCM SRAM 10 KB unused). */
ENTRY(Reset_Handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 126K
  CONFIG (r)  : ORIGIN = 0x0801F800, LENGTH = 2K
  RAM (rwx)   : ORIGIN = 0x20000000, LENGTH = 22K
}

_stack_size = 4K;

SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > FLASH
  .text : {
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
  } > FLASH
  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH
  _sidata = LOADADDR(.data);
  .data : {
    . = ALIGN(4);
    _sdata = .;
    *(.data .data.*)
    . = ALIGN(4);
    _edata = .;
  } > RAM AT > FLASH
  .bss (NOLOAD) : {
    . = ALIGN(4);
    _sbss = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(4);
    _ebss = .;
  } > RAM
  .stack (NOLOAD) : {
    . = ALIGN(8);
    . = . + _stack_size;
    _estack = .;
  } > RAM
  end = _ebss;
  __end__ = _ebss;
}
