# bench_lib.sh - what the mesh benchmarks share (sourced, with BIN and
# MESHES set): a scratch folder T, the peer's cached results in CACHE, its
# best points, the metric's figures.

T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
CACHE=build/bench
mkdir -p "$CACHE"

metric() { "$BIN/sgi-metric" "$1" "$2" --samples "${3:-1000000}"; }
psnr() { awk '{print $(NF-1)}'; }
normals() { sed -n 's/.*normals \([0-9.]*\) deg.*/\1/p'; }
size() { wc -c <"$1" | tr -d ' '; }
# margin A B: A - B in dB to one decimal, signed and bold where A is above
margin() {
    awk -v a="$1" -v b="$2" 'BEGIN {d = a - b; printf "%s%s%.1f%s", (d > 0 ? "**" : ""), (d > 0 ? "+" : ""), d, (d > 0 ? "**" : "")}'
}

# peer MESH KIND: the peer's results (bench_peer.sh), searched once per
# mesh and script and kept in CACHE/peer-MESH-KIND.txt; the best points
# measured again where an older search left them without their normals
# (or a cache rebuilt from recorded points left none)
peer() {
    key=$( (cat "$MESHES/$1.off"; grep '^PEER_VERSION=' tools/bench_peer.sh) | md5sum | cut -c1-12)
    f="$CACHE/peer-$1-$2.txt"
    if [ ! -s "$f" ] || [ "$(cat "$f.key" 2>/dev/null)" != "$key" ]; then
        echo "bench: searching the $2 + Draco peer for $1 (minutes; cached in $f)" >&2
        sh tools/bench_peer.sh "$BIN" "$MESHES/$1.off" "$f" "$2"
        echo "$key" >"$f.key"
    elif awk '$1 == "best" {n++; if (NF < 9) e = 1} END {exit !(e || n == 0)}' "$f"; then
        PEER_BEST_ONLY=1 sh tools/bench_peer.sh "$BIN" "$MESHES/$1.off" "$f" "$2"
    fi
    cat "$f"
}

# best BUDGET FILE FACES: "PSNR (details)" of the peer's best point at or
# under BUDGET (FACES: the whole mesh's)
best() {
    awk -v b="$1" -v nf="$3" '$1 == "best" && $2 == b {
        d = ($5 == nf) ? "whole mesh" : $5 " faces";
        if ($6 != "-") d = d ", threshold " $6 (($7 == "true") ? ", planar" : "");
        printf "%s (%s, qp %s, %s B)", $4, d, $8, $3; f = 1 }
        END { if (!f) printf "-" }' "$2"
}
