#!/bin/sh
# bench_meshes.sh BIN MESHES OUTDIR MESH... - sgi on real meshes against the
# strongest practical peer: MeshLab's quadric edge collapse, then Google
# Draco (bench_peer.sh; OpenMesh's decimation as a second row).  Prints
# markdown: the remeshing (encode time per stage, memory, stretch
# efficiency, the remesh's error each way) and rate-distortion at 1.5, 3
# and 12 KB; writes OUTDIR/rd-MESH.dat and, with gnuplot, OUTDIR/rd-MESH.png.
#
# Each plot and its .dat come whole from one run, stamped with the commit
# it measured (a run never patches single points into an older plot), and
# every sgi point of it is a file encoded from the mesh as a user encodes
# it.
#
# The peer's search takes minutes per mesh and does not depend on sgi, so
# its results are kept in build/bench/peer-MESH-KIND.txt, keyed by a
# checksum of the mesh and bench_peer.sh's PEER_VERSION; delete them to
# search again.
set -eu
BIN=$1
MESHES=$2
OUT=$3
shift 3
. tools/bench_lib.sh
BUDGETS="1500 3000 12000"
# what the plots and .dat files say they measured
RUN="commit $(git rev-parse --short HEAD 2>/dev/null || echo unknown)$(git diff --quiet HEAD 2>/dev/null || echo +changes), $(date -u +%Y-%m-%d)"
PLOT_BUDGETS="1000 2000 4500 6500 9000 18000 24000"
# prefixes of a 12,000-byte stream against files of the same size, on
# sizes between the layer ends (800 * 1.25^j)
PREFIX_MESHES=${PREFIX_MESHES:-bunny00 camel armadillo}
PREFIX_SIZES="1100 1400 1800 2200 2800 3500 4400 5500 6900 8700 10800"


# spherical MESH SRC FLATGIM: the Butterfly wavelets on the regular
# octahedron's image of the same parametrization, against the 9/7 on both
# images; which wavelet --wavelet auto keeps on each image; for the
# PICTURE_MESHES (MESH:VIEW), the 1.5 KB decodes of both schemes rendered
PICTURE_MESHES=${PICTURE_MESHES:-bunny00:front camel:side}
spherical() {
    "$BIN/sgi-encode" "$2" -o "$T/b.sgi" --bytes 3000 --wavelet butterfly --write-gim "$T/octa.pfm" \
        >/dev/null 2>&1
    rem=$(metric "$2" "$T/octa.pfm" | psnr)
    bf=""; oc=""; diff=""; kr=""; kf=""
    for b in $BUDGETS; do
        "$BIN/sgi-encode" "$T/octa.pfm" -o "$T/b.sgi" --bytes "$b" --wavelet butterfly >/dev/null
        "$BIN/sgi-decode" "$T/b.sgi" -o "$T/b.ply" 2>/dev/null
        p=$(metric "$2" "$T/b.ply" | psnr)
        "$BIN/sgi-encode" "$T/octa.pfm" -o "$T/c.sgi" --bytes "$b" --wavelet cdf97 >/dev/null
        "$BIN/sgi-decode" "$T/c.sgi" -o "$T/c.ply" 2>/dev/null
        q=$(metric "$2" "$T/c.ply" | psnr)
        flat=$(awk -v b="$b" '$1 == b {print $2}' "$T/ours")
        bf="$bf${bf:+ / }$p"; oc="$oc${oc:+ / }$q"
        diff="$diff${diff:+ / }$(margin "$p" "$flat")"
        echo "$1 $b $flat $p $q" >>"$OUT/butterfly.dat"
        for img in octa "$1"; do
            "$BIN/sgi-encode" "$T/$img.pfm" -o "$T/a.sgi" --bytes "$b" --wavelet auto -v 2>"$T/alog" >/dev/null
            w=$(sed -n 's/.*kept \([a-z0-9]*\) wavelets.*/\1/p' "$T/alog")
            if [ "$img" = octa ]; then kr="$kr${kr:+ / }$w"; else kf="$kf${kf:+ / }$w"; fi
            echo "$img $w" >>"$T/autowins"
        done
        case " $PICTURE_MESHES " in *" $1:"*)
            if [ "$b" = 1500 ]; then
                view=$(echo " $PICTURE_MESHES " | sed "s/.* $1:\([a-z]*\) .*/\1/")
                "$BIN/sgi-render" "$T/b.ply" "$OUT/$1-1500-butterfly.png" --size 360 --view "$view" >/dev/null
                "$BIN/sgi-decode" "$T/$1-1500.sgi" -o "$T/f.ply" 2>/dev/null
                "$BIN/sgi-render" "$T/f.ply" "$OUT/$1-1500-cdf97.png" --size 360 --view "$view" >/dev/null
            fi ;;
        esac
    done
    echo "| $1 | $rem dB | $(awk '{print $2}' "$T/ours" | paste -sd/ | sed 's|/| / |g') | $bf | $diff | $oc | regular: $kr; flat: $kf |" >>"$T/sph"
}

