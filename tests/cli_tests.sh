#!/bin/sh
# cli_tests.sh - the command-line tools: help, exit codes, clear errors,
# never overwriting an input.  BIN is the tools folder.
set -u
BIN=${BIN:-build/bin}
MESHES=${MESHES:-meshes}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
# every check below, counted: a check that is skipped fails the suite too.
# Under the sanitizers (SANITIZED=1, make sanitize) two encodes that check
# what the encoder chooses, whose code the other mesh encodes run as well,
# are left to the default tree: they cost a minute there.
PLANNED=$([ -n "${SANITIZED:-}" ] && echo 232 || echo 250)
chooses() { [ -z "${SANITIZED:-}" ]; }
pass=0
fail=0

# expect CODE DESCRIPTION CMD... : run, check the exit status
expect() {
    want=$1; what=$2; shift 2
    timeout 300 "$@" >"$T/out" 2>"$T/err"  # nothing here may hang the suite
    got=$?
    if [ "$got" -eq "$want" ]; then pass=$((pass + 1)); else
        fail=$((fail + 1)); echo "FAIL: $what: exit $got, want $want"; cat "$T/err"; fi
}
# lacks PATTERN DESCRIPTION: the last command's stderr+stdout does not match
lacks() {
    if grep -qi -- "$1" "$T/err" "$T/out"; then fail=$((fail + 1)); echo "FAIL: $2: '$1' in:"
        cat "$T/err"; else pass=$((pass + 1)); fi
}

# says PATTERN DESCRIPTION: the last command's stderr+stdout matches
says() {
    if grep -qi -- "$1" "$T/err" "$T/out"; then pass=$((pass + 1)); else
        fail=$((fail + 1)); echo "FAIL: $2: no '$1' in:"; cat "$T/err"; fi
}

for t in sgi-encode sgi-decode sgi-info sgi-shape sgi-creature sgi-compare sgi-metric sgi-decimate \
    sgi-render sgi-view sgi-flash sgi-usb-emu; do
    expect 0 "$t --help" "$BIN/$t" --help
    says usage "$t --help prints usage"
    # sgi-usb-emu passes on its command's status; its own errors are 125
    expect "$([ $t = sgi-usb-emu ] && echo 125 || echo 2)" "$t without arguments" "$BIN/$t"
    says usage "$t without arguments prints usage"
done

expect 0 "make a creature" "$BIN/sgi-creature" --seed 3 --resolution 48 --vertices 600 -o "$T/cr.off"
says "600 vertices" "the creature simplified to the vertices asked"
# a shape the sphere fits badly is parametrized a third way too, from 3000
# bytes up; a sphere is not, nor is a smaller file
expect 0 "encode a creature" "$BIN/sgi-encode" "$T/cr.off" -o "$T/cr.sgi" --bytes 3000 --size 65 \
    --reproject 0 --search off
says "fits this shape badly" "the limb parametrization tried on a limbed shape"
says "--barrier 0.001 --density 0 --normals 0.25: [0-9]" "the limb parametrization coded and measured"
expect 0 "encode a creature, the sphere not turned" "$BIN/sgi-encode" "$T/cr.off" -o "$T/cr.sgi" --bytes 3000 \
    --size 65 --reproject 0 --search off --orient off
says "fits this shape badly" "the fit measured on the sphere when it is not turned"
expect 0 "encode a creature in 2000 bytes" "$BIN/sgi-encode" "$T/cr.off" -o "$T/cr.sgi" --bytes 2000 \
    --size 65 --reproject 0 --search off
lacks "fits this shape badly" "no limb parametrization under 3000 bytes"
expect 0 "encode a sphere" "$BIN/sgi-encode" "$MESHES/sphere.off" -o "$T/sph.sgi" --bytes 3000 --size 65 \
    --reproject 0 --search off
lacks "fits this shape badly" "no limb parametrization for a sphere"
expect 2 "creature resolution too coarse" "$BIN/sgi-creature" --resolution 31 -o "$T/x.off"
says "32 to 400" "the creature's resolution range named"
expect 2 "creature vertices too few" "$BIN/sgi-creature" --vertices 5 -o "$T/x.off"
expect 2 "creature of unknown format" "$BIN/sgi-creature" --resolution 32 -o "$T/x.xyz"
says "unknown mesh format" "the creature's output format named"

expect 0 "make a shape" "$BIN/sgi-shape" blob -n 129 -o "$T/blob.pfm"
expect 2 "unknown shape" "$BIN/sgi-shape" torus -o "$T/x.pfm"
says "unknown shape" "unknown shape named"
expect 0 "encode" "$BIN/sgi-encode" "$T/blob.pfm" -o "$T/blob.sgi" --bytes 2500
size=$(wc -c <"$T/blob.sgi")
if [ "$size" -le 2500 ] && [ "$size" -ge 2475 ]; then pass=$((pass + 1)); else
    fail=$((fail + 1)); echo "FAIL: --bytes 2500 gave $size bytes"; fi
