#!/bin/sh
# run-tests.sh - run every test executable (plain and sanitized) and check script, then print one summary line
set -u
BUILD=${BUILD:-build}
LOGS="$BUILD/test-logs"
mkdir -p "$LOGS"
passed=0; failed=0; skipped=0; failed_names=""
export ASAN_OPTIONS="abort_on_error=0:detect_leaks=1:halt_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"

count_cmocka() { # $1 log: adds cmocka's own PASSED/FAILED counts
    p=$(sed -n 's/^\[  PASSED  \] \([0-9]*\) test.*/\1/p' "$1" | tail -n 1)
    f=$(sed -n 's/^\[  FAILED  \] \([0-9]*\) test.*/\1/p' "$1" | tail -n 1)
    echo "${p:-0} ${f:-0}"
}

run_one() { # $1 label, $2.. command
    label=$1; shift
    log="$LOGS/$(echo "$label" | tr '/ ' '__').log"
    start=$(date +%s)
    timeout 1200 "$@" >"$log" 2>&1
    rc=$?
    secs=$(( $(date +%s) - start ))
    set -- $(count_cmocka "$log")
    cp=$1; cf=$2
    if [ $rc -eq 77 ]; then
        skipped=$((skipped + 1)); echo "SKIP  $label ($(tail -n 1 "$log"))"; return
    fi
    if [ $rc -eq 0 ] && [ "$cf" = 0 ]; then
        [ "$cp" = 0 ] && cp=1
        passed=$((passed + cp)); echo "PASS  $label ($cp, ${secs}s)"
    else
        [ "$cf" = 0 ] && cf=1
        passed=$((passed + cp)); failed=$((failed + cf)); failed_names="$failed_names $label"
        echo "FAIL  $label (exit $rc, ${secs}s); last lines of $log:"
        tail -n 25 "$log" | sed 's/^/    | /'
    fi
}

# only the tests whose source is in the tree (a stale binary in $BUILD is not a test)
for v in host asan; do
    for src in tests/test_*.c; do
        [ -f "$src" ] || continue
        name=$(basename "$src" .c)
        if [ -x "$BUILD/$v/tests/$name" ]; then run_one "$v/$name" "$BUILD/$v/tests/$name"
        else failed=$((failed + 1)); failed_names="$failed_names $v/$name"; echo "FAIL  $v/$name (not built)"; fi
    done
done
for s in tests/check_*.sh; do [ -f "$s" ] && run_one "$(basename "$s" .sh)" sh "$s"; done

[ -n "$failed_names" ] && echo "failed:$failed_names"
[ $skipped -gt 0 ] && echo "skipped suites: $skipped"
echo "tests: $passed passed, $failed failed"
[ $failed -eq 0 ] && [ $passed -gt 0 ]
