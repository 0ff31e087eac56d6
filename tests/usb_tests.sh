#!/bin/sh
# usb_tests.sh BIN - the device path without hardware: an unmodified
# sgi-flash (libusb) against sgi-usb-emu (umockdev) running the host build
# of the firmware.  Checks that device and host decoders agree bit for
# bit, that every injected fault is reported and leaves the previous
# stream intact after a restart from the flash file, that a retry or a
# resume then succeeds, and that bad streams are refused by the tool and
# by the device.
#
# USB_MODE=qemu: the same device cases against the shipped Cortex-M4 image,
# built here and run by QEMU behind the emulator (sgi-usb-emu --qemu), its
# flash in the same host file; the checks of the tool alone and of the
# emulator itself run in the host mode only.
set -u
BIN=${1:-build/bin}
MODE=${USB_MODE:-host}
T=$(mktemp -d /tmp/sgi-usb.XXXXXX)
trap 'rm -rf "$T"' EXIT
# every check below, counted: a check that is skipped fails the suite too
PLANNED=$([ "$MODE" = qemu ] && echo 91 || echo 104)
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; sed 's/^/    | /' "$T/out" | tail -12; }
# a step the checks depend on: if it fails, nothing after it means anything
setup() { "$@" || { echo "usb: setup failed: $*" >&2; exit 1; }; }

FLASH=$T/flash.bin
if [ "$MODE" = qemu ]; then
    # the firmware images, 256 KiB and 1 MiB of RAM, as qemu_tests.sh builds them
    . firmware_demo/qemu/arm_build.sh
    : >"$T/build.log"
    objects "$T/dec" "$DEC_SRC" "$DEC_INC" && firmware "$T/dec" 262144 262144 "" "$T/fw-256k.elf" &&
        firmware "$T/dec" 1048576 1048576 "" "$T/fw-1m.elf" ||
        { echo "usb: setup failed: the firmware image"; cat "$T/build.log"; exit 1; }
fi
# dev [EMU OPTIONS] -- SGI-FLASH ARGS: run sgi-flash on the emulated device
# (in QEMU mode --ram 1048576 picks the 1 MiB image, else the 256 KiB one)
dev() {
    opts=""
    elf=$T/fw-256k.elf
    while [ "$1" != "--" ]; do
        if [ "$MODE" = qemu ] && [ "$1" = --ram ]; then
            [ "$2" = 1048576 ] && elf=$T/fw-1m.elf
            shift 2
            continue
        fi
        opts="$opts $1"
        shift
    done
    [ "$MODE" = qemu ] && opts="$opts --qemu $elf"
    shift
    timeout 120 "$BIN/sgi-usb-emu" --flash "$FLASH" $opts -- "$BIN/sgi-flash" "$@" >"$T/out" 2>&1
    echo $? >"$T/rc"
}
rc() { cat "$T/rc"; }
# expect WANT_RC PATTERN WHAT: the last run's exit status and output
expect() {
    if [ "$(rc)" -eq "$1" ] && { [ -z "$2" ] || grep -q -- "$2" "$T/out"; }; then ok; else bad "$3 (exit $(rc), want $1; want '$2')"; fi
}
host_sum() { # FILE LEVEL: the host decoder's checksum (empty if it fails)
    "$BIN/sgi-decode" "$1" --checksum --level "$2" >"$T/host" 2>&1 && awk '{print $NF}' "$T/host"
}
# active_is FILE WHAT [EMU OPTIONS]: after a restart, the device decodes
# FILE's stream, bit for bit as the host does at the level it reports
active_is() {
    f=$1 what=$2
    shift 2
    dev "$@" -- decode
    lvl=$(sed -n 's/^grid .*(level \([0-9]*\))/\1/p' "$T/out")
    got=$(sed -n 's/^checksum *//p' "$T/out")
    want=$(host_sum "$f" "$lvl")
    if [ "$(rc)" -eq 0 ] && [ -n "$lvl" ] && [ -n "$want" ] && [ "$got" = "$want" ]; then ok; else
        bad "$what: the device does not decode $(basename "$f") (level '$lvl', checksum '$got', host '$want')"; fi
}