expect 2 "encode onto its input" "$BIN/sgi-encode" "$T/blob.pfm" -o "$T/blob.pfm"
says "refusing to overwrite" "input kept"
expect 0 "input intact after refusal" "$BIN/sgi-encode" "$T/blob.pfm" -o "$T/again.sgi"
expect 2 "bad --bytes" "$BIN/sgi-encode" "$T/blob.pfm" -o "$T/x.sgi" --bytes lots
expect 1 "too many levels" "$BIN/sgi-encode" "$T/blob.pfm" -o "$T/x.sgi" --levels 9
says "levels" "levels message"
expect 2 "too many layers" "$BIN/sgi-encode" "$T/blob.pfm" -o "$T/x.sgi" --layers 33
says "from 1 to 32" "layer range named"
expect 0 "one layer, no search" "$BIN/sgi-encode" "$T/blob.pfm" -o "$T/one.sgi" --layers 1 --search off -v
says "open-loop frames" "the stream kept, named"
expect 0 "info of a one-layer stream" "$BIN/sgi-info" "$T/one.sgi"
says ", 1 layers," "one layer in the header"
expect 0 "info of the default stream" "$BIN/sgi-info" "$T/blob.sgi"
says "^layer 3 " "the default 2500-byte stream has layers at 800, 1000, 1250, 1562, 1953 B"
expect 2 "bad --search" "$BIN/sgi-encode" "$T/blob.pfm" -o "$T/x.sgi" --search maybe
# the default thresholds at the file's cut; off codes every coefficient
expect 0 "no thresholding" "$BIN/sgi-encode" "$T/blob.pfm" -o "$T/plain.sgi" --bytes 2500 --rd-threshold off
if cmp -s "$T/blob.sgi" "$T/plain.sgi"; then
    fail=$((fail + 1)); echo "FAIL: --rd-threshold off gives the default's stream"; else pass=$((pass + 1)); fi
expect 2 "bad --rd-threshold" "$BIN/sgi-encode" "$T/blob.pfm" -o "$T/x.sgi" --rd-threshold maybe
expect 0 "Butterfly wavelets" "$BIN/sgi-encode" "$T/blob.pfm" -o "$T/bfly.sgi" --bytes 2500 --wavelet butterfly -v
says "kept butterfly wavelets" "the wavelet kept, named"
expect 0 "info of a Butterfly stream" "$BIN/sgi-info" "$T/bfly.sgi"
says "wavelet butterfly-octahedron" "the stream's wavelet"
expect 0 "decode a Butterfly stream's level 2" "$BIN/sgi-decode" "$T/bfly.sgi" -o "$T/b2.pfm" --level 2
says "17x17" "its level 2 of 129 is 17x17"
expect 0 "both wavelets" "$BIN/sgi-encode" "$T/blob.pfm" -o "$T/auto.sgi" --bytes 2500 --wavelet auto -v
says "kept .* wavelets, .* estimated surface PSNR" "the one kept, with its estimate"
expect 2 "bad --wavelet" "$BIN/sgi-encode" "$T/blob.pfm" -o "$T/x.sgi" --wavelet haar
says "cdf97, butterfly or auto" "the wavelets named"
expect 1 "missing input" "$BIN/sgi-encode" "$T/none.pfm" -o "$T/x.sgi"
says "no such file" "missing input message"

for ext in ply obj off pfm; do
    expect 0 "decode to .$ext" "$BIN/sgi-decode" "$T/blob.sgi" -o "$T/out.$ext"
done
expect 0 "decode a prefix" "$BIN/sgi-decode" "$T/blob.sgi" -o "$T/pre.pfm" --bytes 1200
says "cut short" "prefix reported"
expect 0 "decode a coarse level" "$BIN/sgi-decode" "$T/blob.sgi" -o "$T/l2.pfm" --level 2
says "17x17" "level 2 of 129 with 5 levels is 17x17"
expect 1 "level beyond the stream" "$BIN/sgi-decode" "$T/blob.sgi" -o "$T/l9.pfm" --level 9
says "levels 0..5" "level range named"
expect 2 "unknown output format" "$BIN/sgi-decode" "$T/blob.sgi" -o "$T/out.stl"
expect 2 "decode onto its input" "$BIN/sgi-decode" "$T/blob.sgi" -o "$T/blob.sgi"
expect 0 "compare" "$BIN/sgi-compare" "$T/blob.pfm" "$T/out.pfm" --sgi "$T/blob.sgi"
says "psnr" "psnr printed"
says "^bytes $(wc -c <"$T/blob.sgi")  grid" "--sgi: the stream's size printed"

expect 0 "info on a good stream" "$BIN/sgi-info" "$T/blob.sgi"
says "crc32 .* ok" "crc ok"
head -c 1000 "$T/blob.sgi" >"$T/cut.sgi"
expect 1 "info on a truncated stream" "$BIN/sgi-info" "$T/cut.sgi"
says "truncated" "truncation named"
# flip one payload byte
cp "$T/blob.sgi" "$T/bad.sgi"
printf '\377' | dd of="$T/bad.sgi" bs=1 seek=200 conv=notrunc 2>/dev/null
expect 1 "decode a corrupt stream" "$BIN/sgi-decode" "$T/bad.sgi" -o "$T/bad.ply"
says "crc" "corruption named"
if [ ! -e "$T/bad.ply" ]; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: wrote output of a corrupt stream"; fi
expect 1 "info on a corrupt stream" "$BIN/sgi-info" "$T/bad.sgi"
printf 'hello' >"$T/txt.sgi"
expect 1 "not a stream" "$BIN/sgi-decode" "$T/txt.sgi" -o "$T/x.ply"
says "not an sgi stream" "bad magic named"

