#!/bin/sh
# run_tests.sh TEST... - runs the test programs in $BIN/tests and the CLI
# tests, then prints one closing line "N passed, N failed".
pass=0
fail=0
for t in "$@"; do
    if "$BIN/tests/$t"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAILED: $t"; fi
done
if BIN="$BIN" sh tests/cli_tests.sh; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAILED: cli_tests"; fi
if BIN="$BIN" sh tests/robust_tests.sh; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAILED: robust_tests"; fi
if sh tests/pinned_tests.sh "$BIN"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAILED: pinned_tests"; fi
# the format's step tables (9/7 and Butterfly) are what their program computes
for w in cdf97 butterfly; do
    inc=include/sgi_step_table$([ $w = butterfly ] && echo _bfly).inc
    if "$BIN/gen_step_table" $([ $w = butterfly ] && echo butterfly) | cmp -s - $inc; then pass=$((pass + 1)); else
        fail=$((fail + 1)); echo "FAILED: $inc is not what tools/gen_step_table.c computes"; fi
done
# every planted bug of make mutate still applies
if sh tests/check_mutations.sh; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAILED: check_mutations"; fi
# the install check builds the default tree, so it runs once, not under sanitizers
if [ -z "${SKIP_INSTALL_TEST:-}" ]; then
    if sh tests/install_test.sh; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAILED: install_test"; fi
fi
echo "suites: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