# streams
setup "$BIN/sgi-shape" blob -n 129 -o "$T/blob.pfm"
setup "$BIN/sgi-shape" superquadric -n 129 -o "$T/sq.pfm"
setup "$BIN/sgi-shape" blob -n 513 -o "$T/big.pfm"
setup "$BIN/sgi-encode" "$T/blob.pfm" -o "$T/a.sgi" --bytes 6000 >/dev/null
setup "$BIN/sgi-encode" "$T/sq.pfm" -o "$T/b.sgi" --bytes 9000 >/dev/null
setup "$BIN/sgi-encode" "$T/big.pfm" -o "$T/c.sgi" --bytes 20000 >/dev/null
setup "$BIN/sgi-encode" "$T/big.pfm" -o "$T/huge.sgi" --bytes 40000 >/dev/null
# a slot of a 64 KiB flash holds 28672 bytes: a stream of exactly that, and one byte more
setup "$BIN/sgi-encode" "$T/big.pfm" -o "$T/cap.sgi" --bytes 28672 >/dev/null
setup "$BIN/sgi-encode" "$T/big.pfm" -o "$T/cap1.sgi" --bytes 28673 >/dev/null
[ "$(wc -c <"$T/cap.sgi")" -eq 28672 ] && [ "$(wc -c <"$T/cap1.sgi")" -eq 28673 ] || setup false
setup head -c 3000 "$T/a.sgi" >"$T/cut.sgi"
setup cp "$T/b.sgi" "$T/flip.sgi"
printf '\001' | dd of="$T/flip.sgi" bs=1 seek=5000 conv=notrunc 2>/dev/null || setup false

# ---- the tool without a device --------------------------------------------
if [ "$MODE" = host ]; then
"$BIN/sgi-flash" --help >"$T/out" 2>&1; echo $? >"$T/rc"
expect 0 "exit status" "--help"
"$BIN/sgi-flash" frobnicate >"$T/out" 2>&1; echo $? >"$T/rc"
expect 2 "unknown command" "unknown command"
"$BIN/sgi-flash" info >"$T/out" 2>&1; echo $? >"$T/rc"
expect 3 "no sgi device found" "no device"
"$BIN/sgi-flash" list >"$T/out" 2>&1; echo $? >"$T/rc"
expect 3 "no sgi device found (looked for 1209:0001)" "list without a device"
"$BIN/sgi-flash" -x info >"$T/out" 2>&1; echo $? >"$T/rc"
expect 2 "unknown option '-x'" "a one-dash unknown option"
fi

# ---- flash, activate, decode ---------------------------------------------------
dev -- list
expect 0 "1209:0001 bus 1 device 1" "list"
dev -- info
expect 0 "active       none" "info on a fresh device"
grep -q "decodes grids up to 129x129" "$T/out" && ok ||
    bad "info: the largest grid of 256 KiB of RAM is 129 x 129"
dev -- --serial EMU0001 info
expect 0 "serial EMU0001" "--serial picks the device"
dev -- --serial NOPE info
expect 3 "with serial NOPE" "--serial of no device"
dev -- --device 1209:0002 info
expect 3 "looked for 1209:0002" "--device of no device"
dev -- --device 12x9 info
expect 2 "VID:PID" "a bad --device"
dev -- write "$T/a.sgi"
expect 0 "verified and active in slot 0" "write"
dev -- info
expect 0 "slot 0       valid, 6000 bytes (active)" "info after write"
active_is "$T/a.sgi" "write"
# the bounding box the device reports is the host decode's, at its level
lvl=$(sed -n 's/^grid .*(level \([0-9]*\))/\1/p' "$T/out")
setup "$BIN/sgi-decode" "$T/a.sgi" --level "$lvl" -o "$T/lvl.off" 2>/dev/null
awk 'NR == 2 {nv = $1} NR > 2 && NR <= nv + 2 {for (k = 1; k <= 3; k++) {
         if (NR == 3 || $k < lo[k]) lo[k] = $k; if (NR == 3 || $k > hi[k]) hi[k] = $k}}
     END {print lo[1], lo[2], lo[3], "..", hi[1], hi[2], hi[3]}' "$T/lvl.off" >"$T/hostbox"
