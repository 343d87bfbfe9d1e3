#!/bin/sh
# check_mcu_rv32.sh - the RISC-V rv32imac target on QEMU virt: startup/HAL selftest, fault handler, PIL bit for bit with the host, control loop, budgets (symbols, sizes, stack), counts
set -u
BUILD=${BUILD:-build}
M=$BUILD/mcu/rv32
command -v qemu-system-riscv32 >/dev/null || { echo "qemu-system-riscv32 not installed (qemu-system-misc)"; exit 77; }
command -v riscv64-unknown-elf-nm >/dev/null || { echo "riscv64-unknown-elf binutils not installed"; exit 77; }
[ -f "$M/selftest.elf" ] || { echo "FAIL: no rv32 images in $M (make firmware)"; exit 1; }
fail=0
run() { sh tests/mcu/qemu_run.sh rv32 "$@" 2>&1; }

# 1. startup + HAL: .data/.bss, CLINT ticks (50 at 1 kHz), time within one period of ticks * 1000 us,
# torque latch. -icount: virtual time (and so mtime) follows the instruction count: deterministic.
out=$(run "$M/selftest.elf" -icount shift=5,sleep=off); rc=$?
echo "rv32 selftest: $out (exit $rc)"
if [ $rc -ne 0 ] || ! echo "$out" | grep -q '^selftest: ok ticks=50 '; then echo "FAIL: rv32 selftest (exit $rc)"; fail=1; fi
# an illegal instruction (mcause 2): the trap handler must stop the drives, report and exit 102
out=$(run "$M/faulttest.elf"); rc=$?
echo "rv32 faulttest: $(echo "$out" | tail -n 1) (exit $rc)"
if [ $rc -ne 102 ] || ! echo "$out" | grep -q '^FAULT: mcause 2 mepc=0x8'; then
    echo "FAIL: rv32 trap handler: want exit 102 and 'FAULT: mcause 2 mepc=0x8...', got exit $rc"; fail=1
fi
# a hung guest is killed: without semihosting the first output call is a breakpoint trap, the
# handler's own report traps again and parks the core; timeout must end the run (124)
out=$(timeout 3 qemu-system-riscv32 -M virt -bios none -display none -monitor none -serial none \
      -kernel "$M/faulttest.elf" </dev/null 2>&1); rc=$?
echo "rv32 faulttest without semihosting: parked, killed by timeout (exit $rc)"
[ $rc -eq 124 ] || { echo "FAIL: rv32 faulttest without semihosting: want the timeout's 124, got $rc"; fail=1; }

# 2. processor in the loop: the same generated vectors as the Cortex-M images, every output bit for bit
expect_pass() { # $1 image, $2 vector file, $3 summary prefix
    want=$(sed -n 's/^const uint32_t pil_[a-z]*_count = \([0-9]*\)u;$/\1/p' "$2")
    [ -n "$want" ] || { echo "FAIL: no vector count in $2"; fail=1; return; }
    out=$(run "$M/$1.elf"); rc=$?
    echo "rv32 $1: $(echo "$out" | tail -n 1) (exit $rc)"
    if [ $rc -ne 0 ] || ! echo "$out" | grep -qx "$3: $want vectors, 0 mismatches"; then
        echo "$out" | head -n 8; echo "FAIL: rv32 $1: want exit 0 and '$3: $want vectors, 0 mismatches'"; fail=1
    fi
}
expect_fail() { # $1 image, $2 corrupted vector, $3 prefix: one flipped expectation must be caught, exit 1
    out=$(run "$M/$1.elf"); rc=$?
    if [ $rc -ne 1 ] || ! echo "$out" | grep -q "^$3: MISMATCH at vector $2:" || ! echo "$out" | grep -q " 1 mismatches$"; then
        echo "$out" | head -n 8; echo "FAIL: rv32 $1: a corrupted expectation (vector $2) was not caught (exit $rc)"; fail=1
    else
        echo "rv32 $1: corrupted vector $2 caught (exit 1)"
    fi
}
ran=0
if [ -f "$M/pil_qddot.elf" ]; then
    expect_pass pil_qddot "$BUILD/mcu/gen/pil_qddot_vec.c" "pil qddot"; expect_fail pil_qddot_bad 17 "pil qddot"; ran=1
fi
if [ -f "$M/pil_fw.elf" ]; then
    expect_pass pil_fw "$BUILD/mcu/gen/pil_fw_vec.c" "pil fw"; expect_fail pil_fw_bad 23 "pil fw"; ran=1
fi
[ $ran -eq 1 ] || { echo "FAIL: no rv32 PIL image built"; fail=1; }

