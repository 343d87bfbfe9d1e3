#!/bin/sh
# stack_depth.sh - worst-case stack depth from a root function: -fstack-usage frames (.su) + the call graph from objdump (ARM Thumb or RISC-V)
# usage: stack_depth.sh IMAGE.elf ROOT SU_DIR   -> "stack ROOT BYTES path a>b>c"; exit 1 on recursion,
# an indirect call or jump, a dynamic frame, or a frame that cannot be determined.
# The architecture comes from the ELF header (e_machine 0x28 ARM, 0xf3 RISC-V).
set -u
[ $# -eq 3 ] || { echo "usage: stack_depth.sh IMAGE.elf ROOT SU_DIR" >&2; exit 2; }
elf=$1; root=$2; sudir=$3
[ -f "$elf" ] || { echo "stack_depth: no image '$elf'" >&2; exit 2; }
case $(od -An -tx1 -j18 -N1 "$elf" | tr -d ' ') in
    28) arch=arm; objdump=arm-none-eabi-objdump ;;
    f3) arch=riscv; objdump=riscv64-unknown-elf-objdump ;;
    *) echo "stack_depth: '$elf' is neither an ARM nor a RISC-V ELF" >&2; exit 2 ;;
esac
tmp=$(mktemp); trap 'rm -f "$tmp"' EXIT
# frames from the compiler: "file:line:col:name<TAB>bytes<TAB>static|dynamic|dynamic,bounded"
find "$sudir" -name '*.su' -exec cat {} + 2>/dev/null | awk -F'\t' '{ n = split($1, a, ":"); print "SU", a[n], $2, $3 }' >"$tmp"
# function headers first ("HDR addr name"): a branch target is named by its address, because
# objdump may label an address with an absolute symbol that equals it (STACK_SIZE = 0x800)
$objdump -d --no-show-raw-insn "$elf" | sed -n 's/^\([0-9a-f][0-9a-f]*\) <\([^>]*\)>:$/HDR \1 \2/p' >>"$tmp"
$objdump -d --no-show-raw-insn "$elf" >>"$tmp"
awk -v root="$root" -v arch="$arch" '
$1 == "HDR" { a = $2; sub(/^0+/, "", a); byaddr[a] = $3; next }
$1 == "SU" { f = $2; if (!(f in su) || $3 + 0 > su[f]) su[f] = $3 + 0; if ($4 ~ /dynamic/ && $4 !~ /bounded/) dyn[f] = 1; next }
/^[0-9a-f]+ <[^>]+>:$/ { fn = $2; gsub(/[<>:]/, "", fn); est[fn] = 0; next }
function add_edge(t, k,    key) {
    if (t == fn) return
    key = fn SUBSEP t
    if (!(key in edge)) { edge[key] = 1; kind[key] = k; ncallee[fn]++; callee[fn, ncallee[fn]] = t }
}
# the function a direct branch goes to: the header at the target address (the number
# before "<...>"), else the label objdump printed
function target(    t, a) {
    t = $0; sub(/.*</, "", t); sub(/>$/, "", t)
    a = $0; sub(/[ \t]*<[^<]*>$/, "", a); sub(/.*[ \t,]/, "", a); sub(/^0x/, "", a); sub(/^0+/, "", a)
    return (a in byaddr) ? byaddr[a] : t
}
# RISC-V (objdump prints addi as add, c.* as their full forms, jal ra,X as jal X):
#   frame: add sp,sp,-N;  call: jal X, or auipc + jalr N(reg) # X;  tail: j X, a branch to
#   another function, or auipc + jr N(reg) # X;  indirect: jalr reg, jr reg (but jr ra = ret)
arch == "riscv" && fn != "" && NF >= 2 {
    op = $2
    if ((op == "add" || op == "addi" || op == "c.addi16sp") && $3 ~ /^sp,sp,-[0-9]+$/) { m = $3; sub(/.*,-/, "", m); est[fn] += m + 0 }
    direct = ($0 ~ /<[^>+]+>$/)
    if (op == "jal" || op == "c.jal" || op == "call") { if (direct) add_edge(target(), "call") }
    else if (op == "jalr" || op == "c.jalr") { if (direct && $0 ~ /#/) add_edge(target(), "call"); else indirect[fn] = 1 }
    else if (op == "j" || op == "c.j" || op == "tail" || op ~ /^b/) { if (direct) add_edge(target(), "tail") }
    else if (op == "jr" || op == "c.jr") { if (direct && $0 ~ /#/) add_edge(target(), "tail"); else if ($3 != "ra") indirect[fn] = 1 }
    next
}
fn != "" && NF >= 2 {
    op = $2
    # frame estimate from the prologue for code without a .su (libgcc): push/stmdb, vpush, sub sp
    if (op ~ /^(push|stmdb)/ || op ~ /^vpush/) { r = $0; sub(/^[^{]*\{/, "", r); sub(/\}.*/, "", r)
        k = split(r, regs, ","); w = 0
        for (i = 1; i <= k; i++) { if (regs[i] ~ /-/) { split(regs[i], ab, "-"); gsub(/[^0-9]/, "", ab[1]); gsub(/[^0-9]/, "", ab[2]); w += ab[2] - ab[1] + 1 } else w++ }
        est[fn] += (op ~ /^vpush/ && r ~ /d/) ? 8 * w : 4 * w }
    if (op ~ /^sub/ && $0 ~ /sp, (sp, )?#/) { m = $0; sub(/.*#/, "", m); est[fn] += m + 0 }
    if (op ~ /^blx/ && $3 ~ /^(r[0-9]|ip|lr)/) indirect[fn] = 1
    # an indirect tail call (bx to a register other than lr; bx lr is a return)
    if (op ~ /^bx/ && $3 !~ /^lr/) indirect[fn] = 1
    if ((op ~ /^bl/ || op ~ /^b(\.w|eq|ne|cs|cc|mi|pl|hi|ls|ge|lt|gt|le)?(\.w)?$/) && $0 ~ /<[^>+]+>$/) {
        t = target()
        if (t != fn) { key = fn SUBSEP t; if (!(key in edge)) { edge[key] = 1; kind[key] = (op ~ /^bl/) ? "call" : "tail"; ncallee[fn]++; callee[fn, ncallee[fn]] = t } }
    }
}
function frame(f) { return (f in su) ? su[f] : est[f] }
function depth(f,    i, t, d, best, bp) {
    if (f in memo) return memo[f]
    if (f in onpath) { print "stack_depth: recursion through " f > "/dev/stderr"; bad = 1; return 0 }
    if (f in indirect) { print "stack_depth: indirect call or jump in " f " (a call through a pointer; on RISC-V also a switch jump table, which the MCU builds rule out with -fno-jump-tables)" > "/dev/stderr"; bad = 1 }
    if (f in dyn) { print "stack_depth: dynamic stack frame in " f > "/dev/stderr"; bad = 1 }
    if (!(f in su) && !(f in est)) { print "stack_depth: no frame size for " f > "/dev/stderr"; bad = 1 }
    onpath[f] = 1; best = frame(f); bp = f
    for (i = 1; i <= ncallee[f]; i++) {
        t = callee[f, i]; d = depth(t)
        d += (kind[f, t] == "call") ? frame(f) : 0
        if (d > best) { best = d; bp = f ">" path[t] }
    }
    delete onpath[f]; memo[f] = best; path[f] = bp; return best
}
END {
    if (!(root in est)) { print "stack_depth: no function " root " in the image" > "/dev/stderr"; exit 2 }
    d = depth(root); printf "stack %s %d path %s\n", root, d, path[root]; exit bad ? 1 : 0
}' "$tmp"
