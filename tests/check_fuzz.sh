#!/bin/sh
# check_fuzz.sh - a few seconds of libFuzzer on the bus decoders (make fuzz runs 60 s each)
# SPDX-License-Identifier: MIT
set -u
BUILD=${BUILD:-build}
make --no-print-directory -s BUILD="$BUILD" fuzz-build >"$BUILD/fuzz-build.log" 2>&1 || {
    if grep -q -i 'fuzzer' "$BUILD/fuzz-build.log" && grep -q -i 'cannot find\|not found' "$BUILD/fuzz-build.log"; then
        echo "check_fuzz: clang's libFuzzer runtime missing (libclang-rt-14-dev)"; exit 77; fi
    cat "$BUILD/fuzz-build.log"; exit 1; }
for f in "$BUILD"/fuzz/fuzz_*; do
    [ -x "$f" ] || continue
    "$f" -max_total_time=3 -seed=1 2>&1 | tail -n 3 || { echo "check_fuzz: $f failed"; exit 1; }
done
