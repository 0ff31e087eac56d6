#!/bin/sh
# check_layers.sh - every #include "..." stays inside what its part may see
# (docs/DESIGN.md, the map):
#   decoder/          include/, decoder/, decoder/shared/
#   decoder/shared/   include/, decoder/shared/ (both sides compile it)
#   encoder/          include/, decoder/shared/, encoder/
#   host/             include/, host/, encoder/
#   firmware_demo/    include/, firmware_demo/ (and its qemu/ folder)
#   tools/X/          include/, host/, encoder/, firmware_demo/, tools/X/
#   tools/            include/, host/, encoder/, decoder/shared/
#   tests/            anything
# A header is looked for next to the file first, then in the part's folders,
# in that order; an include found only outside them, or not at all, fails.
# A path is allowed only downward into one of the part's own folders (the
# decoder includes "shared/scan.h", so that it builds with -Iinclude alone).
set -u
bad=0
n=0
# allowed FILE: the folders (and single headers) FILE's part may include
allowed() {
    case $1 in
    decoder/shared/*) echo "include decoder/shared" ;;
    decoder/*) echo "include decoder decoder/shared" ;;
    encoder/*) echo "include decoder/shared encoder encoder/mesh encoder/param encoder/remesh" ;;
    host/*) echo "include host encoder encoder/mesh encoder/param encoder/remesh" ;;
    firmware_demo/qemu/*) echo "include firmware_demo firmware_demo/qemu" ;;
    firmware_demo/*) echo "include firmware_demo" ;;
    tools/*/*) echo "include host encoder encoder/mesh encoder/param encoder/remesh firmware_demo $(dirname "$1")" ;;
    tools/*) echo "include host encoder encoder/mesh encoder/param encoder/remesh decoder/shared" ;;
    *) echo "" ;;
    esac
}
for f in $(git ls-files -co --exclude-standard 'decoder/*' 'encoder/*' 'host/*' 'firmware_demo/*' 'tools/*' |
    grep -E '\.(c|cc|h|hh|inc)$'); do
    [ -f "$f" ] || continue
    dirs=$(allowed "$f")
    for h in $(sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"\([^"]*\)".*/\1/p' "$f"); do
        n=$((n + 1))
        case $h in
        *..*) echo "check_layers: $f includes \"$h\": include by name, not by path"; bad=1; continue ;;
        */*) # a path down into a folder of the file's own part, so that the
             # part builds with -Iinclude alone (the decoder: shared/scan.h)
            sub="$(dirname "$f")/$(dirname "$h")"
            if [ -f "$(dirname "$f")/$h" ] && case " $dirs " in *" $sub "*) true ;; *) false ;; esac; then
                continue
            fi
            echo "check_layers: $f includes \"$h\": a path only into its own part's folders"; bad=1; continue ;;
        esac
        [ -f "$(dirname "$f")/$h" ] && continue
        found=""
        for d in $dirs; do
            case $d in
            *.h) [ "$(basename "$d")" = "$h" ] && found=$d ;;
            *) [ -f "$d/$h" ] && found=$d/$h ;;
            esac
            [ -n "$found" ] && break
        done
        if [ -z "$found" ]; then
            where=$(git ls-files -co --exclude-standard | grep -E "(^|/)$h\$" | head -3 | tr '\n' ' ')
            echo "check_layers: $f includes \"$h\" (${where:-found nowhere}), outside what its part may see: $dirs"
            bad=1
        fi
    done
done
if [ "$bad" -ne 0 ]; then
    echo "layers: the map in docs/DESIGN.md says which part may include which"
    exit 1
fi
echo "layers: $n includes checked, 0 cross a layer"
