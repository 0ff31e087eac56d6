#!/bin/sh
# bench.sh BIN - the benchmarks behind BENCHMARKS.md (`make bench`).
set -eu
BIN=${1:-build/bin}
echo "## Decoder and encoder speed ($(nproc) cores, $(date -u +%Y-%m-%d))"
echo
for w in cdf97 butterfly; do
    for b in 3000 12000 48000; do "$BIN/bench_decode" "$b" 30 blob "$w"; done
done
echo
echo "## Decoder speed against the decoder before the speed work (${SPEED_BASE:-56fed4c}), in the same run"
echo
sh tools/bench_speed.sh "$BIN" "${SPEED_BASE:-56fed4c}"
echo
echo "## Decoder instructions per sample on the Cortex-M4 (QEMU -icount), by stage"
echo
sh tools/bench_m4.sh "$BIN" "${SPEED_BASE:-56fed4c}"
echo
echo "## Rate-distortion on analytic 513x513 shapes (PSNR on the samples)"
echo
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
printf '| shape |'
for b in 1500 3000 12000 48000; do printf ' %s B |' "$b"; done
printf '\n|---|---|---|---|---|\n'
for s in sphere ellipsoid blob superquadric; do
    "$BIN/sgi-shape" "$s" -n 513 -o "$T/$s.pfm"
    printf '| %s |' "$s"
    for b in 1500 3000 12000 48000; do
        "$BIN/sgi-encode" "$T/$s.pfm" -o "$T/$s.sgi" --bytes "$b" >/dev/null
        "$BIN/sgi-decode" "$T/$s.sgi" -o "$T/$s-d.pfm" 2>/dev/null
        printf ' %s |' "$("$BIN/sgi-compare" "$T/$s.pfm" "$T/$s-d.pfm" | awk '{print $6 " dB"}')"
    done
    printf '\n'
done
echo
echo "## Decoder footprint on a Cortex-M4"
echo
sh tests/check_arm.sh | head -1
echo
echo "## Firmware on a Cortex-M4 (QEMU mps2-an386)"
echo
sh tests/qemu_tests.sh "$BIN" | grep '^qemu: \(worst\|firmware\|decoder-m4: [0-9]\)' | sed 's/^qemu: //'
echo
echo "## USB device path (sgi-flash through sgi-usb-emu)"
echo
sh tools/bench_usb.sh "$BIN"