# prefixes MESH SRC GIM: a row of the prefix table, and the single-layer
# files (--layers 1) at the three budgets
prefixes() {
    "$BIN/sgi-encode" "$3" -o "$T/full.sgi" --bytes 12000 >/dev/null
    row="| $1 |"
    for b in $PREFIX_SIZES; do
        "$BIN/sgi-decode" "$T/full.sgi" --bytes "$b" -o "$T/p.ply" 2>/dev/null
        "$BIN/sgi-encode" "$3" -o "$T/f.sgi" --bytes "$b" >/dev/null
        "$BIN/sgi-decode" "$T/f.sgi" -o "$T/f.ply" 2>/dev/null
        a=$(metric "$2" "$T/p.ply" 300000 | psnr)
        f=$(metric "$2" "$T/f.ply" 300000 | psnr)
        echo "$1 $b $a $f" >>"$OUT/prefix.dat"
        row="$row $(awk -v a="$a" -v f="$f" 'BEGIN {printf "%.2f", a - f}') |"
    done
    echo "$row" >>"$T/prefix"
    one="| $1 |"
    for b in $BUDGETS; do
        "$BIN/sgi-encode" "$3" -o "$T/f.sgi" --bytes "$b" --layers 1 >/dev/null
        "$BIN/sgi-decode" "$T/f.sgi" -o "$T/f.ply" 2>/dev/null
        one="$one $(metric "$2" "$T/f.ply" | psnr) |"
    done
    echo "$one" >>"$T/onelayer"
}