# meshes (the CGAL test meshes; MESHES points at them)
expect 0 "encode a mesh" "$BIN/sgi-encode" "$MESHES/cow.off" -o "$T/cow.sgi" --size 65 --bytes 1100 \
    --rotations 3 --write-gim "$T/cow.pfm" --write-sphere "$T/cow-sphere.off" --write-png "$T/cow.png" -v
says "parametrization" "progress of the long stages"
# the spherical parametrization, as turned for the grid: every vertex on the unit sphere
awk 'NR == 2 {nv = $1} NR > 2 && NR <= nv + 2 {r = sqrt($1 * $1 + $2 * $2 + $3 * $3); if (r < 1 - 1e-5 || r > 1 + 1e-5) bad++}
     END {exit !(nv > 0 && !bad)}' "$T/cow-sphere.off" && pass=$((pass + 1)) ||
    { fail=$((fail + 1)); echo "FAIL: --write-sphere: a vertex off the unit sphere"; }
says "stretch efficiency" "-v reports the parametrization"
# two parametrizations under their best rotations, each stream measured
# against the mesh, the closest kept; each named by the options that ask for
# it, their normals (0.1 and 0.08 from 3000 bytes up) 2.83 times as long at
# this budget
P1='--barrier 5e-06 --density 0.667 --normals 0.283'
P2='--barrier 0.0002 --density 0 --normals 0.226'
# (each rotation's stream, then its reprojection passes from its two
# starts: "a -> b -> c, from the half -> d -> e (pass k [from the half]
# kept)", a rotation's figure being its kept pass's)
R='[0-9.]*\( -> [0-9.]*\)*\(, from the half\( -> [0-9.]*\)*\)\? (pass [0-9]\( from the half\)\? kept)'
says "$P1: $R\( / $R\)* dB; $P2: $R\( / $R\)* dB (by rotation, then by reprojection pass, measured against the mesh); kept" \
    "both parametrizations measured under each rotation, and each pass"
line=$(grep 'measured against the mesh' "$T/err")
kept=$(echo "$line" | sed 's/.*; kept \([^,]*\), rotation \([0-9]\)$/\1 \2/')
# the kept candidate's figure is the largest printed (two may tie at two
# decimals, the encoder comparing them unrounded)
closest=$(echo "$line" | sed 's/^sgi-encode: \(.*\) dB (by rotation.*/\1/' | tr ';' '\n' |
    awk -F: -v kept="$kept" '{w = $1; gsub(/^ +| +$/, "", w); n = split($2, p, "/"); for (i = 1; i <= n; i++) {
        m = split(p[i], q, " -> "); sub(/ .*/, "", q[m]); x = 0
        for (j = 1; j <= m; j++) { v = q[j]; sub(/ .*/, "", v); if (v + 0 > x) x = v + 0 }
        if (x > b) b = x
        if (w " " i == kept) kx = x }} END {print (kx != "" && kx == b) ? "yes" : "no " b}')
# Each rotation keeps its best pass, and passes go on only while they gain:
# of the figures a rotation prints (one line each, to two decimals), the
# kept one is the largest, and in each start's list none before the last is
# below one before it (the half start's list begins at its first pass,
# which may measure below the image as given).
passes_ok() {
    echo "$1" | sed 's/^sgi-encode: \(.*\) dB (by rotation.*/\1/' | tr ';/' '\n\n' |
        sed 's/^[^:]*://' | grep '[0-9]' >"$T/passes"
    awk 'function gains(l,   n, v, i, m) { n = split(l, v, / -> /); m = v[1]
            for (i = 2; i <= n; i++) { if (v[i] + 0 < m + 0 && i < n) return 0; if (v[i] + 0 > m + 0) m = v[i] }
            return 1 }
        function top(l,   n, v, i, m) { n = split(l, v, / -> /); m = v[1]
            for (i = 2; i <= n; i++) if (v[i] + 0 > m + 0) m = v[i]
            return m + 0 }
        { half = $0 ~ /from the half kept/; k = $0; sub(/.*\(pass /, "", k); sub(/ .*/, "", k)
          l = $0; sub(/ *\(pass.*/, "", l); sub(/^ +/, "", l); w = l; h = ""; i = index(l, ", from the half -> ")
          if (i) { w = substr(l, 1, i - 1); h = substr(l, i + 19) }
          split(w, wv, / -> /); split(h, hv, / -> /); kept = half ? hv[k] + 0 : wv[k + 1] + 0
          best = top(w); if (h != "" && top(h) > best) best = top(h)
          if (!gains(w) || (h != "" && !gains(h)) || kept != best || (half && h == "")) bad = 1 }
        END {exit bad || NR < 1}' "$T/passes"
}
if passes_ok "$line"; then pass=$((pass + 1)); else
    fail=$((fail + 1)); echo "FAIL: a pass kept that is not the best, or coded after one that lost: $line"; fi
# here the half start's first pass measures below the image as given, and
# its passes go on from it all the same
if echo "$line" | grep -q 'from the half -> [0-9.]* -> [0-9.]*'; then pass=$((pass + 1)); else
    fail=$((fail + 1)); echo "FAIL: the half start stopped after its first pass: $line"; fi
if [ "$closest" = yes ]; then pass=$((pass + 1)); else
    fail=$((fail + 1)); echo "FAIL: kept $kept, not the closest stream ($closest dB): $line"; fi
if echo "$line" | grep -q -- "--normals 0.283: $R / $R"; then pass=$((pass + 1)); else
    fail=$((fail + 1)); echo "FAIL: one rotation coded where three were asked: $line"; fi
# at this budget a rotation other than the first measures closest in some
# parametrization, so keeping each one's first would be caught above
later=$(echo "$line" | sed 's/^sgi-encode: \(.*\) dB (by rotation.*/\1/' | tr ';' '\n' |
    awk -F: '{n = split($2, p, "/"); b = 0; bi = 0; for (i = 1; i <= n; i++) {
        m = split(p[i], q, " -> "); x = 0
        for (j = 1; j <= m; j++) { v = q[j]; sub(/ .*/, "", v); if (v + 0 > x) x = v + 0 }
        if (x > b) { b = x; bi = i } }
        if (bi > 1) later = 1 } END {print later ? "yes" : "no"}')
