/* Section layout shared by every Cortex-M image of the project. The board
 * script defines MEMORY regions VECTORS (where the core boots from; an
 * alias of FLASH where nothing separates them), FLASH and RAM and the
 * symbol __stack_size, then includes this file.
 *
 * No heap: there is no heap section and no `end` symbol, so anything that
 * pulls in newlib's malloc/sbrk fails to link (and tests/target checks the
 * symbols are absent from the image as well). */

ENTRY(Reset_Handler)

SECTIONS
{
  /* The vector table first: the core fetches SP and PC from word 0 and 1. */
  .isr_vector ORIGIN(VECTORS) :
  {
    KEEP(*(.isr_vector))
  } > VECTORS

  .text :
  {
    . = ALIGN(4);
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
  } > FLASH

  .ARM.exidx :
  {
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
  } > FLASH

  /* Static constructors, run by the reset handler before main. */
  .init_array :
  {
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH

  /* Initialised data: stored in FLASH, copied to RAM by the reset handler;
   * with it the code that must run while the flash is busy (.ramfunc:
   * the STM32F4 flash driver's start-and-wait, AQUASERVO_RAMFUNC). */
  .data :
  {
    . = ALIGN(4);
    __data_start = .;
    *(.ramfunc .ramfunc.*)
    *(.data .data.*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > FLASH
  __data_load = LOADADDR(.data);

  .bss (NOLOAD) :
  {
    . = ALIGN(4);
    __bss_start = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > RAM

  /* The main stack sits at the top of RAM; this section only reserves it
   * so the link fails when static data and stack do not fit together. */
  .stack (NOLOAD) :
  {
    . = ALIGN(8);
    . = . + __stack_size;
    . = ALIGN(8);
  } > RAM
  __stack_top = ORIGIN(RAM) + LENGTH(RAM);
  ASSERT(__stack_top - __stack_size >= __bss_end, "static RAM and stack overlap")

  /DISCARD/ :
  {
    *(.ARM.attributes.discard)
  }
}
