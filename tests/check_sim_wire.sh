#!/bin/sh
# check_sim_wire.sh - biped-sim --wire can (hal/sim's in-process CAN wire) walks the default gait exactly as biped-drives --in-process does
# SPDX-License-Identifier: MIT
# Same scenario on both sides: GAIT_DEFAULT, contact rule, g = 9.81, free 1 ms ticks (the
# wire forces --tick-sync free), the orbit's dtheta1- from a 400-interval zero-dynamics grid
# (biped-drives' default_init; --orbit-grid 400), the plant's own clearance figure
# (--clearance plant). Two independent loops (biped-drives drives hal_sim_wire itself;
# biped-sim goes through hal.h, fw_tick and hal_sim) must print the same per-step table,
# byte for byte: any difference in the tick sequence, the start-up or the quantisation shows.
set -u
BUILD=${BUILD:-build}
SIM=$BUILD/host/biped-sim
DRV=$BUILD/host/biped-drives
[ -x "$SIM" ] && [ -x "$DRV" ] || { echo "check_sim_wire: $SIM or $DRV not built"; exit 1; }
T=$(mktemp -d) || exit 1
trap 'rm -rf "$T"' EXIT
fail=0
"$DRV" --in-process --steps 20 >"$T/drv.out" 2>"$T/drv.err" || { echo "FAIL biped-drives --in-process exited $?"; cat "$T/drv.err"; fail=1; }
"$SIM" --wire can --orbit-grid 400 --clearance plant --steps 20 >"$T/sim.out" 2>"$T/sim.err" ||
    { echo "FAIL biped-sim --wire can exited $?"; cat "$T/sim.err"; fail=1; }
# the table: header and the 20 step rows (both print it first)
head -n 21 "$T/drv.out" >"$T/drv.tab"
head -n 21 "$T/sim.out" >"$T/sim.tab"
rows=$(grep -c '^ *[0-9][0-9]* ' "$T/sim.tab")
if [ "$rows" -ne 20 ]; then echo "FAIL biped-sim --wire can printed $rows step rows, not 20"; fail=1; fi
if cmp -s "$T/drv.tab" "$T/sim.tab"; then echo "ok   per-step tables identical (20 steps)"
else echo "FAIL per-step tables differ:"; diff "$T/drv.tab" "$T/sim.tab" | head -20; fail=1; fi
# the wire changes the walk: the ideal run's table is not this one (the comparison can fail)
"$SIM" --tick-sync free --orbit-grid 400 --clearance plant --steps 20 >"$T/ideal.out" 2>&1
if cmp -s "$T/sim.tab" "$(head -n 21 "$T/ideal.out" >"$T/ideal.tab"; echo "$T/ideal.tab")"; then
    echo "FAIL --wire ideal gives the same table as --wire can (the wire is not in the loop)"; fail=1
else echo "ok   --wire ideal differs from --wire can"; fi
# the combination the wire cannot do is refused with a message naming it
if "$SIM" --wire can --tick-sync contact --steps 1 >"$T/bad.out" 2>&1; then echo "FAIL --wire can --tick-sync contact accepted"; fail=1
elif grep -q -- "--wire can needs --tick-sync free" "$T/bad.out"; then echo "ok   --wire can --tick-sync contact refused"
else echo "FAIL no clear message for --wire can --tick-sync contact:"; cat "$T/bad.out"; fail=1; fi
if "$SIM" --wire copper >"$T/bad.out" 2>&1; then echo "FAIL --wire copper accepted"; fail=1
else echo "ok   --wire copper refused"; fi
exit $fail
