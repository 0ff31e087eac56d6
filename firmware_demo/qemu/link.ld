/* link.ld - Cortex-M4 on QEMU's mps2-an386: code in the 4 MB SSRAM at 0,
 * data in RAM at 0x20000000 whose size is a build parameter (RAM_SIZE).
 * No heap: nothing here provides one, so linking malloc fails. */
ENTRY(reset_handler)
MEMORY
{
    CODE (rx) : ORIGIN = 0x00000000, LENGTH = 1M
    FLASHSIM (rw) : ORIGIN = 0x00100000, LENGTH = 1M /* emulated bitstream flash */
    RAM (rwx) : ORIGIN = 0x20000000, LENGTH = RAM_SIZE
}
SECTIONS
{
    .text : {
        KEEP(*(.vectors))
        *(.text*)
        *(.rodata*)
        . = ALIGN(4);
        _etext = .;
    } > CODE
    .data : AT(_etext) {
        _sdata = .;
        *(.data*)
        . = ALIGN(4);
        _edata = .;
    } > RAM
    .bss (NOLOAD) : {
        _sbss = .;
        *(.bss*)
        *(COMMON)
        . = ALIGN(4);
        _ebss = .;
    } > RAM
    .flash (NOLOAD) : { *(.flash*) } > FLASHSIM
    /* the stack takes the rest of RAM; insist on a minimum */
    _estack = ORIGIN(RAM) + LENGTH(RAM);
    ASSERT(_estack - _ebss >= STACK_MIN, "RAM overflow: static data leaves less than STACK_MIN for the stack")
    /DISCARD/ : { *(.ARM.exidx*) *(.ARM.attributes) *(.comment) }
}
