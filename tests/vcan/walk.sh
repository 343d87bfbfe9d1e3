#!/bin/sh
# walk.sh - the firmware walks over a real vcan0 against the real plant (run by check_vcan.sh, inside vm.sh)
# SPDX-License-Identifier: MIT
# biped-drives (plant, drive stand-ins, IMU node) and biped-fwcan (firmware, GAIT_DEFAULT),
# both lockstep. Checks: 20 steps with a per-step table byte-identical to the in-process
# transport's (biped-drives --in-process, hal/sim/hal_sim_wire.c); candump counts, order and
# torque decodes; drives that fall silent and restart; injected frames; drops; a drive fault.
# Every count is in lockstep ticks and every wait is for an event (tests/vcan/lib.sh). Exit 0 = all pass.
set -u
B=${BUILD:-build}/host
T=$(mktemp -d /tmp/biped-walk.XXXXXX)
fails=0
. "$(dirname "$0")/lib.sh"
# captures and the tick lines that are waited on go to a tmpfs (the guest's /dev/shm): over 9p
# candump cannot keep up
D=$T; [ -d /dev/shm ] && [ -w /dev/shm ] && D=$(mktemp -d /dev/shm/biped-walk.XXXXXX)
DUMP_OPTS=-d
# drives NAME ARGS...: biped-drives in the background, bound to vcan0 on return (pid in dp)
drives() { start_drives "$@"; }
# fwcan NAME ARGS...: biped-fwcan in the background (pid in fp), output line-buffered to $D/NAME.out
fwcan() { n=$1; shift; stdbuf -oL $B/biped-fwcan --lockstep --lockstep-timeout-ms $LS_MS --ticks 0 "$@" >"$D/$n.out" 2>&1 & fp=$!; }
stop_fw() { kill -TERM $fp 2>/dev/null; wait $fp; }
# first tick whose --print line has field $1 = $2
first() { awk -v k="$1" -v v="$2" '{for (i = 1; i < NF; i++) if ($i == k && $(i+1) == v) {print $2; f=1; exit}} END {if (!f) print -99999}' "$3"; }

# frames candump -d reported dropped from its socket in capture $1 (0: the capture is complete)
drops() { sed -n 's/^DROPCOUNT: dropped \([0-9]*\).*/\1/p' "$1" | awk '{ s += $1 } END { print s + 0 }'; }
# (a) + (b): 20 steps, table identical to the in-process run; the capture (its socket buffer
# holds every frame of the walk: tests/vcan/guest-init.sh)
dump_start $D/walk.log
drives walk --steps 20
fwcan fw_walk --print
wait $dp; stop_fw
dump_stop
$B/biped-drives --in-process --steps 20 >"$T/mem.tab" 2>"$T/mem.err"
L=$D/walk.log
check "walk: 20 steps over vcan" 'grep -q "^end: walked 20 steps" $T/walk.tab'
check "walk: per-step table byte-identical to the in-process transport" 'cmp $T/walk.tab $T/mem.tab'
check "walk: firmware still walking, no fault, policy ok" \
    '[ "$(kv fw_fault $D/fw_walk.out)" = none ] && grep -q " fw walk " $D/fw_walk.out && [ "$(kv safe_events $D/fw_walk.out)" = 0 ]'
ticks=$(kv ticks $T/walk.err)
# every reply fresh (age one tick) in each of the plant's ticks (the host's ticks after those
# come after biped-drives has stopped and end at the lockstep timeout)
check "walk: no reply missed while the plant ran ($ticks ticks)" \
    '[ "$(awk -v n=$ticks "\$1 == \"tick\" && \$2 < n {for (i = 1; i < NF; i++) if ((\$i == \"ageA\" || \$i == \"ageB\") && \$(i+1) > m) m = \$(i+1)} END {print m + 0}" $D/fw_walk.out)" = 1000 ]'
# Per plant tick (frames up to each IMU frame): one frame to each drive, one reply each
# (b0 naming it, after its command), then the IMU frame; nothing else.
seq=$(cut -d" " -f3 $L | cut -c1-6 | awk '
    /^001#/ {c1 = NR; n1c++} /^002#/ {c2 = NR; n2c++}
    /^000#01/ {r1 = NR; n1++} /^000#02/ {r2 = NR; n2++}
    /^080#/ {if (n1c == 1 && n2c == 1 && n1 == 1 && n2 == 1 && r1 > c1 && r2 > c2) ok++; else bad++
             c1 = c2 = r1 = r2 = n1 = n2 = n1c = n2c = 0}
    END {print ok + 0, bad + 0}')
