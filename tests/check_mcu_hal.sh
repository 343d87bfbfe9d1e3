#!/bin/sh
# check_mcu_hal.sh - the startup code and the MCU HAL backend on both emulated cores: .data/.bss, FPU, SysTick ticks, time, torque latch, the watchdog (M3)
set -u
BUILD=${BUILD:-build}
command -v qemu-system-arm >/dev/null || { echo "qemu-system-arm not installed"; exit 77; }
fail=0
for v in m4f m3; do
    elf="$BUILD/mcu/$v/selftest.elf"
    # -icount: virtual time follows the instruction count, so SysTick ticks are deterministic
    out=$(sh tests/mcu/qemu_run.sh "$v" "$elf" -icount shift=5,sleep=off 2>&1); rc=$?
    echo "$v: $out (exit $rc)"
    # the image itself checks 50 ticks at 1 kHz, time within one period of ticks * 1000 us
    if [ $rc -ne 0 ] || ! echo "$out" | grep -q '^selftest: ok ticks=50 '; then
        echo "FAIL: $v selftest (exit $rc)"; fail=1
    fi
done
for v in m4f m3; do
    # an undefined instruction escalates to HardFault (exception 3): the handler must exit 103
    out=$(sh tests/mcu/qemu_run.sh "$v" "$BUILD/mcu/$v/faulttest.elf" 2>&1); rc=$?
    echo "$v faulttest: $(echo "$out" | tail -n 1) (exit $rc)"
    if [ $rc -ne 103 ] || ! echo "$out" | grep -q '^FAULT: exception 3 '; then
        echo "FAIL: $v fault handler: want exit 103 and 'FAULT: exception 3', got exit $rc"; fail=1
    fi
done
# the watchdog (MPS2 AN385's CMSDK watchdog, 5 ms): quiet over 30 kicked ticks, then, with the
# loop stopped, its NMI within the millisecond after the timeout (last mark 4 or 5 ms)
wdt="$BUILD/mcu/m3/wdt_test.elf"
if [ -f "$wdt" ]; then
    out=$(sh tests/mcu/qemu_run.sh m3 "$wdt" -icount shift=5,sleep=off 2>&1); rc=$?
    last=$(echo "$out" | sed -n 's/^wdt: hang \([0-9]*\) ms$/\1/p' | tail -n 1)
    echo "m3 watchdog: $(echo "$out" | grep -c '^wdt: hang') ms marks, then: $(echo "$out" | tail -n 1 | cut -c1-72)... (exit $rc)"
    if [ $rc -ne 102 ] || ! echo "$out" | grep -q "^wdt: 30 ticks kicked, no trip" || ! echo "$out" | grep -q "^FAULT: exception 2 (watchdog" ||
        [ "${last:-0}" -lt 4 ] || [ "${last:-0}" -gt 5 ]; then
        echo "$out" | head -n 10; echo "FAIL: m3 watchdog: want quiet while kicked, then the NMI 5..6 ms after the last kick (exit 102)"; fail=1
    fi
else
    echo "FAIL: $wdt not built"; fail=1
fi
exit $fail
