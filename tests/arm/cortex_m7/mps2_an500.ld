/* Linker script of the Cortex-M7 firmware for qemu's mps2-an500 board (ARM AN500 FPGA image,
 * Cortex-M7). qemu's hw/arm/mps2.c maps, for AN385/AN386/AN500:
 *   0x00000000 .. 0x003fffff  ZBT SSRAM1 (4 MB; the vector table at 0x0 = VTOR's reset value)
 *   0x20000000 .. 0x203fffff  ZBT SSRAM2 & 3 (4 MB)
 * and for AN500 16 MB of PSRAM at 0x60000000 (unused here). SSRAM1 plays the flash: code,
 * read-only data and the initial values of .data (copied to SSRAM2/3 by startup.cpp), so the
 * image would work from a real ROM too. SSRAM2/3 holds .data, .bss, the heap (newlib's _sbrk,
 * from `end` up to the stack pointer) and the stack at its top. */
MEMORY
{
  SSRAM1  (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  SSRAM23 (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

__stack_size = 64K;  /* generous: the measured use is reported by the firmware */

ENTRY(Reset_Handler)

SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > SSRAM1

  .text :
  {
    *(.text .text.* .gnu.linkonce.t.*)
    *(.glue_7) *(.glue_7t)
    KEEP(*(.init))
    KEEP(*(.fini))
  } > SSRAM1

  .rodata : { *(.rodata .rodata.* .gnu.linkonce.r.*) } > SSRAM1

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > SSRAM1
  .ARM.exidx :
  {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > SSRAM1

  .preinit_array :
  {
    PROVIDE_HIDDEN(__preinit_array_start = .);
    KEEP(*(.preinit_array*))
    PROVIDE_HIDDEN(__preinit_array_end = .);
  } > SSRAM1
  .init_array :
  {
    PROVIDE_HIDDEN(__init_array_start = .);
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array*))
    PROVIDE_HIDDEN(__init_array_end = .);
  } > SSRAM1
  .fini_array :
  {
    PROVIDE_HIDDEN(__fini_array_start = .);
    KEEP(*(SORT(.fini_array.*)))
    KEEP(*(.fini_array*))
    PROVIDE_HIDDEN(__fini_array_end = .);
  } > SSRAM1

  .data : ALIGN(4)
  {
    __data_start__ = .;
    *(.data .data.* .gnu.linkonce.d.*)
    . = ALIGN(4);
    __data_end__ = .;
  } > SSRAM23 AT> SSRAM1
  __data_load = LOADADDR(.data);

  .bss (NOLOAD) : ALIGN(4)
  {
    __bss_start__ = .;
    *(.bss .bss.* .gnu.linkonce.b.*)
    *(COMMON)
    . = ALIGN(8);
    __bss_end__ = .;
  } > SSRAM23

  end = ALIGN(__bss_end__, 8);  /* heap start (newlib's _sbrk) */
  PROVIDE(_end = end);
  __stack_top = ORIGIN(SSRAM23) + LENGTH(SSRAM23);
  __stack_limit = __stack_top - __stack_size;
  ASSERT(end <= __stack_limit, "mps2_an500.ld: .data + .bss run into the stack")
}
