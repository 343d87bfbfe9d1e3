#!/bin/sh
# check_mcu_link.sh - the MCU drive link (hal_mcu + link_can.c + can_policy) on M4F, M3, RV32: a walk's recorded CAN bus replayed (every frame sent bit for bit as the host did), and the operator commands and a drive fault against scripted drives
# SPDX-License-Identifier: MIT
set -u
BUILD=${BUILD:-build}
command -v qemu-system-arm >/dev/null || { echo "qemu-system-arm not installed"; exit 77; }
vec="$BUILD/mcu/gen/pil_link_vec.c"
[ -f "$vec" ] || { echo "check_mcu_link: $vec not generated (make firmware)"; exit 1; }
fail=0
# the recording must be a walk: >= 2000 ticks, >= 2 stance swaps, still walking, policy ok
set -- $(sed -n 's/^const pil_link_final_t pil_link_final = {\(.*\)};$/\1/p' "$vec" | tr -d 'u,')
# state swaps fault fw_ticks walk_ticks walk_drain mode tx rx replies imu
if [ $# -ne 11 ] || [ "$4" -lt 2000 ] || [ "$2" -lt 2 ] || [ "$1" != 2 ] || [ "$7" != 0 ]; then
    echo "FAIL: $vec: want a walk (>= 2000 ticks, >= 2 swaps, state walk, policy ok), got '$*'"; fail=1
else
    echo "recorded bus: $4 ticks ($5 in WALK), $2 stance swaps, $8 frames sent and $9 received by the host side"
fi
ticks=$4 rx=$9 tx=$8
for v in m4f m3 rv32; do
    elf="$BUILD/mcu/$v/pil_link.elf"
    [ -f "$elf" ] || { echo "FAIL: $elf not built"; fail=1; continue; }
    # -icount: SysTick / the CLINT follow the instruction count, so every tick is on time
    out=$(sh tests/mcu/qemu_run.sh "$v" "$elf" -icount shift=5,sleep=off 2>&1); rc=$?
    line=$(echo "$out" | grep "^pil link: [0-9]* ticks")
    echo "$v pil_link: $line (exit $rc)"
    want="pil link: $ticks ticks ($5 in WALK, state walk, policy ok), $rx frames received, $tx sent as recorded, 0 mismatches"
    if [ $rc -ne 0 ] || [ "$line" != "$want" ]; then
        echo "$out" | head -n 12; echo "FAIL: $v pil_link: want exit 0 and '$want'"; fail=1
    fi
    # negative control: one byte of the 4002nd frame the host sent (--corrupt 4001) flipped
    out=$(sh tests/mcu/qemu_run.sh "$v" "$BUILD/mcu/$v/pil_link_bad.elf" -icount shift=5,sleep=off 2>&1); rc=$?
    if [ $rc -ne 1 ] || ! echo "$out" | grep -q "^pil link: MISMATCH (a different frame)" || ! echo "$out" | grep -q " 1 mismatches$"; then
        echo "$out" | head -n 8; echo "FAIL: $v pil_link_bad: the corrupted frame was not caught (exit $rc)"; fail=1
    else
        echo "$v pil_link_bad: corrupted frame caught: $(echo "$out" | grep -m1 MISMATCH | cut -c1-80)... (exit 1)"
    fi
    # the operator's commands and a drive fault against scripted drives (tests/mcu/link_ops.c)
    out=$(sh tests/mcu/qemu_run.sh "$v" "$BUILD/mcu/$v/link_ops.elf" -icount shift=5,sleep=off 2>&1); rc=$?
    line=$(echo "$out" | grep "^link ops: [0-9]* ticks")
    echo "$v link_ops: $line (exit $rc)"
    if [ $rc -ne 0 ] || ! echo "$line" | grep -q "; ok$"; then
        echo "$out" | head -n 12; echo "FAIL: $v link_ops: walk / stop / drive fault / re-enable / walk did not go as scripted"; fail=1
    fi
done
exit $fail
