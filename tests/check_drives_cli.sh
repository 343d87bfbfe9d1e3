#!/bin/sh
# check_drives_cli.sh - biped-drives --in-process honours --drop, --drop-burst and --fault (refuses the bus-only options); biped-drives' and biped-fwcan's bad values exit 2 naming what is wanted
# SPDX-License-Identifier: MIT
set -u
B=${BUILD:-build}/host
D=$B/biped-drives; F=$B/biped-fwcan
for b in "$D" "$F"; do [ -x "$b" ] || { echo "no $b"; exit 77; }; done
T=$(mktemp -d) || exit 1
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
kv() { sed -n "s/.*[ {]$1=\([^ }]*\).*/\1/p" "$2" | tail -n 1; }
run() { n=$1; shift; "$D" --in-process "$@" > "$T/$n.tab" 2> "$T/$n.err"; echo $? > "$T/$n.rc"; }

# 1. --in-process: the options act on the in-memory bus as on a real one
run plain --steps 20
[ "$(cat "$T/plain.rc")" = 0 ] && grep -q "^end: walked 20 steps" "$T/plain.tab" || { cat "$T/plain.err"; fail "plain in-process walk"; }
[ "$(kv replies_dropped "$T/plain.err")" = 0 ] || fail "plain: replies dropped"
# 1 % of the replies lost (seeded): still 20 steps, a different walk; the same seed the same walk
run d1 --steps 20 --drop 0.01 --seed 3
run d1b --steps 20 --drop 0.01 --seed 3
run d1c --steps 20 --drop 0.01 --seed 4
grep -q "^end: walked 20 steps" "$T/d1.tab" || { cat "$T/d1.err"; fail "--drop 0.01: not 20 steps"; }
n=$(kv replies_dropped "$T/d1.err")
[ "$n" -gt 100 ] && [ "$n" -lt 600 ] || fail "--drop 0.01: $n replies dropped of ~29000"
cmp -s "$T/d1.tab" "$T/plain.tab" && fail "--drop 0.01: the walk is byte-identical to the plain one (ignored)"
cmp -s "$T/d1.tab" "$T/d1b.tab" && cmp -s "$T/d1.err" "$T/d1b.err" || fail "--drop: the same seed gave another run"
[ "$(kv replies_dropped "$T/d1c.err")" != "$n" ] || fail "--seed: another seed dropped the same number of replies"
# a 25-tick burst from tick 2000: both drives silent, the policy safe (no reply), the firmware faults
run burst --steps 20 --drop-burst 2000:25
[ "$(kv replies_dropped "$T/burst.err")" = 50 ] && [ "$(kv mode "$T/burst.err")" = safe ] && grep -q "cause=no reply" "$T/burst.err" \
    && [ "$(kv fw_state "$T/burst.err")" = fault ] || { cat "$T/burst.err"; fail "--drop-burst 2000:25"; }
# drive B reports fault code 2 from tick 2000: policy safe (drive fault), firmware fault drive, B latched
run flt --steps 20 --fault 2000:2:2
[ "$(kv fw_fault "$T/flt.err")" = drive ] && grep -q "cause=drive fault" "$T/flt.err" && grep -q "B{state=FAULT fault=2}" "$T/flt.err" \
    && grep -q "A{state=REST fault=0}" "$T/flt.err" || { cat "$T/flt.err"; fail "--fault 2000:2:2"; }
