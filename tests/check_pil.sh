#!/bin/sh
# check_pil.sh - processor in the loop: the MCU builds (M4F, M3) reproduce the host build's outputs bit for bit on emulated cores
set -u
BUILD=${BUILD:-build}
command -v qemu-system-arm >/dev/null || { echo "qemu-system-arm not installed"; exit 77; }
fail=0; ran=0

# $1 variant, $2 image, $3 generated vector file, $4 summary prefix ("pil qddot")
expect_pass() {
    want=$(sed -n 's/^const uint32_t pil_[a-z]*_count = \([0-9]*\)u;$/\1/p' "$3")
    [ -n "$want" ] || { echo "FAIL: no vector count in $3"; fail=1; return; }
    out=$(sh tests/mcu/qemu_run.sh "$1" "$2" 2>&1); rc=$?
    echo "$1 $(basename "$2"): $(echo "$out" | tail -n 1) (exit $rc)"
    if [ $rc -ne 0 ] || ! echo "$out" | grep -qx "$4: $want vectors, 0 mismatches"; then
        echo "$out" | head -n 8; echo "FAIL: $1 $(basename "$2"): want exit 0 and '$4: $want vectors, 0 mismatches'"; fail=1
    fi
    ran=$((ran + 1))
}
# negative control: one expected value flipped at vector $3 -> the image must say so and exit 1
expect_fail() {
    out=$(sh tests/mcu/qemu_run.sh "$1" "$2" 2>&1); rc=$?
    if [ $rc -ne 1 ] || ! echo "$out" | grep -q "^$4: MISMATCH at vector $3:" || ! echo "$out" | grep -q " 1 mismatches$"; then
        echo "$out" | head -n 8; echo "FAIL: $1 $(basename "$2"): a corrupted expectation (vector $3) was not caught (exit $rc)"; fail=1
    else
        echo "$1 $(basename "$2"): corrupted vector $3 caught (exit 1)"
    fi
}

# the fw trace must be a real walk: at least 2 s at 1 kHz and at least two stance swaps (impacts)
vec="$BUILD/mcu/gen/pil_fw_vec.c"
if [ -f "$vec" ]; then
    set -- $(sed -n 's/^const pil_fw_final_t pil_fw_final = {\(-*[0-9]*\), \([0-9]*\)u, \([0-9]*\)u, \([0-9]*\)u, \([0-9]*\)u};$/\1 \2 \3 \4 \5/p' "$vec")
    if [ $# -ne 5 ] || [ "$4" -lt 2000 ] || [ "$2" -lt 2 ]; then
        echo "FAIL: $vec: want >= 2000 ticks and >= 2 stance swaps, got '$*' (state swaps fault ticks walk_ticks)"; fail=1
    else
        echo "pil fw trace: $4 ticks ($5 in WALK), $2 stance swaps, final state $1, fault $3"
    fi
fi

for v in m4f m3; do
    if [ -f "$BUILD/mcu/$v/pil_qddot.elf" ]; then
        expect_pass "$v" "$BUILD/mcu/$v/pil_qddot.elf" "$BUILD/mcu/gen/pil_qddot_vec.c" "pil qddot"
        expect_fail "$v" "$BUILD/mcu/$v/pil_qddot_bad.elf" 17 "pil qddot"
    fi
    if [ -f "$BUILD/mcu/$v/pil_fw.elf" ]; then
        expect_pass "$v" "$BUILD/mcu/$v/pil_fw.elf" "$BUILD/mcu/gen/pil_fw_vec.c" "pil fw"
        expect_fail "$v" "$BUILD/mcu/$v/pil_fw_bad.elf" 23 "pil fw"
    fi
done
[ $ran -gt 0 ] || { echo "no PIL image built yet (model/model_fx.c not in the tree)"; exit 77; }
exit $fail
