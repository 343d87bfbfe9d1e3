#!/bin/sh
# check_fx_smull.sh - the Cortex-M3 fixed-point objects use single SMULLs, never a full 64x64 multiply (GCC 12 pitfall)
set -u
BUILD=${BUILD:-build}
OBJ="$BUILD/nofloat/arm/model"
command -v arm-none-eabi-objdump >/dev/null 2>&1 || { echo "arm-none-eabi-objdump not installed"; exit 77; }
for f in fx.o fx_trig.o model_fx.o; do
    [ -f "$OBJ/$f" ] || { echo "missing $OBJ/$f (run make test-build)"; exit 1; }
done
fail=0
# a 64x64 multiply is a call to __aeabi_lmul or an inline umull + mla sequence
if arm-none-eabi-objdump -dr "$OBJ/fx.o" "$OBJ/fx_trig.o" "$OBJ/model_fx.o" | grep -q '__aeabi_lmul'; then
    echo "FAIL: a fixed-point object calls __aeabi_lmul (a full 64x64 multiply)"; fail=1
fi
# fx.o and model_fx.o: only int32 x int32 products, so no umull at all; fx_trig.o has
# exactly one (k * pi/2, a small int times a 64-bit constant, documented there)
for f in fx.o model_fx.o; do
    n=$(arm-none-eabi-objdump -d "$OBJ/$f" | grep -c -E '\sumull\s')
    [ "$n" -eq 0 ] || { echo "FAIL: $f has $n umull (an operand widened beyond int32?)"; fail=1; }
done
n=$(arm-none-eabi-objdump -d "$OBJ/fx_trig.o" | grep -c -E '\sumull\s')
[ "$n" -le 1 ] || { echo "FAIL: fx_trig.o has $n umull, expected at most 1"; fail=1; }
s=$(arm-none-eabi-objdump -d "$OBJ/fx.o" "$OBJ/fx_trig.o" "$OBJ/model_fx.o" | grep -c -E '\ssm(ull|lal)\s')
[ $fail -eq 0 ] && echo "ok: $s smull/smlal, no 64x64 multiply in fx.o fx_trig.o model_fx.o"
exit $fail