[ "$(cat "$T/flt.rc")" = 1 ] || fail "--fault: the walker fell, exit $(cat "$T/flt.rc") (want 1)"
# the rows before the fault's tick are the plain walk's
awk '$1 ~ /^[0-9]+$/ && $2 < 2.0' "$T/flt.tab" > "$T/a"; awk '$1 ~ /^[0-9]+$/ && $2 < 2.0' "$T/plain.tab" > "$T/b"
[ -s "$T/a" ] && cmp -s "$T/a" "$T/b" || fail "--fault: the steps before tick 2000 differ from the plain walk"
# the bus-only options are refused with the reason
for o in "--timeout-mode damp:no drive can time out" "--wall:one tick per exchange" "--if vcan1:no interface"; do
    opt=${o%%:*}; why=${o#*:}
    "$D" --in-process --steps 1 $opt > /dev/null 2> "$T/err"; rc=$?
    [ $rc -eq 2 ] && grep -q -- "${opt%% *} applies to a bus run only, not with --in-process: .*$why" "$T/err" \
        || { cat "$T/err"; fail "$opt with --in-process: exit $rc"; }
done

# 2. bad values: exit 2, the option, the value and what is wanted
bad() { prog=$1; want=$2; shift 2; "$prog" "$@" > /dev/null 2> "$T/err"; rc=$?
    [ $rc -eq 2 ] && grep -q -- "$want" "$T/err" || { cat "$T/err"; fail "$(basename "$prog") $*: exit $rc, want 2 and '$want'"; }; }
bad "$D" "--seed: bad value '' (want a whole number" --in-process --seed ''
bad "$D" "--seed: bad value '-1'" --in-process --seed -1
bad "$D" "--drop: bad value '' (want a probability in \[0, 1\])" --in-process --drop ''
bad "$D" "--drop: bad value '1.5'" --in-process --drop 1.5
bad "$D" "--drop-burst: bad value '10:5x'" --in-process --drop-burst 10:5x
bad "$D" "--fault: bad value '10:3:1' (want T:D:C" --in-process --fault 10:3:1
bad "$D" "--fault: bad value '10:2:1:'" --in-process --fault 10:2:1:
bad "$F" "--ticks: bad value '' (want a whole number >= 0" --ticks ''
bad "$F" "--ticks: bad value '-5'" --ticks -5
bad "$F" "--torque: bad value '1,2,3' (want A,B" --torque 1,2,3
bad "$F" "--torque: bad value '1,'" --torque 1,
bad "$F" "--walk-at: bad value ''" --walk-at ''
bad "$F" "--reenable-at: bad value 'x'" --reenable-at x
bad "$F" "--lockstep-timeout-ms: bad value '0'" --lockstep-timeout-ms 0
bad "$F" "--if: bad value ''" --if ''
# the commands' shared number syntax (lineio_number): no hex, no blanks, no junk, exact field counts
bad "$D" "--drop: bad value '0x0.1'" --in-process --drop 0x0.1
bad "$D" "--ticks: bad value '0x10'" --in-process --ticks 0x10
bad "$D" "--steps: bad value ' 5'" --in-process --steps ' 5'
bad "$D" "--drop-burst: bad value '5:3:'" --in-process --drop-burst 5:3:
bad "$D" "--drop-burst: bad value '5: 3'" --in-process --drop-burst '5: 3'
bad "$D" "--fault: bad value ' 5:1:2'" --in-process --fault ' 5:1:2'
bad "$D" "--fault: bad value '0x5:1:2'" --in-process --fault 0x5:1:2
bad "$F" "--torque: bad value '0x1,2'" --torque 0x1,2
bad "$F" "--torque: bad value '1, 2'" --torque '1, 2'
bad "$F" "--torque: bad value 'inf,2'" --torque inf,2

# 3. failed writes: the log and stdout (also after --help) are errors with a message, never exit 0
"$D" --in-process --steps 2 --log /dev/full > /dev/null 2> "$T/err"; rc=$?
[ $rc -ne 0 ] && grep -q "error writing the log" "$T/err" || { cat "$T/err"; fail "--log /dev/full: exit $rc"; }
for p in "$D" "$F"; do
    "$p" --help > /dev/full 2> "$T/err"; rc=$?
    [ $rc -ne 0 ] && grep -q "cannot write standard output" "$T/err" || fail "$(basename "$p") --help >/dev/full: exit $rc"
done
echo "ok"
