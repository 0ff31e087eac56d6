#!/bin/sh
# check_mutations.sh [LIST] - every mutation of tests/mutations.txt still
# applies as `make mutate` applies it: its `find:` text stands exactly once
# in its file (on its `line:` when it has one), so that no planted bug goes
# stale unseen.
set -u
LIST=${1:-tests/mutations.txt}
T=$(mktemp)
trap 'rm -f "$T"' EXIT
awk '/^name: /{n = substr($0, 7); l = 0} /^file: /{f = substr($0, 7)} /^line: /{l = substr($0, 7) + 0}
     /^find: /{x = substr($0, 7)} /^tests: /{print n "\t" f "\t" l "\t" x}' "$LIST" >"$T"
bad=0 n=0
while IFS='	' read -r name file line find; do
    n=$((n + 1))
    c=$(FIND="$find" awk -v at="$line" 'BEGIN {f = ENVIRON["FIND"]}
        at == 0 || NR == at {s = $0; while ((i = index(s, f)) > 0) {c++; s = substr(s, i + length(f))}}
        END {print c + 0}' "$file" 2>/dev/null)
    if [ "${c:-0}" -ne 1 ]; then
        printf 'check_mutations: %s: its text occurs %s times in %s%s: %s\n' "$name" "${c:-0}" "$file" \
            "$([ "$line" -gt 0 ] && echo " (line $line)")" "$find"
        bad=1
    fi
done <"$T"
[ "$n" -gt 0 ] || { echo "check_mutations: no mutation in $LIST"; exit 1; }
[ "$bad" -eq 0 ] && echo "mutations: all $n apply"
