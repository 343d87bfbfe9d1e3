#!/bin/sh
# bench-inner.sh - the bus-load bench's run on vcan0 (bench.sh runs it inside vm.sh): the firmware walks 2000 lockstep ticks, candump captures the bus
# SPDX-License-Identifier: MIT
# usage: bench-inner.sh OUT   -> OUT: the capture (candump -L, markers removed); exit 0 = complete
set -u
out=${1:?usage: bench-inner.sh OUT}
B=${BUILD:-build}/host
T=$(mktemp -d /tmp/biped-bench.XXXXXX)
fails=0
. "$(dirname "$0")/lib.sh"
# the capture goes to a tmpfs (the guest's /dev/shm): over 9p candump cannot keep up
D=$T; [ -d /dev/shm ] && [ -w /dev/shm ] && D=$(mktemp -d /dev/shm/biped-bench.XXXXXX)
dump_start "$D/bench.log"
start_drives bench --ticks 2000 --quiet
$B/biped-fwcan --lockstep --lockstep-timeout-ms $LS_MS --ticks 2000 >"$T/fw.out" 2>&1 || no "biped-fwcan: $(tail -n 2 "$T/fw.out")"
wait $dp || no "biped-drives: $(tail -n 2 "$T/bench.err")"
dump_stop
if [ $fails -ne 0 ]; then echo "bench: the vcan run failed; logs in $T"; exit 1; fi
grep -v " 7FF#" "$D/bench.log" >"$out" || { echo "bench: the capture is empty"; exit 1; }
rm -rf "$T"; [ "$D" = "$T" ] || rm -rf "$D"
