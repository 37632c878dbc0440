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
/* 6 KiB main stack: the main context's deepest path is the motion
 * bench planning a move (the fixed-point generator in its frame, then
 * move_to and the planner: 5 600 B of the project's frames plus 24 B of
 * libgcc's __aeabi_fadd), measured from the -fcallgraph-info files
 * (docs/target.md, "What 16 KiB of RAM cut"). The tick path needs far
 * less (test_stack_budget_microbit). */
__stack_size = 6K;
INCLUDE sections.ld
