#!/bin/sh
# make_corpus.sh BIN - rebuild the decoder's seed corpus (tests/fuzz/corpus)
# from the analytic shapes: every shape at 17, 33 and 65 samples and three
# budgets, the Butterfly wavelets on three shapes, a 257 x 257 blob, a
# prefix, a stream with bytes after its end, and two of version 4 (holes,
# parts) from meshes.
# Run it when the format changes, then `sh tests/pinned_tests.sh BIN --update`.
set -eu
BIN=${1:-build/bin}
C=tests/fuzz/corpus
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
rm -f "$C"/*.sgi
for shape in sphere ellipsoid blob superquadric; do
    for spec in "17 2" "33 3" "65 3"; do
        set -- $spec
        "$BIN/sgi-shape" $shape -n "$1" -o "$T/s.pfm"
        for bytes in 60 300 1500; do
            "$BIN/sgi-encode" "$T/s.pfm" -o "$C/$shape-$1-$bytes.sgi" --bytes $bytes --levels "$2" >/dev/null 2>&1
        done
    done
done
# the Butterfly wavelets (wavelet 2): three shapes, two sizes, two budgets
for shape in sphere blob superquadric; do
    for spec in "17 2" "65 4"; do
        set -- $spec
        "$BIN/sgi-shape" $shape -n "$1" -o "$T/s.pfm"
        for bytes in 300 1500; do
            "$BIN/sgi-encode" "$T/s.pfm" -o "$C/bfly-$shape-$1-$bytes.sgi" --bytes $bytes --levels "$2" \
                --wavelet butterfly >/dev/null 2>&1
        done
    done
done
"$BIN/sgi-shape" blob -n 257 -o "$T/s.pfm"
"$BIN/sgi-encode" "$T/s.pfm" -o "$C/blob-257-2000.sgi" --bytes 2000 >/dev/null 2>&1
head -c 100 "$C/blob-65-1500.sgi" >"$C/blob-prefix.sgi"
# a cut one byte into the second layer's table
at=$("$BIN/sgi-info" "$C/blob-65-1500.sgi" | sed -n 's/^layer 1 *bytes \([0-9]*\)\..*/\1/p')
head -c $((at + 1)) "$C/blob-65-1500.sgi" >"$C/blob-cut-in-table.sgi"
# version 4: a part with holes (a mask), and three parts, two with holes
M=${MESHES:-meshes}
"$BIN/sgi-encode" "$M/head.off" -o "$C/holes-head-65-600.sgi" --bytes 600 --size 65 --reproject 0 \
    --search off >/dev/null 2>&1
"$BIN/sgi-encode" "$M/blobby_3cc.off" -o "$C/parts-blobby-65-900.sgi" --bytes 900 --size 65 \
    --reproject 0 --search off >/dev/null 2>&1
# a whole stream, then bytes (the last one odd: the harness reseals it)
{ cat "$C/blob-17-300.sgi"; printf '\001\002\003'; } >"$C/regress-trailing-after-complete.sgi"
echo "corpus: $(ls "$C" | wc -l) streams in $C"
