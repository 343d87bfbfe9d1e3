#!/bin/sh
# bench.sh - exact instruction counts per control step on the emulated M4F, M3 and RV32 (icount TCG plugin), fixed point vs float/double twin
set -u
BUILD=${BUILD:-build}
PLUGIN="$BUILD/mcu/libicount.so"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
[ -f "$PLUGIN" ] || { echo "mcu bench: no $PLUGIN (make $PLUGIN)"; exit 1; }

# $1 variant, $2 image, $3 "all" or "tag" -> "n min max mean" of the net windows (window 0, the
# empty one, subtracted); "tag": only the windows the image tagged (bench_fw: the ticks in WALK).
# Each image runs once (with the per-function profile on); the log is reused.
count() {
    elf="$BUILD/mcu/$1/$2.elf"
    [ -f "$elf" ] || { echo "-"; return; }
    log="$tmp/$1-$2.log"
    if [ ! -f "$log" ] && ! sh tests/mcu/qemu_run.sh "$1" "$elf" -plugin "$PLUGIN,prof=on" -d plugin -D "$log" >"$tmp/out" 2>&1; then
        echo "mcu bench: $1 $2 failed: $(tail -n 2 "$tmp/out")" >&2; rm -f "$log"; echo "-"; return
    fi
    awk -v only="$3" '$1 == "icount" && $2 == "tag" { tag[$3] = 1 }
         $1 == "icount" && $2 == "window" { w[$3] = $4; if ($3 > nw) nw = $3 }
         END { e = w[0]; for (k = 1; k <= nw; k++) { if (only == "tag" && !(k in tag)) continue
                   d = w[k] - e; n++; s += d; if (n == 1 || d < mn) mn = d; if (n == 1 || d > mx) mx = d }
               if (n) printf "%d %d %d %.1f\n", n, mn, mx, s / n; else print "-" }' "$log"
}

row() { # $1 label, $2 variant, $3 image [, $4 "tag"]
    set -- "$1" "$2" "$3" $(count "$2" "$3" "${4:-all}")
    if [ "$4" = "-" ]; then printf '%-44s %-4s %8s\n' "$1" "$2" "(not built)"; return; fi
    printf '%-44s %-4s %8s %8s %10s %5s\n' "$1" "$2" "$5" "$6" "$7" "$4"
    echo "$2 $3 $6 $7" >>"$tmp/max"
}
# worst case (max) and mean of the first row printed for an image
maxof() { awk -v v="$1" -v i="$2" '$1 == v && $2 == i { print $3; exit }' "$tmp/max"; }
meanof() { awk -v v="$1" -v i="$2" '$1 == v && $2 == i { print $4; exit }' "$tmp/max"; }

echo "MCU instructions per call (QEMU TCG plugin, exact; marker overhead subtracted; not cycles)"
printf '%-44s %-4s %8s %8s %10s %5s\n' "what" "core" "min" "max" "mean" "calls"
: >"$tmp/max"
row "model_fx_qddot (fixed point)" m4f bench_qddot
row "model_fx_qddot (fixed point)" m3 bench_qddot
row "model_fx_qddot (fixed point)" rv32 bench_qddot
row "fw_step, ticks in WALK (fixed point)" m4f bench_fw tag
row "fw_step, ticks in WALK (fixed point)" m3 bench_fw tag
row "fw_step, ticks in WALK (fixed point)" rv32 bench_fw tag
row "fw_step, every tick of the trace" m4f bench_fw
row "fw_step, every tick of the trace" m3 bench_fw
row "fw_step, every tick of the trace" rv32 bench_fw
row "fw_step, wide-numerator ticks (see below)" m4f bench_slow tag
row "fw_step, wide-numerator ticks (see below)" m3 bench_slow tag
row "fw_step, wide-numerator ticks (see below)" rv32 bench_slow tag
row "ref_ctl twin, float (FPv4-SP hardware)" m4f bench_ref
row "ref_ctl twin, double (software, libgcc)" m3 bench_ref
row "ref_ctl twin, double (software, libgcc)" rv32 bench_ref
row "ref_ctl twin, float (software, libgcc)" rv32 bench_ref_f

