/* MPS2 AN500 (Cortex-M7) and AN386 (Cortex-M4) as QEMU models them: ZBT SSRAM1 at 0 holds the
 * image (QEMU loads the ELF there, so it stands in for flash), ZBT SSRAM 2&3 at 0x20000000 is
 * the RAM. Both boards have the same two regions, so one script serves both firmwares. */
ENTRY(reset_handler)

MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

/* The stack sits at the bottom of RAM, below .data and .bss, so an overflow faults on the
 * unmapped address below 0x20000000 instead of overwriting the controller's pool. */
STACK_SIZE = 64K;

SECTIONS
{
    .text :
    {
        KEEP(*(.vectors))
        *(.text .text.*)
        *(.rodata .rodata.*)
        . = ALIGN(8);
    } > FLASH

    .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

    .stack (NOLOAD) :
    {
        . = ALIGN(8);
        __stack_bottom = .;
        . += STACK_SIZE;
        __stack_top = .;
    } > RAM

    .data :
    {
        . = ALIGN(8);
        __data_start = .;
        *(.data .data.*)
        . = ALIGN(8);
        __data_end = .;
    } > RAM AT > FLASH
    __data_load = LOADADDR(.data);

    .bss (NOLOAD) :
    {
        . = ALIGN(8);
        __bss_start = .;
        *(.bss .bss.* COMMON)
        . = ALIGN(8);
        __bss_end = .;
    } > RAM

}