sed -n 's/^bbox *//p' "$T/out" | awk -v host="$(cat "$T/hostbox")" '{
    split(host, h, " "); bad = NF != 7
    for (k = 1; k <= 7; k++) if (k != 4) { d = $k - h[k]; if (d < 0) d = -d; if (d > 1e-4) bad = 1 }
    exit bad}' && ok || bad "the device's bounding box '$(sed -n 's/^bbox *//p' "$T/out")', the host's '$(cat "$T/hostbox")'"
dev -- decode -o "$T/dev.ply"
setup "$BIN/sgi-decode" "$T/a.sgi" -o "$T/host.ply" 2>/dev/null
if [ "$(rc)" -eq 0 ] && cmp -s "$T/dev.ply" "$T/host.ply"; then ok; else bad "decode -o: device mesh differs from the host's"; fi
dev -- write "$T/c.sgi"
expect 0 "decode at a coarser level" "a 513 stream on 256 KiB"
dev -- decode
expect 0 "grid      129x129" "256 KiB decodes 129x129 of a 513 stream"
active_is "$T/c.sgi" "513 stream"
dev -- decode -o "$T/dev.pfm"
setup "$BIN/sgi-decode" "$T/c.sgi" --level "$(sed -n 's/^grid .*(level \([0-9]*\))/\1/p' "$T/out")" \
    -o "$T/host.pfm" 2>/dev/null
if [ "$(rc)" -eq 0 ] && cmp -s "$T/dev.pfm" "$T/host.pfm"; then ok; else
    bad "decode -o .pfm: the device's geometry image differs from the host's"; fi
dev --ram 1048576 -- decode
expect 0 "grid      257x257" "1 MiB decodes 257x257"
active_is "$T/c.sgi" "1 MiB, 257x257 of a 513 stream" --ram 1048576
dev -- decode --level 2
lvl2=$(sed -n 's/^checksum *//p' "$T/out")
want=$(host_sum "$T/c.sgi" 2)
[ "$(rc)" -eq 0 ] && grep -q "(level 2)" "$T/out" && [ -n "$want" ] && [ "$lvl2" = "$want" ] && ok ||
    bad "decode --level 2"
dev -- decode --level 7
expect 1 "needs more RAM" "a level beyond the RAM"
# a stream of three parts (version 4): each part decodes on the device as
# on the host; a part past the last is refused
setup "$BIN/sgi-encode" "${MESHES:-meshes}/blobby_3cc.off" -o "$T/p.sgi" --bytes 3000 --size 65 \
    --reproject 0 --search off >/dev/null 2>&1
setup "$BIN/sgi-decode" "$T/p.sgi" --checksum >"$T/parts" 2>&1
dev -- write "$T/p.sgi"
expect 0 "verified and active" "write a stream of 3 parts"
for k in 1 2 3; do
    dev -- decode --part $k
    got=$(sed -n 's/^checksum *//p' "$T/out")
    want=$(sed -n "s/^part $k of 3 .* checksum \([0-9a-f]*\)$/\1/p" "$T/parts")
    [ "$(rc)" -eq 0 ] && grep -q "^part      $k of 3" "$T/out" && [ -n "$want" ] && [ "$got" = "$want" ] &&
        ok || bad "decode --part $k: device '$got', host '$want'"
done
dev -- decode --part 4
expect 1 "no such part" "a part past the last"
dev -- erase
expect 0 "erased both slots" "erase"
dev -- decode
expect 1 "no active stream" "decode after erase"
dev -- write -q "$T/a.sgi"
expect 0 "" "write a again"

