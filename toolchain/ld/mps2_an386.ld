/* QEMU mps2-an386 (Arm AN386 FPGA image, Cortex-M4 with FPU): 4 MiB ZBT
 * SSRAM1 at 0x00000000 holds the image (QEMU's -kernel loads the ELF there
 * and the core boots from the vector table at 0), 4 MiB ZBT SSRAM2/3 at
 * 0x20000000 is data RAM. FLASH is only a name here: it is RAM that the
 * loader fills, which is why the image is read-only by convention. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4096K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4096K
}
REGION_ALIAS("VECTORS", FLASH);  /* the vector table leads the image */
__stack_size = 4K;
INCLUDE sections.ld
