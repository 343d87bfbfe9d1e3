#!/bin/sh
# check_badinput.sh - bad input gets a clear error naming the argument/file/line and the accepted range (biped-gait, biped-sim, biped-stability, the shared option syntax)
# SPDX-License-Identifier: MIT
set -u
BUILD=${BUILD:-build}
H=$BUILD/host
for b in biped-gait biped-sim biped-stability biped-plot biped-model biped-bench; do
    [ -x "$H/$b" ] || { echo "check_badinput: $H/$b not built"; exit 1; }
done
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
ok() { echo "ok: $*"; }

# expect RC PATTERN(grep -E on stderr; "" for an empty stderr) LABEL -- command...; a hang counts as a
# failure (timeout 120 s)
expect() {
    want=$1; pat=$2; label=$3; shift 4
    timeout 120 "$@" >"$TMP/out" 2>"$TMP/err"; rc=$?
    if [ -z "$pat" ]; then [ -s "$TMP/err" ] && m=1 || m=0; else grep -Eq -e "$pat" "$TMP/err" && m=0 || m=1; fi
    if [ $rc -eq "$want" ] && [ $m -eq 0 ]; then ok "$label: exit $rc, '$(head -n 1 "$TMP/err")'"
    else fail "$label: exit $rc (want $want), stderr '$(head -c 300 "$TMP/err")' (want /$pat/)"; fi
}

G=$H/biped-gait
DEF=host_sim/gaits/default.gait

# --- biped-gait --check of the documented example, under ASan: no strcpy overlap (name == g.name) ------
if [ -x "$BUILD/asan/biped-gait" ]; then
    "$BUILD/asan/biped-gait" --check "$DEF" --header - >"$TMP/out" 2>"$TMP/err"; rc=$?
    if [ $rc -eq 0 ] && ! grep -q AddressSanitizer "$TMP/err" && grep -q "gait 'default'" "$TMP/out"; then
        ok "asan biped-gait --check $DEF --header -: exit 0, clean"
    else fail "asan biped-gait --check: exit $rc, $(head -n 3 "$TMP/err")"; fi
fi

# --- --check fails for what biped-sim refuses --------------------------------------------------------
expect 1 "book.gait: no periodic orbit: zeta reaches" "--check of a gait without a periodic orbit" -- \
    "$G" --check host_sim/gaits/book.gait --header -
grep -q "periodic orbit: NO" "$TMP/out" || fail "--check book.gait: the summary no longer says 'periodic orbit: NO'"
sed 's/^theta1_plus .*/theta1_plus -1e308/' "$DEF" >"$TMP/huge.gait"
expect 1 "huge.gait:6: theta1_plus -1e\+308 outside \[-3.14159, 3.14159\] rad" "--check theta1_plus -1e308" -- \
    "$G" --check "$TMP/huge.gait" --header -
[ "$(wc -c <"$TMP/out")" -lt 100 ] || fail "--check theta1_plus -1e308 printed $(wc -c <"$TMP/out") bytes (a 300-digit number?)"
"$H/biped-sim" --gait "$TMP/huge.gait" --steps 1 >/dev/null 2>"$TMP/err" && fail "biped-sim took theta1_plus -1e308"
sed 's/^theta1_plus .*/theta1_plus 0x1p-2/' "$DEF" >"$TMP/hex.gait"
expect 1 "hex.gait:6: theta1_plus: '0x1p-2' is not a finite number" "gait file: hex number" -- "$G" --check "$TMP/hex.gait"
expect 0 "" "--check of the default gait" -- "$G" --check "$DEF" --header -

# --- biped-gait writes only what it reads back --------------------------------------------------------
expect 2 "--name 'a b;c\"d' is not 1 to 31 letters, digits or '_'" "--name with blanks and quotes" -- \
    "$G" --book --name 'a b;c"d' --out "$TMP/n.gait" --header "$TMP/n.h"
[ -e "$TMP/n.gait" ] || [ -e "$TMP/n.h" ] && fail "--name 'a b;c\"d' still wrote a file"
expect 2 "--name 'abcdefghijabcdefghijabcdefghij12' is not 1 to 31" "--name of 32 characters" -- \
    "$G" --book --name abcdefghijabcdefghijabcdefghij12 --out "$TMP/n.gait" --header -
