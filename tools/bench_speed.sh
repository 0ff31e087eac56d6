#!/bin/sh
# bench_speed.sh BIN [BASE] - the decoder's speed on this machine against the
# decoder of git revision BASE, in the same run (part of `make bench`).
#
# The machine is shared and its speed drifts, so a time alone says little:
# BASE's bench_decode is built in a scratch copy of that revision, and the
# two are run in turn, three rounds of 30 decodes each, on the same streams
# (each bench_decode encodes its own; where BASE reads this tree's format
# version, the two decoders' outputs on this tree's stream are compared).  The
# table gives the best time of each over all rounds, and their ratio.
set -eu
BIN=${1:-build/bin}
BASE=${2:-56fed4c}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
if ! git rev-parse -q --verify "$BASE^{commit}" >/dev/null 2>&1; then
    echo "bench_speed: revision $BASE is not in this clone; no comparison" >&2
    exit 0
fi
echo "building the decoder of $BASE for comparison..." >&2
git archive "$BASE" | tar -x -C "$T"
make -s -C "$T" BUILD=build build/bin/bench_decode build/bin/sgi-decode build/bin/sgi-encode >"$T/build.log" 2>&1 ||
    { cat "$T/build.log" >&2; exit 1; }
OLD=$T/build/bin
# version STREAM: its format version (header byte 3)
version() { od -An -tu1 -j3 -N1 "$1" | tr -d ' '; }
# best BIN BYTES WAVELET: the best 513x513 and 129x129 times of one run
best() {
    "$1/bench_decode" "$2" 30 blob "$3" |
        sed 's/.*decode 513x513: median [0-9.]* ms (best \([0-9.]*\)).*129x129 level: median [0-9.]* ms (best \([0-9.]*\)).*/\1 \2/'
}
echo "| stream | $BASE: 513x513 | this tree: 513x513 | ratio | $BASE: 129x129 | this tree: 129x129 | ratio |"
echo "|---|---|---|---|---|---|---|"
for wavelet in cdf97 butterfly; do
    for bytes in 3000 12000 48000; do
        : >"$T/times"
        for round in 1 2 3; do
            echo "old $(best "$OLD" $bytes $wavelet)" >>"$T/times"
            echo "new $(best "$BIN" $bytes $wavelet)" >>"$T/times"
        done
        "$BIN/sgi-shape" blob -n 513 -o "$T/blob.pfm" >/dev/null
        "$BIN/sgi-encode" "$T/blob.pfm" -o "$T/s.sgi" --bytes $bytes --wavelet $wavelet >/dev/null
        "$OLD/sgi-encode" "$T/blob.pfm" -o "$T/o.sgi" --bytes $bytes --wavelet $wavelet >/dev/null
        if [ "$(version "$T/s.sgi")" = "$(version "$T/o.sgi")" ]; then # both read it: the same bits out
            a=$("$OLD/sgi-decode" "$T/s.sgi" -o "$T/d.pfm" --checksum 2>/dev/null)
            b=$("$BIN/sgi-decode" "$T/s.sgi" -o "$T/d.pfm" --checksum 2>/dev/null)
            [ "$a" = "$b" ] || { echo "bench_speed: the decoders differ on $wavelet $bytes B: $a / $b" >&2; exit 1; }
        fi
        awk -v s="$wavelet, $bytes B" '
            { if (!($1 in f) || $2 < f[$1]) f[$1] = $2; if (!($1 in l) || $3 < l[$1]) l[$1] = $3 }
            END { printf "| %s | %.2f ms | %.2f ms | %.2f | %.2f ms | %.2f ms | %.2f |\n", s,
                  f["old"], f["new"], f["old"] / f["new"], l["old"], l["new"], l["old"] / l["new"] }' "$T/times"
    done
done
echo
echo "(best of 3 x 30 decodes each, alternating; \`sh tools/bench_speed.sh $BIN $BASE\`; each decodes its own encoder's stream of the blob at that budget, and where the two formats are the same both outputs of this tree's stream are checked equal by checksum)"
