#!/bin/sh
# check_fuzz.sh - every libFuzzer target (bus decoders, gait files, CSV logs, biped-model lines, option values), a fixed number of runs each
# SPDX-License-Identifier: MIT
# make fuzz runs each for 60 s; this is the deterministic smoke: -runs=FUZZ_SMOKE_RUNS -seed=1 from the seed corpus.
set -u
BUILD=${BUILD:-build}
RUNS=${FUZZ_SMOKE_RUNS:-20000}
mkdir -p "$BUILD"
make --no-print-directory -s BUILD="$BUILD" fuzz-build >"$BUILD/fuzz-build.log" 2>&1 || {
    if grep -q -i 'fuzzer' "$BUILD/fuzz-build.log" && grep -q -i 'cannot find\|not found' "$BUILD/fuzz-build.log"; then
        echo "check_fuzz: clang's libFuzzer runtime missing (libclang-rt-14-dev)"; exit 77; fi
    cat "$BUILD/fuzz-build.log"; exit 1; }
BUILD="$BUILD" sh tests/fuzz/run.sh runs "$RUNS" && exit 0
echo "check_fuzz: a target failed (above)"
exit 1
