#!/bin/sh
# mutate.sh [NAME...] - `make mutate`: plants each mutation of
# tests/mutations.txt (or the ones named) in a scratch copy of the tree, one
# at a time, rebuilds, runs the suites the mutation names until one catches
# it, and says which.  Fails if a mutation survives, does not apply, or does
# not build.  Two scratch copies share the work on two cores.
# MUTATE_LIST=FILE runs the blocks of another list (`make mutate-gen`: the
# generated mutants of tools/mutgen.pl, whose `line:` field says where the
# `find:` text must stand); MUTATE_OUT=DIR works there.
set -u
LIST=${MUTATE_LIST:-tests/mutations.txt}
OUT=${MUTATE_OUT:-build/mutate}
JOBS=${MUTATE_JOBS:-2}
T0=$(date +%s)
rm -rf "$OUT"
mkdir -p "$OUT"

# the mutations as one line each:
# name<TAB>file<TAB>tests<TAB>find<TAB>replace<TAB>what<TAB>line (0: anywhere)
awk -F': ' '
    /^name: / {name = substr($0, 7); line = 0} /^what: / {what = substr($0, 7)}
    /^file: / {file = substr($0, 7)} /^find: / {find = substr($0, 7)}
    /^line: / {line = substr($0, 7) + 0}
    /^replace: / {rep = substr($0, 10)}
    /^tests: / {print name "\t" file "\t" substr($0, 8) "\t" find "\t" rep "\t" what "\t" line}' "$LIST" >"$OUT/all"
if [ $# -gt 0 ]; then
    for n in "$@"; do awk -F'\t' -v n="$n" '$1 == n' "$OUT/all"; done >"$OUT/chosen"
else
    cp "$OUT/all" "$OUT/chosen"
fi
total=$(wc -l <"$OUT/chosen")
[ "$total" -gt 0 ] || { echo "mutate: no mutation named $*"; exit 2; }

TESTS=$(sed -n 's/^TESTS := //p' Makefile)
# a scratch copy of the tree as it is (tracked and new files, not build/)
copy() {
    mkdir -p "$1"
    git ls-files -co --exclude-standard -z | grep -zv '^meshes/' | tar --null -T - -cf - | tar -xf - -C "$1"
    ln -s "$(pwd)/meshes" "$1/meshes"
    # the browser tests' npm packages (installed by make, not tracked)
    [ -d tests/web/node_modules ] && ln -s "$(pwd)/tests/web/node_modules" "$1/tests/web/node_modules"
    return 0
}
build() { # in a scratch copy
    make -s all $(for t in $TESTS; do echo build/bin/tests/$t; done) >build.log 2>&1
}
# asan:SUITE runs SUITE in the sanitizer tree (built on demand in the
# scratch copy, as `make sanitize` builds it): for the mutants whose bug is
# a read or write out of bounds or a leak, which only the sanitizers see
asan_build() {
    make -s BUILD=build/asan CFLAGS="-O1 -g" CXXFLAGS="-O1 -g" \
        SAN="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer" \
        all $(for t in $TESTS; do echo build/asan/bin/tests/$t; done) >asan.log 2>&1
}
# a suite that runs past MUTATE_TIMEOUT seconds (a mutant that hangs) fails
TMO=${MUTATE_TIMEOUT:-600}
suite() { # SUITE: 0 if it passes
    case $1 in
    unit:*) timeout "$TMO" "build/bin/tests/${1#unit:}" ;;
    cli) BIN=build/bin timeout "$TMO" sh tests/cli_tests.sh ;;
    robust) BIN=build/bin timeout "$TMO" sh tests/robust_tests.sh ;;
    pinned) timeout "$TMO" sh tests/pinned_tests.sh build/bin ;;
    usb) timeout "$TMO" sh tests/usb_tests.sh build/bin ;;
    usb-qemu) USB_MODE=qemu timeout $((TMO * 2)) sh tests/usb_tests.sh build/bin ;;
    qemu) timeout $((TMO * 3 / 2)) sh tests/qemu_tests.sh build/bin ;;
    arm) timeout "$TMO" sh tests/check_arm.sh ;;
    web) make -s web web-three >/dev/null 2>&1 && timeout "$TMO" sh tests/web_tests.sh build/web build/bin ;;
    asan:unit:*) asan_build && ASAN_OPTIONS=verify_asan_link_order=0 timeout "$TMO" "build/asan/bin/tests/${1#asan:unit:}" ;;
    asan:usb) asan_build && ASAN_OPTIONS=verify_asan_link_order=0 timeout "$TMO" sh tests/usb_tests.sh build/asan/bin ;;
    asan:robust) asan_build && SANITIZED=1 ASAN_OPTIONS=verify_asan_link_order=0 BIN=build/asan/bin timeout "$TMO" sh tests/robust_tests.sh ;;
    asan:pinned) asan_build && ASAN_OPTIONS=verify_asan_link_order=0 timeout "$TMO" sh tests/pinned_tests.sh build/asan/bin ;;
    asan:cli) asan_build && SANITIZED=1 ASAN_OPTIONS=verify_asan_link_order=0 BIN=build/asan/bin timeout "$TMO" sh tests/cli_tests.sh ;;
    *) echo "mutate: unknown suite $1" >&2; return 0 ;;
    esac
}