# (outputs into $TMP: a biped-gait that took these values would otherwise run and write the repository's gait)
NOWRITE="--out $TMP/opt.gait --header -"
expect 2 "--degree '4.5': expected a whole number in \[4, 6\]" "--degree 4.5" -- "$G" --degree 4.5 --evals 10 $NOWRITE
expect 2 "--evals '0x10': expected a whole number in \[10, 1000000\]" "--evals 0x10" -- "$G" --evals 0x10 $NOWRITE
expect 2 "--evals '': expected a whole number" "--evals ''" -- "$G" --evals '' $NOWRITE
expect 2 "--check writes no gait file: not with --out" "--check with --out" -- "$G" --check "$DEF" --out "$TMP/o.gait"
"$G" --book --name Walker_2 --out "$TMP/w.gait" --header "$TMP/w.h" >"$TMP/out" 2>"$TMP/err" || fail "--book --name Walker_2: $(cat "$TMP/err")"
grep -q '^name Walker_2$' "$TMP/w.gait" && grep -q 'GAIT_WALKER_2_INIT' "$TMP/w.h" || fail "--name Walker_2 not in the outputs"
expect 1 "w.gait: no periodic orbit" "the written gait reads back (the book gait: no orbit, no parse error)" -- \
    "$G" --check "$TMP/w.gait" --header -

# --- biped-sim: --orbit-grid as the analysis takes it; hex by accident; FIFOs refused --------------------
S=$H/biped-sim
expect 2 "--orbit-grid: '5000' is not a whole number in \[20, 4000\]" "biped-sim --orbit-grid 5000" -- "$S" --orbit-grid 5000 --steps 1
expect 2 "--orbit-grid: '401' is not an even whole number in \[20, 4000\]" "biped-sim --orbit-grid 401" -- "$S" --orbit-grid 401 --steps 1
expect 2 "--orbit-grid: '10' is not a whole number in \[20, 4000\]" "biped-sim --orbit-grid 10" -- "$S" --orbit-grid 10 --steps 1
expect 0 "" "biped-sim --orbit-grid 4000 walks" -- "$S" --orbit-grid 4000 --steps 1 --quiet
expect 2 "--steps: '0x5' is not a whole number in \[0, 1000000\]" "biped-sim --steps 0x5" -- "$S" --steps 0x5
expect 2 "--steps: ' 5' is not a whole number" "biped-sim --steps ' 5'" -- "$S" --steps ' 5'
expect 2 "--steps: '5 ' is not a whole number" "biped-sim --steps '5 '" -- "$S" --steps '5 '
expect 2 "--steps: '' is not a whole number" "biped-sim --steps ''" -- "$S" --steps ''
expect 2 "--kp: 'infinity' is not a number in \[0, 10000\]" "biped-sim --kp infinity" -- "$S" --kp infinity
expect 2 "--g: 'nan' is not a number in \[0.1, 15.75\]" "biped-sim --g nan" -- "$S" --g nan
expect 2 "--steps: '\\\\x1b\[2J' is not" "biped-sim: control bytes in a value escaped" -- "$S" --steps "$(printf '\033[2J')"
mkfifo "$TMP/fifo.gait"
expect 2 "fifo.gait: not a regular file \(a FIFO\)" "biped-sim --gait FIFO" -- "$S" --gait "$TMP/fifo.gait" --steps 1
expect 1 "fifo.gait: not a regular file \(a FIFO\)" "biped-gait --check FIFO" -- "$G" --check "$TMP/fifo.gait"
expect 2 "fifo.gait: not a regular file \(a FIFO\)" "biped-stability --gait FIFO" -- "$H/biped-stability" --gait "$TMP/fifo.gait"
expect 2 "/tmp: not a regular file \(a directory\)" "biped-sim --gait a directory" -- "$S" --gait /tmp --steps 1
expect 2 "/dev/zero: not a regular file \(a character device\)" "biped-stability --gait /dev/zero" -- "$H/biped-stability" --gait /dev/zero

# --- biped-stability: what its options accept ----------------------------------------------------------
expect 2 "--theta1d applies to --rule theta only" "biped-stability --theta1d with the contact rule" -- \
    "$H/biped-stability" --theta1d 0.3
expect 2 "--g '0x10': expected a number in \[0.1, 100\]" "biped-stability --g 0x10" -- "$H/biped-stability" --g 0x10
expect 2 "--rule '\\\\x07': contact or theta" "biped-stability --rule BEL escaped" -- "$H/biped-stability" --rule "$(printf '\007')"

# --- biped-bench: its numbers in the shared syntax ---------------------------------------------------
expect 2 "--runs: ' 3' is not a whole number in \[1, 99\]" "biped-bench --runs ' 3'" -- "$H/biped-bench" --runs ' 3'

[ $fails -eq 0 ] && { echo "check_badinput: all passed"; exit 0; }
echo "check_badinput: $fails failed"; exit 1