# progress: plain lines in a log, a bar on a terminal (script(1) gives one)
dev -- write --restart "$T/b.sgi"
expect 0 "^writing: 100% (9000 of 9000 bytes" "progress lines without a terminal"
QEMU_OPT=$([ "$MODE" = qemu ] && echo "--qemu $T/fw-256k.elf")
timeout 120 script -qec "'$BIN/sgi-usb-emu' --flash '$FLASH' $QEMU_OPT -- '$BIN/sgi-flash' write --restart '$T/a.sgi'" \
    /dev/null >"$T/tty" 2>&1
tr '\r' '\n' <"$T/tty" >"$T/out"
grep -q '^writing \[#*\] 100% 6000/6000 bytes' "$T/out" && ok || bad "progress bar on a terminal"

# ---- faults: reported, previous stream intact after a restart, then recovered
dev --fault unplug=3500 -- write "$T/b.sgi"
expect 4 "disconnected" "unplug"
active_is "$T/a.sgi" "after unplug"
dev -- info
expect 0 "transfer     .* of 9000 bytes received" "the cut transfer is known after the restart"
dev -- write "$T/b.sgi"
expect 0 "resuming an interrupted transfer" "resume after unplug"
active_is "$T/b.sgi" "resumed after unplug"

dev --fault powercut=2500 -- write "$T/a.sgi"
expect 4 "disconnected" "power cut while writing flash"
active_is "$T/b.sgi" "after power cut"
dev -- write "$T/a.sgi"
expect 0 "resuming an interrupted transfer" "resume after power cut"
active_is "$T/a.sgi" "resumed after power cut"

dev --fault corrupt=2 -- write "$T/b.sgi"
expect 1 "bad CRC" "corrupted chunk"
grep -q "still has its previous stream" "$T/out" && ok || bad "corrupt: previous stream not mentioned"
active_is "$T/a.sgi" "after corrupted chunk"
dev -- write "$T/b.sgi"
expect 0 "verified and active" "write after corrupted chunk"
active_is "$T/b.sgi" "rewritten after corruption"

dev --fault stall=3 -- write "$T/a.sgi"
expect 0 "stalled the endpoint; retrying (1 of 3)" "one stall is retried"
active_is "$T/a.sgi" "after a retried stall"
dev --fault stall=2x9 -- write "$T/b.sgi"
expect 4 "stalled the endpoint" "stalls beyond the retries"
active_is "$T/a.sgi" "after stalls"
dev -- write "$T/b.sgi"
expect 0 "resuming" "resume after stalls"
active_is "$T/b.sgi" "resumed after stalls"

dev --fault slow=150 -- --timeout 50 --retries 1 write "$T/a.sgi"
expect 4 "timeout" "slow device, short timeout"
active_is "$T/b.sgi" "after timeouts"
dev --fault slow=40 -- --timeout 1000 write "$T/a.sgi"
expect 0 "verified and active" "slow device, long enough timeout"
active_is "$T/a.sgi" "written to a slow device"

# the retries: exactly as many stalls as retries pass, one more fails
dev --fault stall=3x3 -- write "$T/b.sgi"
expect 0 "retrying (3 of 3)" "three stalls, three retries"
active_is "$T/b.sgi" "after three retried stalls"
dev --fault stall=3x4 -- write --restart "$T/a.sgi"
expect 4 "stalled the endpoint" "four stalls, three retries"
dev --fault stall=3 -- --retries 0 write --restart "$T/a.sgi"
expect 4 "stalled the endpoint" "--retries 0: a stall is final"
grep -q retrying "$T/out" && bad "--retries 0 retried" || ok
dev -- write "$T/a.sgi"
expect 0 "verified and active" "written after the stalls"