echo "     walk: $ticks plant ticks; ticks in the expected order, others: $seq"
check "walk: the capture is complete (candump -d reports no dropped frame)" '[ "$(drops $L)" = 0 ]'
check "walk: every tick is one command and one reply per drive, each reply after its command, then the IMU frame ($ticks ticks)" '[ "$seq" = "$ticks 0" ]'
check "walk: frame counts: $ticks IMU, 2 x $ticks replies" '[ $(cnt " 080#" $L) = $ticks ] && [ $(cnt " 000#" $L) = $((2 * ticks)) ]'
# Decode the torque commands back: the command of host loop k follows the (k+1)-th IMU
# frame; t = raw * 130 / 4095 - 65; the logged uA/uB (fw telemetry) within one LSB + rounding.
awk '$1 == "tick" {for (i = 1; i < NF; i++) {if ($i == "uA") a = $(i+1); if ($i == "uB") b = $(i+1); if ($i == "fw") s = $(i+1)}
     if (s == "walk") print $2, a, b}' $D/fw_walk.out >"$T/logged.txt"
dec=$(cut -d" " -f3 $L | awk -v LOG="$T/logged.txt" '
    BEGIN {while ((getline line < LOG) > 0) {split(line, f, " "); ua[f[1]] = f[2]; ub[f[1]] = f[3]}
           for (i = 0; i < 16; i++) hx[sprintf("%X", i)] = i}
    /^080#/ {n++; next}
    /^00[12]#/ {d = substr($0, 5); if (d ~ /^FFFFFFFFFFFFFF/) next
        raw = hx[substr(d, 14, 1)] * 256 + hx[substr(d, 15, 1)] * 16 + hx[substr(d, 16, 1)]
        t = raw * 130 / 4095 - 65; k = n - 1
        want = substr($0, 1, 3) == "001" ? ua[k] : ub[k]
        if (want == "" || k % 97) next
        m++; e = t - want; if (e < 0) e = -e; if (e <= 130 / 4095 + 1e-4) good++; else printf "tick %d %s: frame %.4f logged %s\n", k, substr($0, 1, 3), t, want > "/dev/stderr"}
    END {print good + 0, m + 0}')
echo "     walk: decoded torque commands matching the logged torques: $dec (every 97th tick)"
check "walk: sampled torque commands decode to the logged torques within 1 LSB" 'set -- $dec; [ $2 -gt 100 ] && [ $1 = $2 ]'

# (c) the drives fall silent mid-walk at plant tick DIE (their replies stop; the IMU node goes
# on, so the host's ticks stay lockstep): the firmware's supervisor and the policy; exit. Then
# the drive process is killed and a new one started: it answers, applies nothing, stays at rest.
DIE=2000
dump_start $D/kill.log
drives k1 --drop-burst $DIE:100000000
fwcan fw_kill --print
wait_tick $D/fw_kill.out $((DIE + 60))
kill -9 $dp; wait $dp 2>/dev/null
restart_at=$(last_tick $D/fw_kill.out)
drives k2
wait_tick $D/fw_kill.out $((restart_at + 200))
stop_fw
kill $dp; wait $dp
dump_stop
F=$D/fw_kill.out
walk_t=$(first fw walk $F); fault_t=$(first fw fault $F); deg_t=$(first mode degraded $F); safe_t=$(first mode safe $F)
last_fresh=$(awk -v d="$fault_t" '$1 == "tick" && $2 < d && / ageA 1000 / {t = $2} END {print t + 0}' $F)
echo "     silent drives: walking from tick $walk_t, last fresh reply $last_fresh, firmware fault $fault_t, policy degraded $deg_t, safe $safe_t; restart at tick $restart_at"
check "silent drives: they fell silent while walking, the last fresh reply in the plant tick before" '[ $walk_t -ge 0 ] && [ $walk_t -lt $last_fresh ] && [ $last_fresh = $((DIE - 1)) ]'
check "silent drives: firmware fault (sensor_invalid) within 3 ticks of the last reply, no later than the policy's degrade" \
    '[ "$(kv fw_fault $F)" = sensor_invalid ] && [ $((fault_t - last_fresh)) -ge 1 ] && [ $((fault_t - last_fresh)) -le 3 ] && [ $fault_t -le $deg_t ]'
check "silent drives: policy safe within 20 ms (<= 21 ticks) of the last reply" '[ $((safe_t - last_fresh)) -le 21 ] && [ $((safe_t - last_fresh)) -ge 3 ]'
check "silent drives: exit motor mode to both drives" '[ $(cnt "001#FFFFFFFFFFFFFFFD" $D/kill.log) -ge 1 ] && [ $(cnt "002#FFFFFFFFFFFFFFFD" $D/kill.log) -ge 1 ]'
check "restart: the restarted drives answered but applied nothing, stayed at rest; host still safe" \
    'grep -q "A{state=REST fault=0 replies=[1-9][0-9]* ignored=0 applied=0 " $T/k2.err && grep -q "B{state=REST fault=0 replies=[1-9][0-9]* ignored=0 applied=0 " $T/k2.err && [ "$(kv mode $F)" = safe ] && [ "$(kv fw_state $F)" = fault ]'

