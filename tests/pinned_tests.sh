#!/bin/sh
# pinned_tests.sh BIN - the decoder's exact output on every checked-in test
# stream (the whole streams of tests/fuzz/corpus), at its finest level and
# at level 1: a change in any decoded sample changes a checksum here.  A
# deliberate format change updates tests/pinned.txt in the same commit, and
# says why: `sh tests/pinned_tests.sh BIN --update` rewrites it.
set -u
BIN=${1:-build/bin}
PINS=tests/pinned.txt
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
: >"$T/now"
for f in tests/fuzz/corpus/*.sgi; do
    "$BIN/sgi-info" "$f" >/dev/null 2>&1 || continue # prefixes and damaged streams
    for level in finest 1; do
        if [ $level = finest ]; then
            timeout 60 "$BIN/sgi-decode" "$f" --checksum >"$T/out" 2>&1
        else
            timeout 60 "$BIN/sgi-decode" "$f" --checksum --level 1 >"$T/out" 2>&1
        fi || { echo "pinned: $f does not decode: $(cat "$T/out")"; exit 1; }
        sed "s|^|$(basename "$f") |" "$T/out" >>"$T/now" # a line a part
    done
done
if [ "${2:-}" = --update ]; then
    { echo "# FILE grid N level L checksum CRC (sh tests/pinned_tests.sh BIN --update)"; cat "$T/now"; } >"$PINS"
    echo "pinned: $(wc -l <"$T/now") decodes written to $PINS"
    exit 0
fi
grep -v '^#' "$PINS" >"$T/want"
pass=$(grep -cxFf "$T/want" "$T/now")
planned=$(wc -l <"$T/want")
if ! cmp -s "$T/want" "$T/now"; then
    diff "$T/want" "$T/now" | sed -n 's/^< /pinned: was /p; s/^> /pinned: now /p'
    echo "pinned: the decoder's output changed ($pass of $planned decodes as pinned)"
    exit 1
fi
echo "pinned: $pass passed, 0 failed"
