#!/bin/sh
# bench_usb.sh BIN - the device path through the USB device emulator:
# sgi-flash write throughput, and the end-to-end time from `write` to a
# decoded result on the device (emulator start included), median of 5.
set -eu
BIN=${1:-build/bin}
T=$(mktemp -d /tmp/sgi-bench.XXXXXX)
trap 'rm -rf "$T"' EXIT
"$BIN/sgi-shape" blob -n 513 -o "$T/blob.pfm"
median() { sort -n | awk '{v[NR] = $1} END {print v[int((NR + 1) / 2)]}'; }
echo "| stream | write throughput (KiB/s) | write + decode, end to end (s) | device grid |"
echo "|---|---|---|---|"
for bytes in 12000 48000 120000; do
    "$BIN/sgi-encode" "$T/blob.pfm" -o "$T/s.sgi" --bytes "$bytes" >/dev/null
    : >"$T/rates"
    : >"$T/times"
    for i in 1 2 3 4 5; do
        rm -f "$T/flash.bin"
        t0=$(date +%s.%N)
        "$BIN/sgi-usb-emu" --flash "$T/flash.bin" --flash-size 1048576 --ram 1048576 -- \
            sh -c "'$BIN/sgi-flash' write '$T/s.sgi' && '$BIN/sgi-flash' decode" >"$T/out" 2>&1
        t1=$(date +%s.%N)
        sed -n 's/.*sent .* (\([0-9.]*\) KiB\/s).*/\1/p' "$T/out" >>"$T/rates"
        echo "$t0 $t1" | awk '{printf "%.3f\n", $2 - $1}' >>"$T/times"
    done
    grid=$(sed -n 's/^grid *\([0-9x]*\).*/\1/p' "$T/out")
    echo "| $(wc -c <"$T/s.sgi") B | $(median <"$T/rates") | $(median <"$T/times") | $grid |"
done
echo
echo "(\`sgi-usb-emu --ram 1048576\`: the firmware's host build behind umockdev; every 1 KiB"
echo "chunk is one bulk OUT and one bulk IN transfer, written to the file-backed NOR flash.)"