# (d) + (e) injected frames during a walk with 1 % of the replies dropped: counted,
# ignored, 20 steps, no fault. Injected at host tick 1000, drained before the walk ends.
drives inj --steps 20 --drop 0.01 --seed 3
fwcan fw_inj --print
wait_tick $D/fw_inj.out 1000
cansend vcan0 000#0185                 # reply ID, wrong DLC
cansend vcan0 000#05851E7AD8AA2800     # reply naming drive 5
cansend vcan0 123#1122334455667788     # unknown ID (kernel filter)
cansend vcan0 001#7FFF7FF0000007FF     # spoofed zero-torque command to drive A
settle $D/fw_inj.out
wait $dp; stop_fw
echo "     drop 1 %: $(kv replies_dropped $T/inj.err) replies dropped, host missed A $(kv missedA $D/fw_inj.out) B $(kv missedB $D/fw_inj.out)"
check "inject + drop 1 %: still 20 steps, no firmware fault, never safe" \
    'grep -q "^end: walked 20 steps" $T/inj.tab && [ "$(kv fw_fault $D/fw_inj.out)" = none ] && [ "$(kv safe_events $D/fw_inj.out)" = 0 ] && [ $(kv replies_dropped $T/inj.err) -gt 100 ]'
check "inject: host counted 1 bad DLC, 1 wrong drive, 1 spoofed command, no unknown ID" \
    '[ "$(kv bad_dlc $D/fw_inj.out)" = 1 ] && [ "$(kv bad_drive $D/fw_inj.out)" = 1 ] && [ "$(kv spoofed $D/fw_inj.out)" = 1 ] && [ "$(kv bad_id $D/fw_inj.out)" = 0 ]'
# the runs below end by themselves: the host's --ticks equal the drives'
drives burst --ticks 2500 --drop-burst 2000:25
fwcan fw_burst --ticks 2500
wait $dp; wait $fp
check "burst 25 ticks: firmware fault, policy safe (no reply), drives at rest" \
    '[ "$(kv fw_fault $D/fw_burst.out)" = sensor_invalid ] && [ "$(kv mode $D/fw_burst.out)" = safe ] && [ "$(kv cause $D/fw_burst.out)" = no ] && grep -q "A{state=REST" $T/burst.err'

# (f) --walk-at: the firmware holds IDLE (zero torque) until the given tick, then walks (a
# wall-clock run on real drives never walks without it)
drives walkat --ticks 900
fwcan fw_walkat --ticks 900 --print --walk-at 500
wait $dp; wait $fp
F=$D/fw_walkat.out
walk_t=$(first fw walk $F); idle_t=$(first fw idle $F)
echo "     walk-at 500: IDLE from tick $idle_t, walking from tick $walk_t"
check "walk-at: IDLE from the start, walking from tick 500 on" '[ $idle_t -ge 0 ] && [ $idle_t -lt 500 ] && [ $walk_t -ge 500 ] && [ $walk_t -le 502 ]'

# (g) operator frames (ID 0x100): a wrong check byte and a wrong length are counted and ignored;
# the valid walk frame starts the walk (no --walk-at tick is ever reached here)
drives op --ticks 100000000
fwcan fw_op --print --walk-at 100000000
F=$D/fw_op.out
wait_until "the firmware IDLE" 'grep -q " fw idle " $F'
cansend vcan0 100#01FF                 # check byte wrong
cansend vcan0 100#01FE0000             # DLC 4
settle $F
grep -q " fw walk " $F && early=1 || early=0
op_at=$(last_tick $F)
cansend vcan0 100#01FE                 # walk
settle $F
stop_fw
kill $dp; wait $dp 2>/dev/null
walk_t=$(first fw walk $F)
echo "     operator: walking from tick $walk_t (walk frame sent after tick $op_at); $(grep '^fwcan: fw_state' $F | cut -d' ' -f6-)"
check "operator: malformed frames ignored (not walking before the valid one), the walk frame starts the walk" \
    '[ $early = 0 ] && [ $walk_t -gt $op_at ] && [ "$(kv op_frames $F)" = 3 ] && [ "$(kv op_bad $F)" = 2 ] && [ "$(kv op_applied $F)" = 1 ] && [ "$(kv bad_id $F)" = 0 ]'

# (h) a drive reports a fault code mid-walk.
dump_start $D/fault.log
drives flt --ticks 2500 --fault 2000:2:2
fwcan fw_flt --ticks 2500 --print
wait $dp; wait $fp
dump_stop
F=$D/fw_flt.out
seen=$(awk '$1 == "tick" && / faultB 2 / {print $2; exit}' $F)
check "fault: code 2 from drive B: policy safe and firmware fault (drive) in the tick it arrives" \
    '[ -n "$seen" ] && [ "$(first mode safe $F)" = $seen ] && [ "$(first fw fault $F)" = $seen ] && [ "$(kv fw_fault $F)" = drive ] && [ "$(kv cause $F)" = drive ]'
check "fault: exit motor mode reached drive A (at rest; B stays FAULT, its cause persists)" \
    'grep -q "A{state=REST" $T/flt.err && [ "$(kv mode $F)" = safe ]'

if [ $fails -ne 0 ]; then
    echo "walk: $fails failed; logs in $T and $D"
    for f in "$T"/*.err "$D"/*.out; do echo "== $f"; tail -n 2 "$f"; done
    exit 1
fi
rm -rf "$T"; [ "$D" = "$T" ] || rm -rf "$D"
echo "walk: all passed"
