#!/bin/sh
# check_plot.sh - biped-plot on a real biped-sim log and a synthetic walk (figures cross-checked in awk), bad inputs, memory bound
set -u
BUILD=${BUILD:-build}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
ok() { echo "ok: $*"; }
SIM="$BUILD/host/biped-sim"
[ -x "$SIM" ] && [ -x "$BUILD/host/biped-plot" ] || { echo "no $SIM or $BUILD/host/biped-plot"; exit 1; }
command -v xmllint >/dev/null || { echo "no xmllint (libxml2-utils: make deps)"; exit 1; }

# Synthetic kinematic walk, written here independently of biped-plot: N steps of period T = 0.7 s,
# stance angle from -a to a (a = 0.3927), step length 2 r sin a, legs swap at each step; foot_x_m and
# foot_z_m from the point-foot geometry r (sin th1 - sin th2), r (cos th1 - cos th2); an unknown extra column.
gen_walk() { # $1 steps
    awk -v N="$1" 'BEGIN { T = 0.7; a = 0.3927; r = 1; dt = 0.001; pi = 3.14159265358979
  print "t_s,tick,stance_leg,step,th1_rad,th2_rad,th3_rad,dth1_rad_s,dth2_rad_s,dth3_rad_s,u1_nm,u2_nm,tau_a_nm,tau_b_nm,stance_x_m,foot_x_m,foot_z_m,hip_z_m,energy_j,ctl_s,ctl_y1,ctl_y2,ctl_dy1,ctl_dy2,ctl_mode,ctl_fault,extra_col"
  nt = int(N * T / dt + 0.5) + int(0.3 / dt); step = 0; sx = 0; leg = "A"; tstep = 0
  for (k = 0; k <= nt; k++) {
    t = k * dt; s = (t - tstep) / T
    if (s >= 1 && step < N) { step++; sx += 2 * r * sin(a); leg = (leg == "A") ? "B" : "A"; tstep += T; s = (t - tstep) / T }
    th1 = -a + 2 * a * s; th2 = -th1 - 0.2 * sin(pi * s); th3 = 0.3 + 0.05 * sin(2 * pi * s)
    d1 = 2 * a / T * (1 + 0.3 * sin(pi * s)); u1 = 70 * sin(2 * pi * s); u2 = -20 * cos(2 * pi * s)
    ta = (leg == "A") ? u1 : u2; tb = (leg == "A") ? u2 : u1
    printf "%.6f,%d,%s,%d,%.9g,%.9g,%.9g,%.9g,,,%.6g,%.6g,%.6g,%.6g,%.9g,%.9g,%.9g,%.9g,%.6g,%.6g,%.6g,%.6g,,,1,0,x\n",
      t, k, leg, step, th1, th2, th3, d1, u1, u2, ta, tb, sx, r * (sin(th1) - sin(th2)), r * (cos(th1) - cos(th2)),
      r * cos(th1), 300 + 10 * s, s, 0.01 * sin(2 * pi * s), 0.02 * cos(pi * s) } }'
}

well_formed() { xmllint --noout "$1" 2>/dev/null; }  # $1 file (xmllint: libxml2-utils, tests/deps.sh)

# Every strobe figure against the log row at its time: stance foot x = stance_x_m, swing foot
# (x - stance_x, z) = (foot_x_m, foot_z_m) as the simulator (or the generator) computed them.
# Tolerance 2e-6 m: the SVG prints 6 decimals, the CSV 9 significant digits.
check_strobe() { # $1 csv, $2 strobe.svg, $3 label
    tr '>' '\n' <"$2" | awk -F'"' -v csv="$1" '
      BEGIN { FS = "\""; getline h < csv; n = split(h, H, ","); for (i = 1; i <= n; i++) C[H[i]] = i
              while ((getline line < csv) > 0) { split(line, F, ","); T = sprintf("%.6f", F[C["t_s"]])
                SX[T] = F[C["stance_x_m"]]; FX[T] = F[C["foot_x_m"]]; FZ[T] = F[C["foot_z_m"]] } }
      function abs(x) { return x < 0 ? -x : x }
      /class="frame"/ { t = $4; frames++ }
      /class="foot-stance"/ { if (!(t in SX) || abs($4 - SX[t]) > 2e-6) { bad++; if (bad < 4) print "stance foot t=" t ": " $4 " vs " SX[t] }
                              sx = $4; seen[sprintf("%.6f", $4)] = 1 }
      /class="foot-swing"/ { if (abs($4 - sx - FX[t]) > 2e-6 || abs($6 - FZ[t]) > 2e-6) { bad++; if (bad < 4) print "swing foot t=" t ": " $4 - sx "," $6 " vs " FX[t] "," FZ[t] } }
      END { nx = 0; for (k in seen) nx++; print frames " figures, " nx " distinct stance foot x"; exit (bad > 0 || frames == 0) }' \
      >"$TMP/strobe.out" && ok "$3 strobe feet match the log ($(cat "$TMP/strobe.out"))" || fail "$3 strobe: $(cat "$TMP/strobe.out")"
}

