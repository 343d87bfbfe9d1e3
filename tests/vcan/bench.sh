#!/bin/sh
# bench.sh - bus load per tick from the frames of the firmware walking (2000 ticks, ~3 steps), and (over vcan, wall clock) command->reply latency
# SPDX-License-Identifier: MIT
set -u
BUILD=${BUILD:-build}
B=$BUILD/host
cat >"$BUILD/vcan/bench-inner.sh" <<INNER
cd "$(pwd)"
candump -L -r 8388608 vcan0 >/dev/shm/biped-bench.log 2>/dev/null & c=\$!
sleep 0.2
$B/biped-drives --ticks 2000 --quiet & d=\$!
sleep 0.2
$B/biped-fwcan --lockstep --ticks 0 >/dev/null & f=\$!
wait \$d; kill \$f; sleep 0.3; kill \$c; cp /dev/shm/biped-bench.log "$BUILD/vcan/bench.log"
INNER
sh tests/vcan/vm.sh -- sh "$BUILD/vcan/bench-inner.sh" >/dev/null 2>&1 || { echo "bench: vcan run failed"; exit 0; }
L=$BUILD/vcan/bench.log
awk '{split($3, a, "#"); n = length(a[2]) / 2; nom += 47 + 8 * n; worst += 55 + 10 * n; f++
      if (a[1] == "080") i++ }
     END { printf "bus load: %d frames over %d ticks: %.1f frames/tick, %.0f bits/tick nominal (%.1f %% of 1 Mbit/s at 1 kHz), %.0f worst case (%.1f %%)\n",
           f, i, f / i, nom / i, nom / i / 10, worst / i, worst / i / 10 }' "$L"
# latency: each reply's time minus its command's (b0 names the drive)
awk '{split($3, a, "#"); t = substr($1, 2, length($1) - 2) + 0
      if (a[1] == "001") c1 = t; else if (a[1] == "002") c2 = t
      else if (a[1] == "000") { id = substr(a[2], 1, 2); if (id == "01" && c1) print (t - c1) * 1e6; if (id == "02" && c2) print (t - c2) * 1e6 } }' "$L" |
    sort -n | awk '{v[NR] = $1} END { if (NR) printf "command->reply over vcan (TCG guest, lockstep; not a hardware figure): p50 %.0f us, p99 %.0f us, max %.0f us (n=%d)\n", v[int(NR * 0.5) + 1], v[int(NR * 0.99) + 1], v[NR], NR }'