# worker K: every JOBS-th mutation from the K-th, in scratch copy K
worker() {
    dir=$OUT/src$1
    copy "$dir"
    (cd "$dir" && build) || { echo "mutate: the unmutated tree does not build" >"$OUT/result$1"; return; }
    awk -F'\t' -v k="$1" -v j="$JOBS" 'NR % j == k % j' "$OUT/chosen" | while IFS='	' read -r name file tests find rep what line; do
        (
            cd "$dir" || exit
            cp "$file" "$file.orig"
            # where the text stands: anywhere in the file, or on its line
            n=$(FIND="$find" awk -v at="$line" 'BEGIN {f = ENVIRON["FIND"]}
                at == 0 || NR == at {s = $0; while ((i = index(s, f)) > 0) {c++; s = substr(s, i + length(f))}}
                END {print c + 0}' "$file")
            if [ "$n" -ne 1 ]; then
                echo "ERROR $name: the text to replace occurs $n times in $file${line:+ (line $line)}"
                exit
            fi
            FIND="$find" REP="$rep" awk -v at="$line" 'BEGIN {f = ENVIRON["FIND"]; r = ENVIRON["REP"]}
                at == 0 || NR == at {i = index($0, f); if (i) $0 = substr($0, 1, i - 1) r substr($0, i + length(f))}
                {print}' "$file.orig" >"$file"
            if ! build </dev/null; then
                echo "ERROR $name: does not build ($(grep -m1 error build.log))"
            else
                killers=""
                for s in $tests; do
                    suite "$s" >"suite.log" 2>&1 </dev/null || { killers=" $s"; break; }
                done
                if [ -n "$killers" ]; then echo "KILLED $name:$killers"; else echo "SURVIVED $name ($what)"; fi
            fi
            cp "$file.orig" "$file"
            rm -f "$file.orig"
        ) | tee -a "$OUT/result$1"
    done
}
echo "mutate: $total mutations, $JOBS at a time"
k=1
while [ "$k" -le "$JOBS" ]; do
    worker "$k" &
    k=$((k + 1))
done
wait
cat "$OUT"/result* >"$OUT/results"
killed=$(grep -c '^KILLED' "$OUT/results")
survived=$(grep -c '^SURVIVED' "$OUT/results")
errors=$(grep -vc '^KILLED\|^SURVIVED' "$OUT/results")
echo "mutate: $total mutations: $killed killed, $survived survived, $errors errors" \
    "($(( ($(date +%s) - T0 + 59) / 60 )) min)"
# by part, for names gen-PART-NNN (the generated mutants)
awk '{n = $2; sub(/:.*/, "", n); if (n !~ /^gen-[a-z_]+-[0-9]+$/) next; sub(/^gen-/, "", n); sub(/-[0-9]+$/, "", n)
      t[n]++; if ($1 == "KILLED") k[n]++; if ($1 == "SURVIVED") s[n]++}
     END {for (p in t) printf "mutate: %-9s %3d mutants, %3d killed, %3d survived, %3d not built (%.0f%% of those built killed)\n",
          p, t[p], k[p], s[p], t[p] - k[p] - s[p], 100 * k[p] / (k[p] + s[p] > 0 ? k[p] + s[p] : 1)}' "$OUT/results" | sort
# MUTATE_TRIAGE=FILE (the generated run): a survivor passes only when the
# file explains it as an equivalent mutant (a line: file, find, replace and
# why, tab-separated, so that it holds wherever the line moves); a mutant
# that does not build is the compiler's kill
if [ -n "${MUTATE_TRIAGE:-}" ]; then
    unexplained=$(grep '^SURVIVED' "$OUT/results" | awk '{print $2}' | while read -r n; do
        awk -F'\t' -v n="$n" 'NR == FNR {if ($1 == n) key = $2 "\t" $4 "\t" $5; next}
            $0 !~ /^#/ && ($1 "\t" $2 "\t" $3) == key {found = 1} END {exit !found}' \
            "$OUT/chosen" "$MUTATE_TRIAGE" || echo "$n"; done)
    if [ -n "$unexplained" ]; then
        echo "mutate: survivors that $MUTATE_TRIAGE does not explain:" $unexplained
        exit 1
    fi
    echo "mutate: every survivor is an equivalent mutant of $MUTATE_TRIAGE"
    exit 0
fi
[ "$killed" -eq "$total" ]