# 3. the control image: fw_run on the CLINT tick at 1 kHz, fixed standing-pose sensors, 200 ticks (as check_mcu_control.sh)
if [ -f "$M/control.elf" ]; then
    out=$(run "$M/control.elf" -icount shift=5,sleep=off); rc=$?
    echo "rv32 control: $out (exit $rc)"
    want="control: state walk fault none fw_ticks=200 systicks=200 missed=0 overruns=0 hal_errors=0 "
    if [ $rc -ne 0 ] || ! echo "$out" | grep -q "^$want"; then echo "FAIL: rv32 control image: want exit 0 and '$want...'"; fail=1; fi
    if echo "$out" | grep -q "u_nm_q9_22=0,0$"; then echo "FAIL: rv32 control image: zero torque in WALK"; fail=1; fi
fi

# 4. symbols: no heap, no stdio, no libgcc floating-point routine (__adddf3, __mulsf3, __floatsidf,
# __fixdfsi, __extendsfdf2, comparisons __ltdf2 ...: any __*sf*/__*df* helper) in a control image
FORBID='^(malloc|free|calloc|realloc|_sbrk|sbrk|_malloc_r|_free_r|printf|sprintf|snprintf|vprintf|vsnprintf|vsprintf|fprintf|puts|putchar|iprintf|_printf_r|_vfprintf_r)$|^__[a-z]*([sdt]f|[sdt]c)[0-9]*$|^__(float|fix|extend|trunc)[a-z]*[0-9]*$'
nctl=0
for i in pil_qddot bench_qddot pil_fw bench_fw bench_slow control; do
    elf="$M/$i.elf"; [ -f "$elf" ] || continue
    nctl=$((nctl + 1))
    bad=$(riscv64-unknown-elf-nm "$elf" | awk '{ print $NF }' | grep -E "$FORBID" | tr '\n' ' ')
    if [ -n "$bad" ]; then echo "FAIL: $elf links forbidden symbols: $bad"; fail=1; fi
done
echo "rv32 symbols: $nctl control images link no malloc/free, no printf family, no floating-point helper"
# the check must be able to fire: the soft-double and soft-float twins are full of them
for i in bench_ref bench_ref_f; do
    elf="$M/$i.elf"; [ -f "$elf" ] || continue
    hits=$(riscv64-unknown-elf-nm "$elf" | awk '{ print $NF }' | grep -E "$FORBID" | tr '\n' ' ')
    if [ -n "$hits" ]; then echo "rv32 symbols: the check fires on the twin $i (as it must): $hits"
    else echo "FAIL: the twin $i shows no float helper: the symbol check is broken"; fail=1; fi
done

