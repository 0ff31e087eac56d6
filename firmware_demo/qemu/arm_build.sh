# arm_build.sh - how the firmware image for the Cortex-M4 (QEMU
# mps2-an386) is built: the flags, each part's include path
# (docs/DESIGN.md) and two functions, sourced by tests/qemu_tests.sh and
# tests/usb_tests.sh (the caller sets T, a scratch folder with build.log in
# it).  Run as `sh firmware_demo/qemu/arm_build.sh RAM_BYTES OUT.elf` from
# the top folder, it builds that image (make's firmware target).
ARCH="-std=c99 -Wall -Wextra -Werror -mcpu=cortex-m4 -mthumb -mfloat-abi=soft -O2 -ffreestanding \
 -ffunction-sections -fstack-usage"
DEC_INC="-Iinclude"
FW_INC="-Iinclude -Ifirmware_demo -Ifirmware_demo/qemu"
DEC_SRC="$(ls decoder/*.c decoder/shared/*.c)"
FW_SRC="$(ls firmware_demo/qemu/*.c firmware_demo/fw_*.c)"
# objects DIR SOURCES INCLUDES [FLAGS]: one object per source in DIR
objects() {
    mkdir -p "$1"
    for f in $2; do
        arm-none-eabi-gcc $ARCH $3 ${4:-} -c "$f" -o "$1/$(basename "$f" .c).o" 2>>"$T/build.log" || return 1
    done
}
# firmware DECODER_OBJECTS RAM_BYTES LINK_RAM EXTRA_SOURCE OUT [LINK_FLAGS]:
# the firmware image, linked with the decoder objects of DECODER_OBJECTS
firmware() {
    objects "$T/fw-obj" "$FW_SRC $4" "$FW_INC" "-DRAM_SIZE=$2u" &&
        arm-none-eabi-gcc $ARCH "$T"/fw-obj/*.o "$1"/*.o ${6:-} -nostdlib -lgcc -Wl,--gc-sections \
            -Wl,--defsym=RAM_SIZE="$3" -Wl,--defsym=STACK_MIN=4096 -T firmware_demo/qemu/link.ld \
            -o "$5" 2>>"$T/build.log"
    st=$?
    rm -rf "$T/fw-obj"
    return $st
}

case $0 in
*arm_build.sh)
    [ $# -eq 2 ] || { echo "usage: sh firmware_demo/qemu/arm_build.sh RAM_BYTES OUT.elf" >&2; exit 2; }
    T=$(mktemp -d)
    trap 'rm -rf "$T"' EXIT
    : >"$T/build.log"
    mkdir -p "$(dirname "$2")"
    if objects "$T/dec" "$DEC_SRC" "$DEC_INC" && firmware "$T/dec" "$1" "$1" "" "$2"; then
        echo "firmware image $2 ($1 bytes of RAM)"
    else
        cat "$T/build.log" >&2
        exit 1
    fi ;;
esac
