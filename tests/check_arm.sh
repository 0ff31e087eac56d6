#!/bin/sh
# check_arm.sh - the decoder builds for a Cortex-M4 (soft float, freestanding)
# and needs no allocator, no floating point, no libm and no C library: the
# objects linked together may refer to nothing outside themselves but the
# integer helpers of the ARM run-time ABI.  A float helper (__aeabi_fadd,
# __aeabi_ui2f, __aeabi_d2iz, ...), a libm function (sqrt, lround, fmod,
# atan2, ...) or memcpy would each show up as such a reference.
set -eu
out=build/arm/decoder
mkdir -p "$out"
# integer division, 64-bit shifts, multiplies and compares: what the
# compiler may call for integer code on a Cortex-M4
ALLOWED="__aeabi_idiv __aeabi_idivmod __aeabi_uidiv __aeabi_uidivmod __aeabi_ldivmod
__aeabi_uldivmod __aeabi_llsl __aeabi_llsr __aeabi_lasr __aeabi_lmul __aeabi_lcmp __aeabi_ulcmp"
for c in decoder/*.c decoder/shared/*.c; do
    o="$out/$(basename "$c" .c).o"
    arm-none-eabi-gcc -std=c99 -Wall -Wextra -Wpedantic -Werror -mcpu=cortex-m4 -mthumb \
        -mfloat-abi=soft -Os -ffreestanding -fstack-usage -Iinclude -c "$c" -o "$o"
done
objs=$(ls "$out"/*.o)
arm-none-eabi-ld -r -o "$out/../decoder-linked.o" $objs
bad=0
for sym in $(arm-none-eabi-nm -u "$out/../decoder-linked.o" | awk '{print $2}'); do
    case " $(echo $ALLOWED) " in
    *" $sym "*) ;;
    *) echo "check_arm: the decoder needs '$sym', which is not an integer helper of the run-time ABI"
       bad=1 ;;
    esac
done
[ "$bad" -eq 0 ] || exit 1
text=$(arm-none-eabi-size -t $objs | awk 'END {print $1}')
bss=$(arm-none-eabi-size -t $objs | awk 'END {print $2 + $3}')
stack=$(cat "$out"/*.su | awk '{ if ($2 > m) m = $2 } END { print m }')
echo "check_arm: decoder for Cortex-M4 (-Os): .text $text bytes, static data $bss bytes," \
     "largest frame $stack bytes; no allocator, float or libm"
echo "arm: 1 passed, 0 failed"
