/* QEMU mps2-an386 (and an500): 4 MiB of SSRAM1 at 0 holds the image, as
   flash would; 4 MiB of SSRAM2/3 at 0x20000000 is the RAM. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}
