#!/bin/sh
# install_test.sh - building and installing as users do:
#   1. `make install PREFIX=...` in this tree gives the tools, the headers,
#      the static decoder library and a pkg-config file;
#   2. on a clean copy of the sources, as a user who is not root (nobody,
#      when this runs as root), with apt-get and dpkg absent from PATH and
#      pkg-config seeing none of the tools' libraries: `make lib` builds
#      libsgidec.a, touching a header rebuilds only what includes it, and
#      `make install` installs the decoder and names the packages of the
#      tools it could not build;
#   3. a program builds against each installed library with
#      `pkg-config --cflags --libs sgidec`, and runs.
set -u
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
chmod 755 "$T"
pass=0
fail=0
check() { if eval "$2"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $1"; fi; }

# uses PREFIX: a program against the decoder installed under PREFIX
uses() {
    flags=$(PKG_CONFIG_PATH="$1/lib/pkgconfig" pkg-config --cflags --libs sgidec)
    check "pkg-config knows sgidec in $1" '[ -n "$flags" ]'
    rm -f "$T/use"
    # shellcheck disable=SC2086 # pkg-config's words
    cc -std=c99 "$T/use.c" $flags -o "$T/use" 2>"$T/cc.log"
    check "a program builds against the decoder in $1" '[ -x "$T/use" ]'
    check "and runs" '"$T/use" | grep -q "^0 integrity check failed"'
}
cat >"$T/use.c" <<'C'
#include <sgi_decoder.h>
#include <stdio.h>
int main(void)
{
    static int32_t buf[5 * 5 * 3];
    sgi_decoder d;
    int st = sgi_decoder_init(&d, buf, sizeof buf, 0);
    printf("%d %s\n", st, sgi_status_str(SGI_ERR_CRC));
    return st;
}
C

# 1. this tree
timeout 600 make -s install PREFIX="$T/usr" >"$T/log" 2>&1
check "make install" '[ $? -eq 0 ]'
for f in bin/sgi-encode bin/sgi-decode bin/sgi-info bin/sgi-flash include/sgi/sgi_decoder.h lib/libsgidec.a \
         lib/pkgconfig/sgidec.pc; do
    check "installed $f" '[ -e "$T/usr/$f" ]'
done
uses "$T/usr"

# 2. a user's machine: a clean copy, not root, no package tools
mkdir "$T/src" "$T/bin" "$T/empty" "$T/user"
tar -cf - --exclude=./build --exclude=./meshes --exclude=./.git . | tar -C "$T/src" -xf -
for d in /usr/local/bin /usr/bin /bin; do
    for p in "$d"/*; do
        case ${p##*/} in apt | apt-* | dpkg | dpkg-*) continue ;; esac
        [ -e "$T/bin/${p##*/}" ] || ln -s "$p" "$T/bin/${p##*/}"
    done
done
as_user() { # the command in the copy, as the user
    if [ "$(id -u)" = 0 ]; then
        chown -R nobody "$T/src" "$T/empty" "$T/user"
        setpriv --reuid=nobody --regid=nogroup --clear-groups env -i HOME="$T/empty" PATH="$T/bin" \
            PKG_CONFIG_LIBDIR="$T/empty" sh -c "cd '$T/src' && $1"
    else
        env -i HOME="$T/empty" PATH="$T/bin" PKG_CONFIG_LIBDIR="$T/empty" sh -c "cd '$T/src' && $1"
    fi
}
check "apt-get and dpkg are not on the user's PATH" \
    '! PATH="$T/bin" command -v apt-get >/dev/null && ! PATH="$T/bin" command -v dpkg >/dev/null'
as_user 'make lib' >"$T/lib.log" 2>&1
check "make lib as a user without package tools" '[ $? -eq 0 ] && [ -f "$T/src/build/lib/libsgidec.a" ]'
check "make lib builds the decoder only" '! grep -q "encoder/\|host/" "$T/lib.log"'
# the decoder's .c files that include mask.h (no header includes it)
want=$(grep -l '#include "mask.h"' "$T/src"/decoder/*.c | wc -l)
got=$(as_user 'touch decoder/mask.h && make -n lib' | grep -c ' -c ')
check "touching decoder/mask.h rebuilds the $want objects that include it (got $got)" '[ "$got" -eq "$want" ]'
as_user "make install PREFIX='$T/user'" >"$T/inst.log" 2>&1
check "make install as a user without the tools' packages" '[ $? -eq 0 ]'
check "it names the packages of the tools it did not build" 'grep -q "not built.*libopenmesh-dev" "$T/inst.log"'
for f in include/sgi/sgi_decoder.h include/sgi/sgi_format.h lib/libsgidec.a lib/pkgconfig/sgidec.pc; do
    check "installed $f" '[ -e "$T/user/$f" ]'
done
check "and no tool" '[ ! -e "$T/user/bin/sgi-encode" ]'
uses "$T/user"
as_user 'make -s deps' >"$T/deps.log" 2>&1
check "make deps without dpkg says so" '[ $? -ne 0 ] && grep -q "no dpkg here" "$T/deps.log"'

echo "install: $pass passed, $fail failed"
[ "$fail" -eq 0 ] && [ "$pass" -eq 26 ] # every check ran