# a cut transfer resumes only for the same stream: another one, or one of
# the same length with other bytes, starts again from byte 0
dev --fault unplug=3500 -- write "$T/b.sgi"
expect 4 "disconnected" "unplug before another stream"
dev -- write --force "$T/flip.sgi"
expect 1 "own CRC-32 fails" "the same length with other bytes is sent whole, and refused"
grep -q resuming "$T/out" && bad "resumed a transfer of other bytes" || ok
dev --fault unplug=3500 -- write "$T/b.sgi"
expect 4 "disconnected" "unplug again"
dev -- write "$T/a.sgi"
expect 0 "verified and active" "another stream after a cut transfer"
grep -q resuming "$T/out" && bad "resumed a transfer of another stream" || ok
active_is "$T/a.sgi" "another stream, sent whole"

# a slot's capacity, to the byte: the tool sends a stream of exactly that
# size and refuses one byte more
FLASH=$T/exact.bin
dev --flash-size 65536 -- write "$T/cap.sgi"
expect 0 "verified and active" "a stream of exactly a slot's capacity"
dev --flash-size 65536 -- write "$T/cap1.sgi"
expect 1 "is 28673 bytes; the device's slot holds 28672 bytes" "one byte over a slot's capacity"
FLASH=$T/flash.bin

# ---- a stream sent whole in one run, activated in a later one (the device
# restarted in between)
dev -- write --restart "$T/a.sgi"
dev -- write --no-activate "$T/b.sgi"
expect 0 "not activated (--no-activate)" "write without activating"
active_is "$T/a.sgi" "a transfer not activated leaves the active stream"
dev -- info
expect 0 "transfer     .*9000 of 9000 bytes received" "after the restart the whole transfer is known"
dev -- activate
expect 0 "verified and active" "activate after a restart"
active_is "$T/b.sgi" "activated after a restart"
dev -- activate
expect 1 "no transfer is waiting" "activate with nothing sent says what to do"

# ---- power lost during ACTIVATE, at every byte it writes: after the restart
# exactly one of the old and the new stream is active and decodes, the new
# one from the first cut that leaves its commit whole; a new activate then
# finishes the job
dev -- write --restart "$T/a.sgi"
dev -- write --no-activate "$T/b.sgi"
setup cp "$FLASH" "$T/before-activate.bin"
k=0 cuts=0 order=ok
while [ $k -le 64 ]; do
    cp "$T/before-activate.bin" "$FLASH"
    dev --fault powercut=$k -- activate
    [ "$(rc)" -eq 4 ] || break # the activation wrote all it writes before the cut
    cuts=$((cuts + 1))
    dev -- decode
    got=$(sed -n 's/^checksum *//p' "$T/out")
    lvl=$(sed -n 's/^grid .*(level \([0-9]*\))/\1/p' "$T/out")
    if [ "$got" = "$(host_sum "$T/b.sgi" "$lvl")" ]; then now=new
    elif [ "$got" = "$(host_sum "$T/a.sgi" "$lvl")" ]; then now=old
    else now=none; fi
    case "$now.${was:-old}" in none.*|old.new) order="cut at byte $k: $now after ${was:-old}" ;; esac
    was=$now
    if [ $now = old ]; then
        dev -- activate
        [ "$(rc)" -eq 0 ] || order="cut at byte $k: the activate after the restart failed: $(tail -1 "$T/out")"
    fi
    k=$((k + 1))
done
if [ "$(rc)" -eq 0 ] && [ $cuts -ge 20 ] && [ "$order" = ok ]; then ok; else
    bad "power cuts during activate: $cuts cuts, last exit $(rc), $order"; fi
echo "usb: power cut at each of the $cuts bytes ACTIVATE writes: one stream active every time"
active_is "$T/b.sgi" "activated after every cut"

# the late answer to an earlier request (its sequence number is old) is
# skipped, not taken for the answer to the current one
dev --fault stale=3 -- write --restart "$T/a.sgi"
expect 0 "verified and active" "a stale answer is skipped"
grep -q "fault: answered request 3 with the previous answer first" "$T/out" && ok || bad "no stale answer sent"
active_is "$T/a.sgi" "after a stale answer"

