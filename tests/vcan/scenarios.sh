#!/bin/sh
# scenarios.sh - the stand-in drives and the SocketCAN backend over a real vcan0 (run by check_vcan.sh, inside vm.sh)
# SPDX-License-Identifier: MIT
# Each scenario runs biped-drives and biped-fwcan (lockstep: deterministic under TCG),
# captures the bus with candump -L and checks counts, order and decodes. Exit 0 = all pass.
# Every count is in lockstep ticks: the drives fall silent at a plant tick (--drop-burst), the
# host's ticks end on the IMU node's frames, and each wait is for an event (tests/vcan/lib.sh).
set -u
B=${BUILD:-build}/host
T=$(mktemp -d /tmp/biped-vcan.XXXXXX)
fails=0
. "$(dirname "$0")/lib.sh"
# first tick whose line says "mode M" (-99999 if none); the tick lines come from biped-fwcan --print
first_mode() { awk -v m="$1" '$5 == "mode" && $6 == m {print $2; f=1; exit} END {if (!f) print -99999}' "$2"; }
FW="$B/biped-fwcan --test --lockstep --lockstep-timeout-ms $LS_MS"

# 1. Nominal exchange: 100 ticks, torques 1.5 / -1.5 N m.
dump_start $T/nominal.log
start_drives d1 --ticks 100
$FW --ticks 100 --torque 1.5,-1.5 >"$T/f1.out" 2>&1
wait $dp
dump_stop
L=$T/nominal.log
check "nominal: host ends in mode ok, no miss" '[ "$(kv mode $T/f1.out)" = ok ] && [ "$(kv missedA $T/f1.out)" = 0 ] && [ "$(kv missedB $T/f1.out)" = 0 ]'
# per drive: the poll of tick 0 (zero command), one per loop iteration (enter, then torque), exit at shutdown
check "nominal: 102 frames to each drive" '[ $(cnt " 001#" $L) = 102 ] && [ $(cnt " 002#" $L) = 102 ]'
check "nominal: 200 replies and 100 IMU frames (the drives stop after 100 ticks)" '[ $(cnt " 000#" $L) = 200 ] && [ $(cnt " 080#" $L) = 100 ]'
# Order: zero command first (a drive that remembers must not see torque at enter), then enter.
check "nominal: zero command, then enter motor mode" \
    '[ "$(grep " 001#" $L | sed -n 1p | cut -d" " -f3)" = 001#7FFF7FF0000007FF ] && [ "$(grep " 001#" $L | sed -n 2p | cut -d" " -f3)" = 001#FFFFFFFFFFFFFFFC ]'
# +1.5 N m at +-65: floor(66.5*4095/130) = 2094 = 0x82E; -1.5: floor(63.5*4095/130) = 2000 = 0x7D0.
check "nominal: torque commands decode to +-1.5 N m (99 each)" \
    '[ $(cnt "001#7FFF7FF00000082E" $L) = 99 ] && [ $(cnt "002#7FFF7FF0000007D0" $L) = 99 ]'
