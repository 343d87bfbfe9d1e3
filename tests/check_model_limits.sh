#!/bin/sh
# check_model_limits.sh - biped-model qddot --fixed --params: a refusal names the fixed-point limit hit and the range each parameter may take
# SPDX-License-Identifier: MIT
set -u
BIN=${BUILD:-build}/host/biped-model
[ -x "$BIN" ] || { echo "no $BIN"; exit 77; }
T=$(mktemp -d) || exit 1
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
Z="0 0 0 0 0 0 0 0"
# g = 20: g1c = 20 * 32.5 = 650 N m > Q9.22; with the other defaults g may go up to 15.7538
echo "$Z" | "$BIN" qddot --fixed --params g=20 > "$T/out" 2> "$T/err"; rc=$?
[ $rc -eq 2 ] || { cat "$T/err"; fail "--params g=20 --fixed: exit $rc, want 2"; }
grep -q "not representable in the fixed-point formats: the gravity term g1c = g (2 MH + 3 m + 2 MT) r / 2 = 650 N m is outside Q9.22's range \[-512, 512)" "$T/err" \
    || { cat "$T/err"; fail "g=20: the limit hit is not named"; }
grep -q "g up to 15.7538 m/s^2" "$T/err" || { cat "$T/err"; fail "g=20: g's range not given"; }
grep -q "no l," "$T/err" || { cat "$T/err"; fail "g=20: l (not in g1c) should have no value that helps"; }
# the range given is the one that works: its end is accepted, just beyond it refused
echo "$Z" | "$BIN" qddot --fixed --params g=15.7538 > "$T/out" 2> "$T/err" || { cat "$T/err"; fail "g=15.7538 (inside) refused"; }
echo "$Z" | "$BIN" qddot --fixed --params g=15.7539 > "$T/out" 2> "$T/err" && fail "g=15.7539 (outside) accepted"
# m = 100: d11 = 150 kg m^2 > Q6.25's 64; m's own range with the others as given: [0.25, 6.24315] kg
echo "$Z" | "$BIN" qddot --fixed --params m=100 > "$T/out" 2> "$T/err"
grep -q "d11 = (5/4 m + MH + MT) r^2 = 150 kg m^2 is outside Q6.25's range \[-64, 64)" "$T/err" || { cat "$T/err"; fail "m=100: d11 not named"; }
grep -q "m in \[0.25, 6.24315\] kg" "$T/err" || { cat "$T/err"; fail "m=100: m's range not given"; }
# the double model takes any positive parameters
echo "$Z" | "$BIN" qddot --params g=20 > "$T/out" 2> "$T/err" || { cat "$T/err"; fail "double model refused g=20"; }
echo "ok"
