#!/bin/sh
# bench_limbs.sh BIN MESHES OUTDIR MESH... [-- HELDOUT...] - sgi on shapes
# with long limbs (the paper's weak case) against the MeshLab + Draco peer
# (bench_peer.sh, cached as bench_meshes.sh caches it): surface PSNR and
# the normals' RMS angle to the mesh's (the ripples) at 1.5 / 3 / 12 KB,
# 1,000,000 samples each way.  The meshes after `--` are the held-out ones
# (seeds of sgi-creature never tuned on), in a table of their own.  Writes
# OUTDIR/limbs-MESH-{mesh,sgi,peer}.png, the 3 KB decodes beside the mesh,
# for the first PICTURES meshes of each table.
set -eu
BIN=$1
MESHES=$2
OUT=$3
shift 3
. tools/bench_lib.sh
mkdir -p "$OUT"
BUDGETS="1500 3000 12000"
PICTURES=${PICTURES:-2}
# the view each picture is taken from (sgi-render), front unless named
VIEWS=${VIEWS:-camel:side}
view() { for v in $VIEWS; do [ "${v%%:*}" = "$1" ] && { echo "${v#*:}"; return; }; done; echo front; }

# row MESH: one table row, and the pictures of the first PICTURES
row() {
    m=$1 src="$MESHES/$1.off"
    ours="" ang="" ml="" mla="" gain="" eff=""
    peer "$m" meshlab >"$T/peer"
    for b in $BUDGETS; do
        "$BIN/sgi-encode" "$src" -o "$T/o.sgi" --bytes "$b" -v >/dev/null 2>"$T/enc.log" ||
            { cat "$T/enc.log" >&2; exit 1; }
        [ -n "$eff" ] || eff=$(grep -o 'geometry image [0-9x]*, stretch efficiency [0-9.]*' "$T/enc.log" | awk '{print $NF}')
        "$BIN/sgi-decode" "$T/o.sgi" -o "$T/o-$b.ply" 2>/dev/null
        metric "$src" "$T/o-$b.ply" >"$T/m"
        p=$(psnr <"$T/m") a=$(normals <"$T/m")
        ours="$ours${ours:+ / }$p" ang="$ang${ang:+ / }$a"
        q=$(awk -v b="$b" '$1 == "best" && $2 == b {print $4}' "$T/peer")
        qa=$(awk -v b="$b" '$1 == "best" && $2 == b {print $9}' "$T/peer")
        ml="$ml${ml:+ / }${q:--}" mla="$mla${mla:+ / }${qa:--}"
        [ -z "$q" ] || gain="$gain${gain:+ / }$(margin "$p" "$q")"
    done
    echo "| $m | $eff | $ours | $ml | $gain | $ang | $mla |"
    if [ "$pictures" -lt "$PICTURES" ] && [ -s "$CACHE/peer-$m-meshlab.txt.3000.ply" ]; then
        pictures=$((pictures + 1))
        v=$(view "$m")
        "$BIN/sgi-render" "$src" "$OUT/limbs-$m-mesh.png" --size 360 --view "$v" 2>/dev/null
        "$BIN/sgi-render" "$T/o-3000.ply" "$OUT/limbs-$m-sgi.png" --size 360 --view "$v" 2>/dev/null
        "$BIN/sgi-render" "$CACHE/peer-$m-meshlab.txt.3000.ply" "$OUT/limbs-$m-peer.png" --size 360 \
            --view "$v" 2>/dev/null
        echo "$m" >>"$T/pictured"
    fi
}

table() {
    echo "| mesh | image stretch efficiency | sgi PSNR at 1500 / 3000 / 12000 B | MeshLab + Draco, best at or under | sgi − peer (dB) | sgi normals (RMS degrees) | peer normals |"
    echo "|---|---|---|---|---|---|---|"
    pictures=0
    while [ $# -gt 0 ] && [ "$1" != -- ]; do
        row "$1"
        shift
    done
}

: >"$T/pictured"
tuned=""
while [ $# -gt 0 ] && [ "$1" != -- ]; do tuned="$tuned $1"; shift; done
[ $# -eq 0 ] || shift
echo "### Shapes with long limbs: tuned on"
echo
table $tuned
if [ $# -gt 0 ]; then
    echo
    echo "### Shapes with long limbs: held out (never tuned on)"
    echo
    table "$@"
fi
echo
echo "The 3 KB decodes beside the mesh (sgi-render; camel from the side, the others from the front):"
echo
echo "| mesh | sgi, 3000 B | MeshLab + Draco, 3000 B |"
echo "|---|---|---|"
while read -r m; do
    echo "| ![$m]($OUT/limbs-$m-mesh.png) | ![$m, sgi]($OUT/limbs-$m-sgi.png) | ![$m, peer]($OUT/limbs-$m-peer.png) |"
done <"$T/pictured"