# a client killed with a request in flight: the next one is not confused
timeout 60 "$BIN/sgi-usb-emu" --flash "$FLASH" $QEMU_OPT --fault slow=200 -- sh -c \
    "timeout -s KILL 0.1 '$BIN/sgi-flash' info; '$BIN/sgi-flash' --timeout 1000 info" >"$T/out" 2>&1
echo $? >"$T/rc"
expect 0 "firmware     1.00" "a client killed mid-request"

dev --fault busy -- info
expect 3 "device busy" "interface claimed elsewhere"
dev -- info
expect 0 "firmware     1.00" "the device answers once the interface is free again"

# ---- bad streams: refused by the tool, and by the device (--force) ------------
dev -- write "$T/flip.sgi"
expect 1 "CRC-32 mismatch" "tool refuses a corrupt file"
dev -- write --force "$T/flip.sgi"
expect 1 "own CRC-32 fails" "device refuses a corrupt file"
grep -q "sending it anyway (--force)" "$T/out" && ok || bad "--force says it sends a bad file anyway"
dev -- write "$T/cut.sgi"
expect 1 "truncated" "tool refuses a truncated file"
dev -- write --force "$T/cut.sgi"
expect 1 "no valid sgi stream" "device refuses a truncated file"
active_is "$T/a.sgi" "after refused streams"
FLASH=$T/small.bin
dev --flash-size 65536 -- write "$T/huge.sgi"
expect 1 "is 40000 bytes; the device's slot holds 28672 bytes" "tool refuses an oversize stream"
dev --flash-size 65536 -- write --force "$T/huge.sgi"
expect 1 "larger than a slot" "device refuses an oversize stream"

# ---- the emulator itself ---------------------------------------------------------
if [ "$MODE" = host ]; then
printf 'precious' >"$T/precious"
timeout 60 "$BIN/sgi-usb-emu" --flash "$T/precious" -- true >"$T/out" 2>&1; echo $? >"$T/rc"
[ "$(cat "$T/precious")" = precious ] && ok || bad "a foreign flash file was overwritten"
expect 125 "not a flash image" "a foreign flash file is refused"
for size in 16383 1073741825; do
    timeout 60 "$BIN/sgi-usb-emu" --flash-size $size -- true >"$T/out" 2>&1; echo $? >"$T/rc"
    expect 125 "takes 16384 .. 2^30 bytes" "--flash-size $size refused"
done
timeout 60 "$BIN/sgi-usb-emu" -- sh -c 'exit 7' >"$T/out" 2>&1; echo $? >"$T/rc"
[ "$(rc)" -eq 7 ] && ok || bad "exit status of the command not passed on ($(rc))"
timeout 60 "$BIN/sgi-usb-emu" -- /nonexistent/cmd >"$T/out" 2>&1; echo $? >"$T/rc"
expect 127 "cannot run" "a missing command"
timeout 60 "$BIN/sgi-usb-emu" --fault bogus=1 -- true >"$T/out" 2>&1; echo $? >"$T/rc"
expect 125 "bad fault" "a bad fault spec"

# a long TMPDIR would break umockdev's socket paths: the emulator uses /tmp
# for its testbed, and the command still sees the caller's TMPDIR
long=$T/a-temporary-directory-with-a-name-long-enough-to-overflow-a-unix-socket-path
mkdir -p "$long"
TMPDIR=$long timeout 60 "$BIN/sgi-usb-emu" -- sh -c "'$BIN/sgi-flash' info && echo \"tmp=\$TMPDIR\"" \
    >"$T/out" 2>&1; echo $? >"$T/rc"
expect 0 "tmp=$long" "a long TMPDIR"
fi

echo "usb ($MODE): $pass passed, $fail failed"
[ "$fail" -eq 0 ] || exit 1
[ "$pass" -eq "$PLANNED" ] || { echo "usb ($MODE): $pass checks ran, $PLANNED planned"; exit 1; }
