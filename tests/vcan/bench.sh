#!/bin/sh
# bench.sh - bus load per tick from the frames of the firmware walking (2000 ticks, ~3 steps), and (over vcan, wall clock) command->reply latency
# SPDX-License-Identifier: MIT
# The run is tests/vcan/bench-inner.sh in the vcan guest (tests/vcan/vm.sh). A bench that
# cannot run fails: exit 1, the cause on stderr.
set -u
BUILD=${BUILD:-build}
die() { echo "bench: $*" >&2; exit 1; }
for b in biped-drives biped-fwcan; do
    [ -x "$BUILD/host/$b" ] || die "$BUILD/host/$b not built (make $BUILD/host/$b)"
done
mkdir -p "$BUILD/vcan" || die "cannot create $BUILD/vcan"
L=$BUILD/vcan/bench.log
log=$BUILD/vcan/bench-vm.log
rm -f "$L"
sh tests/vcan/vm.sh --timeout 900 -- sh tests/vcan/bench-inner.sh "$L" >"$log" 2>&1
rc=$?
if [ $rc -ne 0 ]; then
    echo "bench: the vcan run failed (tests/vcan/vm.sh exit $rc$( [ $rc = 77 ] && echo ': it cannot run on this machine')); the end of $log:" >&2
    tail -n 15 "$log" | sed 's/^/    | /' >&2
    exit 1
fi
[ -s "$L" ] && grep -q " 080#" "$L" || die "the capture $L holds no IMU frame (end of $log: $(tail -n 3 "$log"))"
awk '{split($3, a, "#"); n = length(a[2]) / 2; nom += 47 + 8 * n; worst += 55 + 10 * n; f++
      if (a[1] == "080") i++ }
     END { printf "bus load: %d frames over %d ticks: %.1f frames/tick, %.0f bits/tick nominal (%.1f %% of 1 Mbit/s at 1 kHz), %.0f worst case (%.1f %%)\n",
           f, i, f / i, nom / i, nom / i / 10, worst / i, worst / i / 10 }' "$L"
# latency: each reply's time minus its command's (b0 names the drive)
awk '{split($3, a, "#"); t = substr($1, 2, length($1) - 2) + 0
      if (a[1] == "001") c1 = t; else if (a[1] == "002") c2 = t
      else if (a[1] == "000") { id = substr(a[2], 1, 2); if (id == "01" && c1) print (t - c1) * 1e6; if (id == "02" && c2) print (t - c2) * 1e6 } }' "$L" |
    sort -n | awk '{v[NR] = $1} END { if (NR) printf "command->reply over vcan (TCG guest, lockstep; not a hardware figure): p50 %.0f us, p99 %.0f us, max %.0f us (n=%d)\n", v[int(NR * 0.5) + 1], v[int(NR * 0.99) + 1], v[NR], NR }'