if [ "$later" = yes ]; then pass=$((pass + 1)); else
    fail=$((fail + 1)); echo "FAIL: the first rotation is every parametrization's closest here, so keeping it would pass: $line"; fi
kp=${kept% *}
# the kept options fix the parametrization (its rotations still compared):
# the very stream kept above
if chooses; then
    # shellcheck disable=SC2086 # the options, word by word
    expect 0 "encode with the kept parametrization alone" "$BIN/sgi-encode" "$MESHES/cow.off" \
        -o "$T/cowk.sgi" --size 65 --bytes 1100 $kp --rotations 3
    if cmp -s "$T/cow.sgi" "$T/cowk.sgi"; then pass=$((pass + 1)); else
        fail=$((fail + 1)); echo "FAIL: $kp does not give the stream the search kept"; fi
    says "^sgi-encode: $kp: $R / $R.*kept $kp, rotation ${kept##* }" "--barrier compares its rotations alone"
fi
# and one rotation of one parametrization, without reprojection, is one
# candidate: nothing to measure (these on the cow cut to 800 vertices,
# which parametrizes in half the time)
# closer_by M A B WHAT: stream B.sgi decodes more than M dB closer to the
# 800-vertex cow than stream A.sgi (sgi-metric, 50,000 samples each way)
closer_by() {
    "$BIN/sgi-decode" "$2.sgi" -o "$2.ply" 2>/dev/null
    "$BIN/sgi-decode" "$3.sgi" -o "$3.ply" 2>/dev/null
    p0=$("$BIN/sgi-metric" "$T/cow800.ply" "$2.ply" --samples 50000 2>&1 | awk '{print $(NF-1)}')
    p1=$("$BIN/sgi-metric" "$T/cow800.ply" "$3.ply" --samples 50000 2>&1 | awk '{print $(NF-1)}')
    if awk -v a="$p0" -v b="$p1" -v m="$1" 'BEGIN {exit !(b > a + m)}'; then pass=$((pass + 1)); else
        fail=$((fail + 1)); echo "FAIL: $4: $p1 dB against $p0 dB without"; fi
}
expect 0 "a smaller cow" "$BIN/sgi-decimate" "$MESHES/cow.off" "$T/cow800.ply" --vertices 800
expect 0 "encode one candidate" "$BIN/sgi-encode" "$T/cow800.ply" -o "$T/cow1.sgi" \
    --size 129 --bytes 2000 --barrier 2e-4 --normals 0.1 --rotations 1 --reproject 0 \
    --write-gim "$T/cow129.pfm"
if grep -q 'measured against the mesh' "$T/err"; then
    fail=$((fail + 1)); echo "FAIL: --barrier --rotations 1 --reproject 0 still measured candidates"; else pass=$((pass + 1)); fi
# reprojection: the same candidate coded again from its decode; at this
# budget the first pass gains, so the stream is another one and closer to
# the mesh (sgi-metric, not the encoder's own measure: 58.09 -> 58.99 dB
# measured with these 50,000 samples; the normals as at 3000 bytes and up,
# where this budget's 0.184 measured 58.66 -> 59.16)
expect 0 "encode one candidate, reprojected" "$BIN/sgi-encode" "$T/cow800.ply" -o "$T/cow1r.sgi" \
    --size 129 --bytes 2000 --barrier 2e-4 --normals 0.1 --rotations 1 --reproject 1