echo "### Remeshing (513x513, flat octahedron)"
echo
echo "| mesh | vertices | encode (s): read+simplify / parametrize / remesh / code (total) | peak MB | stretch efficiency: sphere / image | remesh alone | RMS mesh to remesh / remesh to mesh |"
echo "|---|---|---|---|---|---|---|"
: >"$T/rd"
: >"$T/prefix"
: >"$T/onelayer"
: >"$OUT/prefix.dat"
: >"$OUT/butterfly.dat"
: >"$T/sph"
: >"$T/autowins"
: >"$T/kept"
for m in "$@"; do
    src="$MESHES/$m.off"
    log="$T/$m.log"
    /usr/bin/time -f "%e %M" -o "$T/time" "$BIN/sgi-encode" "$src" -o "$T/$m.sgi" --bytes 3000 \
        --write-gim "$T/$m.pfm" -v 2>"$log" >/dev/null
    total=$(awk '{print $1}' "$T/time")
    peak=$(awk '{printf "%d", $2 / 1024}' "$T/time")
    nv=$(grep -o '[0-9]* vertices, [0-9]* faces' "$log" | head -1 | awk '{print $1}')
    nf=$(grep -o '[0-9]* vertices, [0-9]* faces' "$log" | head -1 | awk '{print $3}')
    stages=$(grep 'parametrize' "$log" | sed 's/.*read \([0-9.]*\) s, simplify \([0-9.]*\) s, parametrize \([0-9.]*\) s.*remesh \([0-9.]*\) s.*/\1 \2 \3 \4/')
    seff=$(grep -o 'sphere stretch efficiency [0-9.]*' "$log" | awk '{print $4}')
    geff=$(grep -o 'geometry image [0-9x]*, stretch efficiency [0-9.]*' "$log" | awk '{print $NF}')
    code=$(grep 'transform' "$log" | sed 's/.*transform \([0-9.]*\) s, coding \([0-9.]*\) s, rate allocation \([0-9.]*\) s, search \([0-9.]*\) s.*/\1 \2 \3 \4/' | awk '{printf "%.2f", $1 + $2 + $3 + $4}')
    metric "$src" "$T/$m.pfm" >"$T/rem"
    rem=$(psnr <"$T/rem")
    dirs=$(sed 's/.*A->B \([0-9.e+-]*\), B->A \([0-9.e+-]*\)).*/\1 \2/' "$T/rem" | awk '{printf "%.3g / %.3g (%.2fx)", $1, $2, $2 / $1}')
    echo "| $m | $nv | $(echo "$stages" | awk '{printf "%.2f / %.2f / %.2f", $1 + $2, $3, $4}') / $code ($total) | $peak | $seff / $geff | $rem dB | $dirs |"
    # rate-distortion: the three budgets precisely, more points for the
    # plot; every one from the mesh, as a user encodes it (the
    # parametrization chosen at that budget)
    dat="$T/rd-$m.dat"
    echo "# $m: sgi and the peers, PSNR (dB) against file size (B); $RUN, tools/bench_meshes.sh" >"$dat"
    : >"$T/ours"
    for b in $BUDGETS $PLOT_BUDGETS; do
        "$BIN/sgi-encode" "$src" -o "$T/o.sgi" --bytes "$b" >/dev/null 2>"$T/enc.log" ||
            { cat "$T/enc.log" >&2; exit 1; }
        case " $BUDGETS " in
        *" $b "*) echo "$m $b $(sed -n 's/.*; kept \([^,]*\),.*/\1/p' "$T/enc.log")" >>"$T/kept" ;;
        esac
        [ "$b" = 1500 ] && cp "$T/o.sgi" "$T/$m-1500.sgi"
        "$BIN/sgi-decode" "$T/o.sgi" -o "$T/o.ply" 2>/dev/null
        case " $BUDGETS " in
        *" $b "*) p=$(metric "$src" "$T/o.ply" | psnr); echo "$b $p" >>"$T/ours" ;;
        *) p=$(metric "$src" "$T/o.ply" 300000 | psnr) ;;
        esac
        echo "sgi $(size "$T/o.sgi") $p" >>"$dat"
    done
    case " $PREFIX_MESHES " in *" $m "*) prefixes "$m" "$src" "$T/$m.pfm" ;; esac
    spherical "$m" "$src" "$T/$m.pfm"
    peer "$m" meshlab >"$T/meshlab"
    peer "$m" openmesh >"$T/openmesh"
    awk '$1 == "point" {print "meshlab", $2, $3}' "$T/meshlab" >>"$dat"
    awk '$1 == "point" {print "openmesh", $2, $3}' "$T/openmesh" >>"$dat"
    mv "$dat" "$OUT/rd-$m.dat"
    ours=$(awk '{print $2}' "$T/ours" | paste -sd/ | sed 's|/| / |g')
    ml=$(for b in $BUDGETS; do best "$b" "$T/meshlab" "$nf"; echo; done | paste -sd/ | sed 's|/| / |g')
    om=$(for b in $BUDGETS; do best "$b" "$T/openmesh" "$nf" | awk '{print $1}'; done | paste -sd/ | sed 's|/| / |g')
    # sgi's margin over the MeshLab peer, bold where sgi wins
    gain=""
    for b in $BUDGETS; do
        peer_db=$(awk -v b="$b" '$1 == "best" && $2 == b {print $4}' "$T/meshlab")
        [ -n "$peer_db" ] || continue
        gain="$gain${gain:+ / }$(margin "$(awk -v b="$b" '$1 == b {print $2}' "$T/ours")" "$peer_db")"
    done
    echo "| $m | $ours | $ml | $gain | $om |" >>"$T/rd"
    if command -v gnuplot >/dev/null 2>&1; then
        gnuplot <<GP