# The animation loops at real-time speed: every <animate> has one value per frame and dur = (frames-1) x 40 ms.
check_anim() { # $1 walk.svg, $2 label
    tr '>' '\n' <"$1" | awk -F'"' '/<animate / { for (i = 1; i < NF; i++) { if ($i ~ /dur=$/) d = $(i + 1); if ($i ~ /values=$/) v = $(i + 1) }
        if ($0 ~ /attributeName="width"/) next; n = split(v, V, ";"); cnt++
        if (nfr == "") nfr = n; if (n != nfr || abs(d + 0 - (n - 1) * 0.04) > 1e-3) bad++ }
      function abs(x) { return x < 0 ? -x : x }
      END { print cnt " animations of " nfr " frames"; exit (bad > 0 || cnt < 10) }' >"$TMP/anim.out" \
      && ok "$2 animation $(cat "$TMP/anim.out")" || fail "$2 animation: $(cat "$TMP/anim.out")"
}

run_ok() { # $1 bin, $2 csv, $3 dir, $4 label, rest: options
    bin=$1; csv=$2; dir=$3; label=$4; shift 4
    if "$bin" "$csv" -o "$dir" "$@" >"$TMP/out" 2>"$TMP/err" && tail -n 1 "$TMP/out" | grep -q "$dir/index.html"; then
        ok "$label: exit 0, prints index.html"; else fail "$label: exit $?: $(cat "$TMP/err")"; return; fi
    for f in angles torques phase energy strobe walk; do
        [ -s "$dir/$f.svg" ] && well_formed "$dir/$f.svg" || fail "$label: $f.svg missing or not well-formed XML"
    done
    grep -q 'src="strobe.svg"' "$dir/index.html" && grep -q 'src="walk.svg"' "$dir/index.html" \
        || fail "$label: index.html does not show the figures"
}

expect_err() { # $1 label, $2 pattern (grep -E) the message must match, rest: command
    label=$1; pat=$2; shift 2
    "$@" >"$TMP/out" 2>"$TMP/err"; rc=$?
    if [ $rc -eq 2 ] && grep -Eq -e "$pat" "$TMP/err"; then ok "$label: exit 2, '$(head -n 1 "$TMP/err")'"
    else fail "$label: exit $rc (want 2), message '$(cat "$TMP/err")' (want /$pat/)"; fi
}

gen_walk 20 >"$TMP/walk.csv"
"$SIM" --steps 3 --log "$TMP/sim.csv" >"$TMP/sim.out" 2>/dev/null
[ -s "$TMP/sim.csv" ] || fail "biped-sim wrote no log"
# biped-sim's own summary: steps, stance foot x, average speed over steps 2..n (exact impact times)
sim_sum=$(sed -n 's/^summary: \([0-9]*\) steps in .* x = \([-0-9.]*\) m\(, average speed \([-0-9.]*\) m\/s\)*.*/\1 \2 \4/p' "$TMP/sim.out")
# expected gait figures of the synthetic walk (from the generator's own constants)
want=$(awk 'BEGIN { printf "20 steps.*\nperiod 0.700 s, step %.3f m, speed %.3f m/s", 2 * sin(0.3927), 2 * sin(0.3927) / 0.7 }')