says "^sgi-encode: --barrier 0.0002 --density 0.667 --normals 0.1: [0-9.]* -> [0-9.]*, from the half -> [0-9.]* (pass 1 kept) dB" "the pass measured and kept"
closer_by 0.5 "$T/cow1" "$T/cow1r" "reprojected"
# at 400 bytes some passes lose (the decode is too far off the mesh for its
# nearest points to be a better image): they must not be kept
expect 0 "encode with four passes" "$BIN/sgi-encode" "$T/cow800.ply" -o "$T/cow4.sgi" \
    --size 65 --bytes 400 --barrier 2e-4 --rotations 1 --reproject 4
line=$(grep 'measured against the mesh' "$T/err")
if passes_ok "$line" && echo "$line" | grep -q 'pass [0-3]\( from the half\)\? kept'; then pass=$((pass + 1)); else
    fail=$((fail + 1)); echo "FAIL: four passes, a losing one kept (or none lost): $line"; fi
# --barrier alone keeps the default normals, scaled for the budget as the
# defaults' are (--normals, above, is taken as given)
if echo "$line" | grep -q -- '--barrier 0.0002 --density 0.667 --normals 0.283:'; then pass=$((pass + 1)); else
    fail=$((fail + 1)); echo "FAIL: --barrier at 400 bytes without --normals, not the budget's 0.283: $line"; fi
# the half start: its first pass projects the decode of the stream's first
# half and measures below the whole start's, the pass after it above every
# pass of the whole start (63.67 -> 64.19 against 63.87 -> 63.99 here); it
# is then the closer start and goes on alone, and its third pass is kept.
# The whole start stops at the two passes both starts code, though its
# second still gained.
if chooses; then
    expect 0 "encode from the half start" "$BIN/sgi-encode" "$T/cow800.ply" -o "$T/cowh.sgi" \
        --size 257 --bytes 4000 --barrier 2e-4 --normals 0.1 --rotations 1
    line=$(grep 'measured against the mesh' "$T/err")
    if passes_ok "$line" && echo "$line" | grep -q 'pass 3 from the half kept'; then pass=$((pass + 1)); else
        fail=$((fail + 1)); echo "FAIL: the half start's third pass not kept: $line"; fi
    whole=$(echo "$line" | sed 's/^sgi-encode: [^:]*: \(.*\), from the half.*/\1/' |
        awk -F' -> ' '{print (NF == 3 && $3 + 0 > $2 + 0) ? "yes" : "no"}')
    if [ "$whole" = yes ]; then pass=$((pass + 1)); else
        fail=$((fail + 1)); echo "FAIL: the farther start not two passes, still gaining: $line"; fi
fi
# the cuts start: from 4800 bytes a third start's first passes project the
# stream's 1/8, 1/4 and 1/2 cuts (of 1200 bytes or more) along the surface,
# so a viewer's prefix of the stream is a good stream of its size too.  On
# the bunny at 257 x 257 and 6000 bytes (parametrized simplified to 12,000
# faces, for time) it is kept, and its 1500-byte cut measures 61.86 dB
# against 60.90 for the stream made without it (--cuts off), the whole
# streams 78.92 and 78.86 (50,000 samples each way).
if chooses; then
    bunny_cut() { # STREAM BYTES: that prefix's PSNR against the bunny
        "$BIN/sgi-decode" "$1" --bytes "$2" -o "$T/cut.ply" 2>/dev/null
        "$BIN/sgi-metric" "$MESHES/bunny00.off" "$T/cut.ply" --samples 50000 2>&1 | awk '{print $(NF-1)}'
    }
    expect 0 "encode without the cuts start" "$BIN/sgi-encode" "$MESHES/bunny00.off" -o "$T/bcoff.sgi" \
        --size 257 --bytes 6000 --rotations 1 --barrier 2e-4 --param-faces 12000 --cuts off
    lacks "from the cuts" "--cuts off codes no cuts start"
    expect 0 "encode with the cuts start" "$BIN/sgi-encode" "$MESHES/bunny00.off" -o "$T/bcon.sgi" \
        --size 257 --bytes 6000 --rotations 1 --barrier 2e-4 --param-faces 12000
    says "from the cuts\( -> [0-9.]*\)\{3,\} (pass [0-9] from the cuts kept)" \
        "the cuts start's two cuts and a whole pass or more coded, and its stream kept"
    c0=$(bunny_cut "$T/bcoff.sgi" 1500) c1=$(bunny_cut "$T/bcon.sgi" 1500)
    if awk -v a="$c0" -v b="$c1" 'BEGIN {exit !(b > a + 0.5)}'; then pass=$((pass + 1)); else
        fail=$((fail + 1)); echo "FAIL: the 1500-byte cut with the cuts start at $c1 dB, without $c0"; fi
    w0=$(bunny_cut "$T/bcoff.sgi" 6000) w1=$(bunny_cut "$T/bcon.sgi" 6000)
    if awk -v a="$w0" -v b="$w1" 'BEGIN {exit !(b > a - 0.3)}'; then pass=$((pass + 1)); else
        fail=$((fail + 1)); echo "FAIL: the whole stream with the cuts start at $w1 dB, without $w0"; fi
