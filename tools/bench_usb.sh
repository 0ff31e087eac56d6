#!/bin/sh
# bench_usb.sh BIN - the device path through the USB device emulator:
# sgi-flash write throughput, and the end-to-end time from `write` to a
# decoded result on the device (emulator start included), median of 5, with
# the host build of the firmware behind the emulator and with the Cortex-M4
# image in QEMU (--qemu).
set -eu
BIN=${1:-build/bin}
T=$(mktemp -d /tmp/sgi-bench.XXXXXX)
trap 'rm -rf "$T"' EXIT
"$BIN/sgi-shape" blob -n 513 -o "$T/blob.pfm"
sh firmware_demo/qemu/arm_build.sh 1048576 "$T/fw.elf" >/dev/null
median() { sort -n | awk '{v[NR] = $1} END {print v[int((NR + 1) / 2)]}'; }
echo "| device | stream | write throughput (KiB/s) | write + decode, end to end (s) | device grid |"
echo "|---|---|---|---|---|"
for run in "host 12000" "host 48000" "host 120000" "qemu 12000" "qemu 48000"; do
    set -- $run
    mode=$1 bytes=$2
    dev=$([ "$mode" = qemu ] && echo "--qemu $T/fw.elf" || echo "--ram 1048576")
    "$BIN/sgi-encode" "$T/blob.pfm" -o "$T/s.sgi" --bytes "$bytes" >/dev/null
    : >"$T/rates"
    : >"$T/times"
    for i in 1 2 3 4 5; do
        rm -f "$T/flash.bin"
        t0=$(date +%s.%N)
        "$BIN/sgi-usb-emu" --flash "$T/flash.bin" --flash-size 1048576 $dev -- \
            sh -c "'$BIN/sgi-flash' write '$T/s.sgi' && '$BIN/sgi-flash' decode" >"$T/out" 2>&1
        t1=$(date +%s.%N)
        sed -n 's/.*sent .* (\([0-9.]*\) KiB\/s).*/\1/p' "$T/out" >>"$T/rates"
        echo "$t0 $t1" | awk '{printf "%.3f\n", $2 - $1}' >>"$T/times"
    done
    grid=$(sed -n 's/^grid *\([0-9x]*\).*/\1/p' "$T/out")
    what=$([ "$mode" = qemu ] && echo "Cortex-M4 image in QEMU" || echo "host build")
    echo "| $what | $(wc -c <"$T/s.sgi") B | $(median <"$T/rates") | $(median <"$T/times") | $grid |"
done
# the decode's instruction count on the QEMU device: -icount shift=0 makes
# one instruction a nanosecond, and SysTick counts the 25 MHz processor clock
for wavelet in cdf97 butterfly; do
    "$BIN/sgi-encode" "$T/blob.pfm" -o "$T/s.sgi" --bytes 12000 --wavelet $wavelet >/dev/null
    rm -f "$T/flash.bin"
    "$BIN/sgi-usb-emu" --flash "$T/flash.bin" --flash-size 1048576 --qemu "$T/fw.elf" --icount -- \
        sh -c "'$BIN/sgi-flash' write -q '$T/s.sgi' && '$BIN/sgi-flash' decode" >"$T/out" 2>&1
    ticks=$(sed -n 's/^time *\([0-9]*\) device clock ticks/\1/p' "$T/out")
    g=$(sed -n 's/^grid *\([0-9]*\)x.*/\1/p' "$T/out")
    echo "$wavelet $ticks $g" | awk '{printf "decode on the QEMU device (-icount shift=0), %s, 12000 B, %dx%d: %d ticks = %.1f M instructions, %d per sample\n", $1, $3, $3, $2, $2 * 40 / 1e6, $2 * 40 / ($3 * $3)}'
done
echo
echo "(\`sgi-usb-emu --ram 1048576\`: the firmware's host build behind umockdev; \`--qemu fw.elf\`: the"
echo "1 MiB Cortex-M4 image in qemu-system-arm, each request framed over its UART. Every 1 KiB"
echo "chunk is one bulk OUT and one bulk IN transfer, written to the file-backed NOR flash.)"
