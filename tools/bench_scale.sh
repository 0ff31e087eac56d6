#!/bin/sh
# bench_scale.sh BIN MESHES - `make bench-scale`: the encoder's time and
# peak memory against the size of its input, at 3,000 bytes (BENCHMARKS.md,
# "Encoder speed and scale").  The inputs are bunny00 and its 1:4 midpoint
# subdivisions with a scanner's noise (tools/subdivide.awk): 300K faces,
# 1.2M, and 2.4M (the 1.2M mesh simplified to half, then subdivided), made
# once into build/bench/scale.
set -eu
BIN=${1:-build/bin}
MESHES=${2:-meshes}
D=build/bench/scale
mkdir -p "$D"
here=$(dirname "$0")
make_input() { # NAME FROM SEED: FROM subdivided into NAME.off
    [ -s "$D/$1.off" ] || awk -v SEED="$3" -f "$here/subdivide.awk" "$2" >"$D/$1.off"
}
echo "making the inputs in $D (once)..." >&2
make_input b300k "$MESHES/bunny00.off" 1
make_input b1200k "$D/b300k.off" 2
[ -s "$D/b600k.off" ] || "$BIN/sgi-decimate" "$D/b1200k.off" "$D/b600k.off" --vertices 301600 >/dev/null
make_input b2400k "$D/b600k.off" 3
echo "| input | faces | wall time (s) | peak memory (MB) | PSNR (dB) |"
echo "|---|---|---|---|---|"
for m in bunny00 b300k b1200k b2400k; do
    f=$D/$m.off
    [ "$m" = bunny00 ] && f=$MESHES/bunny00.off
    echo "encoding $m..." >&2
    /usr/bin/time -f "%e %M" -o "$D/time" "$BIN/sgi-encode" "$f" -o "$D/$m.sgi" --bytes 3000 2>/dev/null >/dev/null
    "$BIN/sgi-decode" "$D/$m.sgi" -o "$D/$m.ply" >/dev/null 2>&1
    p=$("$BIN/sgi-metric" "$f" "$D/$m.ply" --json | sed 's/.*"psnr": *\([0-9.]*\).*/\1/')
    faces=$(awk 'NR > 1 && !/^#/ && NF {print $2; exit}' "$f")
    read -r t kb <"$D/time"
    echo "| $m | $faces | $t | $((kb / 1024)) | $p |"
done
echo
echo "(\`sh tools/bench_scale.sh $BIN $MESHES\`, one encode at a time: \`/usr/bin/time -f \"%e %M\" sgi-encode IN -o S --bytes 3000\`, PSNR by sgi-metric at 1,000,000 samples each way)"