# 5. sizes
echo "rv32 sizes (riscv64-unknown-elf-size, bytes):"
for elf in "$M"/*.elf; do riscv64-unknown-elf-size "$elf" | tail -n 1; done
symval() { riscv64-unknown-elf-nm "$1" | awk -v s="$2" '$3 == s { print $1 }'; }
if [ -f "$M/control.elf" ]; then
    set -- $(riscv64-unknown-elf-size "$M/control.elf" | tail -n 1)
    stk=$(( 0x$(symval "$M/control.elf" _estack) - 0x$(symval "$M/control.elf" _sstack) ))
    echo "rv32 control.elf: flash (text+data) $(( $1 + $2 )) B, RAM (data+bss+stack) $(( $2 + $3 )) B (of which stack region $stk B)"
fi

# 6. worst-case stack (static), and the stack actually used (startup paints the free stack) RISC-V has no hardware exception frame: the trap handler saves the
# registers in its own frame (interrupt attribute, counted in its .su). Interrupts do not nest
# (mstatus.MIE is 0 in the handler), but a fault inside the tick handler traps again, and a
# fault while reporting once more: main path + 3 x the trap handler's worst case.
stack_check() { # $1 image, $2 step function [, $3 loop function]
    elf="$M/$1.elf"; [ -f "$elf" ] || return 0
    step=$(sh tests/mcu/stack_depth.sh "$elf" "$2" "$M/obj") || { echo "FAIL: rv32 $1: stack analysis of $2: $step"; fail=1; return; }
    loop=""
    if [ $# -ge 3 ]; then
        loop=$(sh tests/mcu/stack_depth.sh "$elf" "$3" "$M/obj") || { echo "FAIL: rv32 $1: stack analysis of $3: $loop"; fail=1; return; }
        loop="; $3 $(echo "$loop" | awk '{ print $3 }') B"
    fi
    mainp=$(sh tests/mcu/stack_depth.sh "$elf" _start "$M/obj") || { echo "FAIL: rv32 $1: stack analysis: $mainp"; fail=1; return; }
    trap_=$(sh tests/mcu/stack_depth.sh "$elf" mcu_trap_handler "$M/obj") || { echo "FAIL: rv32 $1: stack analysis of the trap handler: $trap_"; fail=1; return; }
    s_step=$(echo "$step" | awk '{ print $3 }'); s_main=$(echo "$mainp" | awk '{ print $3 }'); s_trap=$(echo "$trap_" | awk '{ print $3 }')
    region=$(( 0x$(symval "$elf" _estack) - 0x$(symval "$elf" _sstack) ))
    total=$(( s_main + 3 * s_trap ))
    echo "stack rv32 $1: $2 $s_step B ($(echo "$step" | awk '{ print $5 }'))$loop; image worst case $total B = main path $s_main + 3 x trap handler $s_trap ($(echo "$trap_" | awk '{ print $5 }')); stack region $region B"
    if [ "$total" -gt "$region" ]; then echo "FAIL: rv32 $1: worst-case stack $total B exceeds the $region B stack region"; fail=1; fi
}
if [ -f "$M/bench_fw.elf" ]; then stack_check bench_fw fw_step; else stack_check bench_qddot model_fx_qddot; fi
stack_check control fw_step fw_run
# measured <= static: the deepest painted word the image saw against the analysis of that image
peak_check() { # $1 image, $2 output line prefix, $3 trap handlers to add to the main path [, qemu args]
    img=$1; pre=$2; ntrap=$3; shift 3
    [ -f "$M/$img.elf" ] || return 0
    peak=$(run "$M/$img.elf" "$@" | sed -n "s/^$pre: stack peak \([0-9]*\) B$/\1/p")
    st=$(sh tests/mcu/stack_depth.sh "$M/$img.elf" _start "$M/obj" | awk '{ print $3 }')
    tr=$(sh tests/mcu/stack_depth.sh "$M/$img.elf" mcu_trap_handler "$M/obj" | awk '{ print $3 }')
    bound=$(( ${st:-0} + ntrap * ${tr:-0} ))
    echo "stack rv32 $img: measured peak ${peak:-?} B <= static bound $bound B (main path ${st:-?} + $ntrap x trap handler ${tr:-?})"
    if [ -z "$peak" ] || [ "$peak" -le 0 ] || [ "$peak" -gt "$bound" ]; then
        echo "FAIL: rv32 $img: the measured stack peak (${peak:-none}) is not within the static bound $bound B"; fail=1
    fi
}
peak_check pil_fw "pil fw" 0
peak_check control control 1 -icount shift=5,sleep=off
peak_check pil_link "pil link" 1 -icount shift=5,sleep=off

# 7. instruction counts, two independent ways: the TCG plugin (make bench) and the core's own
# minstret, exact under -icount shift=0; fw_step on the WALK ticks of the trace, worst and sum
if [ -f "$M/bench_fw.elf" ] && [ -f "$BUILD/mcu/libicount.so" ]; then
    log=$(mktemp); trap 'rm -f "$log"' EXIT
    run "$M/bench_fw.elf" -plugin "$BUILD/mcu/libicount.so" -d plugin -D "$log" >/dev/null
    set -- $(awk '$1 == "icount" && $2 == "tag" { tag[$3] = 1 } $1 == "icount" && $2 == "window" { w[$3] = $4; if ($3 > nw) nw = $3 }
                  END { e = w[0]; for (k = 1; k <= nw; k++) { if (!(k in tag)) continue; d = w[k] - e; n++; s += d; if (d > mx) mx = d }
                        printf "%d %d %d\n", n, mx, s }' "$log")
    pn=$1; pmax=$2; psum=$3
    set -- $(run "$M/bench_fw.elf" -icount shift=0 | sed -n 's/^bench fw: minstret WALK ticks \([0-9]*\) max \([0-9]*\) sum \([0-9]*\)$/\1 \2 \3/p')
    echo "rv32 fw_step instructions, WALK ticks: plugin $pn ticks max $pmax sum $psum; minstret (icount shift=0) ${1:-?} ticks max ${2:-?} sum ${3:-?}"
    if [ $# -ne 3 ] || [ "$pn" -lt 2000 ] || [ "$1" != "$pn" ] || [ "$2" != "$pmax" ] || [ "$3" != "$psum" ]; then
        echo "FAIL: rv32: the plugin's and minstret's instruction counts of fw_step differ"; fail=1
    fi
fi
exit $fail
