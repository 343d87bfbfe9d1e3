#!/bin/sh
# check_writes.sh - every command checks its writes: stdout on /dev/full, an output file on a full device or in no directory -> a message naming it, non-zero exit
# SPDX-License-Identifier: MIT
set -u
BUILD=${BUILD:-build}
H=$BUILD/host
for b in biped-sim biped-plot biped-stability biped-gait biped-model biped-bench biped-benchctl biped-pilgen biped-drives; do
    [ -x "$H/$b" ] || { echo "check_writes: $H/$b not built"; exit 1; }
done
[ -c /dev/full ] || { echo "check_writes: no /dev/full"; exit 77; }
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
ok() { echo "ok: $*"; }
# Output files go to symlinks to /dev/full, so a command that removes a failed output removes the link.
ln -s /dev/full "$TMP/full.csv"
ln -s /dev/full "$TMP/full.gait"
ln -s /dev/full "$TMP/full.h"
ln -s /dev/full "$TMP/full.c"
: >"$TMP/afile" # "$TMP/afile/x": a path whose directory is a regular file

# full LABEL PATTERN(grep -E on stderr) -- command... (its stdout is /dev/full unless the command redirects)
full() {
    label=$1; pat=$2; shift 3
    timeout 600 "$@" >/dev/full 2>"$TMP/err"; rc=$?
    if [ $rc -ne 0 ] && [ $rc -ne 124 ] && grep -Eq -e "$pat" "$TMP/err"; then ok "$label: exit $rc, '$(grep -E -e "$pat" "$TMP/err" | head -n 1)'"
    else fail "$label: exit $rc (want non-zero), stderr '$(head -c 300 "$TMP/err")' (want /$pat/)"; fi
}
# tofile LABEL PATTERN -- command... (stdout kept: only the file write fails)
tofile() {
    label=$1; pat=$2; shift 3
    timeout 600 "$@" >"$TMP/out" 2>"$TMP/err"; rc=$?
    if [ $rc -ne 0 ] && [ $rc -ne 124 ] && grep -Eq -e "$pat" "$TMP/err"; then ok "$label: exit $rc, '$(grep -E -e "$pat" "$TMP/err" | head -n 1)'"
    else fail "$label: exit $rc (want non-zero), stderr '$(head -c 300 "$TMP/err")' (want /$pat/)"; fi
}
STDOUT="cannot write standard output: "

# --- stdout on a full device -----------------------------------------------------------------------------
full "biped-sim --steps 3" "biped-sim: $STDOUT" -- "$H/biped-sim" --steps 3
full "biped-stability" "biped-stability: $STDOUT" -- "$H/biped-stability"
full "biped-gait --check" "biped-gait: $STDOUT" -- "$H/biped-gait" --check host_sim/gaits/default.gait --header -
full "biped-gait --book" "biped-gait: $STDOUT" -- "$H/biped-gait" --book --out "$TMP/b.gait" --header "$TMP/b.h"
echo "0 0 0 0 0 0" >"$TMP/state"
full "biped-model energy" "biped-model: $STDOUT" -- sh -c "exec '$H/biped-model' energy <'$TMP/state'"
full "biped-bench" "biped-bench: $STDOUT" -- "$H/biped-bench" --runs 1 --calls 1000
full "biped-benchctl" "biped-benchctl: $STDOUT" -- "$H/biped-benchctl" --runs 1 --iters 10
full "biped-pilgen -o -" "biped-pilgen: $STDOUT" -- "$H/biped-pilgen" qddot -n 3 -o -
full "biped-drives --in-process" "biped-drives: $STDOUT" -- "$H/biped-drives" --in-process --steps 1
for b in biped-sim biped-plot biped-stability biped-gait biped-model biped-bench biped-benchctl biped-pilgen; do
    full "$b --help" "$b: $STDOUT" -- "$H/$b" --help
done
"$H/biped-sim" --steps 3 --log "$TMP/walk.csv" >/dev/null 2>&1 || fail "biped-sim --log: no log for biped-plot"
full "biped-plot" "biped-plot: $STDOUT" -- "$H/biped-plot" "$TMP/walk.csv" -o "$TMP/plots"

# --- output files on a full device or where no file can be created -----------------------------------------
tofile "biped-sim --log on a full device" "biped-sim: error writing the log: No space left on device" -- \
    "$H/biped-sim" --steps 3 --log "$TMP/full.csv"
for f in angles.svg walk.svg index.html; do
    rm -rf "$TMP/p-$f"; mkdir "$TMP/p-$f"; ln -s /dev/full "$TMP/p-$f/$f"
    tofile "biped-plot $f on a full device" "biped-plot: .*p-$f/$f: cannot write: No space left on device" -- \
        "$H/biped-plot" "$TMP/walk.csv" -o "$TMP/p-$f"
done
tofile "biped-gait --out on a full device" "biped-gait: .*full.gait: cannot write: No space left on device" -- \
    "$H/biped-gait" --book --out "$TMP/full.gait" --header -
tofile "biped-gait --header on a full device" "biped-gait: .*full.h: cannot write: No space left on device" -- \
    "$H/biped-gait" --book --out "$TMP/b.gait" --header "$TMP/full.h"
tofile "biped-gait --out in no directory" "biped-gait: .*afile/x.gait: cannot create" -- \
    "$H/biped-gait" --book --out "$TMP/afile/x.gait" --header -
tofile "biped-pilgen -o on a full device" "biped-pilgen: cannot write .*full.c: No space left on device" -- \
    "$H/biped-pilgen" qddot -n 3 -o "$TMP/full.c"
[ -L "$TMP/full.c" ] && [ -c /dev/full ] && ok "biped-pilgen left the device alone" || fail "biped-pilgen removed its output device"
tofile "biped-pilgen -o in no directory" "biped-pilgen: cannot write .*afile/x.c" -- "$H/biped-pilgen" qddot -n 3 -o "$TMP/afile/x.c"

# --- biped-fwcan: its end-of-run report needs a CAN interface ------------------------------------------------
if [ -x "$H/biped-fwcan" ] && ip link show vcan0 >/dev/null 2>&1; then
    full "biped-fwcan --test" "biped-fwcan: $STDOUT" -- "$H/biped-fwcan" --test --ticks 5
else echo "note: biped-fwcan not run (no vcan0 on this host; tests/check_vcan.sh runs it in a guest)"; fi

[ $fails -eq 0 ] && { echo "check_writes: all passed"; exit 0; }
echo "check_writes: $fails failed"; exit 1
