#!/bin/sh
# bench_m4.sh BIN [BASE] - the decoder's instructions per decoded sample on
# the emulated Cortex-M4, stage by stage (part of `make bench`).
#
# The decoder is built for the Cortex-M4 at -O2 with -DSGI_PROFILE (each
# reconstruction stage reports its end), linked into
# firmware_demo/qemu/bench/bench_m4.c and run
# in qemu-system-arm -M mps2-an386 -icount shift=0: one instruction per
# virtual nanosecond, SysTick at 25 MHz, so a tick is 40 instructions and
# every run gives the same count.  Streams: the 513x513 blob at 3 and 12 KB,
# both wavelets, decoded to the 129x129 level.  With BASE (a git revision),
# the decoder of that revision is measured the same way beside it (stages it
# cannot mark are counted in the last one it marks), on the same stream, or
# where it cannot read this tree's format on the stream its own encoder
# makes of the same image and budget; each checksum must equal sgi-decode's
# (that revision's for its own stream).
set -eu
BIN=${1:-build/bin}
BASE=${2:-}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
: >"$T/build.log"
. firmware_demo/qemu/arm_build.sh
BENCH_SRC="firmware_demo/qemu/bench/bench_m4.c firmware_demo/qemu/startup.c firmware_demo/qemu/semihost.c firmware_demo/qemu/fmt.c"

# image DECODER_SOURCES_ROOT OUT.elf: the bench linked with that tree's decoder
image() {
    rm -rf "$T/dec" "$T/bench"
    (cd "$1" && objects "$T/dec" "$(ls decoder/*.c decoder/shared/*.c)" "-Iinclude" "-DSGI_PROFILE") &&
        objects "$T/bench" "$BENCH_SRC" "$FW_INC" "-DRAM_SIZE=1048576u" &&
        arm-none-eabi-gcc $ARCH "$T"/bench/*.o "$T"/dec/*.o -nostdlib -lgcc -Wl,--gc-sections \
            -Wl,--defsym=RAM_SIZE=1048576 -Wl,--defsym=STACK_MIN=4096 -T firmware_demo/qemu/link.ld \
            -o "$2" 2>>"$T/build.log" || { cat "$T/build.log" >&2; exit 1; }
}
image . "$T/new.elf"
if [ -n "$BASE" ]; then
    mkdir "$T/base"
    git archive "$BASE" | tar -x -C "$T/base"
    echo "building the encoder and decoder of $BASE for comparison..." >&2
    make -s -C "$T/base" BUILD=build build/bin/sgi-encode build/bin/sgi-decode build/bin/sgi-info \
        >>"$T/build.log" 2>&1 || { cat "$T/build.log" >&2; exit 1; }
    # a base without the profiling hook gets it planted after the same calls
    # (and a last one before the image is handed out, for what they miss)
    grep -q SGI_PROFILE "$T/base/decoder/decoder.c" || sed -i \
        -e '1i void sgi_profile_mark(int stage);' \
        -e 's/^\( *dequantize(s, [0l]);\)$/\1 sgi_profile_mark(0);/' \
        -e 's/^\( *sgi_frames_to_xyz(.*);\)$/\1 sgi_profile_mark(1);/' \
        -e 's/^\( *sgi_boundary_[a-z_]*(.*);\)$/\1 sgi_profile_mark(2);/' \
        -e 's/^\(            sgi97_inverse_fixed(.*);\)$/\1\n        sgi_profile_mark(3);/' \
        -e 's/^\(    out->samples = s->buf;\)/    sgi_profile_mark(3);\n\1/' "$T/base/decoder/decoder.c"
    image "$T/base" "$T/base.elf"
fi

"$BIN/sgi-shape" blob -n 513 -o "$T/blob.pfm" >/dev/null
# run ELF STREAM LEVEL: the bench's output
run() {
    (cd "$T" && timeout 300 qemu-system-arm -M mps2-an386 -nographic -monitor none -serial none \
        -icount shift=0 -semihosting-config "enable=on,target=native,arg=bench,arg=$2,arg=$3" \
        -kernel "$1")
}
echo "| decoder | stream | setup | scan | dequantize | frames | boundary | lifting | total | scan per symbol |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for wavelet in cdf97 butterfly; do
    for bytes in 3000 12000; do
        for which in new base; do
            [ -f "$T/$which.elf" ] || continue
            bin=$BIN
            "$BIN/sgi-encode" "$T/blob.pfm" -o "$T/s.sgi" --bytes $bytes --wavelet $wavelet >/dev/null
            if [ $which = base ] && ! "$T/base/build/bin/sgi-info" "$T/s.sgi" >/dev/null 2>&1; then
                bin=$T/base/build/bin # another format: the base's own stream
                "$bin/sgi-encode" "$T/blob.pfm" -o "$T/s.sgi" --bytes $bytes --wavelet $wavelet >/dev/null
            fi
            level=$("$bin/sgi-info" "$T/s.sgi" | sed -n "s/^grid .*, \([0-9]*\) levels.*/\1/p")
            level=$((level - 2))
            want=$("$bin/sgi-decode" "$T/s.sgi" -o "$T/d.pfm" --level "$level" --checksum | awk '{print $NF}')
            run "$T/$which.elf" s.sgi "$level" >"$T/out" 2>&1 || { cat "$T/out" >&2; exit 1; }
            got=$(awk '/^checksum/ {print $2}' "$T/out")
            [ "$got" = "$want" ] || { echo "bench_m4: $which decoder's checksum $got, sgi-decode's $want" >&2; exit 1; }
            label=$([ $which = new ] && echo "this tree" || echo "$BASE")
            awk -v label="$label" -v s="$wavelet, $bytes B" '
                /^grid/ {g = $2}
                /^symbols/ {sym = $2}
                /^(setup|scan|dequantize|frames|boundary|lifting) / {t[$1] = $2; all += $2}
                END {
                    n = g * g
                    printf "| %s | %s, %dx%d |", label, s, g, g
                    split("setup scan dequantize frames boundary lifting", k, " ")
                    for (i = 1; i <= 6; i++) printf " %.0f |", t[k[i]] * 40 / n
                    printf " %.0f (%.1f M) |", all * 40 / n, all * 40 / 1e6
                    if (sym) printf " %.0f (%d symbols) |\n", t["scan"] * 40 / sym, sym; else printf " |\n"
                }' "$T/out"
        done
    done
done
echo
echo "(instructions per decoded sample; \`sh tools/bench_m4.sh $BIN${BASE:+ $BASE}\`)"
