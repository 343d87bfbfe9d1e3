#!/bin/sh
# coverage_run.sh - run the --coverage build (make coverage-build), print line coverage per folder, hold the floor
# usage: BUILD=build COV_FLOOR=90 COV_FOLDERS="firmware model hal/can hal/sim" sh tests/coverage_run.sh
# Runs every cmocka suite of $BUILD/cov/tests and a few walks of the commands, then gcovr over
# firmware/, model/ and hal/; exit 1 if a folder of COV_FOLDERS is under COV_FLOOR % of lines.
set -u
BUILD=${BUILD:-build}
FLOOR=${COV_FLOOR:-90}
FOLDERS=${COV_FOLDERS:-firmware model hal/can hal/sim}
C=$BUILD/cov
[ -d "$C/obj" ] || { echo "coverage: no $C/obj (make coverage-build)"; exit 1; }
find "$C/obj" -name '*.gcda' -exec rm -f {} +
T=$(mktemp -d) || exit 1
trap 'rm -rf "$T"' EXIT
bad=0
for t in "$C"/tests/test_*; do
    [ -x "$t" ] || continue
    [ -f "tests/$(basename "$t").c" ] || continue # a stale binary is not a suite
    "$t" >"$T/log" 2>&1 || { echo "coverage: $t failed:"; tail -n 5 "$T/log"; bad=1; }
done
# the commands the suites do not reach: the firmware's own loop in a walk, each controller, a fault
run() { "$@" >"$T/log" 2>&1 || { echo "coverage: '$*' failed:"; tail -n 5 "$T/log"; bad=1; }; }
run "$C/biped-sim" --steps 10
run "$C/biped-sim" --steps 4 --controller ctc
run "$C/biped-sim" --steps 4 --log "$T/walk.csv"
"$C/biped-sim" --steps 4 --inject imu-stale@200 >"$T/log" 2>&1 # a fault stops the walk (exit 1)
[ $bad = 0 ] || exit 1
gcovr -r . --filter firmware/ --filter model/ --filter hal/ --csv -o "$T/cov.csv" "$C/obj" 2>"$T/gcovr.err" ||
    { cat "$T/gcovr.err"; echo "coverage: gcovr failed"; exit 1; }
# filename,line_total,line_covered,line_percent,...: per folder (the file's directory)
awk -F, -v floor="$FLOOR" -v folders="$FOLDERS" '
    NR == 1 { next }
    { d = $1; sub(/\/[^\/]*$/, "", d); tot[d] += $2; cov[d] += $3; if (!(d in seen)) { seen[d] = 1; order[++n] = d } }
    END {
        m = split(folders, f, " "); for (i = 1; i <= m; i++) want[f[i]] = 1
        fail = 0
        for (i = 1; i <= n; i++) {
            d = order[i]; p = tot[d] ? 100.0 * cov[d] / tot[d] : 100.0
            mark = (d in want) ? (p + 1e-9 < floor ? "  UNDER THE FLOOR" : "") : "  (no floor)"
            if ((d in want) && p + 1e-9 < floor) fail = 1
            printf "coverage: %-14s %5.1f %% of %5d lines%s\n", d "/", p, tot[d], mark
            delete want[d]
        }
        for (d in want) { printf "coverage: %s/: not measured\n", d; fail = 1 }
        if (fail) { printf "coverage: FAIL: a folder is under %s %% of its lines\n", floor; exit 1 }
        printf "coverage: every folder with a floor holds %s %% of its lines\n", floor
    }' "$T/cov.csv"
