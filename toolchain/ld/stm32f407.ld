/* STM32F407VG/ZG (RM0090, DS8626): 1 MiB flash at 0x08000000 (aliased at 0
 * when booting from flash), 128 KiB contiguous SRAM1+SRAM2 at 0x20000000.
 * The 64 KiB CCM RAM is not used (no DMA reaches it; nothing needs it).
 * Flash sectors (RM0090 table 5): 0-3 16 KiB, 4 64 KiB, 5-11 128 KiB.
 * Sector 0 holds the vector table (the core fetches it from 0x08000000);
 * sectors 1 and 2 (0x08004000..0x0800BFFF) hold the two parameter records
 * (hal/stm32f4/.../param_flash.h), small sectors because a 16 KiB erase
 * takes at most 0.5 s against 2 s for 128 KiB; the image continues at
 * sector 3. The rest of sector 0 stays empty (15.6 KiB). */
MEMORY
{
  VECTORS (rx) : ORIGIN = 0x08000000, LENGTH = 16K
  FLASH (rx)   : ORIGIN = 0x0800C000, LENGTH = 1024K - 48K
  RAM   (rwx)  : ORIGIN = 0x20000000, LENGTH = 128K
}
__stack_size = 4K;
INCLUDE sections.ld
