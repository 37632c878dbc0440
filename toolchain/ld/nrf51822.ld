/* nRF51822 (QEMU -M microbit): 256 KiB flash at 0x00000000, 16 KiB RAM at
 * 0x20000000 (nRF51822 product specification, memory map; the micro:bit's
 * xxAA part). The core boots from the vector table at flash address 0.
 * QEMU's -kernel loads the ELF's flash sections there. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 256K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 16K
}
REGION_ALIAS("VECTORS", FLASH);
/* 2 KiB main stack: the tick path's worst case is measured against it
 * (tests/target, test_stack_budget_microbit), the rest is the main
 * context's (frame handling, configure-time design). */
__stack_size = 2K;
INCLUDE sections.ld
