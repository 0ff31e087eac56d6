#!/bin/sh
# bench_prefix.sh BIN MESHES MESH... - `make bench-prefix`: what a viewer
# shows as a stream arrives (BENCHMARKS.md, "Prefixes of a stream from a
# mesh").  Each mesh's 12,000-byte stream cut at 1,500, 3,000 and 6,000
# bytes against a file encoded at that size, then the whole stream against
# one encoded with --cuts off (the passes serving its own length alone).
# Prints markdown; the files are kept in build/bench/prefix.
set -eu
BIN=${1:-build/bin}
MESHES=${2:-meshes}
shift 2
D=build/bench/prefix
mkdir -p "$D"
CUTS="1500 3000 6000"
psnr() { # MESH PLY: the PSNR of PLY against the mesh, 300,000 samples each way
    "$BIN/sgi-metric" "$MESHES/$1.off" "$2" --samples 300000 --json | sed 's/.*"psnr": *\([0-9.]*\).*/\1/'
}
encode() { # MESH BYTES OUT [OPTION...]
    m=$1 b=$2 o=$3
    shift 3
    "$BIN/sgi-encode" "$MESHES/$m.off" -o "$o" --bytes "$b" "$@" >/dev/null 2>&1
}
echo "| mesh | cut - file at 1500 / 3000 / 6000 B (dB) | 12000 B: --cuts off -> on (dB) |"
echo "|---|---|---|"
for m in "$@"; do
    echo "encoding $m..." >&2
    encode "$m" 12000 "$D/$m-12000.sgi"
    encode "$m" 12000 "$D/$m-12000-off.sgi" --cuts off
    gaps=""
    for b in $CUTS; do
        encode "$m" "$b" "$D/$m-$b.sgi"
        "$BIN/sgi-decode" "$D/$m-$b.sgi" -o "$D/f.ply" >/dev/null 2>&1
        "$BIN/sgi-decode" "$D/$m-12000.sgi" --bytes "$b" -o "$D/c.ply" >/dev/null 2>&1
        g=$(awk -v c="$(psnr "$m" "$D/c.ply")" -v f="$(psnr "$m" "$D/f.ply")" 'BEGIN {printf "%+.2f", c - f}')
        gaps="${gaps:+$gaps / }$g"
    done
    "$BIN/sgi-decode" "$D/$m-12000-off.sgi" -o "$D/f.ply" >/dev/null 2>&1
    "$BIN/sgi-decode" "$D/$m-12000.sgi" -o "$D/c.ply" >/dev/null 2>&1
    echo "| $m | $gaps | $(psnr "$m" "$D/f.ply") -> $(psnr "$m" "$D/c.ply") |"
done
echo
echo "(\`sh tools/bench_prefix.sh $BIN $MESHES $*\`: \`sgi-encode MESH.off -o S --bytes B\`, \`sgi-decode S --bytes B\`, \`sgi-metric MESH.off P.ply --samples 300000\`)"
