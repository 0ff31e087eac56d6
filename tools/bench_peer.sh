#!/bin/sh
# bench_peer.sh BIN MESH.off OUT [meshlab|openmesh] - the strongest practical
# peer of sgi at each byte budget: a decimated mesh coded by Google Draco.
#
# meshlab: MeshLab's "Quadric Edge Collapse Decimation" (meshlabserver under
#   xvfb-run) with optimal placement, preserved topology and normals, at
#   quality thresholds 0.3 and 1.0, with and without planar simplification.
# openmesh: OpenMesh's quadric decimater (sgi-decimate), kept as a second row.
#
# The face count runs over a ladder from 200 faces up to the whole mesh, and
# Draco's -qp over 5..16 (-cl 10).  Draco's size is known before any
# measurement, so for each decimated mesh and budget only the two finest
# -qp that fit are measured: a coarser quantization of the same mesh only
# adds error.  Around the best face count of each budget and setting the
# ladder is then refined in steps of about 5%.  Every measured point goes to
# OUT as
#     point BYTES PSNR FACES QTHR PLANAR QP
# and the best point at or under each budget, re-measured with 1,000,000
# samples each way (the figure sgi is given), with the RMS angle of its
# normals to the mesh's (degrees; sgi-metric), as
#     best BUDGET BYTES PSNR FACES QTHR PLANAR QP NORMALS
# and its decoded mesh kept as OUT.BUDGET.ply.  PEER_BEST_ONLY=1 skips the
# search and measures the best points of an existing OUT again.
set -eu
# what bench_meshes.sh keys its cache of these results on: bump it when a
# change to this script changes what it finds
PEER_VERSION=1
BIN=$1
SRC=$2
OUT=$3
KIND=${4:-meshlab}
BUDGETS=${PEER_BUDGETS:-"1500 3000 12000"}
SEARCH_SAMPLES=${PEER_SAMPLES:-300000}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
NAME=$(basename "$SRC" .off)

log() { echo "bench_peer: $NAME ($KIND): $*" >&2; }
size() { wc -c <"$1" | tr -d ' '; }
# metric MESH SAMPLES: the PSNR, or nothing (with a message) if it fails
metric() {
    "$BIN/sgi-metric" "$SRC" "$1" --samples "$2" >"$T/metric" 2>&1 &&
        awk '{print $(NF-1)}' "$T/metric" || log "sgi-metric failed: $(cat "$T/metric")"
}

# decimate FACES QTHR PLANAR OUT.ply
decimate() {
    if [ "$1" = "$NF" ]; then
        cp "$T/full.ply" "$4"
    elif [ "$KIND" = openmesh ]; then
        "$BIN/sgi-decimate" "$SRC" "$4" --vertices $(($1 / 2 + 2))
    else
        cat >"$T/q.mlx" <<EOF
<!DOCTYPE FilterScript>
<FilterScript>
 <filter name="Simplification: Quadric Edge Collapse Decimation">
  <Param type="RichInt" name="TargetFaceNum" value="$1"/>
  <Param type="RichFloat" name="TargetPerc" value="0"/>
  <Param type="RichFloat" name="QualityThr" value="$2"/>
  <Param type="RichBool" name="PreserveBoundary" value="false"/>
  <Param type="RichFloat" name="BoundaryWeight" value="1"/>
  <Param type="RichBool" name="PreserveNormal" value="true"/>
  <Param type="RichBool" name="PreserveTopology" value="true"/>
  <Param type="RichBool" name="OptimalPlacement" value="true"/>
  <Param type="RichBool" name="PlanarQuadric" value="$3"/>
  <Param type="RichFloat" name="PlanarWeight" value="0.001"/>
  <Param type="RichBool" name="QualityWeight" value="false"/>
  <Param type="RichBool" name="AutoClean" value="true"/>
  <Param type="RichBool" name="Selected" value="false"/>
 </filter>
</FilterScript>
EOF
        if ! xvfb-run -a meshlabserver -i "$SRC" -o "$4" -s "$T/q.mlx" >"$T/meshlab.log" 2>&1; then
            log "meshlabserver failed on $1 faces:"
            tail -5 "$T/meshlab.log" >&2
            return 1
        fi
    fi
}

