#!/bin/sh
# run.sh - run every libFuzzer target of tests/fuzz/ from its seed corpus, one summary line each (make fuzz, check_fuzz.sh)
# SPDX-License-Identifier: MIT
# usage: run.sh time SECS   each target for SECS s; the working corpus grows in $BUILD/fuzz/corpus/<target>
#        run.sh runs N      each target for N executions with -seed=1 from an empty working corpus: the same
#                           inputs every time (no corpus reload, and no address randomisation, as the compare
#                           operands libFuzzer learns from include addresses)
# Per target: tests/fuzz/corpus/<target>/ the seeds (never written), tests/fuzz/<target>.dict a
# dictionary, tests/fuzz/<target>.flags more libFuzzer flags ('#' lines are comments).
# The line: executions (stat::number_of_executed_units), the last cov:/ft:/corp: libFuzzer printed, and
# "of N edges", N the coverage counters it loaded (the parser's sources; tests/fuzz.mk leaves the target's
# own checks uninstrumented).
# Exit 0 when every target ran without a crash, else 1 (a crashing input is kept in $BUILD/fuzz/crashes/).
set -u
BUILD=${BUILD:-build}
mode=${1:-}; amount=${2:-}
case "$mode" in
time) ;; runs) ;; *) echo "usage: $0 time SECS | runs N" >&2; exit 2 ;;
esac
case "$amount" in ''|*[!0-9]*) echo "run.sh: '$amount' is not a whole number" >&2; exit 2 ;; esac
mkdir -p "$BUILD/fuzz/crashes" "$BUILD/fuzz/logs"
fixed=""
if [ "$mode" = runs ] && setarch "$(uname -m)" -R true 2>/dev/null; then fixed="setarch $(uname -m) -R"; fi
bad=0; n=0
for src in tests/fuzz/fuzz_*.c; do
    name=$(basename "$src" .c)
    bin="$BUILD/fuzz/$name"
    seeds="tests/fuzz/corpus/$name"
    log="$BUILD/fuzz/logs/$name.log"
    if [ ! -x "$bin" ]; then echo "fuzz: $name: $bin not built"; bad=1; continue; fi
    if [ ! -d "$seeds" ]; then echo "fuzz: $name: no seed corpus $seeds"; bad=1; continue; fi
    if [ "$mode" = time ]; then
        work="$BUILD/fuzz/corpus/$name"; limit="-max_total_time=$amount"
    else
        work="$BUILD/fuzz/smoke/$name"; rm -rf "$work"; limit="-runs=$amount -seed=1 -reload=0"
    fi
    mkdir -p "$work"
    dict=""; [ -f "tests/fuzz/$name.dict" ] && dict="-dict=tests/fuzz/$name.dict"
    flags=""; [ -f "tests/fuzz/$name.flags" ] && flags=$(grep -v '^#' "tests/fuzz/$name.flags")
    # shellcheck disable=SC2086 # the flag lists split into words on purpose
    $fixed "$bin" $limit $dict $flags -print_final_stats=1 -timeout=20 -artifact_prefix="$BUILD/fuzz/crashes/$name-" \
        "$work" "$seeds" >"$log" 2>&1
    rc=$?
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
    edges=$(sed -n 's/^INFO: Loaded [0-9]* modules *(\([0-9]*\) inline 8-bit counters).*/\1/p' "$log" | head -n 1)
    cov=$(grep -E '^#[0-9]+.* cov: ' "$log" | tail -n 1 |
          sed -n "s/.* cov: \([0-9]*\) ft: \([0-9]*\) corp: \([0-9]*\).*/cov \1 of ${edges:-?} edges, ft \2, corpus \3/p")
    n=$((n + 1))
    if [ $rc -ne 0 ] || [ -z "$execs" ] || [ "$execs" = 0 ]; then
        bad=1
        echo "fuzz: $name: FAILED (exit $rc) after ${execs:-?} executions; $log ends:"
        grep -E 'invariant failed|ERROR: |SUMMARY: |Test unit written' "$log" | head -n 8 | sed 's/^/    | /'
        tail -n 5 "$log" | sed 's/^/    | /'
    else
        if [ "$mode" = time ]; then how="in $amount s"; else how="(-runs=$amount -seed=1)"; fi
        echo "fuzz: $name: $execs executions $how, ${cov:-cov ?}, 0 crashes"
    fi
done
[ $n -gt 0 ] || { echo "fuzz: no target in tests/fuzz/"; exit 1; }
exit $bad
