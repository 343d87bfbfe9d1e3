#!/bin/sh
# check_figures.sh - the figures README.md and docs/ quote from `make bench` and the MCU budget checks equal the measured ones, and their command transcripts are what the commands print
#
# In README.md and docs/*.md:
#  - NUMBER<!--fig:NAME--> quotes the measured figure NAME (the list: `sh tests/check_figures.sh
#    --list`). The number is compared at the precision it is written with: 40 matches 39.9, 15.6
#    matches 15.601, 783 matches only 783 (instruction counts under QEMU are exact). Commas group
#    thousands (1,586). A NAME that is not measured fails, so does a number that disagrees.
#  - Between <!--figures--> and <!--/figures--> every number must carry a marker: a figure
#    sentence cannot quote an unchecked number.
#  - A paragraph ending in <!--out:COMMAND--> is followed by an indented block whose every line is
#    a line of COMMAND's output; one ending in <!--shell--> by a block of "$ COMMAND" lines, each
#    followed by exactly the lines COMMAND prints.
# Wall-clock figures (host ns per call, simulated seconds per wall second) are not checked: the
# docs give them as examples of `make bench` on the build machine.
# Measured here: tests/mcu/bench.sh (the TCG plugin's exact counts, ~3 s), the images' sizes,
# tests/check_mcu_budget.sh's stack and goal lines, tests/mcu/stack_depth.sh on the rv32 control
# image. Needs the images of `make firmware` and build/mcu/libicount.so (both built by make test).
set -u
mode=${1:-}
BUILD=${BUILD:-build}
cd "$(dirname "$0")/.." || exit 2
M=$BUILD/mcu
tmp=$(mktemp -d) || exit 2
trap 'rm -rf "$tmp"' EXIT
for t in arm-none-eabi-size arm-none-eabi-nm riscv64-unknown-elf-size riscv64-unknown-elf-nm qemu-system-arm qemu-system-riscv32; do
    command -v "$t" >/dev/null || { echo "check_figures: $t not installed"; exit 77; }
done
for f in m4f-hw/control m4f/control m3/control rv32/control m4f/bench_fw; do
    [ -f "$M/$f.elf" ] || { echo "check_figures: $M/$f.elf not built (make firmware)"; exit 77; }
done
[ -f "$M/libicount.so" ] || { echo "check_figures: $M/libicount.so not built"; exit 77; }
for c in biped-sim biped-model; do
    [ -x "$BUILD/host/$c" ] || { echo "check_figures: $BUILD/host/$c not built"; exit 77; }
done
fail=0
meas=$tmp/meas   # "NAME VALUE" per line

# 1. make bench's MCU part: per row (NAME_CORE_min/max/mean/calls), ratios, goals, profiles
if ! BUILD=$BUILD sh tests/mcu/bench.sh >"$tmp/bench" 2>&1; then
    echo "FAIL: tests/mcu/bench.sh failed:"; tail -n 5 "$tmp/bench"; exit 1
