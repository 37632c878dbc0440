/* STM32F407VG/ZG (RM0090, DS8626): 1 MiB flash at 0x08000000 (aliased at 0
 * when booting from flash), 128 KiB contiguous SRAM1+SRAM2 at 0x20000000.
 * The 64 KiB CCM RAM is not used (no DMA reaches it; nothing needs it).
 * Sectors 10 and 11 (0x080C0000..0x080FFFFF) hold the two parameter
 * records (hal/stm32f4/.../param_flash.h): the image gets sectors 0..9. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 768K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}
__stack_size = 4K;
INCLUDE sections.ld