ratio() { # $1 label, $2 num, $3 den
    [ -n "$2" ] && [ -n "$3" ] && [ "$3" -gt 0 ] && awk -v a="$2" -v b="$3" -v l="$1" 'BEGIN { printf "%-60s %6.1fx\n", l, a / b }'
}
fx4=$(maxof m4f bench_fw); fx3=$(maxof m3 bench_fw); rf4=$(maxof m4f bench_ref); rf3=$(maxof m3 bench_ref)
echo "(fw_step: the pil_fw trace, a walk recorded in the host simulator; the twin: 8 walking-range states;"
echo " wide-numerator ticks: every 10th WALK tick once more with the torso 0.45 rad and the swing leg 0.7 rad off"
echo " their references, the ticks where |Cramer numerator| >= 64 and the law normalises it, div_wide: not in the goal's figure)"
ratio "ratio M3: soft-double twin / fixed-point step (worst case)" "$rf3" "$fx3"
mratio() { [ -n "$2" ] && [ -n "$3" ] && awk -v a="$2" -v b="$3" -v l="$1" 'BEGIN { if (b > 0) printf "%-60s %6.1fx\n", l, a / b }'; }
mratio "ratio M3: soft-double twin / fixed-point step (mean)" "$(meanof m3 bench_ref)" "$(meanof m3 bench_fw)"
ratio "ratio M4F: hardware-float twin / fixed-point step" "$rf4" "$fx4"
ratio "ratio fixed-point step: M3 / M4F" "$fx3" "$fx4"
fxr=$(maxof rv32 bench_fw); rfr=$(maxof rv32 bench_ref); rffr=$(maxof rv32 bench_ref_f)
ratio "ratio RV32: soft-double twin / fixed-point step (worst case)" "$rfr" "$fxr"
mratio "ratio RV32: soft-double twin / fixed-point step (mean)" "$(meanof rv32 bench_ref)" "$(meanof rv32 bench_fw)"
ratio "ratio RV32: soft-float twin / fixed-point step (worst case)" "$rffr" "$fxr"
mratio "ratio RV32: soft-float twin / fixed-point step (mean)" "$(meanof rv32 bench_ref_f)" "$(meanof rv32 bench_fw)"
ratio "ratio fixed-point step: RV32 / M3" "$fxr" "$fx3"
q4=$(maxof m4f bench_qddot); q3=$(maxof m3 bench_qddot)
ratio "ratio model_fx_qddot: M3 / M4F" "$q3" "$q4"
ratio "ratio model_fx_qddot: RV32 / M3" "$(maxof rv32 bench_qddot)" "$q3"
if [ -n "$fx4" ]; then
    verdict=FAIL; [ "$fx4" -le 800 ] && verdict=ok
    echo "goal: full fixed-point step on M4F <= 800 instructions: $fx4 ($verdict)"
else
    echo "goal: full fixed-point step on M4F <= 800 instructions: fw_step not built (firmware/fw.h missing); model_fx_qddot alone: ${q4:-?}"
fi
if [ -n "$fx3" ] && [ -n "$rf3" ]; then
    awk -v a="$rf3" -v b="$fx3" 'BEGIN { r = a / b; printf "goal: M3 fixed point >= 25x fewer than soft double: %.1fx (%s)\n", r, (r >= 25) ? "ok" : "FAIL" }'
else
    echo "goal: M3 fixed point >= 25x fewer than soft double: twin or fw_step not built yet"
fi

