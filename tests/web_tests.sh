#!/bin/sh
# web_tests.sh WEBDIR BIN - the decoder built for WebAssembly (make web),
# run by Node: its decodes of every pinned stream are the native decoder's,
# bit for bit (tests/pinned.txt); a stream cut short decodes to what the
# native decoder makes of the same prefix; a damaged, foreign or padded
# one gives its clear message and no part; streamed, a picture at each
# layer; the mesh it hands a page is sgi-decode's; the .wasm within 64 KiB.
set -u
WEB=${1:-build/web}
BIN=${2:-build/bin}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
check() { if eval "$2"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $1"; fi; }

size=$(wc -c <"$WEB/sgi.wasm")
check "the .wasm is $size bytes, at most 65536" '[ "$size" -le 65536 ]'

node tests/web/pinned.mjs "$WEB/sgi.wasm" tests/fuzz/corpus >"$T/now" 2>"$T/err"
grep -v '^#' tests/pinned.txt >"$T/want"
check "every pinned decode, bit for bit ($(grep -cxFf "$T/want" "$T/now") of $(wc -l <"$T/want"))" \
    'cmp -s "$T/want" "$T/now"'

for s in tests/fuzz/corpus/blob-257-2000.sgi tests/fuzz/corpus/parts-blobby-65-900.sgi; do
    [ -f "$s" ] || { check "$s is in the corpus" false; continue; }
    node tests/web/robust.mjs "$WEB/sgi.wasm" "$s" >"$T/r" 2>&1
    n=$(basename "$s" .sgi)
    line() { grep "^$1 " "$T/r"; }
    check "$n: whole decodes" 'line whole | grep -q "^whole 0 "'
    half=$(wc -c <"$s")
    head -c $((half / 2)) "$s" >"$T/half.sgi"
    native=$("$BIN/sgi-decode" "$T/half.sgi" --checksum 2>/dev/null | tail -1 | awk '{print $NF}')
    check "$n: half of it decodes as the native decoder decodes it ($native)" \
        'line half | grep -q "^half 2 [1-9][0-9]* $native "'
    check "$n: cut in its header: need more" 'line header-cut | grep -q "^header-cut 1 0 "'
    check "$n: nothing: need more" 'line empty | grep -q "^empty 1 0 "'
    check "$n: a bit flipped: the integrity check says so" 'line flipped | grep -q "^flipped -6 .* integrity check failed"'
    check "$n: not sgi: said so" 'line magic | grep -q "^magic -2 0 - "'
    check "$n: bytes past its end: said so" 'line padded | grep -q "^padded -7 "'
done

# streaming: fed in pieces of 16 bytes (less than any two layer ends
# apart), a picture at every layer's end, each its prefix's decode, the
# last the whole file's
for s in tests/fuzz/corpus/blob-257-2000.sgi tests/fuzz/corpus/parts-blobby-65-900.sgi; do
    node tests/web/stream.mjs "$WEB/sgi.wasm" "$s" 16 >"$T/s" 2>&1
    check "$(basename "$s" .sgi) streamed: $(grep -c '^layer ' "$T/s") pictures, $(tail -1 "$T/s")" \
        '[ "$(tail -1 "$T/s")" = ok ]'
done

# the mesh a page draws is sgi-decode's: closed, of parts, with holes
for s in blob-257-2000 parts-blobby-65-900 holes-head-65-600; do
    "$BIN/sgi-decode" "tests/fuzz/corpus/$s.sgi" -o "$T/$s.off" 2>/dev/null
    node tests/web/mesh.mjs "$WEB/sgi.wasm" "tests/fuzz/corpus/$s.sgi" "$T/$s.off" >"$T/m" 2>&1
    check "$s: the page's mesh is sgi-decode's: $(cat "$T/m")" 'grep -q "^ok" "$T/m"'
done

echo "web: $pass passed, $fail failed"
[ "$fail" -eq 0 ] && [ "$pass" -eq 21 ] # every check ran