fi
# the parallel parametrizations' early choice: with --drop-margin 0 the one
# whose first coding measures lower codes no pass, and the other, left
# alone with both cores, codes the stream it codes when it is the only one
# asked for (its --barrier, --density and --normals, as -v names them)
if chooses; then
    expect 0 "encode, the farther parametrization dropped" "$BIN/sgi-encode" "$MESHES/bunny00.off" \
        -o "$T/drop.sgi" --size 257 --bytes 3000 --param-faces 12000 --drop-margin 0
    says "(no pass: too far under the closest first coding)" "the farther parametrization codes no pass"
    kept=$(sed -n 's/.*; kept \(--barrier [^,]*\), rotation 1$/\1/p' "$T/err")
    # shellcheck disable=SC2086 # the kept options, word by word
    expect 0 "encode with the kept parametrization alone" "$BIN/sgi-encode" "$MESHES/bunny00.off" \
        -o "$T/alone.sgi" --size 257 --bytes 3000 --param-faces 12000 $kept
    if [ -n "$kept" ] && cmp -s "$T/drop.sgi" "$T/alone.sgi"; then pass=$((pass + 1)); else
        fail=$((fail + 1)); echo "FAIL: the stream left alone ($kept) is not its stream alone"; fi
    expect 0 "encode, every parametrization going on" "$BIN/sgi-encode" "$MESHES/bunny00.off" \
        -o "$T/nodrop.sgi" --size 257 --bytes 3000 --param-faces 12000 --drop-margin 1000
    lacks "no pass:" "--drop-margin 1000 drops none"
fi
expect 2 "too many passes" "$BIN/sgi-encode" "$MESHES/cow.off" -o "$T/cow1.sgi" --reproject 5
says "reproject takes 0 to 4 passes" "pass count range named"
# an image is coded as it is by default; --reproject projects its decode
# onto the image's own surface, which brings the stream closer to the mesh
# the image samples (58.35 -> 58.91 dB with these 50,000 samples)
expect 0 "encode an image" "$BIN/sgi-encode" "$T/cow129.pfm" -o "$T/img.sgi" --bytes 2000
if grep -q 'own surface' "$T/err"; then
    fail=$((fail + 1)); echo "FAIL: an image reprojected by default"; else pass=$((pass + 1)); fi
expect 0 "encode an image, no passes" "$BIN/sgi-encode" "$T/cow129.pfm" -o "$T/img0.sgi" --bytes 2000 \
    --reproject 0
if cmp -s "$T/img.sgi" "$T/img0.sgi"; then pass=$((pass + 1)); else
    fail=$((fail + 1)); echo "FAIL: an image's default stream is not its --reproject 0 stream"; fi
expect 0 "encode an image, reprojected" "$BIN/sgi-encode" "$T/cow129.pfm" -o "$T/img1.sgi" --bytes 2000 \
    --reproject 1
says "^sgi-encode: measured against the image's own surface, by reprojection pass: [0-9.]* -> [0-9.]*, from the half -> [0-9.]* (pass 1 kept) dB" \
    "the image's pass measured and kept"
closer_by 0.3 "$T/img0" "$T/img1" "the image reprojected"
# --density 0 (the even-by-area map) and --normals (the stretch of the
# points and normals) each give a different image from the default's
expect 0 "encode with the even map" "$BIN/sgi-encode" "$T/cow800.ply" -o "$T/cowe.sgi" \
    --size 129 --bytes 2000 --barrier 2e-4 --normals 0.1 --rotations 1 --density 0 --reproject 0
if cmp -s "$T/cow1.sgi" "$T/cowe.sgi"; then
    fail=$((fail + 1)); echo "FAIL: --density 0 gives the default's stream"; else pass=$((pass + 1)); fi
expect 0 "encode with the points alone" "$BIN/sgi-encode" "$T/cow800.ply" -o "$T/cown.sgi" \
    --size 129 --bytes 2000 --barrier 2e-4 --rotations 1 --density 0 --normals 0 --reproject 0
if cmp -s "$T/cowe.sgi" "$T/cown.sgi"; then
    fail=$((fail + 1)); echo "FAIL: --normals 0 gives the normals' stream"; else pass=$((pass + 1)); fi
expect 2 "density out of range" "$BIN/sgi-encode" "$MESHES/cow.off" -o "$T/cowe.sgi" --density 3
says "density takes a number from 0 to 2" "density range named"
expect 2 "normals out of range" "$BIN/sgi-encode" "$MESHES/cow.off" -o "$T/cowe.sgi" --normals 2
says "normals takes a number from 0 to 1" "normals range named"
expect 2 "too many rotations" "$BIN/sgi-encode" "$MESHES/cow.off" -o "$T/cow1.sgi" --rotations 4
says "rotations takes a count from 1 to 3" "rotation count range named"
for f in cow.sgi cow.pfm cow-sphere.off cow.png; do
    if [ -s "$T/$f" ]; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $f not written"; fi
done
if head -c 8 "$T/cow.png" | od -An -c | grep -q 'P   N   G'; then pass=$((pass + 1)); else
    fail=$((fail + 1)); echo "FAIL: cow.png is not a PNG"; fi
