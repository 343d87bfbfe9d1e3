#!/bin/sh
# check_vcan.sh - drive stand-ins and the SocketCAN backend over a real vcan0 (natively, or in a qemu guest)
# SPDX-License-Identifier: MIT
set -u
BUILD=${BUILD:-build}
for b in biped-drives biped-fwcan; do
    [ -x "$BUILD/host/$b" ] || { echo "check_vcan: $BUILD/host/$b not built"; exit 1; }
done
command -v candump >/dev/null && command -v cansend >/dev/null || { echo "check_vcan: can-utils missing"; exit 77; }
start=$(date +%s)
BUILD=$BUILD sh tests/vcan/vm.sh --timeout 300 -- sh tests/vcan/scenarios.sh
rc=$?
echo "check_vcan: boot + scenarios took $(( $(date +%s) - start )) s (exit $rc)"
exit $rc
