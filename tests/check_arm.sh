#!/bin/sh
# check_arm.sh - the decoder builds for a Cortex-M4 (soft float, freestanding)
# and needs no allocator, no floating point and no libm.
set -eu
out=build/arm/decoder
mkdir -p "$out"
bad=0
for c in decoder/*.c; do
    o="$out/$(basename "$c" .c).o"
    arm-none-eabi-gcc -std=c99 -Wall -Wextra -Wpedantic -Werror -mcpu=cortex-m4 -mthumb \
        -mfloat-abi=soft -Os -ffreestanding -fstack-usage -Iinclude -Idecoder -c "$c" -o "$o"
    forbidden=$(arm-none-eabi-nm -u "$o" | awk '{print $2}' |
        grep -E '^(malloc|calloc|realloc|free|_sbrk|__aeabi_[fd]|__aeabi_.2[fd]|sqrt|pow|exp|log|sin|cos|floor|ceil|memcpy|memset)' || true)
    if [ -n "$forbidden" ]; then
        echo "check_arm: $c needs: $forbidden"
        bad=1
    fi
done
[ "$bad" -eq 0 ] || exit 1
text=$(arm-none-eabi-size -t "$out"/*.o | awk 'END {print $1}')
bss=$(arm-none-eabi-size -t "$out"/*.o | awk 'END {print $2 + $3}')
stack=$(cat "$out"/*.su | awk '{ if ($2 > m) m = $2 } END { print m }')
echo "check_arm: decoder for Cortex-M4 (-Os): .text $text bytes, static data $bss bytes," \
     "largest frame $stack bytes; no allocator, float or libm"
echo "arm: 1 passed, 0 failed"