expect 0 "metric between a mesh and a decoded stream" "$BIN/sgi-decode" "$T/cow.sgi" -o "$T/cow.ply"
expect 0 "metric" "$BIN/sgi-metric" "$MESHES/cow.off" "$T/cow.ply" --samples 20000 --json
says '"psnr"' "metric json"
# the error pictures: an n x n map of a geometry image, and its mesh rendered
expect 0 "error map" "$BIN/sgi-metric" "$MESHES/cow.off" "$T/cow.pfm" --samples 20000 \
    --error-map "$T/cow-map.png" --error-render "$T/cow-err.png" --view top
n=$(sed -n 2p "$T/cow.pfm" | awk "{print \$1}")
w=$(od -An -tu1 -j16 -N4 "$T/cow-map.png" | awk '{print $1 * 16777216 + $2 * 65536 + $3 * 256 + $4}')
if [ "$w" = "$n" ]; then pass=$((pass + 1)); else
    fail=$((fail + 1)); echo "FAIL: the error map is $w pixels wide, the image $n samples"; fi
if head -c 8 "$T/cow-err.png" | od -An -c | grep -q 'P   N   G'; then pass=$((pass + 1)); else
    fail=$((fail + 1)); echo "FAIL: --error-render wrote no PNG"; fi
expect 2 "error map of a mesh refused" "$BIN/sgi-metric" "$MESHES/cow.off" "$T/cow.ply" --error-map "$T/x.png"
says "must be a .pfm" "error map needs a geometry image"
expect 2 "error map onto an input" "$BIN/sgi-metric" "$MESHES/cow.off" "$T/cow.pfm" --error-map "$T/cow.pfm"
# a mesh against itself measures zero
expect 0 "metric of a mesh against itself" "$BIN/sgi-metric" "$T/cow.ply" "$T/cow.ply" --samples 5000 --json
says '"rms": 0,\|"rms": [0-9.]*e-1[0-9]' "zero distance to itself"
# the regular octahedron and its triangle filter, end to end
expect 0 "encode on the regular octahedron" "$BIN/sgi-encode" "$MESHES/cow.off" -o "$T/octa.sgi" \
    --size 65 --bytes 3000 --domain octa --barrier 2e-4 --reproject 0
expect 0 "decode it" "$BIN/sgi-decode" "$T/octa.sgi" -o "$T/octa.ply"
p=$("$BIN/sgi-metric" "$MESHES/cow.off" "$T/octa.ply" --samples 20000 2>&1 | awk '{print $(NF-1)}')
if awk -v p="$p" 'BEGIN {exit !(p > 58)}'; then pass=$((pass + 1)); else  # measured 58.67 dB
    fail=$((fail + 1)); echo "FAIL: cow on the regular octahedron at 3000 bytes: psnr '$p'"; fi
# a mesh past --param-faces is parametrized and remeshed simplified, and
# its passes and measures are made on the whole mesh: the sphere written is
# the simplified mesh's, and the file comes as close as the whole mesh's
pfopts="--size 65 --bytes 3000 --barrier 2e-4 --reproject 1 --search off"
expect 0 "encode simplified for the parametrization" "$BIN/sgi-encode" "$MESHES/cow.off" -o "$T/pf.sgi" \
    $pfopts --param-faces 2000 --write-sphere "$T/pf-sphere.off" -v
says "simplified to [0-9]* faces (.*), measured against all 5804" "the simplification said"
awk 'NR == 2 {exit !($2 > 1000 && $2 <= 2000)}' "$T/pf-sphere.off" && pass=$((pass + 1)) ||
    { fail=$((fail + 1)); echo "FAIL: --param-faces 2000: the sphere written is not the simplified mesh's"; }
expect 0 "decode it" "$BIN/sgi-decode" "$T/pf.sgi" -o "$T/pf.ply"
expect 0 "encode the whole mesh" "$BIN/sgi-encode" "$MESHES/cow.off" -o "$T/pw.sgi" $pfopts --param-faces 0
expect 0 "decode it" "$BIN/sgi-decode" "$T/pw.sgi" -o "$T/pw.ply"
p=$("$BIN/sgi-metric" "$MESHES/cow.off" "$T/pf.ply" --samples 20000 2>&1 | awk '{print $(NF-1)}')
q=$("$BIN/sgi-metric" "$MESHES/cow.off" "$T/pw.ply" --samples 20000 2>&1 | awk '{print $(NF-1)}')
if awk -v p="$p" -v q="$q" 'BEGIN {exit !(p > q - 1.7)}'; then pass=$((pass + 1)); else  # 58.27 against 59.56; projected onto the simplified mesh 57.33
    fail=$((fail + 1)); echo "FAIL: parametrized simplified: $p dB against $q whole"; fi
expect 2 "--param-faces not a count" "$BIN/sgi-encode" "$MESHES/cow.off" -o "$T/x.sgi" --param-faces many
says "face count" "the option's range said"
expect 0 "render" "$BIN/sgi-render" "$T/cow.ply" "$T/cow-view.png" --size 64 --view side
if head -c 8 "$T/cow-view.png" | od -An -c | grep -q 'P   N   G'; then pass=$((pass + 1)); else
    fail=$((fail + 1)); echo "FAIL: sgi-render wrote no PNG"; fi