set terminal png size 760,500
set output "$OUT/rd-$m.png"
set title "$m: surface PSNR (symmetric RMS distance, as Metro) against file size\n$RUN"
set xlabel "bytes"; set ylabel "PSNR (dB)"; set logscale x; set key bottom right; set grid
set xrange [900:30000]
plot "< grep '^sgi ' $OUT/rd-$m.dat | sort -n -k2" using 2:3 with linespoints lw 2 pt 7 title "sgi", \
     "< grep '^meshlab ' $OUT/rd-$m.dat" using 2:3 with points pt 6 ps 0.5 title "MeshLab quadric edge collapse + Draco (every setting tried)", \
     "< grep '^openmesh ' $OUT/rd-$m.dat" using 2:3 with points pt 1 ps 0.5 title "OpenMesh decimation + Draco"
GP
    fi
done
echo
echo "### Rate-distortion against Draco after decimation"
echo
echo "| mesh | sgi at 1500 / 3000 / 12000 B | MeshLab quadric edge collapse + Draco, best at or under each budget | sgi − MeshLab+Draco (dB) | OpenMesh decimation + Draco (second row) |"
echo "|---|---|---|---|---|"
cat "$T/rd"
echo
echo "The parametrization each file kept (of \`--barrier 5e-6 --density 0.667 --normals 0.1\` and \`--barrier 2e-4 --density 0 --normals 0.08\`, their normals grown under 3000 B, 0.283 and 0.226 at 1500 B; by its stream measured against the mesh; named by its barrier weight), at 1500 / 3000 / 12000 B:"
echo
awk '{k[$1] = k[$1] (k[$1] == "" ? "" : " / ") $4} !($1 in o) {o[$1] = n++} END {for (m in o) r[o[m]] = m; for (i = 0; i < n; i++) printf "* %s: %s\n", r[i], k[r[i]]}' "$T/kept"
echo
echo "### Spherical wavelets: lifted Butterfly on the regular octahedron"
echo
echo "The same parametrization remeshed onto the regular octahedron (\`--wavelet butterfly\`, whose default domain that is) and coded with the Butterfly wavelets, against sgi's default (9/7 on the flat octahedron, the table above) and against the 9/7 on the regular octahedron's image. Surface PSNR at 1500 / 3000 / 12000 B, 1,000,000 samples each way; every point in docs/butterfly.dat. The last column: the wavelet \`--wavelet auto\` keeps at each budget, on the regular and on the flat image."
echo
echo "| mesh | regular image alone | 9/7, flat (default) | Butterfly, regular | Butterfly − 9/7 flat (dB) | 9/7, regular | auto keeps at 1.5 / 3 / 12 KB |"
echo "|---|---|---|---|---|---|---|"
cat "$T/sph"
echo
for img in octa flat; do
    if [ $img = octa ]; then sel='$1 == "octa"'; else sel='$1 != "octa"'; fi
    awk "$sel" "$T/autowins" | awk -v img=$img '{n[$2]++; t++} END {printf "auto on the %s images: Butterfly kept %d of %d times, 9/7 %d\n", (img == "octa" ? "regular" : "flat"), n["butterfly"], t, n["cdf97"]}'
    echo
done
echo "### Prefixes of a 12,000-byte stream"
echo
echo "PSNR of the stream cut at each size minus that of a file encoded at that size (dB; 300,000 samples each way; every point in docs/prefix.dat)."
echo
printf '| mesh |'
for b in $PREFIX_SIZES; do printf ' %s B |' "$b"; done
printf '\n|---|'
for b in $PREFIX_SIZES; do printf -- '---|'; done
printf '\n'
cat "$T/prefix"
echo
echo "### One layer (--layers 1) at 1500 / 3000 / 12000 B"
echo
echo "| mesh | 1500 B | 3000 B | 12000 B |"
echo "|---|---|---|---|"
cat "$T/onelayer"
