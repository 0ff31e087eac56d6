#!/bin/sh
# fetch_meshes.sh DIR - extracts the test meshes (data/meshes/*.off) of the
# Debian package libcgal-demo into DIR.  The package is downloaded, not
# installed; nothing is committed.  Idempotent.
set -eu
dir=${1:-meshes}
[ -f "$dir/.complete" ] && exit 0
mkdir -p "$dir"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
(cd "$work" && apt-get download libcgal-demo >/dev/null 2>&1) || {
    # the package lists may be missing on a fresh machine
    if [ "$(id -u)" = 0 ]; then apt-get update -qq >/dev/null; fi
    (cd "$work" && apt-get download libcgal-demo >/dev/null)
}
dpkg-deb -x "$work"/libcgal-demo_*.deb "$work/pkg"
tar -xzf "$work/pkg/usr/share/doc/libcgal-dev/data.tar.gz" -C "$work" --wildcards 'data/meshes/*.off'
mv "$work"/data/meshes/*.off "$dir/"
touch "$dir/.complete"
echo "meshes: $(ls "$dir"/*.off | wc -l) OFF files in $dir"