expect 0 "decimate" "$BIN/sgi-decimate" "$MESHES/cow.off" "$T/cow-small.ply" --vertices 500
expect 0 "the decimated mesh is a valid input" "$BIN/sgi-encode" "$T/cow-small.ply" -o "$T/cs.sgi" --size 65 --bytes 800
expect 2 "decimate onto its input" "$BIN/sgi-decimate" "$T/cow-small.ply" "$T/cow-small.ply"
expect 1 "genus 3 refused" "$BIN/sgi-encode" "$MESHES/elephant.off" -o "$T/e.sgi"
says "genus 3" "genus named"
# holes and parts: closed for the parametrization, kept in the stream
expect 0 "a mesh with 3 holes encodes" "$BIN/sgi-encode" "$MESHES/head.off" -o "$T/h.sgi" --bytes 3000 \
    --size 129 --reproject 0 --search off
says "1 part, 3 holes" "the holes named"
expect 0 "its stream described" "$BIN/sgi-info" "$T/h.sgi"
says "hole mask *129x129 samples" "the mask described"
expect 0 "decode the holed stream" "$BIN/sgi-decode" "$T/h.sgi" -o "$T/h.ply"
expect 0 "the decoded mesh described" "$BIN/sgi-info" "$T/h.ply"
says "holes *3 boundary loops" "the decode has the input's 3 holes"
expect 0 "a mesh of 3 parts encodes" "$BIN/sgi-encode" "$MESHES/blobby_3cc.off" -o "$T/b.sgi" --bytes 3000 \
    --size 65 --reproject 0 --search off
says "3 parts, 4 holes" "the parts and holes named"
expect 0 "decode the parts" "$BIN/sgi-decode" "$T/b.sgi" -o "$T/b.ply"
expect 0 "the decoded parts described" "$BIN/sgi-info" "$T/b.ply"
says "^parts *3$" "the decode has the input's 3 parts"
says "holes *4 boundary loops" "and its 4 holes"
expect 1 "parts to one image refused" "$BIN/sgi-decode" "$T/b.sgi" -o "$T/b.pfm"
says "not one .pfm" "why: several parts"
expect 0 "a cut file of parts decodes" "$BIN/sgi-decode" "$T/b.sgi" -o "$T/b2.ply" --bytes 1200
says "the parts it holds" "what a cut file of parts gives"
# two parts coded again at equal rate-distortion slope, and the file of
# less estimated error kept
expect 0 "two parts split at equal slope" "$BIN/sgi-encode" "$MESHES/mask_cone.off" -o "$T/mc.sgi" \
    --bytes 3000 --size 65 --reproject 0 --search off
says "the parts again, at equal rate-distortion slope" "the parts coded again at equal slope"
if sed -n 's/.*estimated error: by area \([^,]*\), at equal slope \([^:]*\): \(.*\) kept$/\1 \2 \3/p' "$T/err" |
    awk '{ exit !(NF >= 3 && (($1 + 0 <= $2 + 0) == ($3 == "by"))) }'; then pass=$((pass + 1)); else
    fail=$((fail + 1)); echo "FAIL: the split of less estimated error kept:"; cat "$T/err"; fi
expect 0 "a mesh sgi takes, described" "$BIN/sgi-info" "$MESHES/head.off"
says "takes it" "taken"
expect 1 "a mesh sgi refuses, described" "$BIN/sgi-info" "$MESHES/elephant.off"
says "refuses it: the mesh has genus 3" "refused, and why"
expect 1 "more parts than the budget holds" "$BIN/sgi-encode" "$MESHES/boeing.off" -o "$T/x.sgi" --bytes 3000
says "122 parts need at least" "the least budget named"
expect 1 "a shape with holes under its floor" "$BIN/sgi-encode" "$MESHES/head.off" -o "$T/x.sgi" --bytes 100
says "a shape with holes needs at least 112 bytes" "its floor named"
# a damaged byte in the second part is caught there
len0=$("$BIN/sgi-info" "$T/b.sgi" | sed -n 's/^part *1 of 3, bytes 0\.\.\([0-9]*\)$/\1/p')
# a cut inside the second part's header gives the first part
expect 0 "a cut inside a part's header decodes" "$BIN/sgi-decode" "$T/b.sgi" -o "$T/b3.ply" --bytes $((len0 + 10))
says "1 of 3 parts" "the part before the cut"
cp "$T/b.sgi" "$T/bad.sgi"
printf '\377' | dd of="$T/bad.sgi" bs=1 seek=$((len0 + 60)) conv=notrunc 2>/dev/null
expect 1 "a damaged part found" "$BIN/sgi-info" "$T/bad.sgi"
says "CRC-32 mismatch in a part" "the damage named"
expect 2 "bad domain" "$BIN/sgi-encode" "$MESHES/cow.off" -o "$T/x.sgi" --domain cube
expect 2 "bad size" "$BIN/sgi-encode" "$MESHES/cow.off" -o "$T/x.sgi" --size 100
says "65, 129, 257, 513 or 1025" "size rule named"

echo "cli: $pass passed, $fail failed"
[ "$fail" -eq 0 ] || exit 1
[ "$pass" -eq "$PLANNED" ] || { echo "cli: $pass checks ran, $PLANNED planned"; exit 1; }
