#!/bin/sh
# robust_tests.sh - hostile inputs and failing disks (issue 37): a bad
# header never aborts a tool or makes it allocate what the file cannot
# hold; a tool that fails leaves no file behind and an existing output as
# it was; a path that cannot be written is refused before the work; a
# budget too small for a shape is refused with the one that works.
# BIN is the tools folder.
set -u
BIN=${BIN:-build/bin}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
PLANNED=90
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }

# capped CMD...: run with at most 100 MB of address space (not under the
# sanitizers, which reserve terabytes of it), and never more than 60 s
capped() {
    if [ -n "${SANITIZED:-}" ]; then timeout 60 "$@"; else (ulimit -v 102400; exec timeout 60 "$@"); fi
}
# refuses WHAT PATTERN CMD...: exit 1 (not a signal, not a usage error) and
# a message matching PATTERN, within the cap
refuses() {
    what=$1; pat=$2; shift 2
    capped "$@" >"$T/out" 2>"$T/err"
    got=$?
    if [ "$got" -eq 1 ]; then ok; else bad "$what: exit $got, want 1"; cat "$T/err"; fi
    if grep -q -- "$pat" "$T/err" "$T/out"; then ok; else bad "$what: no '$pat' in:"; cat "$T/err"; fi
}
# nothing_left WHAT: no file in $T/out.d (the output folder) but those listed in $T/keep
nothing_left() {
    left=$(ls -A "$T/o" | grep -vxF -f "$T/keep")
    if [ -z "$left" ]; then ok; else bad "$1: left behind: $left"; fi
}

TET_V='0 0 0\n1 0 0\n0 1 0\n0 0 1\n'
TET_F='3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n'
printf "OFF\n-4 4 0\n$TET_V$TET_F" >"$T/neg.off"
printf "OFF\n4 2000000000 0\n$TET_V$TET_F" >"$T/bigf.off"
printf "OFF\n2000000000 4 0\n$TET_V$TET_F" >"$T/bigv.off"
printf "OFF\n4 3 0\n$TET_V$TET_F" >"$T/extra.off"
printf "OFF\n# a comment\n4 4 0\n$TET_V# the faces\n$TET_F" >"$T/comment.off"
printf 'ply\nformat ascii 1.0\nelement vertex 2000000000\nproperty float x\nproperty float y\nproperty float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n' >"$T/bigv.ply"
printf 'ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 400000000\nproperty list uchar int vertex_indices\nend_header\n' >"$T/bigf.ply"

# every tool that reads a mesh: the same precise refusals
for tool in "sgi-encode @ -o $T/x.sgi" "sgi-metric @ $T/comment.off" "sgi-render @ $T/x.png" "sgi-decimate @ $T/x.off"; do
    name=${tool%% *}
    for f in neg.off bigf.off bigv.off bigv.ply bigf.ply extra.off; do
        case $f in
        neg.off) pat="negative count" ;;
        extra.off) pat="more than its header says" ;;
        bigv.ply) pat="does not declare a count" ;;
        *) pat="bytes or more" ;;
        esac
        # shellcheck disable=SC2086
        refuses "$name $f" "$pat" "$BIN"/$(echo "$tool" | sed "s|@|$T/$f|")
    done
done
# a comment line is no error: the tetrahedron reads as one (its metric
# against itself is exact)
capped "$BIN/sgi-metric" "$T/comment.off" "$T/comment.off" --samples 1000 >"$T/out" 2>"$T/err"
if [ $? -eq 0 ] && grep -q "psnr [2-9][0-9][0-9]" "$T/out"; then ok; else bad "OFF with comments read"; cat "$T/out" "$T/err"; fi

# streams: read by their head, never whole when the head is wrong
refuses "sgi-info /dev/zero" "bad magic" "$BIN/sgi-info" /dev/zero
refuses "sgi-decode /dev/zero" "bad magic" "$BIN/sgi-decode" /dev/zero -o "$T/x.ply"
head -c 3000000 /dev/urandom >"$T/noise.sgi"
refuses "sgi-info of noise" "bad magic" "$BIN/sgi-info" "$T/noise.sgi"

# a stream, and a larger file that begins with it: the trailing bytes named
"$BIN/sgi-shape" blob -n 65 -o "$T/blob.pfm" >/dev/null
"$BIN/sgi-encode" "$T/blob.pfm" -o "$T/blob.sgi" --bytes 1500 >/dev/null 2>&1
cat "$T/blob.sgi" "$T/noise.sgi" >"$T/long.sgi"
refuses "sgi-info of a stream with 3 MB after it" "trailing bytes" "$BIN/sgi-info" "$T/long.sgi"

# a file size limit (a full disk): the tool fails, leaves nothing, and an
# output that was there stays as it was
mkdir -p "$T/o"
: >"$T/keep"
(ulimit -f 1; exec "$BIN/sgi-encode" "$T/blob.pfm" -o "$T/o/b.sgi" --bytes 3000 \
    --write-png "$T/o/b.png" --write-gim "$T/o/b.pfm") >"$T/out" 2>"$T/err"
