#!/bin/sh
# check_mcu_budget.sh - MCU image budgets: no malloc/printf/float helpers in control images, sizes, worst-case stack vs the stack region, RAM/flash goals
set -u
BUILD=${BUILD:-build}
M=$BUILD/mcu
command -v arm-none-eabi-nm >/dev/null || { echo "arm-none-eabi binutils not installed"; exit 77; }
fail=0
# forbidden in a control image: the heap, stdio, and every floating-point helper of libgcc
FORBID='^(malloc|free|calloc|realloc|_sbrk|sbrk|_malloc_r|_free_r|printf|sprintf|snprintf|vprintf|vsnprintf|vsprintf|fprintf|puts|putchar|iprintf|_printf_r|_vfprintf_r|__aeabi_[fd].*|__aeabi_[ui]?l?2[fd]|__(add|sub|mul|div)[sd]f3|__float.*|__fix.*|__extendsfdf2|__truncdfsf2)$'

# 1. symbols. Control images: everything that links the fixed-point control path.
ctl_images=""
for v in m4f m3 m4f-hw; do
    for i in pil_qddot bench_qddot pil_fw bench_fw bench_slow control; do
        [ -f "$M/$v/$i.elf" ] && ctl_images="$ctl_images $M/$v/$i.elf"
    done
done
[ -n "$ctl_images" ] || { echo "no control image built yet (model/model_fx.c missing)"; exit 77; }
for elf in $ctl_images; do
    bad=$(arm-none-eabi-nm "$elf" | awk '{ print $NF }' | grep -E "$FORBID" | tr '\n' ' ')
    if [ -n "$bad" ]; then echo "FAIL: $elf links forbidden symbols: $bad"; fail=1; fi
done
echo "symbols: $(echo $ctl_images | wc -w) control images link no malloc/free, no printf family, no floating-point helper"
# the check must be able to fire: the soft-double twin on M3 must show __aeabi_d* helpers
if [ -f "$M/m3/bench_ref.elf" ]; then
    if arm-none-eabi-nm "$M/m3/bench_ref.elf" | awk '{ print $NF }' | grep -qE "$FORBID"; then
        echo "symbols: control check fires on the soft-double twin image (as it must)"
    else
        echo "FAIL: the soft-double twin shows no float helper: the symbol check is broken"; fail=1
    fi
fi

# 2. sizes
echo "sizes (arm-none-eabi-size, bytes):"
for elf in $M/m4f/*.elf $M/m3/*.elf $M/m4f-hw/*.elf; do [ -f "$elf" ] && arm-none-eabi-size "$elf" | tail -n 1; done

# 3. worst-case stack: the control step, and the whole image (main path + the deepest exception
# handler + the hardware exception frame: 8 words, 26 with the FP context on the M4F)
symval() { arm-none-eabi-nm "$1" | awk -v s="$2" '$3 == s { print $1 }'; }
stack_check() { # $1 variant, $2 image, $3 step function [, $4 loop function]
    elf="$M/$1/$2.elf"; [ -f "$elf" ] || return 0
    step=$(sh tests/mcu/stack_depth.sh "$elf" "$3" "$M/$1/obj") || { echo "FAIL: $1 $2: stack analysis of $3: $step"; fail=1; return; }
    loop=""
    if [ $# -ge 4 ]; then
        loop=$(sh tests/mcu/stack_depth.sh "$elf" "$4" "$M/$1/obj") || { echo "FAIL: $1 $2: stack analysis of $4: $loop"; fail=1; return; }
        loop="; $4 $(echo "$loop" | awk '{ print $3 }') B"
    fi
    mainp=$(sh tests/mcu/stack_depth.sh "$elf" Reset_Handler "$M/$1/obj") || { echo "FAIL: $1 $2: stack analysis: $mainp"; fail=1; return; }
    isr1=$(sh tests/mcu/stack_depth.sh "$elf" SysTick_Handler "$M/$1/obj" | awk '{ print $3 }')
    isr2=$(sh tests/mcu/stack_depth.sh "$elf" mcu_fault_handler "$M/$1/obj" | awk '{ print $3 }')
    xf=32; [ "$1" != m3 ] && xf=104
    lo=$(symval "$elf" _sstack); hi=$(symval "$elf" _estack)
    region=$(( 0x$hi - 0x$lo ))
    s_step=$(echo "$step" | awk '{ print $3 }'); s_main=$(echo "$mainp" | awk '{ print $3 }')
    isr=${isr1:-0}; [ "${isr2:-0}" -gt "$isr" ] && isr=$isr2
    # a fault can be taken inside SysTick: both handlers nest, each with its own frame
    total=$(( s_main + ${isr1:-0} + xf + ${isr2:-0} + xf ))
    echo "stack $1 $2: $3 $s_step B ($(echo "$step" | awk '{ print $5 }'))$loop; image worst case $total B = main path $s_main + SysTick ${isr1:-0} + fault handler ${isr2:-0} + 2 exception frames of $xf; stack region $region B"
    if [ "$total" -gt "$region" ]; then echo "FAIL: $1 $2: worst-case stack $total B exceeds the $region B stack region"; fail=1; fi
}
for v in m4f m3; do
    if [ -f "$M/$v/bench_fw.elf" ]; then stack_check $v bench_fw fw_step; else stack_check $v bench_qddot model_fx_qddot; fi
    stack_check $v control fw_step fw_run
done
# the chip's image runs the same loop, fw_run, over the CAN drive link (link_can.c: the operator's commands too)
stack_check m4f-hw control fw_step fw_run

# 4. goals for the M4F control image: RAM (data + bss + stack) <= 4 KiB, flash <= 16 KiB
# (bss includes the 2 KiB stack region, linker/sections.ld). Both the emulated image and the
# one for the chip are shown; the goal is about the chip's.
verdict() { [ "$1" -le "$2" ] && echo ok || echo "NOT MET"; }
for img in $M/m4f-hw/control.elf $M/m4f/control.elf; do
    [ -f "$img" ] || continue
    set -- $(arm-none-eabi-size "$img" | tail -n 1)
    flash=$(( $1 + $2 )); ram=$(( $2 + $3 ))
    stk=$(( 0x$(symval "$img" _estack) - 0x$(symval "$img" _sstack) ))
    echo "goal $img (M4F): flash (text+data) $flash B <= 16384: $(verdict $flash 16384); RAM (data+bss+stack) $ram B <= 4096: $(verdict $ram 4096) (of which stack region $stk B, fw_t and HAL state $(( ram - stk )) B)"
done
exit $fail
