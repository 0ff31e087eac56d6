#!/bin/sh
# bench_web.sh BIN WEB - the decoder built for WebAssembly against the
# native build, in the same run, on the same streams (part of `make
# bench`): a 513x513 blob at 3, 12 and 48 KB, 30 decodes each, the
# native bench_decode (with its AVX2 paths) and web/sgi.mjs under Node.
# Prints a markdown table; times in ms (median, best).
set -eu
BIN=${1:-build/bin}
WEB=${2:-build/web}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
echo "| stream | native: median (best) | WebAssembly under Node: median (best) | ratio of medians |"
echo "|---|---|---|---|"
for b in 3000 12000 48000; do
    nat=$("$BIN/bench_decode" $b 30 blob cdf97 "$T/s.sgi" |
        sed 's/.*decode 513x513: median \([0-9.]*\) ms (best \([0-9.]*\)).*/\1 \2/')
    web=$(node tools/bench_web.mjs "$WEB/sgi.wasm" "$T/s.sgi" 30 | awk '{print $2, $4}')
    echo "$nat $web" | awk -v b=$b -v n="$(wc -c <"$T/s.sgi")" \
        '{printf "| blob 513x513, %d B | %.2f (%.2f) | %.2f (%.2f) | %.2f |\n", n, $1, $2, $3, $4, $3 / $1}'
done
echo
echo "The .wasm: $(wc -c <"$WEB/sgi.wasm") bytes."
