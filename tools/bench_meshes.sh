#!/bin/sh
# bench_meshes.sh BIN MESHES OUTDIR MESH... - rate-distortion on real meshes against
# Google Draco (full mesh, and decimated to fit each budget), remeshing
# error, encode time per stage, memory and stretch efficiency.  Prints
# markdown; writes OUTDIR/rd-MESH.dat and, with gnuplot, OUTDIR/rd-MESH.png.
set -eu
BIN=$1
MESHES=$2
OUT=$3
shift 3
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
BUDGETS="1500 3000 12000"
metric() { "$BIN/sgi-metric" "$1" "$2" --samples "${3:-1000000}" | awk '{print $(NF-1)}'; }
size() { wc -c <"$1" | tr -d ' '; }

echo "| mesh | vertices | encode (s): read+simplify / parametrize / remesh / code | peak MB | stretch eff. | remesh PSNR | sgi 1500 / 3000 / 12000 B | Draco, best decimation (vertices, qp) at 1500 / 3000 / 12000 B | Draco full mesh -qp 8 / 10 / 12 |"
echo "|---|---|---|---|---|---|---|---|---|"
for m in "$@"; do
    src="$MESHES/$m.off"
    log="$T/$m.log"
    /usr/bin/time -f "%e %M" -o "$T/time" "$BIN/sgi-encode" "$src" -o "$T/$m.sgi" --bytes 3000 \
        --write-gim "$T/$m.pfm" -v 2>"$log" >/dev/null
    total=$(awk '{print $1}' "$T/time")
    peak=$(awk '{printf "%d", $2 / 1024}' "$T/time")
    nv=$(grep -o '[0-9]* vertices, [0-9]* faces' "$log" | head -1 | awk '{print $1}')
    stages=$(grep 'parametrize' "$log" | sed 's/.*read \([0-9.]*\) s, simplify \([0-9.]*\) s, parametrize \([0-9.]*\) s.*remesh \([0-9.]*\) s.*/\1 \2 \3 \4/')
    eff=$(grep -o 'stretch efficiency [0-9.]*' "$log" | awk '{print $3}')
    code=$(grep 'transform' "$log" | sed 's/.*transform \([0-9.]*\) s, coding \([0-9.]*\) s, rate allocation \([0-9.]*\) s.*/\1 \2 \3/' | awk '{printf "%.2f", $1 + $2 + $3}')
    rem=$(metric "$src" "$T/$m.pfm")
    ours=""
    : >"$OUT/rd-$m.dat"
    for b in $BUDGETS; do
        "$BIN/sgi-encode" "$T/$m.pfm" -o "$T/o.sgi" --bytes "$b" >/dev/null
        "$BIN/sgi-decode" "$T/o.sgi" -o "$T/o.ply" 2>/dev/null
        p=$(metric "$src" "$T/o.ply")
        ours="$ours${ours:+ / }$p"
        echo "sgi $(size "$T/o.sgi") $p" >>"$OUT/rd-$m.dat"
    done
    # Draco on the full mesh
    "$BIN/sgi-decimate" "$src" "$T/full.ply"
    : >"$T/fullpts"
    full=""
    for qp in 8 10 12; do
        draco_encoder -i "$T/full.ply" -o "$T/d.drc" -qp "$qp" -cl 10 >/dev/null 2>&1
        draco_decoder -i "$T/d.drc" -o "$T/d.ply" >/dev/null 2>&1
        p=$(metric "$src" "$T/d.ply" 300000)
        full="$full${full:+ / }$p ($(size "$T/d.drc") B)"
        echo "draco-full $(size "$T/d.drc") $p" >>"$OUT/rd-$m.dat"
        echo "$(size "$T/d.drc") $p ${nv:-0} $qp" >>"$T/fullpts"
    done
    # Draco on decimated meshes (and on the full mesh, the mildest
    # decimation): the best PSNR at or under each budget
    : >"$T/ladder"
    for v in 100 160 250 400 600 900 1300 2000 3000 4500 7000; do
        [ "$v" -lt "${nv:-0}" ] || continue
        "$BIN/sgi-decimate" "$src" "$T/dec.ply" --vertices "$v"
        for qp in 8 9 10 11 12; do
            draco_encoder -i "$T/dec.ply" -o "$T/d.drc" -qp "$qp" -cl 10 >/dev/null 2>&1
            draco_decoder -i "$T/d.drc" -o "$T/d.ply" >/dev/null 2>&1
            echo "$(size "$T/d.drc") $(metric "$src" "$T/d.ply" 300000) $v $qp" >>"$T/ladder"
        done
    done
    best=""
    for b in $BUDGETS; do
        r=$(cat "$T/ladder" "$T/fullpts" | awk -v b="$b" '$1 <= b && $2 > p {p = $2; s = $1; v = $3; q = $4} END {if (p) print p, s, v, q; else print "-"}')
        best="$best${best:+ / }$(echo "$r" | awk '{ if ($1 == "-") print "-"; else printf "%s (%d v, qp %d)", $1, $3, $4 }')"
    done
    awk '{print "draco-dec", $1, $2}' "$T/ladder" >>"$OUT/rd-$m.dat"
    echo "| $m | $nv | $(echo "$stages" | awk '{printf "%.2f / %.2f / %.2f", $1 + $2, $3, $4}') / $code (total $total) | $peak | $eff | $rem | $ours | $best | $full |"
    if command -v gnuplot >/dev/null 2>&1; then
        gnuplot <<GP
set terminal png size 720,480
set output "$OUT/rd-$m.png"
set title "$m: PSNR (symmetric RMS surface distance) against file size"
set xlabel "bytes"; set ylabel "PSNR (dB)"; set logscale x; set key bottom right; set grid
set xrange [800:60000]
plot "< grep '^sgi ' $OUT/rd-$m.dat" using 2:3 with linespoints lw 2 title "sgi (this codec)", \
     "< grep '^draco-dec ' $OUT/rd-$m.dat | sort -n -k2" using 2:3 with points pt 7 ps 0.6 title "Draco on decimated meshes", \
     "< grep '^draco-full ' $OUT/rd-$m.dat" using 2:3 with linespoints title "Draco, full mesh"
GP
    fi
done
