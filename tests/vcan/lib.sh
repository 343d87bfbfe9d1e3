# lib.sh - shared helpers of the vcan suites (scenarios.sh, walk.sh, bench.sh): checks, bus readiness, captures, lockstep waits
# SPDX-License-Identifier: MIT
# Sourced, not run. Needs B (the build's host directory), T (a scratch directory) and fails=0.
#
# No check may depend on how fast the guest runs. Every wait here is for an event on the bus or
# in a program's output (a receiver registered on vcan0, a marker frame in a capture, a tick
# line), never for a span of wall time; the polls' bound is a hang guard only (a process that
# died or hung), and a guard that runs out is a failure, never a silent go-ahead.
# biped-fwcan gets a lockstep timeout of $LS_MS ms: while the IMU node is alive every host tick
# ends on its frame; a tick ends at the timeout only when no IMU frame comes for 5 s (an empty
# bus: the drive process killed or stopped; no stall of a running guest is that long).
IF=${IF:-vcan0}
LS_MS=5000

ok() { echo "ok   - $*"; }
no() { echo "FAIL - $*"; fails=$((fails + 1)); }
check() { # description, then a shell condition
    d=$1; shift
    if eval "$@"; then ok "$d"; else no "$d  [$*]"; fi
}
kv() { sed -n "s/.*[ {]$1=\([^ }]*\).*/\1/p" "$2" | tail -n 1; }  # key file
cnt() { grep -c "$1" "$2"; }

[ -r /proc/net/can/rcvlist_all ] || { echo "vcan: no /proc/net/can (the CAN core's receiver lists): cannot tell when a node is on the bus"; exit 1; }

# wait_until WHAT CONDITION: poll the shell condition until it holds; the bound (6000 polls,
# >= 5 min) is a hang guard: running out is a failure naming WHAT
wait_until() {
    w=$1; shift
    n=0
    until eval "$@"; do
        n=$((n + 1))
        [ $n -le 6000 ] || { no "gave up waiting for $w (6000 polls): a process hung or died"; return 1; }
        sleep 0.05
    done
}

# receivers on $IF for exact CAN ID $1 (hex, as candump prints it): a socket counts once bound
rcv_count() {
    cat /proc/net/can/rcvlist_* 2>/dev/null | awk -v i="$IF" -v id="$1" '$1 == i && tolower($2) == tolower(id) { n++ } END { print n + 0 }'
}

# start_drives NAME ARGS...: biped-drives in the background (pid in dp), table to $T/NAME.tab,
# summary to $T/NAME.err; returns once its socket is bound (its receiver for 0x001 registered)
start_drives() {
    sd_n=$1; shift
    sd_r0=$(rcv_count 001)
    $B/biped-drives "$@" >"$T/$sd_n.tab" 2>"$T/$sd_n.err" & dp=$!
    wait_until "biped-drives ($sd_n) on $IF" '[ $(rcv_count 001) -gt $sd_r0 ] || ! kill -0 $dp 2>/dev/null'
}

# the number of the last tick line biped-fwcan --print wrote to $1 (-1: none yet)
last_tick() { tail -n 2 "$1" 2>/dev/null | awk '$1 == "tick" { t = $2 } END { print (t == "" ? -1 : t) }'; }
# wait_tick FILE N: until biped-fwcan (stdbuf -oL ... --print >FILE) has printed tick N
wait_tick() { wt_f=$1; wt_n=$2; wait_until "tick $2 in $1" '[ $(last_tick "$wt_f") -ge $wt_n ]'; }
# after frames were injected: wait until the host has ended 4 more ticks on the IMU node's
# frames. The frames of the tick after next were sent after the injected ones, so by then
# the host has drained what was injected (the socket delivers in order).
settle() { st_k=$(last_tick "$1"); wait_tick "$1" $((st_k + 4)); }

# dump_start FILE [SPEC]: capture the bus with candump -L into FILE (SPEC: candump's
# interface[,filters] argument, default $IF; extra options in $DUMP_OPTS; a filter must pass 7FF).
# A capture is live once the start marker (ID 0x7FF, which nothing here consumes) is in it;
# it is complete once the end marker is: the socket delivers in order, so every frame sent
# before the end marker is in the file. markers() lists a capture without them.
dump_start() {
    dump_file=$1
    stdbuf -oL candump -L ${DUMP_OPTS:-} -r 134217728 "${2:-$IF}" >"$dump_file" 2>"$dump_file.err" & dump_pid=$!
    n=0
    until grep -q " 7FF#00" "$dump_file" 2>/dev/null; do
        n=$((n + 1))
        [ $n -le 3000 ] || { no "candump never showed the start marker in $dump_file (3000 tries)"; break; }
        kill -0 $dump_pid 2>/dev/null || { no "candump exited: $(cat "$dump_file.err")"; break; }
        cansend "$IF" 7FF#00; sleep 0.1
    done
}
dump_stop() {
    cansend "$IF" 7FF#EE
    wait_until "the end marker in $dump_file" 'grep -q " 7FF#EE" "$dump_file"'
    kill $dump_pid 2>/dev/null; wait $dump_pid 2>/dev/null
}
