#!/bin/sh
# qemu_tests.sh BIN - the firmware on an emulated Cortex-M4 (QEMU
# mps2-an386): builds it for 256 KiB and 1 MiB of RAM, checks that the
# build refuses an allocator and a RAM overflow, then flashes real streams
# through the firmware's own commands and compares every decode's checksum
# with the host decoder's, bit for bit.
set -u
BIN=${1:-build/bin}
OUT=build/arm
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
# every check below, counted: a check that is skipped fails the suite too
PLANNED=51
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
# a step the checks depend on: if it fails, nothing after it means anything
setup() { "$@" || { echo "qemu: setup failed: $*" >&2; exit 1; }; }

. firmware_demo/qemu/arm_build.sh
: >"$T/build.log"
setup objects "$OUT/dec" "$DEC_SRC" "$DEC_INC"
# build RAM_BYTES LINK_RAM EXTRA_SOURCE OUT [LINK_FLAGS]: the firmware image
build() {
    : >"$T/build.log"
    firmware "$OUT/dec" "$@"
}
mkdir -p "$OUT"
for ram in 262144 1048576; do
    if build $ram $ram "" "$OUT/fw-$ram.elf"; then ok; else bad "firmware build for $ram bytes"; cat "$T/build.log"; fi
done
printf '#include <stdlib.h>\nvoid *grab(void) { return malloc(16); }\n' >"$T/alloc.c"
if build 262144 262144 "$T/alloc.c" "$T/x.elf" -Wl,-u,grab; then bad "a build that calls malloc links"; else
    grep -q "undefined reference to .malloc" "$T/build.log" && ok || { bad "malloc not named"; cat "$T/build.log"; }; fi
if build 262144 131072 "" "$T/x.elf"; then bad "a RAM overflow links"; else
    grep -q "RAM' overflowed\|RAM overflow" "$T/build.log" && ok || { bad "overflow not named"; cat "$T/build.log"; }; fi

# worst-case stack by static analysis of the call graph (function
# pointers: the decoder's symbol source and the board's callbacks)
: >"$T/build.log"
objects "$T/ci" "$DEC_SRC" "$DEC_INC" "-DRAM_SIZE=262144u -fcallgraph-info=su -dumpdir $T/ci/" &&
    objects "$T/ci" "$FW_SRC" "$FW_INC" "-DRAM_SIZE=262144u -fcallgraph-info=su -dumpdir $T/ci/"
