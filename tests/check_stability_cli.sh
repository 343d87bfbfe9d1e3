#!/bin/sh
# check_stability_cli.sh - biped-stability on the default gait exits 0 (stable) and reports; bad input gives clear errors
set -u
BIN=${BUILD:-build}/host/biped-stability
[ -x "$BIN" ] || { echo "no $BIN"; exit 77; }
out=$("$BIN" --gait host_sim/gaits/default.gait) || { echo "FAIL: default gait not stable (exit $?)"; echo "$out"; exit 1; }
echo "$out" | grep -q "STABLE (all inside the unit circle)" || { echo "FAIL: no verdict line"; exit 1; }
"$BIN" --gait /nonexistent.gait 2>/tmp/stab_err.$$ ; rc=$?
[ $rc -eq 2 ] && grep -q "/nonexistent.gait: cannot open" /tmp/stab_err.$$ || { echo "FAIL: missing file: rc $rc"; exit 1; }
"$BIN" --rule sideways 2>/tmp/stab_err.$$; rc=$?
[ $rc -eq 2 ] && grep -q "rule 'sideways'" /tmp/stab_err.$$ || { echo "FAIL: bad rule: rc $rc"; exit 1; }
rm -f /tmp/stab_err.$$
"$BIN" --help | grep -q "usage: biped-stability" || { echo "FAIL: --help"; exit 1; }
echo "ok"