for BIN in "$BUILD/host/biped-plot" "$BUILD/asan/biped-plot"; do
    [ -x "$BIN" ] || { [ "$BIN" = "$BUILD/host/biped-plot" ] && { echo "no $BIN"; exit 1; }; continue; }
    tag=$(basename "$(dirname "$BIN")")
    "$BIN" --help >"$TMP/out" 2>&1 && grep -q '^usage: biped-plot' "$TMP/out" && ok "$tag --help" || fail "$tag --help"

    run_ok "$BIN" "$TMP/sim.csv" "$TMP/$tag-sim" "$tag biped-sim log" --every 20
    check_strobe "$TMP/sim.csv" "$TMP/$tag-sim/strobe.svg" "$tag biped-sim log"
    check_anim "$TMP/$tag-sim/walk.svg" "$tag biped-sim log"
    # the plot's summary against biped-sim's: same steps and distance (x0 = 0); speed within 1 %
    # (the plot sees impacts at tick resolution, 1 ms in >= 1.4 s between the first and last impact)
    if echo "$sim_sum $(head -n 2 "$TMP/out" | tr '\n' ' ')" | awk '{ n = $1; x = $2; v = $3
         if (!match($0, /: [0-9]+ steps/)) exit 1; ps = substr($0, RSTART + 2, RLENGTH - 8) + 0
         if (!match($0, /distance [-0-9.]+/)) exit 1; pd = substr($0, RSTART + 9, RLENGTH - 9) + 0
         pv = v; if (match($0, /speed [-0-9.]+/)) pv = substr($0, RSTART + 6, RLENGTH - 6) + 0
         d = pd - x; if (d < 0) d = -d; e = (v == "") ? 0 : (pv - v) / v; if (e < 0) e = -e
         exit !(ps == n && d < 1e-3 && e < 0.01) }'; then ok "$tag summary matches biped-sim's ($sim_sum)"
    else fail "$tag summary '$(head -n 2 "$TMP/out" | tr '\n' ' ')' vs biped-sim '$sim_sum'"; fi

    run_ok "$BIN" "$TMP/walk.csv" "$TMP/$tag-walk" "$tag synthetic walk"
    check_strobe "$TMP/walk.csv" "$TMP/$tag-walk/strobe.svg" "$tag synthetic walk"
    check_anim "$TMP/$tag-walk/walk.svg" "$tag synthetic walk"
    head -n 2 "$TMP/out" | tr '\n' ' ' | grep -Eq "$(printf '%s' "$want" | tr '\n' ' ')" \
        && ok "$tag summary: $(sed -n 2p "$TMP/out")" || fail "$tag summary '$(head -n 2 "$TMP/out")' want '$want'"
    [ -s "$TMP/$tag-walk/outputs.svg" ] && well_formed "$TMP/$tag-walk/outputs.svg" || fail "$tag outputs.svg (ctl columns present)"
    # 20 impacts, one dashed mark each (plus the legend's sample)
    nimp=$(grep -c 'stroke="#999999" stroke-width="0.8" stroke-dasharray="3,3"' "$TMP/$tag-walk/angles.svg")
    [ "$nimp" = 20 ] && ok "$tag angles.svg marks 20 impacts" || fail "$tag angles.svg impact marks $nimp, want 20"

    # columns found by name: reversed column order gives the same figures
    mkdir -p "$TMP/rev"
    awk -F, '{ s = $NF; for (i = NF - 1; i >= 1; i--) s = s "," $i; print s }' "$TMP/walk.csv" >"$TMP/rev/walk.csv"
    "$BIN" "$TMP/rev/walk.csv" -o "$TMP/$tag-rev" >/dev/null 2>&1
    same=1; for f in angles torques phase energy strobe walk outputs; do cmp -s "$TMP/$tag-walk/$f.svg" "$TMP/$tag-rev/$f.svg" || same=0; done
    [ $same = 1 ] && ok "$tag reversed column order: identical SVGs" || fail "$tag reversed column order changes the output"

    # time window: 5 s .. 8 s holds the impacts at 5.6, 6.3, 7.0, 7.7 s
    "$BIN" "$TMP/walk.csv" -o "$TMP/$tag-win" --from 5 --to 8 >"$TMP/out" 2>&1 && grep -q '^walk.csv: 4 steps in 3.00 s' "$TMP/out" \
        && ok "$tag --from 5 --to 8: 4 impacts" || fail "$tag --from/--to: $(head -n 1 "$TMP/out")"

    # bad inputs
    expect_err "$tag missing file" "nonexistent.csv: cannot open" "$BIN" "$TMP/nonexistent.csv" -o "$TMP/x"
    : >"$TMP/empty.csv"
    expect_err "$tag empty file" "empty.csv: empty file" "$BIN" "$TMP/empty.csv" -o "$TMP/x"
    head -n 1 "$TMP/walk.csv" >"$TMP/header.csv"
    expect_err "$tag header only" "no data rows" "$BIN" "$TMP/header.csv" -o "$TMP/x"
    cut -d, -f1-5,7- "$TMP/walk.csv" >"$TMP/nocol.csv" # drops th2_rad
    expect_err "$tag missing column" "nocol.csv:1: required column 'th2_rad'" "$BIN" "$TMP/nocol.csv" -o "$TMP/x"
    awk -F, -v OFS=, 'NR == 57 { $7 = "0.3abc" } { print }' "$TMP/walk.csv" >"$TMP/bad.csv"
    expect_err "$tag malformed number" "bad.csv:57: column 'th3_rad' \(field 7\): '0.3abc' is not a number" "$BIN" "$TMP/bad.csv" -o "$TMP/x"
    awk -F, -v OFS=, 'NR == 123 { NF = 20 } { print }' "$TMP/walk.csv" >"$TMP/short.csv"
    expect_err "$tag short row" "short.csv:123: 20 fields, the header has 27" "$BIN" "$TMP/short.csv" -o "$TMP/x"
    awk -F, -v OFS=, 'NR == 200 { $15 = "" } { print }' "$TMP/walk.csv" >"$TMP/hole.csv"
    expect_err "$tag empty required cell" "hole.csv:200: column 'stance_x_m' \(field 15\) is empty" "$BIN" "$TMP/hole.csv" -o "$TMP/x"
    awk -F, -v OFS=, 'NR == 300 { $3 = "C" } { print }' "$TMP/walk.csv" >"$TMP/leg.csv"
    expect_err "$tag bad stance_leg" "leg.csv:300: column 'stance_leg' \(field 3\): 'C' is not A or B" "$BIN" "$TMP/leg.csv" -o "$TMP/x"
    awk -F, -v OFS=, 'NR == 400 { $1 = "0.1" } { print }' "$TMP/walk.csv" >"$TMP/back.csv"
    expect_err "$tag time backwards" "back.csv:400: column 't_s': time goes backwards" "$BIN" "$TMP/back.csv" -o "$TMP/x"
    : >"$TMP/afile"
    expect_err "$tag output is a file" "afile: exists and is not a directory" "$BIN" "$TMP/walk.csv" -o "$TMP/afile"
    expect_err "$tag uncreatable directory" "afile/sub: cannot create the output directory" "$BIN" "$TMP/walk.csv" -o "$TMP/afile/sub"
    expect_err "$tag empty window" "no rows in the time window" "$BIN" "$TMP/walk.csv" -o "$TMP/x" --from 100 --to 200
    expect_err "$tag no -o" "no output directory" "$BIN" "$TMP/walk.csv"
    expect_err "$tag bad option value" "--every: 'fast' is not a number" "$BIN" "$TMP/walk.csv" -o "$TMP/x" --every fast
    expect_err "$tag unknown option" "unknown option '--bogus'" "$BIN" "$TMP/walk.csv" -o "$TMP/x" --bogus
    # numbers from the log are bounded (a time of 1e308 once hung the strobe loop); inf/nan are named
    printf 't_s,th1_rad,th2_rad,th3_rad,stance_x_m\n1e308,0,0,0,0\n' >"$TMP/huge.csv"
    expect_err "$tag t_s = 1e308" "huge.csv:2: column 't_s' \(field 1\): 1e\+308 is outside \[-1e\+09, 1e\+09\]" \
        timeout 60 "$BIN" "$TMP/huge.csv" -o "$TMP/x"
    printf 't_s,th1_rad,th2_rad,th3_rad,stance_x_m,u1_nm\n0,0,0,0,0,inf\n' >"$TMP/inf.csv"
    expect_err "$tag inf cell" "inf.csv:2: column 'u1_nm' \(field 6\): 'inf' is not a finite number" "$BIN" "$TMP/inf.csv" -o "$TMP/x"
    printf 't_s,th1_rad,th2_rad,th3_rad,stance_x_m\n0,nan,0,0,0\n' >"$TMP/nan.csv"
    expect_err "$tag nan in a required cell" "nan.csv:2: column 'th1_rad' \(field 2\): 'nan' is not a finite number" \
        "$BIN" "$TMP/nan.csv" -o "$TMP/x"
    printf 't_s,th1_rad,th2_rad,th3_rad,stance_x_m\n0x10,0,0,0,0\n' >"$TMP/hex.csv"
    expect_err "$tag hex cell" "hex.csv:2: column 't_s' \(field 1\): '0x10' is not a number" "$BIN" "$TMP/hex.csv" -o "$TMP/x"
    awk -F, -v OFS=, 'NR == 300 { $3 = "\033[2J" } { print }' "$TMP/walk.csv" >"$TMP/esc.csv"
    expect_err "$tag control bytes escaped" "esc.csv:300: column 'stance_leg' \(field 3\): '\\\\x1b\[2J' is not A or B" \
        "$BIN" "$TMP/esc.csv" -o "$TMP/x"
    # a NUL byte is named wherever it is: mid-line, and in a last line with no newline (never read as the line's end)
    printf 't_s,th1_rad,th2_rad,th3_rad,stance_x_m\n0,0,0\0009,0,0\n' >"$TMP/nul.csv"
    expect_err "$tag NUL mid-line" "nul.csv:2: NUL byte in the line" "$BIN" "$TMP/nul.csv" -o "$TMP/x"
    printf 't_s,th1_rad,th2_rad,th3_rad,stance_x_m\n0,0,0,0,0\n1,0,0,0,0\0009' >"$TMP/nulend.csv"
    expect_err "$tag NUL in the unterminated last line" "nulend.csv:3: NUL byte in the line" "$BIN" "$TMP/nulend.csv" -o "$TMP/x"
    mkfifo "$TMP/fifo.csv"
    expect_err "$tag FIFO log" "fifo.csv: not a regular file \(a FIFO\)" timeout 60 "$BIN" "$TMP/fifo.csv" -o "$TMP/x"
    rm -f "$TMP/fifo.csv"
    expect_err "$tag device log" "/dev/zero: not a regular file" "$BIN" /dev/zero -o "$TMP/x"
    # a gap of 1e9 s at a 1 ms strobe: the spacing grid is advanced in one step (10^12 loop turns before)
    printf 't_s,th1_rad,th2_rad,th3_rad,stance_x_m\n0,0,0,0,0\n1e9,0,0,0,0\n' >"$TMP/gap.csv"
    if timeout 120 "$BIN" "$TMP/gap.csv" -o "$TMP/$tag-gap" --every 1 >"$TMP/out" 2>"$TMP/err" \
        && grep -q '2 figures' "$TMP/$tag-gap/strobe.svg"; then ok "$tag a 1e9 s gap: 2 strobe figures"
    else fail "$tag a 1e9 s gap: exit $?, $(cat "$TMP/err")"; fi
    head -c 3000 /dev/urandom | tr -d '\000' >"$TMP/noise.csv"
    "$BIN" "$TMP/noise.csv" -o "$TMP/x" >/dev/null 2>"$TMP/err"; rc=$?
    [ $rc -eq 2 ] && ok "$tag random bytes: exit 2 ($(head -c 80 "$TMP/err"))" || fail "$tag random bytes: exit $rc"
