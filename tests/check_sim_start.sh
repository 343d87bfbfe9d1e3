#!/bin/sh
# check_sim_start.sh - biped-sim's initial state: the gait's orbit (checked against the file's fact and hybrid invariance), the closed-loop fixed point, a given rate
# SPDX-License-Identifier: MIT
set -u
B=${BUILD:-build}/host
SIM=$B/biped-sim; GAIT=$B/biped-gait
for b in "$SIM" "$GAIT"; do [ -x "$b" ] || { echo "no $b"; exit 77; }; done
T=$(mktemp -d) || exit 1
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
run() { "$@" > "$T/out" 2> "$T/err"; rc=$?; }

# 1. A gait file's dtheta1_minus fact that is not its orbit's rate: both tools refuse, naming both numbers
# a fact beyond any walking rate: the reader refuses it (both commands), naming the line and range
sed 's/^dtheta1_minus .*/dtheta1_minus 100/' host_sim/gaits/default.gait > "$T/fact100.gait"
run "$SIM" --gait "$T/fact100.gait" --steps 1 --quiet
[ $rc -eq 2 ] && grep -q "fact100.gait:[0-9]*: dtheta1_minus 100 outside \[-32, 32\] rad/s" "$T/err" \
    || { cat "$T/err"; fail "fact 100: biped-sim exit $rc, want 2 and the range"; }
run "$GAIT" --check "$T/fact100.gait" --header -
[ $rc -eq 1 ] && grep -q "fact100.gait:[0-9]*: dtheta1_minus 100 outside \[-32, 32\] rad/s" "$T/err" \
    || { cat "$T/err"; fail "fact 100: biped-gait --check exit $rc, want 1 and the range"; }
# a fact in range that is not the gait's orbit: refused by both, naming both rates
sed 's/^dtheta1_minus .*/dtheta1_minus 5/' host_sim/gaits/default.gait > "$T/fact5.gait"
run "$SIM" --gait "$T/fact5.gait" --steps 1 --quiet
[ $rc -eq 2 ] || { cat "$T/err"; fail "fact 5: biped-sim exit $rc, want 2"; }
grep -q "fact5.gait': the file's fact dtheta1_minus 5 rad/s is not the rate of its periodic orbit, 1.8413 rad/s at g = 9.81 (they must agree within 0.1 %)" "$T/err" \
    || { cat "$T/err"; fail "fact 5: biped-sim message"; }
run "$GAIT" --check "$T/fact5.gait" --header -
[ $rc -eq 1 ] && grep -q "fact5.gait: the file's fact dtheta1_minus 5 rad/s is not the rate of its periodic orbit" "$T/err" \
    || { cat "$T/err"; fail "fact 5: biped-gait --check exit $rc, want 1 and the message"; }
# the committed file's fact, and one rounded to 4 digits, agree: the same walk
sed 's/^dtheta1_minus .*/dtheta1_minus 1.8413/' host_sim/gaits/default.gait > "$T/fact4.gait"
"$SIM" --gait host_sim/gaits/default.gait --steps 3 > "$T/a" 2>&1 || { cat "$T/a"; fail "default.gait refused"; }
"$SIM" --gait "$T/fact4.gait" --steps 3 > "$T/b" 2>&1 || { cat "$T/b"; fail "fact rounded to 4 digits refused"; }
cmp -s "$T/a" "$T/b" || fail "the rounded fact changed the walk (the fact must never be used)"
"$GAIT" --check host_sim/gaits/default.gait --header - > /dev/null 2>&1 || fail "biped-gait --check default.gait: exit $?"

# 2. Not hybrid invariant: the classic theta2 = -theta1, torso at pi/6, degree 4, theta rule at pi/8
cat > "$T/classic.gait" <<'G'
name classic
degree 4
theta1_plus -0.39269908169872414
theta1_minus 0.39269908169872414
alpha_torso 0.52359877559829882 0.52359877559829882 0.52359877559829882 0.52359877559829882 0.52359877559829882
alpha_swing 0.39269908169872414 0.19634954084936207 0 -0.19634954084936207 -0.39269908169872414
G
run "$SIM" --gait "$T/classic.gait" --impact theta --steps 1 --quiet
[ $rc -eq 2 ] || { cat "$T/err"; fail "classic: exit $rc, want 2"; }
grep -q "is not hybrid invariant (residual 2.17 > 0.001): its zero dynamics do not survive the impact, so the zero-dynamics analysis does not apply" "$T/err" \
    || { cat "$T/err"; fail "classic: the reason (hybrid invariance) not named"; }
grep -q "zeta reaches" "$T/err" && fail "classic: the misleading zero-dynamics stall is still given"
# from the closed-loop fixed point it starts (the gait needs 131 N m: the firmware's torque limit ends it)
run "$SIM" --gait "$T/classic.gait" --impact theta --steps 1 --start fixed-point
grep -q "^start: the closed-loop fixed point .* dtheta1- 1.597[0-9]* rad/s" "$T/out" || { cat "$T/out" "$T/err"; fail "classic: no fixed-point start"; }
grep -q "firmware fault torque_limit" "$T/err" || { cat "$T/err"; fail "classic: want the firmware's torque_limit fault"; }
# the book gait under another name (not invariant, residual 1.93) walks from its fixed point or a given rate
sed 's/^name book/name bookcopy/' host_sim/gaits/book.gait > "$T/bookcopy.gait"
run "$SIM" --gait "$T/bookcopy.gait" --impact theta --steps 1 --quiet
[ $rc -eq 2 ] && grep -q "residual 1.93 > 0.001" "$T/err" || { cat "$T/err"; fail "bookcopy orbit start: exit $rc"; }
run "$SIM" --gait "$T/bookcopy.gait" --impact theta --steps 5 --start fixed-point
[ $rc -eq 0 ] && grep -q "^end: walked 5 steps" "$T/out" || { cat "$T/out" "$T/err"; fail "bookcopy from its fixed point: exit $rc"; }
run "$SIM" --gait "$T/bookcopy.gait" --impact theta --steps 5 --start dtheta1=1.55
[ $rc -eq 0 ] && grep -q "^start: the constraint surface at s = 1 with dtheta1- 1.550000 rad/s" "$T/out" \
    || { cat "$T/out" "$T/err"; fail "bookcopy from dtheta1=1.55: exit $rc"; }
for v in sideways dtheta1=0 dtheta1= dtheta1=30 dtheta1=1x; do
    run "$SIM" --start "$v" --steps 1
    [ $rc -eq 2 ] && grep -q -- "--start: '$v' is not orbit, fixed-point or dtheta1=X" "$T/err" || { cat "$T/err"; fail "--start $v: exit $rc"; }
done
echo "ok"