[ $? -eq 1 ] && ok || bad "encode past the file size limit: exit $?, want 1"
grep -q "File too large" "$T/err" && ok || { bad "the limit named"; cat "$T/err"; }
nothing_left "a failed encode and its side outputs"
echo "was here" >"$T/o/old.ply"
echo old.ply >"$T/keep"
(ulimit -f 1; exec "$BIN/sgi-decode" "$T/blob.sgi" -o "$T/o/old.ply") >"$T/out" 2>"$T/err"
[ $? -eq 1 ] && ok || bad "decode past the file size limit: exit $?, want 1"
grep -q "old.ply: write failed: File too large" "$T/err" && ok || { bad "the decode's limit named"; cat "$T/err"; }
[ "$(cat "$T/o/old.ply")" = "was here" ] && ok || bad "decode past the limit replaced the old output"
nothing_left "a failed decode"
# side outputs too: an encode that fails after writing its picture
"$BIN/sgi-encode" "$T/blob.pfm" -o "$T/o/small.sgi" --bytes 43 --write-png "$T/o/small.png" \
    --write-gim "$T/o/small.pfm" >"$T/out" 2>"$T/err"
[ $? -eq 1 ] && ok || bad "43-byte encode: exit $?, want 1"
nothing_left "a failed encode's --write-png and --write-gim"
# and a success writes them all, with the mode a new file gets
"$BIN/sgi-encode" "$T/blob.pfm" -o "$T/o/b.sgi" --bytes 1500 --write-png "$T/o/b.png" >/dev/null 2>&1
[ -s "$T/o/b.sgi" ] && [ -s "$T/o/b.png" ] && ok || bad "a good encode writes its outputs"
[ "$(stat -c %a "$T/o/b.sgi")" = "$(umask 022; touch "$T/m"; stat -c %a "$T/m")" ] && ok ||
    bad "the output's mode is $(stat -c %a "$T/o/b.sgi")"
echo b.sgi >>"$T/keep"; echo b.png >>"$T/keep"
nothing_left "a good encode leaves no temporary file"

# a path that cannot be written: said at once, before any work
refuses "output in a missing folder" "does not exist" "$BIN/sgi-encode" "$T/blob.pfm" -o "$T/nowhere/x.sgi"
[ -s "$T/out" ] && bad "the refused encode printed a result" || ok
refuses "--write-png in a missing folder" "does not exist" "$BIN/sgi-encode" "$T/blob.pfm" -o "$T/x.sgi" \
    --write-png "$T/nowhere/x.png"
mkdir "$T/d.ply"
refuses "output is a folder" "is a directory" "$BIN/sgi-decode" "$T/blob.sgi" -o "$T/d.ply"
refuses "decode into a missing folder" "does not exist" "$BIN/sgi-decode" "$T/blob.sgi" -o "$T/nowhere/x.ply"

# budgets too small for a shape: refused with the smallest that works,
# which then works
refuses "43 bytes" "decodes this shape to a point" "$BIN/sgi-encode" "$T/blob.pfm" -o "$T/x.sgi" --bytes 43
need=$(sed -n 's/.*the smallest budget that keeps half its extent along every axis is \([0-9]*\) bytes.*/\1/p' "$T/err")
[ -n "$need" ] && [ "$need" -gt 43 ] && [ "$need" -lt 200 ] && ok || bad "smallest budget '$need'"
"$BIN/sgi-encode" "$T/blob.pfm" -o "$T/x.sgi" --bytes "$need" >/dev/null 2>&1 && ok || bad "the budget named ($need) works"
"$BIN/sgi-encode" "$T/blob.pfm" -o "$T/x.sgi" --bytes $((need - 1)) >/dev/null 2>&1 && bad "one byte less ($((need - 1))) works" || ok
refuses "below the header" "below the" "$BIN/sgi-encode" "$T/blob.pfm" -o "$T/x.sgi" --bytes 20

# the largest budget the tool takes costs no more than one the shape fills:
# the same file, within the cap
"$BIN/sgi-shape" blob -n 257 -o "$T/blob257.pfm" >/dev/null
"$BIN/sgi-encode" "$T/blob257.pfm" -o "$T/whole.sgi" --bytes 200000 >/dev/null 2>&1
capped "$BIN/sgi-encode" "$T/blob257.pfm" -o "$T/max.sgi" --bytes 1073741824 >"$T/out" 2>"$T/err"
[ $? -eq 0 ] && cmp -s "$T/whole.sgi" "$T/max.sgi" && ok || { bad "--bytes 1073741824 within 100 MB and 60 s"; cat "$T/err"; }

# option values: a bad number is a usage error (2) everywhere
for opt in "--size abc" "--size 100" "--levels x" "--bytes lots"; do
    # shellcheck disable=SC2086
    "$BIN/sgi-encode" "$T/blob.pfm" -o "$T/x.sgi" $opt >/dev/null 2>&1
    got=$?
    [ "$got" -eq 2 ] && ok || bad "sgi-encode $opt: exit $got, want 2"
done

echo "robust: $pass passed, $fail failed"
[ "$fail" -eq 0 ] || exit 1
[ "$pass" -eq "$PLANNED" ] || { echo "robust: $pass checks ran, $PLANNED planned"; exit 1; }