done

# Bounded memory: 1000 steps (about 700k rows, ~100 MB of CSV) under a 64 MB address-space limit,
# and the decimation keeps every time series at <= 4000 points (2 per bucket, 2000 buckets).
gen_walk 1000 >"$TMP/long.csv"
rows=$(($(wc -l <"$TMP/long.csv") - 1))
if (ulimit -v 65536; "$BUILD/host/biped-plot" "$TMP/long.csv" -o "$TMP/long") >"$TMP/out" 2>"$TMP/err"; then
    maxpts=$(awk -F'points="' '/<polyline/ { n = split($2, P, " ") - 1; if (n > m) m = n } END { print m + 0 }' "$TMP/long/angles.svg")
    nfig=$(grep -c 'class="frame"' "$TMP/long/strobe.svg")
    if grep -q '^long.csv: 1000 steps' "$TMP/out" && [ "$maxpts" -le 4000 ] && [ "$nfig" -le 600 ]; then
        ok "1000 steps, $rows rows in 64 MB: $maxpts points max per polyline, $nfig strobe figures"
    else fail "long log: $(head -n 1 "$TMP/out"), $maxpts points, $nfig figures"; fi
else fail "long log under 64 MB: $(cat "$TMP/err")"; fi

[ $fails -eq 0 ] && echo "check_plot: all passed" || echo "check_plot: $fails failed"
[ $fails -eq 0 ]
