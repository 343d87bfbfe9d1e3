#!/bin/sh
# check_stack_depth.sh - the stack analyser itself (tests/mcu/stack_depth.sh) on small programs with known answers, Thumb-2 and RV32
# SPDX-License-Identifier: MIT
# The budget checks (check_mcu_budget.sh, check_mcu_rv32.sh) trust stack_depth.sh; here it must
# (1) follow a call chain and sum its frames (the frames' buffers are known, so the depth has a
# lower bound independent of the tool), (2) refuse recursion, a call through a pointer, an
# indirect tail call, a dynamic frame and (RV32) a switch jump table, (3) accept the jump table
# once the MCU flag -fno-jump-tables is given (and Thumb-2's TBB/TBH tables as they are).
set -u
command -v arm-none-eabi-gcc >/dev/null && command -v riscv64-unknown-elf-gcc >/dev/null ||
    { echo "check_stack_depth: arm-none-eabi-gcc / riscv64-unknown-elf-gcc not installed"; exit 77; }
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
fails=0
ok() { echo "ok   - $*"; }
no() { echo "FAIL - $*"; fails=$((fails + 1)); }
CC_arm="arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb"
CC_rv32="riscv64-unknown-elf-gcc -march=rv32imac -mabi=ilp32"

# build ARCH NAME [FLAGS]: $T/ARCH-NAME/NAME.elf from the C text on stdin (entry point: root)
build() {
    d="$T/$1-$2"; mkdir -p "$d"; cat >"$d/$2.c"
    eval "cc=\$CC_$1"
    $cc -O2 ${3:-} -fstack-usage -c "$d/$2.c" -o "$d/$2.o" &&
        $cc -nostdlib -Wl,-e,root "$d/$2.o" -o "$d/$2.elf" || { no "$1 $2: does not build"; return 1; }
}
# analyse ARCH NAME -> $out (stdout + stderr), $rc
analyse() { out=$(sh tests/mcu/stack_depth.sh "$T/$1-$2/$2.elf" root "$T/$1-$2" 2>&1); rc=$?; }

for a in arm rv32; do
    # (1) a chain with 40 + 100 + 200 bytes of locals: the depth is the sum of the three frames
    # (each at least its buffer), along root > mid > leaf
    build $a chain <<'EOF' || continue
__attribute__((noinline)) int leaf(int x) { volatile char b[200]; b[0] = (char)x; return b[0] + 1; }
__attribute__((noinline)) int mid(int x) { volatile char b[100]; b[0] = (char)x; return leaf(b[0]) + 2; }
int root(int x) { volatile char b[40]; b[0] = (char)x; return mid(b[0]) + leaf(x); }
EOF
    analyse $a chain
    sum=$(awk -F'\t' '{ s += $2 } END { print s + 0 }' "$T/$a-chain/chain.su")
    bytes=$(echo "$out" | awk '$1 == "stack" { print $3 }')
    if [ $rc -eq 0 ] && [ "$bytes" = "$sum" ] && [ "$bytes" -ge 340 ] && echo "$out" | grep -q "path root>mid>leaf"; then
        ok "$a: chain root>mid>leaf: $bytes B = the three frames' sum (>= 340 B of buffers)"
    else no "$a: chain: '$out' (rc $rc, frames sum $sum)"; fi

    # (2) what the analysis cannot bound must fail, naming the function
    build $a recursion <<'EOF' || continue
__attribute__((noipa)) int odd(int n);
__attribute__((noipa)) int root(int n) { volatile char b[16]; b[0] = (char)n; return n ? odd(n - 1) + b[0] : 0; }
int odd(int n) { return n ? root(n - 1) + 1 : 1; }
EOF
    analyse $a recursion
    if [ $rc -ne 0 ] && echo "$out" | grep -qi "recurs"; then ok "$a: mutual recursion refused"; else no "$a: recursion: '$out' (rc $rc)"; fi
    build $a pointer <<'EOF' || continue
int root(int (*f)(int), int x) { return f(x) + 1; }
EOF
    analyse $a pointer
    if [ $rc -ne 0 ] && echo "$out" | grep -q "indirect call or jump in root"; then ok "$a: call through a pointer refused"; else no "$a: pointer call: '$out' (rc $rc)"; fi
    build $a tail <<'EOF' || continue
int root(int (*f)(int), int x) { return f(x + 1); }
EOF
    analyse $a tail
    if [ $rc -ne 0 ] && echo "$out" | grep -q "indirect call or jump in root"; then ok "$a: indirect tail call refused"; else no "$a: indirect tail call: '$out' (rc $rc)"; fi
    build $a vla <<'EOF' || continue
int root(int n) { volatile char b[n]; b[0] = 1; return b[0]; }
EOF
    analyse $a vla
    if [ $rc -ne 0 ]; then ok "$a: dynamic frame refused"; else no "$a: dynamic frame accepted: '$out'"; fi
done

# (3) a dense switch: RV32 GCC makes a jump table (jr reg) unless -fno-jump-tables, which the
# MCU builds pass (linker/mcu.mk); Thumb-2's TBB/TBH needs nothing
SWITCH='volatile int g;
int root(int x) {
    switch (x) { case 0: g = 3; break; case 1: g += 5; break; case 2: g *= 7; break; case 3: g ^= 9; break;
    case 4: g -= 11; break; case 5: g = g << 2; break; case 6: g = g >> 3; break; case 7: g |= 13; break;
    case 8: g &= 17; break; default: g = 0; break; }
    return g;
}'
if echo "$SWITCH" | build rv32 switch; then
    analyse rv32 switch
    if [ $rc -ne 0 ] && echo "$out" | grep -q "indirect call or jump in root"; then ok "rv32: switch jump table refused"
    else no "rv32: switch jump table: '$out' (rc $rc)"; fi
fi
if echo "$SWITCH" | build rv32 switch_nojt -fno-jump-tables; then
    analyse rv32 switch_nojt
    if [ $rc -eq 0 ]; then ok "rv32: the same switch with -fno-jump-tables accepted"; else no "rv32: -fno-jump-tables: '$out'"; fi
fi
if echo "$SWITCH" | build arm switch; then
    analyse arm switch
    if [ $rc -eq 0 ]; then ok "arm: the same switch (TBB/TBH table) accepted"; else no "arm: switch: '$out'"; fi
fi
grep -q -- "-fno-jump-tables" linker/mcu.mk && ok "linker/mcu.mk builds rv32 with -fno-jump-tables" ||
    no "linker/mcu.mk: rv32 without -fno-jump-tables"

[ $fails -eq 0 ] && echo "check_stack_depth: all passed" || echo "check_stack_depth: $fails failed"
[ $fails -eq 0 ]
