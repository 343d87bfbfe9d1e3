#!/bin/sh
# check_sim_cli.sh - biped-sim's command line: --help, every bad argument exits 2 naming the option, unreadable or unrunnable gait files name the file
set -u
BIN=${BUILD:-build}/host/biped-sim
[ -x "$BIN" ] || { echo "no $BIN"; exit 77; }
T=$(mktemp -d) || exit 1
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
"$BIN" --help > "$T/help" || fail "--help exit $?"
for w in --steps --gait --controller --kp --kd --impact --inject --log --bench ctl_stance ctl_u1_nm ctl_compute_us "Exit:"; do
    grep -q -- "$w" "$T/help" || fail "--help does not mention $w"
done
# option, value, text the message must contain
check() {
    "$BIN" "$@" > "$T/out" 2> "$T/err"; rc=$?
    [ $rc -eq 2 ] || { cat "$T/err"; fail "'$*': exit $rc, want 2"; }
}
check --steps abc;          grep -q -- "--steps: 'abc' is not" "$T/err" || fail "--steps abc"
check --steps 1.5;          grep -q -- "--steps: '1.5' is not a whole number" "$T/err" || fail "--steps 1.5"
check --duration -1;        grep -q -- "--duration: '-1'" "$T/err" || fail "--duration"
check --controller pid;     grep -q -- "--controller: 'pid' is not 'hzd' or 'ctc'" "$T/err" || fail "--controller"
check --impact sideways;    grep -q -- "--impact: 'sideways' is not 'contact' or 'theta'" "$T/err" || fail "--impact"
check --kp -5;              grep -q -- "--kp: '-5'" "$T/err" || fail "--kp"
check --kd 1e9;             grep -q -- "--kd: '1e9'" "$T/err" || fail "--kd"
check --tick 5;             grep -q -- "--tick: '5'" "$T/err" || fail "--tick"
check --inject bogus@10;    grep -q -- "--inject: 'bogus@10'" "$T/err" || fail "--inject kind"
check --inject imu-stale@0; grep -q -- "--inject: 'imu-stale@0'" "$T/err" || fail "--inject tick 0"
check --inject imu-stale;   grep -q -- "--inject: 'imu-stale'" "$T/err" || fail "--inject no tick"
check --log;                grep -q -- "--log: '(missing)'" "$T/err" || fail "--log missing"
check --frobnicate;         grep -q -- "unknown option '--frobnicate' (argument 1" "$T/err" || fail "unknown option"
check --gait "$T/none.gait"; grep -q -- "--gait: .*none.gait" "$T/err" || fail "missing gait file"
printf 'degree 5\ntheta1_plus -0.3\ntheta1_minus 0.3\nalpha_torso 1 2\n' > "$T/bad.gait"
check --gait "$T/bad.gait"; grep -q -- "bad.gait:4" "$T/err" || { cat "$T/err"; fail "bad gait file: no line number"; }
# a gait the firmware's law cannot hold (the torso's first point 2.1 rad from its middle one): named, refused at load
printf 'degree 3\ntheta1_plus -0.3\ntheta1_minus 0.3\nalpha_torso 2.7 0.5 0.5 0.5\nalpha_swing 0.3 0.3 -0.3 -0.3\n' > "$T/wide.gait"
check --gait "$T/wide.gait"; grep -q -- "wide.gait: .*beyond the firmware's law" "$T/err" || { cat "$T/err"; fail "wide gait: not refused by name"; }
# --g: the accepted range is the one the firmware's formats take (15.7538 with the default masses,
# offered as 15.75), and the refusal names the limit above it: Q9.22's 512 N m for g1c
grep -q "\[0.1, 15.75\]" "$T/help" || fail "--help does not give --g's range [0.1, 15.75]"
check --g 15.76;            grep -q -- "--g: '15.76' is not a number in \[0.1, 15.75\] (above 15.7538 m/s^2 .*g1c = g (2 MH + 3 m + 2 MT) r / 2 = 512.* N m is outside Q9.22's range \[-512, 512)" "$T/err" || { cat "$T/err"; fail "--g 15.76: range or limit not named"; }
check --g 100;              grep -q -- "--g: '100' is not a number in \[0.1, 15.75\]" "$T/err" || { cat "$T/err"; fail "--g 100"; }
check --g 0.05;             grep -q -- "--g: '0.05' is not a number in \[0.1, 15.75\]" "$T/err" || { cat "$T/err"; fail "--g 0.05"; }
"$BIN" --g 15.75 --steps 1 --quiet 2> "$T/err"; rc=$?
[ $rc -ne 2 ] && ! grep -q "cannot be represented" "$T/err" || { cat "$T/err"; fail "--g 15.75 (inside the range) refused: exit $rc"; }
# steps are counted alike everywhere: step k is the one the k-th impact ends, and the tick that
# sees an impact (the firmware computes on the post-impact state) is in the new step. The first
# impact is at t = 0.7068 s: a fault latched at tick 707 is in step 2 (row 1 counts none), one
# at tick 700 in step 1; the walker then falls in step 2.
for k in 707:2:0 700:1:1; do
    tick=${k%%:*}; rest=${k#*:}; step=${rest%%:*}; row=${rest#*:}
    "$BIN" --steps 4 --inject "imu-invalid@$tick" > "$T/out" 2> "$T/err"
    grep -q "firmware fault sensor_invalid (code 1) at t = [0-9.]* s, step $step: drives disabled" "$T/err" \
        && grep -q "FALL during step 2: t = [0-9.]* s, step 2: " "$T/err" \
        && awk -v r="$row" '$1 == "1" && $11 != r {bad = 1} $1 == "1" {seen = 1} END {exit bad || !seen}' "$T/out" \
        || { cat "$T/out" "$T/err"; fail "inject @$tick: step numbers (fault step $step, fall step 2, row 1 faults $row)"; }
done
check --log /nonexistent-dir/x.csv --steps 1; grep -q "/nonexistent-dir/x.csv" "$T/err" || fail "unwritable log"
echo "ok"