check "nominal: last frames are exit motor mode" '[ "$(grep -E " 00[12]#" $L | tail -n 2 | cut -d"#" -f2 | sort -u)" = FFFFFFFFFFFFFFFD ]'
# Every reply follows its command: in each tick the pattern is 001, 000(b0=01), 002, 000(b0=02), 080.
# Per tick (frames up to each IMU frame): one command per drive, one reply per drive, each
# reply after its own command and naming its drive in b0.
seq_ok=$(cut -d" " -f3 $L | cut -c1-6 | awk '
    /^001#/ {c1 = NR} /^002#/ {c2 = NR}
    /^000#01/ {r1 = NR; n1++} /^000#02/ {r2 = NR; n2++}
    /^080#/ {if (c1 && c2 && r1 > c1 && r2 > c2 && n1 == 1 && n2 == 1) ok++; c1 = c2 = r1 = r2 = n1 = n2 = 0}
    END {print ok + 0}')
check "nominal: every tick has command, reply(b0=01) and command, reply(b0=02) before the IMU ($seq_ok of 100)" '[ $seq_ok = 100 ]'

# 2. Injected frames are counted and ignored: injected once the host is ticking, and the host
#    stopped only once it has ended 4 more ticks on the IMU node's frames (it has drained them).
dump_start $T/inject.log vcan0,123:7FF,7FF:7FF,00000001:1FFFFFFF
start_drives d2
stdbuf -oL $FW --ticks 100000000 --print >"$T/f2.out" 2>&1 &
fp=$!
wait_tick $T/f2.out 5
cansend vcan0 000#0185         # reply ID, DLC 2
cansend vcan0 000#05851E7AD8AA2800  # a reply whose b0 names drive 5
cansend vcan0 123#1122334455667788  # unknown ID (the kernel filter drops it)
cansend vcan0 00000001#7FFF7FF0000007FF  # extended-ID look-alike of a command
cansend vcan0 001#7FFF              # a command ID with DLC 2
cansend vcan0 001#R                 # a remote frame on a command ID
settle $T/f2.out
kill -TERM $fp; wait $fp
kill $dp; wait $dp
dump_stop
check "inject: the bus carried the injected frames" '[ $(cnt "123#1122334455667788" $T/inject.log) = 1 ] && [ $(cnt "00000001#" $T/inject.log) = 1 ]'
check "inject: host counted 1 bad DLC and 1 wrong-drive reply, ended ok" \
    '[ "$(kv bad_dlc $T/f2.out)" = 1 ] && [ "$(kv bad_drive $T/f2.out)" = 1 ] && [ "$(kv mode $T/f2.out)" = ok ]'
check "inject: host saw nothing of the unknown/extended IDs (kernel filter)" '[ "$(kv bad_id $T/f2.out)" = 0 ]'
check "inject: drive A ignored the short command; EFF and RTR look-alikes never reached it" \
    'grep -q "A{state=[A-Z]* fault=0 replies=[0-9]* ignored=1 " $T/d2.err'

# 3. The drives fall silent at plant tick DIE (their replies stop, the IMU node goes on, so the
#    host's ticks stay lockstep): degrade, then safe within 20 ms (21 ticks) of the last reply,
#    exit motor mode to every drive. Then the drive process is killed and a new one started
#    (drives that lost their state): that restart does not re-enable; the explicit one at RE does.
DIE=300; RE=700; NT=1000
dump_start $T/kill.log
start_drives d3 --drop-burst $DIE:100000000
stdbuf -oL $FW --ticks $NT --reenable-at $RE --print >"$T/f3.out" 2>&1 &
fp=$!
wait_tick $T/f3.out $((DIE + 60))
kill -9 $dp; wait $dp 2>/dev/null
restart_at=$(last_tick $T/f3.out)
start_drives d3b
wait $fp
kill $dp; wait $dp
dump_stop
F=$T/f3.out
first_deg=$(first_mode degraded $F)
first_safe=$(first_mode safe $F)
last_fresh=$(awk -v d="$first_deg" '$5 == "mode" && $2 < d && / ageA 1000 / {t=$2} END {print t+0}' $F)
echo "     silent drives: last fresh reply at tick $last_fresh, first degraded $first_deg, first safe $first_safe; restart at tick $restart_at"
check "silent drives: the last fresh reply in the plant tick before they fell silent" '[ $last_fresh = $((DIE - 1)) ]'
check "silent drives: degraded 3 ticks after the last fresh reply" '[ $((first_deg - last_fresh)) -ge 1 ] && [ $((first_deg - last_fresh)) -le 3 ]'
check "silent drives: safe within 20 ms (<= 21 ticks) of the last reply" '[ $((first_safe - last_fresh)) -ge 3 ] && [ $((first_safe - last_fresh)) -le 21 ]'
check "silent drives: exit motor mode sent to both drives" '[ $(cnt "001#FFFFFFFFFFFFFFFD" $T/kill.log) -ge 1 ] && [ $(cnt "002#FFFFFFFFFFFFFFFD" $T/kill.log) -ge 1 ]'
mode_before=$(awk -v re=$RE '$5 == "mode" && $2 == re - 1 {print $6}' $F)
check "restart: still safe just before the explicit re-enable (the restart did not re-enable)" '[ "$mode_before" = safe ]'
# The restarted drives answered from (about) the restart tick on; torque commands were
# applied only after the re-enable (NT - RE ticks, less the zero/enter ticks).
applied=$(sed -n 's/.*A{state=[A-Z]* fault=[0-9]* replies=\([0-9]*\) ignored=[0-9]* applied=\([0-9]*\).*/\1 \2/p' $T/d3b.err)
echo "     restart: restarted drive A: replies, applied = $applied"
check "restart: the restarted drives answered from the restart on and applied commands only after the explicit re-enable" \
    'set -- $applied; [ $1 -ge $((NT - restart_at - 5)) ] && [ $1 -le $((NT - restart_at + 2)) ] && [ $2 -le $((NT - RE)) ] && [ $2 -ge $((NT - RE - 10)) ]'
check "restart: after the explicit re-enable the host is ok again" '[ "$(kv mode $F)" = ok ]'

# 4. Dropped replies: 5 % survived; a 5-tick burst degrades and recovers; 25 ticks -> safe.
start_drives d4 --ticks 1000 --drop 0.05 --seed 7
$FW --ticks 1000 >"$T/f4.out" 2>&1; wait $dp
dropped=$(kv replies_dropped $T/d4.err); missed=$(( $(kv missedA $T/f4.out) + $(kv missedB $T/f4.out) ))
echo "     drop 5 %: drive dropped $dropped replies, host counted $missed misses"
check "drop 5 %: no safe state, host misses = drops" '[ "$(kv safe_events $T/f4.out)" = 0 ] && [ $missed = $dropped ] && [ $dropped -gt 20 ]'
start_drives d5 --ticks 300 --drop-burst 100:5
$FW --ticks 300 >"$T/f5.out" 2>&1; wait $dp
check "burst 5 ticks: degraded once, recovered, never safe" '[ "$(kv degrade_events $T/f5.out)" = 1 ] && [ "$(kv safe_events $T/f5.out)" = 0 ] && [ "$(kv mode $T/f5.out)" = ok ]'
start_drives d6 --ticks 300 --drop-burst 100:25
$FW --ticks 300 >"$T/f6.out" 2>&1; wait $dp
check "burst 25 ticks: safe (no reply)" '[ "$(kv mode $T/f6.out)" = safe ] && [ "$(kv cause $T/f6.out)" = no ]'

# 5. A drive fault code -> safe state, exit to every drive.
dump_start $T/fault.log
start_drives d7 --ticks 200 --fault 50:2:4
$FW --ticks 200 --print >"$T/f7.out" 2>&1; wait $dp
dump_stop
check "fault: code 4 (encoder) from drive B -> safe" '[ "$(kv mode $T/f7.out)" = safe ] && grep -q "cause=drive" $T/f7.out && grep -q "faultB 4" $T/f7.out'
fault_seen=$(awk '$5 == "mode" && / faultB 4 / {print $2; exit}' $T/f7.out)
check "fault: safe in the tick the fault code arrives, exit to both drives" \
    '[ -n "$fault_seen" ] && [ "$(first_mode safe $T/f7.out)" = "$fault_seen" ] && [ $(cnt "001#FFFFFFFFFFFFFFFD" $T/fault.log) -ge 1 ] && [ $(cnt "002#FFFFFFFFFFFFFFFD" $T/fault.log) -ge 1 ]'

# 6. Bus-off (an error frame injected below the backend: vcan has no error states).
start_drives d8
stdbuf -oL $FW --ticks 100000000 --print >"$T/f8.out" 2>&1 &
fp=$!
wait_tick $T/f8.out 5
cansend vcan0 20000040#0000000000000000
settle $T/f8.out
kill -TERM $fp; wait $fp; kill $dp; wait $dp
check "bus-off error frame -> safe (cause bus-off)" '[ "$(kv mode $T/f8.out)" = safe ] && grep -q "cause=bus-off" $T/f8.out'

# 7. Nothing on the bus at all (no drives, no IMU node): each host tick ends at its lockstep
#    timeout (30 ms here), so the ticks still count: degraded after 3 missed ticks, safe once
#    20 ms (20 ticks) have passed without a reply, every tick's IMU frame counted missing.
dump_start $T/silent.log
$B/biped-fwcan --test --lockstep --lockstep-timeout-ms 30 --ticks 40 --print >"$T/f9.out" 2>&1
dump_stop
F=$T/f9.out
echo "     empty bus: first degraded $(first_mode degraded $F), first safe $(first_mode safe $F), imu_missed $(kv imu_missed $F)"
check "empty bus: degraded by tick 3, safe at tick 20 or 21, exit to both drives" \
    '[ $(first_mode degraded $F) -ge 1 ] && [ $(first_mode degraded $F) -le 3 ] && [ $(first_mode safe $F) -ge 20 ] && [ $(first_mode safe $F) -le 21 ] && [ "$(kv cause $F)" = no ] && [ $(cnt "001#FFFFFFFFFFFFFFFD" $T/silent.log) -ge 1 ] && [ $(cnt "002#FFFFFFFFFFFFFFFD" $T/silent.log) -ge 1 ]'
check "empty bus: 40 ticks, no frame received" '[ "$(kv rx $F)" = 0 ] && [ "$(grep -c "^tick " $F)" = 40 ]'

# 8. biped-drives --in-process applies --drop and --fault as the bus does: with the firmware
#    walking in lockstep, the same per-step table (the same seeded drops; the fault raised after
#    tick 2000's replies), and biped-fwcan's exit status and end-of-run report. The lockstep
#    timeout is $LS_MS ms (lib.sh): a tick whose frames come late under a loaded TCG is never
#    skipped (it would change the walk, not test the drops).
start_drives d9 --steps 20 --drop 0.01 --seed 3
$B/biped-fwcan --lockstep --lockstep-timeout-ms $LS_MS --ticks 0 >"$T/f9.out" 2>&1 &
fp=$!; wait $dp; kill -TERM $fp; wait $fp
$B/biped-drives --in-process --steps 20 --drop 0.01 --seed 3 >"$T/m9.tab" 2>"$T/m9.err"
check "in-process --drop 0.01 --seed 3: table byte-identical to the bus run's, same replies dropped" \
    'grep -q "^end: walked 20 steps" $T/d9.tab && cmp $T/d9.tab $T/m9.tab && [ "$(kv replies_dropped $T/d9.err)" = "$(kv replies_dropped $T/m9.err)" ]'
start_drives d10 --ticks 2600 --fault 2000:2:2
$B/biped-fwcan --lockstep --lockstep-timeout-ms $LS_MS --ticks 2500 >"$T/f10.out" 2>"$T/f10.err"; f10rc=$?
kill $dp 2>/dev/null; wait $dp
$B/biped-drives --in-process --ticks 2600 --fault 2000:2:2 >"$T/m10.tab" 2>"$T/m10.err"
rows() { awk '$1 ~ /^[0-9]+$/' "$1"; }
check "in-process --fault 2000:2:2: the same steps as on the bus, the same firmware fault" \
    '[ -n "$(rows $T/m10.tab)" ] && [ "$(rows $T/d10.tab)" = "$(rows $T/m10.tab)" ] && [ "$(kv fw_fault $T/f10.out)" = drive ] && [ "$(kv fw_fault $T/m10.err)" = drive ]'
check "fwcan: a run that ends in a fault exits 1" '[ $f10rc = 1 ] && [ "$(kv fw_state $T/f10.out)" = fault ]'
# no drives on the bus: every lockstep wait times out, INIT never sees a valid sensor, the policy
# goes safe (no reply): counted, explained, exit 1
$B/biped-fwcan --lockstep --lockstep-timeout-ms 5 --ticks 40 >"$T/f11.out" 2>"$T/f11.err"; f11rc=$?
check "fwcan without drives: 40 lockstep timeouts, 'did not walk: ... never left INIT' with 40 invalid-sensor ticks, exit 1" \
    '[ $f11rc = 1 ] && [ "$(kv lockstep_timeouts $T/f11.out)" = 40 ] && grep -q "did not walk: the firmware never left INIT in 40 ticks.*40 with a sensor invalid" $T/f11.err && [ "$(kv mode $T/f11.out)" = safe ]'
# the walk tick not reached: said so, exit 0 (IDLE, policy ok)
start_drives d12
$B/biped-fwcan --lockstep --lockstep-timeout-ms $LS_MS --ticks 300 --walk-at 500 >"$T/f12.out" 2>"$T/f12.err"; f12rc=$?
kill $dp; wait $dp
check "fwcan --walk-at 500 --ticks 300: 'did not walk: ... ended after 300 ticks, before --walk-at 500', exit 0" \
    '[ $f12rc = 0 ] && grep -q "did not walk: the run ended after 300 ticks, before --walk-at 500" $T/f12.err'
# wall clock: the timing line is printed (its figures depend on the machine; only its keys here)
start_drives d13 --wall
$B/biped-fwcan --ticks 300 >"$T/f13.out" 2>"$T/f13.err"
kill $dp; wait $dp
check "fwcan on the wall clock: timing line (late, wake_max_us, overruns) and why it did not walk" \
    'grep -q "^fwcan: timing: clock=wall ticks=300 late=[0-9]* wake_max_us=[0-9]* wake_mean_us=[0-9.]* lockstep_timeouts=0 overruns=[0-9]* max_compute_us=[0-9]* init_late=[0-9]*$" $T/f13.out && grep -q "did not walk: " $T/f13.err'

if [ $fails -ne 0 ]; then
    echo "scenarios: $fails failed; logs in $T"
    for f in "$T"/*.err "$T"/f*.out; do echo "== $f"; tail -n 3 "$f"; done
    exit 1
fi
rm -rf "$T"
echo "scenarios: all passed"