# where fw_step spends its instructions: self counts per function over all the trace's windows
for vi in m4f:bench_fw m3:bench_fw rv32:bench_fw m4f:bench_slow; do
    v=${vi%%:*}; img=${vi#*:}
    log="$tmp/$v-$img.log"; [ -f "$log" ] || continue
    n=$(awk '$1 == "icount" && $2 == "window" && $3 > 0 { n++ } END { print n + 0 }' "$log")
    what="fw_step"; [ "$img" = bench_slow ] && what="fw_step on the wide-numerator ticks"
    echo "profile $what $v: top 10 functions by instructions (self, summed over $n ticks; per tick = sum / $n)"
    awk -v n="$n" '$1 == "icount" && $2 == "func" && $3 !~ /^bench_/ { c[$3] = $4; t += $4 }
        END { for (f in c) printf "%12d %6.1f%% %8.1f/tick  %s\n", c[f], 100 * c[f] / t, c[f] / n, f }' "$log" \
        | sort -nr | head -n 10
done

# GCC 12 pitfall: a full 64x64 multiply (__aeabi_lmul, or umull + mla chains) where one smull would do
echo "hot-path multiplies (objdump of the fixed-point images): function: smull umull mla bl-lmul bl-ldivmod"
for v in m4f m3; do
    elf="$BUILD/mcu/$v/bench_fw.elf"; [ -f "$elf" ] || elf="$BUILD/mcu/$v/bench_qddot.elf"
    [ -f "$elf" ] || continue
    arm-none-eabi-objdump -d --no-show-raw-insn "$elf" | awk -v v="$v" '
        /^[0-9a-f]+ <[^>]+>:$/ { fn = $2; gsub(/[<>:]/, "", fn); next }
        fn ~ /^(fx_|model_fx|fw_|ctl_|hzd_|gait_|bez)/ {
            if ($2 == "smull" || $2 == "smlal") sm[fn]++
            else if ($2 == "umull" || $2 == "umlal") um[fn]++
            else if ($2 == "mla" || $2 == "mls") ml[fn]++
            else if ($2 == "bl" && $0 ~ /__aeabi_lmul/) lm[fn]++
            else if (($2 == "bl" || $2 == "b.w") && $0 ~ /__aeabi_.*ldivmod|__udivmoddi4|__divdi3|__udivdi3/) dv[fn]++
            seen[fn] = 1 }
        END { for (f in seen) if (um[f] + ml[f] + lm[f] + dv[f] + sm[f] > 0)
                  printf "  %s %-28s %3d %3d %3d %3d %3d\n", v, f, sm[f], um[f], ml[f], lm[f], dv[f] }' | sort
done
# RV32 (rv32imac: mul, mulh, mulhu, mulhsu; no 64-bit multiply or divide instruction): the
# products per function, and calls of libgcc's 64-bit multiply/divide routines
echo "hot-path multiplies rv32 (objdump of bench_fw): function: mul mulh mulhu mulhsu jal-muldi3 jal-divdi3/udivdi3/moddi3"
elf="$BUILD/mcu/rv32/bench_fw.elf"
if [ -f "$elf" ]; then
    riscv64-unknown-elf-objdump -d --no-show-raw-insn "$elf" | awk '
        /^[0-9a-f]+ <[^>]+>:$/ { fn = $2; gsub(/[<>:]/, "", fn); next }
        fn ~ /^(fx_|model_fx|fw_|ctl_|hzd_|gait_|bez)/ {
            if ($2 == "mul") m[fn]++
            else if ($2 == "mulh") mh[fn]++
            else if ($2 == "mulhu") mhu[fn]++
            else if ($2 == "mulhsu") mhsu[fn]++
            else if (($2 == "jal" || $2 == "j") && $0 ~ /<__muldi3>/) lm[fn]++
            else if (($2 == "jal" || $2 == "j") && $0 ~ /<__(u?divdi3|u?moddi3)>/) dv[fn]++
            seen[fn] = 1 }
        END { for (f in seen) if (m[f] + mh[f] + mhu[f] + mhsu[f] + lm[f] + dv[f] > 0)
                  printf "  rv32 %-28s %3d %3d %3d %3d %3d %3d\n", f, m[f], mh[f], mhu[f], mhsu[f], lm[f], dv[f] }' | sort
fi
