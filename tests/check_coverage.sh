#!/bin/sh
# check_coverage.sh - `make coverage`: the suites and walks built with --coverage hold 90 % of lines in firmware/, model/, hal/can/ and hal/sim/
set -u
BUILD=${BUILD:-build}
command -v gcovr >/dev/null 2>&1 || { echo "check_coverage: gcovr not installed (tests/deps.sh)"; exit 1; }
make -s --no-print-directory -j2 BUILD="$BUILD" coverage-build >"$BUILD/coverage-build.log" 2>&1 ||
    { tail -n 20 "$BUILD/coverage-build.log"; echo "check_coverage: FAIL: make coverage-build"; exit 1; }
BUILD=$BUILD sh tests/coverage_run.sh || { echo "check_coverage: FAIL"; exit 1; }
# the floor can fail: an impossible one must
BUILD=$BUILD COV_FLOOR=100.1 sh tests/coverage_run.sh >"$BUILD/coverage-self.log" 2>&1 &&
    { echo "check_coverage: FAIL: a floor of 100.1 % passed"; exit 1; }
grep -q 'UNDER THE FLOOR' "$BUILD/coverage-self.log" || { cat "$BUILD/coverage-self.log"; echo "check_coverage: FAIL: no folder named under the floor"; exit 1; }
echo "check_coverage: self-test: a floor of 100.1 % fails, naming the folders under it"
