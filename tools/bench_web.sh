#!/bin/sh
# bench_web.sh BIN WEB - the decoder built for WebAssembly against the
# native build, in the same run, on the same streams (part of `make
# bench`): a 513x513 blob at 3, 12 and 48 KB, 30 decodes each (after 10
# to warm up), the native bench_decode (with its AVX2 paths), web/sgi.mjs
# under Node and in headless Chromium (tests/web/bench.mjs); then the
# viewer in Chromium, from a stream's first byte to its first picture.
# Prints markdown tables; times in ms (median, best).
set -eu
BIN=${1:-build/bin}
WEB=${2:-build/web}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
for b in 3000 12000 48000; do
    "$BIN/bench_decode" $b 30 blob cdf97 "$T/s$b.sgi" |
        sed 's/.*decode 513x513: median \([0-9.]*\) ms (best \([0-9.]*\)).*/\1 \2/' >"$T/native$b"
    node tools/bench_web.mjs "$WEB/sgi.wasm" "$T/s$b.sgi" 30 >"$T/node$b"
done
node tests/web/bench.mjs "$WEB" 30 "$T/s3000.sgi" "$T/s12000.sgi" "$T/s48000.sgi" >"$T/chromium"
echo "Decoding (ms, median and best of 30): the samples alone, then with the mesh a page draws (positions,"
echo "triangles, normals; native: none, bench_decode decodes the samples only)."
echo
echo "| stream | native | WebAssembly, Node | WebAssembly, Chromium | Chromium / native | Node, with the mesh | Chromium, with the mesh |"
echo "|---|---|---|---|---|---|---|"
for b in 3000 12000 48000; do
    echo "$(cat "$T/native$b") $(cat "$T/node$b") $(grep "^decode $T/s$b.sgi " "$T/chromium" | cut -d' ' -f3-)" |
        awk -v n="$(wc -c <"$T/s$b.sgi")" '{printf "| blob 513x513, %d B | %.2f (%.2f) | %.2f (%.2f) | %.2f (%.2f) | %.2f | %.2f (%.2f) | %.2f (%.2f) |\n", n, $1, $2, $3, $4, $7, $8, $7 / $1, $5, $6, $9, $10}'
done
echo
echo "The viewer in Chromium (web/viewer.html, its WebGL SwiftShader's software renderer here), from a"
echo "stream's first byte to its first geometry (decoded, with normals) and to its first picture drawn:"
echo
echo "| stream | sent whole: geometry | drawn | at 100 KB/s: geometry | drawn |"
echo "|---|---|---|---|---|"
for b in 3000 12000 48000; do
    f="$T/s$b.sgi"
    echo "$(grep "^first $f " "$T/chromium" | cut -d' ' -f3-) $(grep "^first-slow $f " "$T/chromium" | cut -d' ' -f3-)" |
        awk -v n="$(wc -c <"$f")" '{printf "| blob 513x513, %d B | %.0f | %.0f | %.0f | %.0f |\n", n, $1, $2, $3, $4}'
done
echo
echo "The .wasm: $(wc -c <"$WEB/sgi.wasm") bytes."