stack=$(awk -v root=reset_handler -v indirect="frame97 sgi_bfly_frame f_read f_write f_erase cyc lg" \
    -v irq="systick_handler" -f tools/stack_usage.awk "$T"/ci/*.ci)
if [ $? -eq 0 ] && [ "$(echo "$stack" | awk 'NR == 1 {print $3}')" -lt 4096 ]; then ok; else
    bad "stack bound: $stack"; cat "$T/build.log"; fi
echo "qemu: $stack" | head -1

# streams: shape, grid, budget, wavelet (s4 and s5 spherical wavelets)
i=0
for spec in "blob 513 12000 cdf97" "superquadric 513 3000 cdf97" "sphere 257 6000 cdf97" \
    "ellipsoid 129 1500 cdf97" "blob 513 12000 butterfly" "superquadric 129 3000 butterfly"; do
    set -- $spec
    setup "$BIN/sgi-shape" "$1" -n "$2" -o "$T/s.pfm"
    setup "$BIN/sgi-encode" "$T/s.pfm" -o "$T/s$i.sgi" --bytes "$3" --wavelet "$4" >/dev/null
    i=$((i + 1))
done
setup head -c 900 "$T/s0.sgi" >"$T/cut.sgi"
setup cp "$T/s1.sgi" "$T/flip.sgi"
printf '\001' | dd of="$T/flip.sgi" bs=1 seek=700 conv=notrunc 2>/dev/null || setup false
# host_checksum FILE LEVEL: what sgi-decode --checksum gives (the suite
# stops if it cannot say)
host_checksum() {
    setup "$BIN/sgi-decode" "$T/$1" --checksum --level "$2" >"$T/host"
    awk '{print $NF}' "$T/host"
}

run() { # ELF ARGS...: the firmware's output
    elf=$1
    shift
    args=""
    for a in fw "$@"; do args="$args,arg=$a"; done
    (cd "$T" && timeout 120 qemu-system-arm -M mps2-an386 -nographic -monitor none -serial none \
        -semihosting-config "enable=on,target=native$args" -kernel "$elf") >"$T/out" 2>&1
    echo $? >"$T/rc"
}
for ram in 262144 1048576; do
    elf=$(pwd)/$OUT/fw-$ram.elf
    run "$elf" s0.sgi s1.sgi s2.sgi s3.sgi s4.sgi s5.sgi s0.sgi 2 cut.sgi flip.sgi s3.sgi
    n=0
    for f in s0.sgi s1.sgi s2.sgi s3.sgi s4.sgi s5.sgi "s0.sgi 2"; do
        set -- $f
        line=$(grep "firmware: $1: " "$T/out" | sed -n "$(( $(echo "$f" | grep -c ' ') + 1 ))p")
        [ "$f" = "s0.sgi 2" ] && line=$(grep "firmware: s0.sgi: " "$T/out" | sed -n 2p)
        grid=$(echo "$line" | sed -n 's/.* grid \([0-9]*\) level \([0-9]*\) .*/\1 \2/p')
        if [ -z "$grid" ]; then bad "$ram: no decode of $f: $line"; continue; fi
        lvl=$(echo "$grid" | awk '{print $2}')
        # a level asked for is the level decoded; else the finest that fits
        if [ $# -eq 2 ] && [ "$lvl" != "$2" ]; then bad "$ram: $f: decoded at level $lvl"; continue; fi
        want=$(host_checksum "$1" "$lvl")
        got=$(echo "$line" | sed -n 's/.* checksum \([0-9a-f]*\) .*/\1/p')
        if [ "$got" = "$want" ]; then ok; else bad "$ram: $f: device checksum $got, host $want"; fi
        # the bounding box: three minima, then three maxima not below them
        set -- $(echo "$line" | sed -n 's/.* bbox \(.*\) checksum .*/\1/p')
        if [ $# -eq 6 ] && [ "$1" -lt "$4" ] && [ "$2" -lt "$5" ] && [ "$3" -lt "$6" ]; then ok; else
            bad "$ram: $f: bounding box '$*'"; fi
        n=$((n + 1))
    done
    # with 256 KiB the 513 stream decodes at 129x129, with 1 MiB at 257x257
    want_grid=$([ $ram = 262144 ] && echo 129 || echo 257)
    grep -q "s0.sgi: grid $want_grid " "$T/out" && ok || bad "$ram: 513 stream not decoded at $want_grid"
    grep -q "cut.sgi: flash failed, status 8" "$T/out" && ok || bad "$ram: truncated stream not refused"
    grep -q "flip.sgi: flash failed, status 13" "$T/out" && ok || bad "$ram: corrupt stream not refused"
    # the device kept working after the refusals
    [ "$(grep -c 's3.sgi: grid' "$T/out")" -eq 2 ] && ok || bad "$ram: no decode after the refusals"
    [ "$(cat "$T/rc")" -eq 2 ] && ok || bad "$ram: exit status $(cat "$T/rc"), want 2 (two refused streams)"
done

# a shape with holes (one part, a mask) and one of three parts (version 4):
# every part decodes on the device as on the host
MESHES=${MESHES:-meshes}
setup "$BIN/sgi-encode" "$MESHES/head.off" -o "$T/h.sgi" --bytes 3000 --size 129 --reproject 0 \
    --search off >/dev/null 2>&1
setup "$BIN/sgi-encode" "$MESHES/blobby_3cc.off" -o "$T/p.sgi" --bytes 3000 --size 65 --reproject 0 \
    --search off >/dev/null 2>&1
run "$(pwd)/$OUT/fw-262144.elf" h.sgi p.sgi
for f in h.sgi p.sgi; do
    setup "$BIN/sgi-decode" "$T/$f" --checksum >"$T/host"
    want=$(sed -n 's/.* checksum \([0-9a-f]*\)$/\1/p' "$T/host" | tr '\n' ' ')
    got=$(grep "firmware: $f: " "$T/out" | sed -n 's/.* checksum \([0-9a-f]*\) .*/\1/p' | tr '\n' ' ')
    [ "$(echo $want | wc -w)" -eq "$(sed -n 's/^part 1 of \([0-9]*\) .*/\1/p' "$T/host")" ] && ok ||
        bad "$f: the host decodes $(echo $want | wc -w) parts"
    [ -n "$want" ] && [ "$got" = "$want" ] && ok || bad "$f: device checksums '$got', host '$want'"
done
grep -q "firmware: p.sgi: part 3 of 3: grid 65 " "$T/out" && ok || bad "p.sgi: its parts not named"
grep "firmware: h.sgi: grid 129 .* bbox -[0-9]" "$T/out" | grep -vq -- "-2147483648" && ok ||
    bad "h.sgi: the holes in the bounding box"

# the decoder's own unit tests on the Cortex-M4, in fixed memory with guards
M4SRC="tests/m4/test_decoder_m4.c firmware_demo/qemu/startup.c firmware_demo/qemu/semihost.c \
 firmware_demo/qemu/fmt.c"
: >"$T/build.log"
if objects "$T/m4-obj" "$M4SRC" "$FW_INC -Itests" && arm-none-eabi-gcc $ARCH "$T"/m4-obj/*.o "$OUT"/dec/*.o \
    -nostdlib -lgcc -Wl,--gc-sections -Wl,--defsym=RAM_SIZE=1048576 -Wl,--defsym=STACK_MIN=4096 \
    -T firmware_demo/qemu/link.ld -o "$OUT/test-decoder-m4.elf" 2>>"$T/build.log"; then
    ok
    m4args=""
    # 129, 257, and 129 of a 513 stream; Butterfly: 129, and 129 of a 513
    # stream; a 129 part with holes
    for spec in "s3.sgi" "s2.sgi" "s1.sgi --level 5" "s5.sgi" "s4.sgi --level 5" "h.sgi"; do
        set -- $spec
        f=$1
        shift
        setup "$BIN/sgi-decode" "$T/$f" --checksum "$@" >"$T/host"
        # the checksums in hex, of either case (the 513 streams' in capitals)
        case $spec in *--level*) up=1 ;; *) up=0 ;; esac
        m4args="$m4args $f $(sed -n 's/.* level \([0-9]*\) checksum \([0-9a-f]*\)$/\1 \2/p' "$T/host" |
            awk -v up=$up '{print $1, "0x" (up ? toupper($2) : $2)}')"
    done
    run "$(pwd)/$OUT/test-decoder-m4.elf" $m4args
    grep "^decoder-m4: \|^FAIL" "$T/out" | sed 's/^/qemu: /'
    if [ "$(cat "$T/rc")" -eq 0 ] && grep -q "^decoder-m4: 6 streams, [1-9][0-9]* passed, 0 failed" "$T/out"; then ok; else
        bad "decoder unit tests on the Cortex-M4 (exit $(cat "$T/rc"))"; tail -5 "$T/out"; fi
else
    bad "decoder test build for the Cortex-M4"; cat "$T/build.log"
fi

for ram in 262144 1048576; do
    text=$(arm-none-eabi-size -A "$OUT/fw-$ram.elf" | awk '$1 == ".text" {print $2}')
    static=$(arm-none-eabi-size -A "$OUT/fw-$ram.elf" | awk '$1 == ".data" || $1 == ".bss" {s += $2} END {print s}')
    echo "qemu: firmware for $((ram / 1024)) KiB RAM: .text $text bytes; static RAM $static bytes," \
        "decoder buffer $((ram - 24576)) of them; the stack gets the remaining $((ram - static)) bytes"
done
echo "qemu: decoder checksums equal the host's"
echo "qemu: $pass passed, $fail failed"
[ "$fail" -eq 0 ] || exit 1
[ "$pass" -eq "$PLANNED" ] || { echo "qemu: $pass checks ran, $PLANNED planned"; exit 1; }