# points FACES QTHR PLANAR BUDGET...: the decimated mesh coded at every -qp,
# the two finest that fit each budget measured; fails when none fits
points() {
    faces=$1 qthr=$2 planar=$3
    shift 3
    decimate "$faces" "$qthr" "$planar" "$T/dec.ply" || return 0
    : >"$T/sizes"
    for qp in 5 6 7 8 9 10 11 12 13 14 15 16; do
        draco_encoder -i "$T/dec.ply" -o "$T/q$qp.drc" -qp "$qp" -cl 10 >/dev/null 2>&1
        echo "$qp $(size "$T/q$qp.drc")" >>"$T/sizes"
    done
    wanted=$(for b in "$@"; do
        awk -v b="$b" '$2 <= b {print $1}' "$T/sizes" | sort -n | tail -2
    done | sort -nu)
    [ -n "$wanted" ] || return 1
    for qp in $wanted; do
        grep -q "^point [0-9]* [0-9.]* $faces $qthr $planar $qp\$" "$OUT" && continue
        draco_decoder -i "$T/q$qp.drc" -o "$T/d.ply" >/dev/null 2>&1
        p=$(metric "$T/d.ply" "$SEARCH_SAMPLES")
        [ -n "$p" ] && echo "point $(awk -v q="$qp" '$1 == q {print $2}' "$T/sizes") $p $faces $qthr $planar $qp" >>"$OUT"
    done
    return 0
}

# best BUDGET [QTHR PLANAR]: the best measured point at or under BUDGET
best() {
    awk -v b="$1" -v q="${2:-}" -v pl="${3:-}" '$1 == "point" && $2 <= b && (q == "" || ($5 == q && $6 == pl)) &&
        $3 > p {p = $3; r = $0} END {print r}' "$OUT"
}

"$BIN/sgi-decimate" "$SRC" "$T/full.ply"
NF=$(grep -m1 -a -o 'element face [0-9]*' "$T/full.ply" | awk '{print $3}')
if [ "${PEER_BEST_ONLY:-0}" = 1 ]; then
    grep -v '^best ' "$OUT" >"$T/points" || true
    cp "$T/points" "$OUT"
    configs=
else
    : >"$OUT"
    log "the whole mesh, $NF faces"
    points "$NF" - - $BUDGETS || true
    if [ "$KIND" = meshlab ]; then
        configs="0.3:false 0.3:true 1.0:false 1.0:true"
    else
        configs="-:-"
    fi
fi
for cfg in $configs; do
    qthr=${cfg%:*} planar=${cfg#*:}
    log "quality threshold $qthr, planar simplification $planar: the ladder"
    for f in 200 300 400 500 650 800 1000 1300 1600 2000 2500 3200 4000 5000 6500 8000 \
        10000 13000 16000 20000 25000 32000 40000 50000 64000; do
        [ "$f" -lt "$NF" ] || break
        points "$f" "$qthr" "$planar" $BUDGETS || break
    done
    for b in $BUDGETS; do
        r=$(best "$b" "$qthr" "$planar")
        [ -n "$r" ] || continue
        f0=$(echo "$r" | awk '{print $4}')
        log "quality threshold $qthr, planar $planar: refining around $f0 faces for $b bytes"
        for k in 80 85 90 95 105 110 115 120; do
            f=$((f0 * k / 100))
            [ "$f" -ge 100 ] && [ "$f" -lt "$NF" ] && points "$f" "$qthr" "$planar" "$b" || true
        done
    done
done
# the best at or under each budget, measured again as precisely as sgi is
for b in $BUDGETS; do
    r=$(best "$b")
    [ -n "$r" ] || continue
    set -- $r
    faces=$4 qthr=$5 planar=$6 qp=$7
    decimate "$faces" "$qthr" "$planar" "$T/dec.ply"
    draco_encoder -i "$T/dec.ply" -o "$T/b.drc" -qp "$qp" -cl 10 >/dev/null 2>&1
    draco_decoder -i "$T/b.drc" -o "$T/d.ply" >/dev/null 2>&1
    p=$(metric "$T/d.ply" 1000000)
    nrm=$(sed -n 's/.*normals \([0-9.]*\) deg.*/\1/p' "$T/metric")
    cp "$T/d.ply" "$OUT.$b.ply"
    echo "best $b $(size "$T/b.drc") ${p:-?} $faces $qthr $planar $qp ${nrm:-?}" >>"$OUT"
    log "best at $b bytes: $(size "$T/b.drc") bytes, ${p:-?} dB ($faces faces, quality threshold $qthr, planar $planar, qp $qp)"
done
