#!/bin/sh
# bench_holes.sh BIN MESHES [MESH...] - shapes with holes and of several
# parts (part of `make bench`, `make bench-holes`):
#   1. what sgi takes of the CGAL meshes: sgi-info on every one;
#   2. every taken mesh of at least 500 faces with holes or parts, at
#      3000 B: its file, its masks, and its decode's parts and boundary
#      loops (sgi-info on the decode) against the input's;
#   3. the named meshes (default: mannequin-devil ChineseDragon-10kv
#      lion-head) against MeshLab + Draco at 1500 / 3000 / 12000 B
#      (bench_peer.sh, cached), 1,000,000 samples each way.
set -u
BIN=${1:-build/bin}
MESHES=${2:-meshes}
shift 2 2>/dev/null || shift $#
PEERS=${*:-mannequin-devil ChineseDragon-10kv lion-head}
. tools/bench_lib.sh

# survey: NAME FACES PARTS HOLES VERDICT
for f in "$MESHES"/*.off; do
    n=$(basename "$f" .off)
    case $n in creature-*) continue ;; esac
    "$BIN/sgi-info" "$f" >"$T/i" 2>&1
    faces=$(sed -n 's/.*vertices, \([0-9]*\) faces$/\1/p' "$T/i")
    parts=$(sed -n 's/^parts *//p' "$T/i")
    holes=$(sed -n 's/^holes *\([0-9]*\).*/\1/p' "$T/i")
    why=$(sed -n 's/^sgi *//p' "$T/i")
    echo "$n ${faces:-0} ${parts:--} ${holes:--} $why"
done >"$T/survey"
total=$(wc -l <"$T/survey")
taken=$(grep -c " takes it" "$T/survey")
v4=$(grep -c "version 4" "$T/survey")
echo "Of the $total CGAL meshes, sgi takes $taken: $((taken - v4)) closed shapes of one part (version 3)" \
    "and $v4 with holes or of several parts (version 4). It refuses $((total - taken)):"
echo
grep " refuses it" "$T/survey" | sed 's/^\([^ ]*\) [^ ]* [^ ]* [^ ]* refuses it: /\1: /' |
    sed 's/^\([^:]*\): [^ ]*\.off: /\1: /' | sed 's/^/* /'
echo

echo "| mesh | faces | parts | holes | file (B) | masks (B) | decode: parts | decode: holes | PSNR (dB) | encode (s) |"
echo "|---|---|---|---|---|---|---|---|---|---|"
ok=0 all=0
awk '$5 == "takes" && $2 >= 500 && /version 4/ {print $1, $2, $3, $4}' "$T/survey" >"$T/v4"
while read -r n faces parts holes; do
    all=$((all + 1))
    t0=$(date +%s.%N)
    if ! "$BIN/sgi-encode" "$MESHES/$n.off" -o "$T/s.sgi" --bytes 3000 >"$T/enc" 2>&1; then
        echo "| $n | $faces | $parts | $holes | refused: $(tail -1 "$T/enc" | sed 's/^sgi-encode: //; s/|/\\|/g') | | | | | |"
        continue
    fi
    t1=$(date +%s.%N)
    "$BIN/sgi-decode" "$T/s.sgi" -o "$T/d.ply" 2>/dev/null
    "$BIN/sgi-info" "$T/d.ply" >"$T/di" 2>&1
    dp=$(sed -n 's/^parts *//p' "$T/di")
    dh=$(sed -n 's/^holes *\([0-9]*\).*/\1/p' "$T/di")
    mask=$(grep -o "its mask [0-9]* bytes" "$T/enc" | awk '{s += $3} END {print s + 0}')
    p=$(metric "$MESHES/$n.off" "$T/d.ply" 200000 | psnr)
    [ "$dp" = "$parts" ] && [ "$dh" = "$holes" ] && ok=$((ok + 1))
    echo "| $n | $faces | $parts | $holes | $(size "$T/s.sgi") | $mask | $dp | $dh | $p | $(echo "$t1 - $t0" | bc | xargs printf '%.1f') |"
done <"$T/v4"
echo
echo "$ok of $all decode with the input's parts and holes (PSNR: 200,000 samples each way)."
echo

echo "| mesh | sgi PSNR at 1500 / 3000 / 12000 B | its masks (B) | MeshLab + Draco, best at or under | sgi − peer (dB) |"
echo "|---|---|---|---|---|"
for n in $PEERS; do
    peer "$n" meshlab >"$T/peer"

    s="" m="" pp="" d=""
    for b in 1500 3000 12000; do
        "$BIN/sgi-encode" "$MESHES/$n.off" -o "$T/s.sgi" --bytes $b >"$T/enc" 2>&1 || { s="$s / -"; continue; }
        "$BIN/sgi-decode" "$T/s.sgi" -o "$T/d.ply" 2>/dev/null
        q=$(metric "$MESHES/$n.off" "$T/d.ply" | psnr)
        r=$(awk -v b=$b '$1 == "best" && $2 == b {print $4}' "$T/peer")
        s="$s / $q"
        m="$m / $(grep -o "its mask [0-9]* bytes" "$T/enc" | awk '{s += $3} END {print s + 0}')"
        pp="$pp / ${r:--}"
        d="$d / $([ -n "$r" ] && margin "$q" "$r" || echo -)"
    done
    echo "| $n | ${s# / } | ${m# / } | ${pp# / } | ${d# / } |"
done
