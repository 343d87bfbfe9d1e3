#!/bin/sh
# check_vcan.sh - drive stand-ins, plant and firmware over a real vcan0 (natively, or in a qemu guest)
# SPDX-License-Identifier: MIT
set -u
BUILD=${BUILD:-build}
for b in biped-drives biped-fwcan; do
    [ -x "$BUILD/host/$b" ] || { echo "check_vcan: $BUILD/host/$b not built"; exit 1; }
done
command -v candump >/dev/null && command -v cansend >/dev/null || { echo "check_vcan: can-utils missing"; exit 77; }
start=$(date +%s)
# one guest boot for both suites: the exchange scenarios and the firmware walking
BUILD=$BUILD sh tests/vcan/vm.sh --timeout 900 -- sh -c 'sh tests/vcan/scenarios.sh; a=$?; sh tests/vcan/walk.sh; b=$?; [ $a = 0 ] && [ $b = 0 ]' 
rc=$?
echo "check_vcan: boot + scenarios took $(( $(date +%s) - start )) s (exit $rc)"
exit $rc
