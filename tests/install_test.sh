#!/bin/sh
# install_test.sh - `make install PREFIX=...` gives tools, headers, the static
# decoder library and a pkg-config file a program can build against.
set -u
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
check() { if eval "$2"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $1"; fi; }
timeout 600 make -s install PREFIX="$T/usr" >"$T/log" 2>&1
check "make install" '[ $? -eq 0 ]'
for f in bin/sgi-encode bin/sgi-decode bin/sgi-info bin/sgi-flash include/sgi/sgi_decoder.h lib/libsgidec.a \
         lib/pkgconfig/sgidec.pc; do
    check "installed $f" '[ -e "$T/usr/$f" ]'
done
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
flags=$(PKG_CONFIG_PATH="$T/usr/lib/pkgconfig" pkg-config --cflags --libs sgidec)
check "pkg-config knows sgidec" '[ -n "$flags" ]'
cc -std=c99 "$T/use.c" $flags -o "$T/use" 2>"$T/cc.log"
check "a program builds against the installed decoder" '[ -x "$T/use" ]'
check "and runs" '"$T/use" | grep -q "^0 integrity check failed"'
echo "install: $pass passed, $fail failed"
[ "$fail" -eq 0 ] && [ "$pass" -eq 11 ] # every check ran