fi
awk '
    function row(k) { if (NF >= 5 && $NF ~ /^[0-9]+$/) { c = $(NF - 4)
        v[k "_" c "_min"] = $(NF - 3); v[k "_" c "_max"] = $(NF - 2); v[k "_" c "_mean"] = $(NF - 1); v[k "_" c "_calls"] = $NF } }
    function r(name, a, b) { if ((a in v) && (b in v) && v[b] > 0) v[name] = v[a] / v[b] }
    /^model_fx_qddot \(fixed point\)/           { row("qddot"); next }
    /^fw_step, ticks in WALK/                   { row("walk"); next }
    /^fw_step, every tick/                      { row("every"); next }
    /^fw_step, wide-numerator ticks/            { row("slow"); next }
    /^ref_ctl twin, float \(FPv4-SP/            { row("twin"); next }
    /^ref_ctl twin, double/                     { row("twin"); next }
    /^ref_ctl twin, float \(software/           { row("twinf"); next }
    /^goal: full fixed-point step on M4F <= /   { v["goal_m4f_step"] = $8; next }
    /^goal: M3 fixed point >= /                 { x = $6; sub(/x$/, "", x); v["goal_m3_ratio"] = x; next }
    /^profile fw_step on the wide-numerator ticks m4f:/ { prof = "slow_m4f"; next }
    /^profile fw_step (m4f|m3|rv32):/           { prof = $3; sub(/:$/, "", prof); next }
    prof != "" && NF == 4 && $3 ~ /\/tick$/     { t = $3; sub(/\/tick$/, "", t); v["prof_" prof "_" $4] = t; next }
    { prof = "" }
    END {
        r("ratio_m3_double_worst", "twin_m3_max", "walk_m3_max");   r("ratio_m3_double_mean", "twin_m3_mean", "walk_m3_mean")
        r("ratio_m4f_float", "twin_m4f_max", "walk_m4f_max");       r("ratio_step_m3_m4f", "walk_m3_max", "walk_m4f_max")
        r("ratio_rv32_double_worst", "twin_rv32_max", "walk_rv32_max"); r("ratio_rv32_double_mean", "twin_rv32_mean", "walk_rv32_mean")
        r("ratio_rv32_float_worst", "twinf_rv32_max", "walk_rv32_max"); r("ratio_rv32_float_mean", "twinf_rv32_mean", "walk_rv32_mean")
        r("ratio_step_rv32_m3", "walk_rv32_max", "walk_m3_max");    r("ratio_qddot_m3_m4f", "qddot_m3_max", "qddot_m4f_max")
        r("ratio_qddot_rv32_m3", "qddot_rv32_max", "qddot_m3_max"); r("ratio_twin_rv32_m3_mean", "twin_rv32_mean", "twin_m3_mean")
        for (k in v) print k, v[k]
    }' "$tmp/bench" >"$meas"

# 2. sizes of the control images (flash = text + data, RAM = data + bss; bss holds the stack region)
for vi in m4f-hw:control m4f:control m3:control rv32:control; do
    v=${vi%%:*}; img=${vi#*:}; elf=$M/$v/$img.elf; n=$(echo "$v" | tr -d -)
    pre=arm-none-eabi; [ "$v" = rv32 ] && pre=riscv64-unknown-elf
    set -- $("$pre-size" "$elf" | tail -n 1)
    lo=$("$pre-nm" "$elf" | awk '$3 == "_sstack" { print $1 }'); hi=$("$pre-nm" "$elf" | awk '$3 == "_estack" { print $1 }')
    awk -v p="size_${n}_$img" -v t="$1" -v d="$2" -v b="$3" -v reg="$(( 0x$hi - 0x$lo ))" 'BEGIN {
        print p "_text", t; print p "_data", d; print p "_bss", b; print p "_flash", t + d; print p "_ram", d + b
        print p "_flash_kib", (t + d) / 1024; print p "_ram_kib", (d + b) / 1024
        print p "_stack", reg; print p "_stack_kib", reg / 1024; print p "_ram_beyond_stack", d + b - reg
        print p "_bss_beyond_stack", b - reg }' >>"$meas"
done
awk '$1 == "size_rv32_control_text" { r = $2 } $1 == "size_m3_control_text" { m = $2 }
     END { if (m > 0) print "ratio_size_rv32_m3", r / m }' "$meas" >>"$meas"

# 3. the budget check's stack and goal lines
if ! BUILD=$BUILD sh tests/check_mcu_budget.sh >"$tmp/budget" 2>&1; then
    echo "FAIL: tests/check_mcu_budget.sh failed:"; grep FAIL "$tmp/budget" | head -n 5; exit 1
fi
awk '
    /^stack (m4f|m3|m4f-hw) [a-z_]+: / {
        v = $2; gsub(/-/, "", v); img = $3; sub(/:$/, "", img); p = "stack_" v "_" img
        print p "_" $4, $5
        if (match($0, /; [a-z_]+ [0-9]+ B; image/)) { split(substr($0, RSTART + 2, RLENGTH), w, " "); print p "_" w[1], w[2] }
        if (match($0, /image worst case [0-9]+ B = main path [0-9]+ \+ SysTick [0-9]+ \+ fault handler [0-9]+ \+ 2 exception frames of [0-9]+/)) {
            split(substr($0, RSTART, RLENGTH), w, " ")
            print p "_image", w[4]; print p "_main", w[9]; print p "_systick", w[12]; print p "_fault", w[16]; print p "_frame", w[22] }
    }
    /^goal .*m4f-hw\/control.elf/ {
        if (match($0, /flash \(text\+data\) [0-9]+ B <= [0-9]+/)) { split(substr($0, RSTART, RLENGTH), w, " "); print "goal_flash", w[6]; print "goal_flash_kib", w[6] / 1024; fl = w[3]; gf = w[6] }
        if (match($0, /RAM \(data\+bss\+stack\) [0-9]+ B <= [0-9]+/)) { split(substr($0, RSTART, RLENGTH), w, " "); print "goal_ram", w[6]; print "goal_ram_kib", w[6] / 1024 }
        if (gf != "") print "size_m4fhw_control_flash_spare", gf - fl
    }' "$tmp/budget" >>"$meas"

# 4. rv32: the control image's worst-case stack (main path from _start + 3 nested traps, as
# tests/check_mcu_rv32.sh counts it)
for fn in fw_step fw_run _start mcu_trap_handler; do
    s=$(sh tests/mcu/stack_depth.sh "$M/rv32/control.elf" "$fn" "$M/rv32/obj") || { echo "FAIL: rv32 stack analysis of $fn: $s"; exit 1; }
    echo "$s" | awk -v f="$fn" '{ print "stack_rv32_control_" f, $3 }' >>"$meas"
done
awk '$1 == "stack_rv32_control__start" { m = $2 } $1 == "stack_rv32_control_mcu_trap_handler" { t = $2 }
     END { print "stack_rv32_control_main", m; print "stack_rv32_control_trap", t; print "stack_rv32_control_image", m + 3 * t }' "$meas" >>"$meas"

# 5. the control images' bounded run, as tests/check_mcu_control.sh and check_mcu_rv32.sh make it
# (-icount shift=5: 32 ns of virtual time per instruction): compute time, torques; rv32 also the
# painted stack peak of the control, pil_fw and pil_link images, each against its main path
for v in m4f m3 rv32; do
    out=$(sh tests/mcu/qemu_run.sh "$v" "$M/$v/control.elf" -icount shift=5,sleep=off 2>&1) || { echo "FAIL: $v control.elf: $out"; exit 1; }
    echo "$out" | awk -v p="control_$v" '/^control: state / { for (i = 1; i <= NF; i++) {
            if ($i ~ /^max_compute_us=/) { u = substr($i, 16); print p "_compute_us", u; print p "_compute_kinsns", u * 1000 / 32 / 1000 }
            if ($i ~ /^u_nm_q9_22=/) { split(substr($i, 12), w, ","); print p "_u1_q9_22", w[1]; print p "_u2_q9_22", w[2] } } }
        /^control: stack peak / { print "stack_rv32_control_peak", $4 }' >>"$meas"
