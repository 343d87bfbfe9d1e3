#!/bin/sh
# bench.sh - bus load per tick from the frames of the firmware walking (2000 ticks, ~3 steps), and (over vcan, wall clock) command->reply latency
# SPDX-License-Identifier: MIT
set -u
BUILD=${BUILD:-build}
B=$BUILD/host
cat >"$BUILD/vcan/bench-inner.sh" <<INNER
cd "$(pwd)"
# the guest's chroot has no /dev/shm: a tmpfs keeps candump from falling behind (over 9p it drops)
[ -d /dev/shm ] || { mkdir -p /dev/shm && mount -t tmpfs tmpfs /dev/shm; }
L=/dev/shm/biped-bench.log
stdbuf -oL candump -L -r 33554432 vcan0 >\$L 2>/dev/null & c=\$!
n=0; until grep -q " 7FF#" \$L 2>/dev/null || [ \$n -ge 100 ]; do cansend vcan0 7FF#00; sleep 0.1; n=\$((n + 1)); done
$B/biped-drives --ticks 2000 --quiet & d=\$!
sleep 0.2
$B/biped-fwcan --lockstep --ticks 0 >/dev/null & f=\$!
wait \$d; kill \$f
n=0; prev=-1; size=\$(wc -c <\$L); while [ "\$size" != "\$prev" ] && [ \$n -lt 600 ]; do prev=\$size; sleep 0.3; size=\$(wc -c <\$L); n=\$((n + 1)); done
kill \$c; grep -v " 7FF#" \$L >"$BUILD/vcan/bench.log"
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
