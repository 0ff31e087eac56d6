#!/bin/sh
# web_tests.sh WEBDIR BIN - the decoder built for WebAssembly (make web),
# run by Node: its decodes of every pinned stream are the native decoder's,
# bit for bit (tests/pinned.txt); a stream cut short decodes to what the
# native decoder makes of the same prefix; a damaged, foreign or padded
# one gives its clear message and no part; streamed, a picture at each
# layer; the mesh it hands a page is sgi-decode's; the .wasm within 64 KiB.
# Then the viewer (web/viewer.html) in headless Chromium: each part drawn
# from the native decode (checksums), its silhouette sgi-render's; a slow
# stream drawn at each layer, its last picture the whole file's; a cut or
# damaged stream's message on the page; sgi-view's page opened from the disk.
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

# ---- the viewer in headless Chromium (tests/web/browser.mjs) ----
C=tests/fuzz/corpus
cases=""
for s in blob-257-2000 parts-blobby-65-900 holes-head-65-600; do
    "$BIN/sgi-decode" "$C/$s.sgi" -o "$T/$s.off" >/dev/null 2>&1
    "$BIN/sgi-render" "$T/$s.off" "$T/$s.png"
    cases="$cases $s=$C/$s.sgi,ref=$T/$s.png"
done
b=$C/blob-257-2000.sgi
n=$(wc -c <"$b")
head -c $((n / 2)) "$b" >"$T/half.sgi"
head -c 20 "$b" >"$T/headcut.sgi"
cp "$b" "$T/flipped.sgi"
printf '\377' | dd of="$T/flipped.sgi" bs=1 seek=$((n - 100)) conv=notrunc 2>/dev/null
"$BIN/sgi-view" "$C/parts-blobby-65-900.sgi" -o "$T/page.html" >/dev/null
node tests/web/browser.mjs "$WEB" $cases "slow=$b,slow=16/40,same=blob-257-2000" \
    "half=$T/half.sgi" "headcut=$T/headcut.sgi" "flipped=$T/flipped.sgi" \
    "page=$T/page.html,html,same=parts-blobby-65-900" >"$T/b" 2>&1
field() { sed -n "s/^$1 .* $2 \([^ ]*\).*/\1/p" "$T/b"; }
native() { "$BIN/sgi-decode" "$1" --checksum 2>/dev/null | awk '{print $NF}' | paste -sd, -; }
for s in blob-257-2000 parts-blobby-65-900 holes-head-65-600; do
    want=$(native "$C/$s.sgi")
    check "browser: $s drawn from the native decode ($want): $(field $s sums)" '[ "$(field $s sums)" = "$want" ]'
    iou=$(sed -n "s/^$s iou //p" "$T/b")
    check "browser: $s's silhouette is sgi-render's (IoU ${iou:-none}, at least 0.97)" \
        'awk -v x="${iou:-0}" "BEGIN { exit !(x >= 0.97) }"'
done
layers=$(node tests/web/stream.mjs "$WEB/sgi.wasm" "$b" 16 | grep -c '^layer ')
frames=$(field slow frames)
check "browser: streamed 16 bytes at a time, 40 ms apart, a picture at each of its $layers layers ($(field slow layers))" \
    '[ "$(field slow layers)" = "$layers" ]'
check "browser: each layer drawn before the next came (frames $frames)" \
    'echo "$frames" | tr , "\n" | awk "NR > 1 && \$1 <= p { bad = 1 } { p = \$1 } END { exit bad || NR < 2 }"'
check "browser: the last picture is the whole file's (differing pixels: $(sed -n 's/^slow same //p' "$T/b"))" \
    '[ "$(field slow sums)" = "$(native "$b")" ] && [ "$(sed -n "s/^slow same //p" "$T/b")" = 0.00000 ]'
check "browser: half a stream drawn as the native decoder decodes it, and said" \
    '[ "$(field half sums)" = "$(native "$T/half.sgi")" ] && grep -q "^half status 2 .* class error message .*half: stream cut short" "$T/b"'
check "browser: a stream cut in its header: a message, no picture" \
    'grep -q "^headcut status error .* class error message sgi: .*headcut: [a-z]" "$T/b"'
check "browser: a damaged stream: the integrity check's message" \
    'grep -q "^flipped status error .* class error message sgi: .*integrity check failed" "$T/b"'
check "browser: sgi-view's page, opened from the disk: the native decode, the server's picture" \
    '[ "$(field page sums)" = "$(native "$C/parts-blobby-65-900.sgi")" ] && grep -qx "page same 0.00000" "$T/b"'
"$BIN/sgi-view" "$T/headcut.sgi" -o "$T/bad.html" 2>"$T/e"
check "sgi-view: a cut stream refused ($(cat "$T/e"))" '[ $? -eq 1 ] && [ ! -e "$T/bad.html" ] && [ -s "$T/e" ]'
[ "$fail" -eq 0 ] || sed 's/^/  browser: /' "$T/b"

echo "web: $pass passed, $fail failed"
[ "$fail" -eq 0 ] && [ "$pass" -eq 35 ] # every check ran