done
for img in pil_fw pil_link; do
    args=""; [ "$img" = pil_link ] && args="-icount shift=5,sleep=off"
    out=$(sh tests/mcu/qemu_run.sh rv32 "$M/rv32/$img.elf" $args 2>&1) || { echo "FAIL: rv32 $img.elf: $out"; exit 1; }
    echo "$out" | awk -v p="stack_rv32_$img" '/: stack peak [0-9]+ B/ { for (i = 1; i < NF; i++) if ($i == "peak") print p "_peak", $(i + 1) }' >>"$meas"
    s=$(sh tests/mcu/stack_depth.sh "$M/rv32/$img.elf" _start "$M/rv32/obj") || { echo "FAIL: rv32 stack analysis of $img: $s"; exit 1; }
    echo "$s" | awk -v p="stack_rv32_$img" '{ print p "_main", $3 }' >>"$meas"
done

if [ "$mode" = --list ]; then sort "$meas"; exit 0; fi

# 6. the markers, and numbers without one inside figure blocks
awk '
    FNR == 1 { inblk = 0 }
    { L = $0; gsub(/`[^`]*`/, "``", L) }   # code spans show markers literally: not markers
    L ~ /<!--figures-->/ { inblk = 1 }
    {
        line = L
        while (match(line, /<!--fig:[A-Za-z0-9_]+-->/)) {   # record the number before it, drop both
            name = substr(line, RSTART + 8, RLENGTH - 11); pre = substr(line, 1, RSTART - 1); rest = substr(line, RSTART + RLENGTH)
            if (match(pre, /-?[0-9][0-9,]*(\.[0-9]+)?$/)) {
                q = substr(pre, RSTART); pre = substr(pre, 1, RSTART - 1); gsub(/,/, "", q)
                printf "%s %d %s %s\n", FILENAME, FNR, name, q
            } else printf "%s %d %s -\n", FILENAME, FNR, name
            line = pre rest
        }
        if (inblk) {
            t = line; gsub(/<!--\/?figures-->/, "", t)
            while (match(t, /[0-9][0-9,.]*/)) {
                s = RSTART; e = RSTART + RLENGTH; before = (s > 1) ? substr(t, s - 1, 1) : ""; after = substr(t, e, 1)
                num = substr(t, s, RLENGTH); t = substr(t, e)
                if (before ~ /[A-Za-z0-9_.-]/ || after ~ /[A-Za-z_]/) continue
                printf "%s %d UNMARKED %s\n", FILENAME, FNR, num
            }
        }
    }
    L ~ /<!--\/figures-->/ { inblk = 0 }' README.md docs/*.md >"$tmp/quoted"
nq=0
while read -r f n name q; do
    if [ "$name" = UNMARKED ]; then
        echo "FAIL: $f:$n: $q in a figure block carries no <!--fig:NAME--> marker"; fail=1; continue
    fi
    nq=$((nq + 1))
    m=$(awk -v k="$name" '$1 == k { print $2; exit }' "$meas")
    if [ "$q" = - ]; then echo "FAIL: $f:$n: marker fig:$name follows no number"; fail=1
    elif [ -z "$m" ]; then echo "FAIL: $f:$n: fig:$name is no measured figure (sh tests/check_figures.sh --list)"; fail=1
    elif ! awk -v q="$q" -v m="$m" 'BEGIN { d = 0; if (index(q, ".")) d = length(q) - index(q, ".")
                                            tol = 0.5 / (10 ^ d) + 1e-9; x = q - m; if (x < 0) x = -x; exit !(x <= tol) }'; then
        echo "FAIL: $f:$n: quotes $q for $name, measured $m"; fail=1
    fi
done <"$tmp/quoted"

# 7. transcripts: <!--out:COMMAND--> and <!--shell--> blocks
nt=0
for md in README.md docs/*.md; do
    awk -v md="$md" -v dir="$tmp" '
        function flush() { if (kind != "") { close(out) } kind = "" }
        /<!--out:.*-->$/ { flush(); c = $0; sub(/.*<!--out:/, "", c); sub(/-->$/, "", c); nb++
                           out = dir "/t" nb; kind = "out"; print "out " FNR " " c > (out ".cmd"); close(out ".cmd"); started = 0; next }
        /<!--shell-->$/  { flush(); nb++; out = dir "/t" nb; kind = "shell"; print "shell " FNR > (out ".cmd"); close(out ".cmd"); started = 0; next }
        kind != "" && /^    / { started = 1; print substr($0, 5) > out; next }
        kind != "" && /^$/ { if (started) flush(); next }
        { flush() }
        END { flush() }' "$md"
    for c in "$tmp"/t*.cmd; do
        [ -f "$c" ] || continue
        body=${c%.cmd}; set -- $(head -n 1 "$c"); kind=$1; n=$2
        if [ ! -s "$body" ]; then echo "FAIL: $md:$n: marker without an indented block after it"; fail=1; rm -f "$c"; continue; fi
        nt=$((nt + 1))
        if [ "$kind" = out ]; then
            cmd=$(sed '1s/^out [0-9]* //' "$c" | sed "s#^build/#$BUILD/#")
            sh -c "$cmd" >"$tmp/got" 2>&1
            while IFS= read -r l; do
                grep -qxF -- "$l" "$tmp/got" || { echo "FAIL: $md:$n: \"$l\" is not a line of what \`$cmd\` prints"; fail=1; }
            done <"$body"
        else
            # split into commands ("$ ...") and their expected output, run each, compare exactly
            awk -v d="$tmp" 'BEGIN { k = 0 } /^\$ / { k++; print substr($0, 3) > (d "/s" k ".cmd"); printf "" > (d "/s" k ".exp"); next }
                             k > 0 { print > (d "/s" k ".exp") }' "$body"
            for sc in "$tmp"/s*.cmd; do
                [ -f "$sc" ] || continue
                cmd=$(sed "s#build/host/#$BUILD/host/#g" "$sc")
                sh -c "$cmd" >"$tmp/got" 2>&1
                if ! cmp -s "$tmp/got" "${sc%.cmd}.exp"; then
                    echo "FAIL: $md:$n: \`$cmd\` prints something else than the block shows:"; diff "${sc%.cmd}.exp" "$tmp/got" | head -n 6; fail=1
                fi
                rm -f "$sc" "${sc%.cmd}.exp"
            done
        fi
        rm -f "$c" "$body"
    done
done

[ "$nq" -gt 0 ] || { echo "FAIL: no <!--fig:NAME--> marker found in README.md or docs/"; fail=1; }
echo "check_figures: $nq quoted figures against $(wc -l <"$meas") measured ones (make bench's MCU counts, image sizes, budget check), $nt transcripts"
exit $fail
