#!/bin/sh
# debs.sh - the Debian packages a make target needs.
#   debs.sh install PKG...        install those that are missing (as root;
#                                 quiet when every one is there)
#   debs.sh need TARGET PKG...    fail, naming them, if any is missing
# Only `make deps`, `make demo` and `make test` install; the other targets
# that need packages say which and stop.  Without dpkg (not Debian) nothing
# can be told, so `need` lets the build try.
set -eu
mode=$1
shift
[ "$mode" = need ] && { target=$1; shift; }

missing() {
    for p in "$@"; do
        dpkg-query -W -f='${Status}\n' "$p" 2>/dev/null | grep -q 'ok installed' || echo "$p"
    done
}

if ! command -v dpkg-query >/dev/null 2>&1; then
    [ "$mode" = need ] && exit 0
    echo "make deps: no dpkg here; install by hand what docs/BUILD.md lists: $*" >&2
    exit 1
fi
m=$(missing "$@" | tr '\n' ' ')
[ -z "$m" ] && exit 0
case $mode in
need)
    echo "$target needs the Debian packages: $m(make deps installs them, as root)" >&2
    exit 1 ;;
install)
    echo "installing: $m"
    if [ "$(id -u)" != 0 ]; then
        echo "make deps: run as root to install packages" >&2
        exit 1
    fi
    export DEBIAN_FRONTEND=noninteractive
    # shellcheck disable=SC2086 # one word per package
    apt-get update -qq && apt-get install -y -qq --no-install-recommends $m >/dev/null ;;
*)
    echo "debs.sh: unknown mode $mode" >&2
    exit 2 ;;
esac
