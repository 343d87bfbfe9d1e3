#!/bin/sh
# check_mcu_control.sh - the control image (fw_run on SysTick at 1 kHz) on both emulated cores: a bounded run with the fixed standing-pose sensors (board_*.c), every tick served, no fault
set -u
BUILD=${BUILD:-build}
command -v qemu-system-arm >/dev/null || { echo "qemu-system-arm not installed"; exit 77; }
ran=0; fail=0
for v in m4f m3; do
    elf="$BUILD/mcu/$v/control.elf"
    [ -f "$elf" ] || continue
    ran=$((ran + 1))
    # -icount shift=5: virtual time is 32 ns per instruction, so a 1 ms tick gives the loop
    # 31250 instructions (deterministic; a real 168 MHz M4F has 168000 cycles). sleep=off: wfi
    # skips to the next SysTick instead of waiting in real time.
    out=$(sh tests/mcu/qemu_run.sh "$v" "$elf" -icount shift=5,sleep=off 2>&1); rc=$?
    echo "$v control: $out (exit $rc)"
    # app_main.c: 10 ticks INIT -> IDLE, FW_CMD_WALK, WALK to tick 200 on a still robot
    # (hal_mcu_stub_sensors); the HZD law holds it without saturating, so no fault may latch,
    # every SysTick must be served (missed=0) and every fw_tick must have fit its period.
    want="control: state walk fault none fw_ticks=200 systicks=200 missed=0 overruns=0 hal_errors=0 "
    if [ $rc -ne 0 ] || ! echo "$out" | grep -q "^$want"; then
        echo "FAIL: $v control image: want exit 0 and '$want...'"; fail=1
    fi
    # the torques the loop computed are the law's, not zero (drives were enabled in WALK)
    if echo "$out" | grep -q "u_nm_q9_22=0,0$"; then echo "FAIL: $v control image: zero torque in WALK"; fail=1; fi
done
[ $ran -gt 0 ] || { echo "no control image built (firmware/fw.h not in the tree)"; exit 77; }
exit $fail
