#!/bin/sh
# check_model_cli.sh - biped-model against values computed here (awk, from the point-mass geometry), errors, --help
set -u
BUILD=${BUILD:-build}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
ok() { echo "ok: $*"; }

# Point-mass geometry of docs/model.md "Conventions", written out in awk: stance leg m at (r/2)(s1,c1),
# hip MH at r(s1,c1), torso MT at hip + l(s3,c3), swing leg m at hip - (r/2)(s2,c2).
# Velocities differentiated by hand. H about (px, pz) = sum m [(z-pz) vx - (x-px) vz].
AWK_MODEL='
function setp() { r=1; l=0.5; m=5; MH=15; MT=10; g=9.81 }
function masses(q1,q2,q3,d1,d2,d3) {
  hx=r*sin(q1); hz=r*cos(q1); hvx=r*cos(q1)*d1; hvz=-r*sin(q1)*d1
  M[1]=m;  X[1]=hx/2; Z[1]=hz/2; VX[1]=hvx/2; VZ[1]=hvz/2
  M[2]=MH; X[2]=hx;   Z[2]=hz;   VX[2]=hvx;   VZ[2]=hvz
  M[3]=MT; X[3]=hx+l*sin(q3); Z[3]=hz+l*cos(q3); VX[3]=hvx+l*cos(q3)*d3; VZ[3]=hvz-l*sin(q3)*d3
  M[4]=m;  X[4]=hx-r/2*sin(q2); Z[4]=hz-r/2*cos(q2); VX[4]=hvx-r/2*cos(q2)*d2; VZ[4]=hvz+r/2*sin(q2)*d2
}
function kin(  i,t) { t=0; for (i=1;i<=4;i++) t+=0.5*M[i]*(VX[i]^2+VZ[i]^2); return t }
function pot(  i,v) { v=0; for (i=1;i<=4;i++) v+=M[i]*g*Z[i]; return v }
function angmom(px,pz,  i,h) { h=0; for (i=1;i<=4;i++) h+=M[i]*((Z[i]-pz)*VX[i]-(X[i]-px)*VZ[i]); return h }
function abs(x) { return x < 0 ? -x : x }
'

for BIN in "$BUILD/host/biped-model" "$BUILD/asan/biped-model"; do
  [ -x "$BIN" ] || { [ "$BIN" = "$BUILD/host/biped-model" ] && { echo "no $BIN"; exit 1; }; continue; }
  tag=$(basename "$(dirname "$BIN")")

  # --- help -----------------------------------------------------------------------
  if "$BIN" --help >"$TMP/out" 2>"$TMP/err" && grep -q '^usage: biped-model' "$TMP/out" && grep -q 'impact' "$TMP/out"; then
    ok "$tag --help"; else fail "$tag --help"; fi

  # --- energy against the point masses (awk) -----------------------------------
  cat >"$TMP/states" <<'S'
# q1 q2 q3 dq1 dq2 dq3
0 0 0 0 0 0
0 0 0 1 0 0
0.3927 -0.3927 0.49647 1.5499 -2.03162 -0.43151
-0.5 1.2 2.5 -3 2 1
S
  "$BIN" energy <"$TMP/states" >"$TMP/out" 2>"$TMP/err" || fail "$tag energy exit status $?"
  grep -v '^#' "$TMP/states" | paste -d' ' - "$TMP/out" | awk "$AWK_MODEL"'
    BEGIN { setp(); bad=0 }
    { masses($1,$2,$3,$4,$5,$6); t=kin(); v=pot()
      # tolerance 1e-9 J: the same quantities summed in another order (|E| < 400 J)
      if (abs($7-t) > 1e-9 || abs($8-v) > 1e-9 || abs($9-t-v) > 1e-9) { print "energy line " NR ": got " $7, $8, $9 " want " t, v, t+v; bad=1 } }
    END { if (NR != 4) { print "energy: " NR " output lines, want 4"; bad=1 }; exit bad }' \
    && ok "$tag energy = point-mass T, V (4 states)" || fail "$tag energy vs awk"
  # at rest at q = 0: V = g ((3/2 m + MH + MT) r - m r/2 + MT l) = 9.81 * 35 = 343.35 J exactly by hand
  v0=$(echo "0 0 0 0 0 0" | "$BIN" energy | awk '{ print $2 }')
  awk -v v="$v0" 'BEGIN { exit !(v - 343.35 < 1e-9 && 343.35 - v < 1e-9) }' && ok "$tag V(0) = 343.35 J" || fail "$tag V(0) = $v0, want 343.35"
  # --params changes it: g=9.8, l=1 -> 9.8 * (32.5 - 2.5 + 10) = 392
  v1=$(echo "0 0 0 0 0 0" | "$BIN" energy --params g=9.8,l=1 | awk '{ print $2 }')
  awk -v v="$v1" 'BEGIN { exit !(v - 392 < 1e-9 && 392 - v < 1e-9) }' && ok "$tag --params g=9.8,l=1: V(0) = 392 J" || fail "$tag --params: V(0) = $v1, want 392"

  # --- impact: q+ = R q-, angular momentum about the landing foot, energy drop --------
  cat >"$TMP/pre" <<'S'
0.39269908169872414 -0.39269908169872414 0.49647 1.5499 -2.03162 -0.43151
0.3 -0.3 0.1 1.2 -1.5 0.2
0.5 -0.5 -0.2 0.7 -2.5 -1
S
  "$BIN" impact <"$TMP/pre" >"$TMP/out" 2>"$TMP/err" || fail "$tag impact exit status $?"
  paste -d' ' "$TMP/pre" "$TMP/out" | awk "$AWK_MODEL"'
    BEGIN { setp(); bad=0 }
    { # q+ = R q- exactly (the same doubles printed with %.17g)
      if ($7 != $2 || $8 != $1 || $9 != $3) { print "impact line " NR ": q+ is not R q-"; bad=1 }
      masses($1,$2,$3,$4,$5,$6); fx=r*(sin($1)-sin($2)); fz=r*(cos($1)-cos($2))
      hm=angmom(fx,fz); tm=kin()
      masses($7,$8,$9,$10,$11,$12); hp=angmom(0,0); tp=kin()
      # 1e-9: the awk sums and the C sums round differently (|H| < 100)
      if (abs(hp-hm) > 1e-9) { print "impact line " NR ": H " hm " -> " hp; bad=1 }
      if (tp > tm + 1e-9) { print "impact line " NR ": T rose " tm " -> " tp; bad=1 }
      if ($14 <= 0) { print "impact line " NR ": Fz = " $14 " <= 0"; bad=1 } }
    END { if (NR != 3) { print "impact: " NR " output lines, want 3"; bad=1 }; exit bad }' \
    && ok "$tag impact: q+ = R q-, H about the landing foot conserved, T drops, Fz > 0" || fail "$tag impact vs awk"

  # --- qddot: residual of eq (1) with D, C dq, G, B written from the paper in awk ------
  cat >"$TMP/dyn" <<'S'
0 0 0 0 0 0 0 0
0.3 -0.3 0.1 1 -1 0.5 10 -20
-1 2 0.5 3 -2 1 -40 30
S
  "$BIN" qddot <"$TMP/dyn" >"$TMP/out" 2>"$TMP/err" || fail "$tag qddot exit status $?"
  paste -d' ' "$TMP/dyn" "$TMP/out" | awk "$AWK_MODEL"'
    BEGIN { setp(); bad=0 }
    { q1=$1; q2=$2; q3=$3; d1=$4; d2=$5; d3=$6; u1=$7; u2=$8; a1=$9; a2=$10; a3=$11
      D11=(1.25*m+MH+MT)*r*r; D12=-0.5*m*r*r*cos(q1-q2); D13=MT*r*l*cos(q1-q3); D22=0.25*m*r*r; D33=MT*l*l
      k12=0.5*m*r*r*sin(q1-q2); k13=MT*r*l*sin(q1-q3)
      G1=-0.5*g*(2*MH+3*m+2*MT)*r*sin(q1); G2=0.5*g*m*r*sin(q2); G3=-g*MT*l*sin(q3)
      e1=D11*a1+D12*a2+D13*a3 - k12*d2*d2 + k13*d3*d3 + G1 + u1
      e2=D12*a1+D22*a2 + k12*d1*d1 + G2 + u2
      e3=D13*a1+D33*a3 - k13*d1*d1 + G3 - u1 - u2
      # 1e-9 N m on terms of at most ~300 N m
      if (abs(e1) > 1e-9 || abs(e2) > 1e-9 || abs(e3) > 1e-9) { print "qddot line " NR ": residual " e1, e2, e3; bad=1 }
      if (NR == 1 && (a1 != 0 || a2 != 0 || a3 != 0)) { print "qddot at rest upright not 0"; bad=1 } }
    END { if (NR != 3) { print "qddot: " NR " output lines, want 3"; bad=1 }; exit bad }' \
    && ok "$tag qddot satisfies eq (1) (awk residual)" || fail "$tag qddot residual"

  # --- qddot --fixed agrees with double to 1e-5 rad/s^2 (Q8.23 LSB 1.2e-7, inputs rounded
  # to Q2.29/Q5.26/Q9.22) ------------------------------------------------------------
  cat >"$TMP/fx" <<'S'
0.3927 -0.3927 0.49647 1.5499 -2.03162 -0.43151 -30 10
0.1 0.05 0.3 0.9 -1.2 0.1 -20 -5
-0.3 0.3 0.2 1.1 0.8 -0.3 -10 15
0 0 0 0 0 0 0 0
S
  if "$BIN" qddot --fixed <"$TMP/fx" >"$TMP/fxout" 2>"$TMP/fxerr"; then
    "$BIN" qddot <"$TMP/fx" >"$TMP/dbl"
    paste -d' ' "$TMP/dbl" "$TMP/fxout" | awk 'function abs(x) { return x < 0 ? -x : x }
      { for (i = 1; i <= 3; i++) if (abs($i - $(i+3)) > 1e-5) { print "line " NR " ddq" i ": " $i " vs " $(i+3); bad=1 } }
      END { if (NR != 4) bad=1; exit bad }' && ok "$tag qddot --fixed = qddot within 1e-5" || fail "$tag qddot --fixed differs"
    "$BIN" qddot --fixed --params g=9.8,l=0.6,MT=8 <"$TMP/fx" >"$TMP/fxout" && "$BIN" qddot --params g=9.8,l=0.6,MT=8 <"$TMP/fx" >"$TMP/dbl"
    paste -d' ' "$TMP/dbl" "$TMP/fxout" | awk 'function abs(x) { return x < 0 ? -x : x }
      { for (i = 1; i <= 3; i++) if (abs($i - $(i+3)) > 1e-5) { print "line " NR " ddq" i ": " $i " vs " $(i+3); bad=1 } }
      END { if (NR != 4) bad=1; exit bad }' && ok "$tag qddot --fixed --params = qddot --params within 1e-5" || fail "$tag qddot --fixed --params differs"
  else
    fail "$tag qddot --fixed: $(head -n 2 "$TMP/fxerr")"
  fi

  # --- malformed lines: stderr names the line, good lines still print, exit 2 ----------
  printf '%s\n' '0 0 0 0 0 0' '# comment' '' '1 2 3 4 5' '1 2 3 4 5 6 7' '0.1 x 0 0 0 0' \
    '0.1 0 0 0 0 nan' '0.1 0 0 0 0 1e999' '0.1 0 0 0 0 1.5junk' '0.1,0 0 0 0 0' '  0.2 0 0 0 0 0  ' >"$TMP/bad"
  "$BIN" energy <"$TMP/bad" >"$TMP/out" 2>"$TMP/err"; rc=$?
  [ $rc -eq 2 ] && ok "$tag malformed input: exit 2" || fail "$tag malformed input: exit $rc, want 2"
  [ "$(wc -l <"$TMP/out")" -eq 2 ] && ok "$tag malformed input: the 2 good lines still print" || fail "$tag malformed: $(wc -l <"$TMP/out") output lines, want 2"
  for n in 4 5 6 7 8 9 10; do
    grep -q "line $n:" "$TMP/err" || fail "$tag malformed input: no message for line $n"
  done
  grep -q 'line 4: expected 6 numbers, got 5' "$TMP/err" && grep -q 'line 6: field 2 "x" is not a number' "$TMP/err" \
    && grep -q 'line 7: field 6 "nan" is not finite' "$TMP/err" && grep -q 'line 9: field 6 "1.5junk" is not a number' "$TMP/err" \
    && ok "$tag malformed input: messages say what was wrong" || { fail "$tag malformed messages"; cat "$TMP/err"; }
  [ "$(wc -l <"$TMP/err")" -eq 7 ] || fail "$tag malformed: $(wc -l <"$TMP/err") messages, want 7"
  # a line longer than the buffer, then a good line
  { awk 'BEGIN { for (i = 0; i < 3000; i++) printf "0 "; print "" }'; echo "0 0 0 0 0 0"; } | "$BIN" energy >"$TMP/out" 2>"$TMP/err"; rc=$?
  [ $rc -eq 2 ] && grep -q 'line 1: line longer' "$TMP/err" && [ "$(wc -l <"$TMP/out")" -eq 1 ] \
    && ok "$tag over-long line reported, next line still processed" || fail "$tag over-long line (exit $rc)"
  # a finite input outside the model's input range is named with the range (its result would overflow)
  echo "0 0 0 1e200 0 0" | "$BIN" energy >"$TMP/out" 2>"$TMP/err"; rc=$?
  [ $rc -eq 2 ] && grep -q 'line 1: dq1 = 1e+200 outside \[-1000, 1000\] rad/s' "$TMP/err" && [ ! -s "$TMP/out" ] \
    && ok "$tag out-of-range rate reported with its range" || fail "$tag out-of-range rate (exit $rc): $(cat "$TMP/err")"
  # 1e308 into the impact map: out of range, not "singular"
  echo "0.2 -0.2 0.1 1e308 0 0" | "$BIN" impact >"$TMP/out" 2>"$TMP/err"; rc=$?
  [ $rc -eq 2 ] && grep -q 'line 1: dq1 = 1e+308 outside \[-1000, 1000\] rad/s' "$TMP/err" && ! grep -q singular "$TMP/err" \
    && ok "$tag impact 1e308: out of range" || fail "$tag impact 1e308 (exit $rc): $(cat "$TMP/err")"
  printf '1e4 0 0 0 0 0 0 0\n0 0 0 0 0 0 0 2e6\n' | "$BIN" qddot >"$TMP/out" 2>"$TMP/err"; rc=$?
  [ $rc -eq 2 ] && grep -q 'line 1: q1 = 10000 outside \[-1000, 1000\] rad' "$TMP/err" \
    && grep -q 'line 2: u2 = 2e+06 outside \[-1e+06, 1e+06\] N m' "$TMP/err" \
    && ok "$tag qddot: angle and torque ranges named" || fail "$tag qddot ranges (exit $rc): $(cat "$TMP/err")"
  # hex by accident (strtod's 0x) and control bytes: refused, and escaped in the message
  printf '0x10 0 0 0 0 0\n0 0 \001\033[2J 0 0 0\n' | "$BIN" energy >"$TMP/out" 2>"$TMP/err"; rc=$?
  [ $rc -eq 2 ] && grep -q 'line 1: field 1 "0x10" is not a number' "$TMP/err" \
    && grep -q 'line 2: field 3 "\\x01\\x1b\[2J" is not a number' "$TMP/err" && ! grep -q "$(printf '\033')" "$TMP/err" \
    && ok "$tag hex refused, control bytes escaped" || fail "$tag hex / control bytes (exit $rc): $(cat -v "$TMP/err")"
  # an input without a newline (/dev/zero) ends with an error instead of being read forever
  head -c 3000000 /dev/zero | "$BIN" energy >"$TMP/out" 2>"$TMP/err"; rc=$?
  [ $rc -eq 2 ] && grep -q 'stdin: line 1: no end of line in 1048576 bytes' "$TMP/err" \
    && ok "$tag endless line abandoned" || fail "$tag endless line (exit $rc): $(cat "$TMP/err")"

  # --- argument errors: exit 2 with a message naming the problem ---------------------
  check_arg_err() { # $1 expected stderr text, then the arguments
    want=$1; shift
    echo "0 0 0 0 0 0" | "$BIN" "$@" >"$TMP/out" 2>"$TMP/err"; rc=$?
    if [ $rc -eq 2 ] && grep -q -- "$want" "$TMP/err" && [ ! -s "$TMP/out" ]; then ok "$tag $* -> \"$want\"";
    else fail "$tag '$*': exit $rc, stderr: $(cat "$TMP/err")"; fi
  }
  check_arg_err 'unknown parameter "x"' energy --params x=1
  check_arg_err 'value of m "abc" is not a finite number' energy --params m=abc
  check_arg_err 'value of r "inf" is not a finite number' energy --params r=inf
  check_arg_err 'value of r "0x1" is not a finite number' energy --params r=0x1
  check_arg_err 'value of g " 9.81" is not a finite number' energy --params 'g= 9.81'
  check_arg_err 'unknown mode "\\x1b\[2J"' "$(printf '\033[2J')"
  check_arg_err 'm (leg mass) must be finite and > 0' energy --params m=-5
  check_arg_err 'g must be finite and > 0' energy --params=g=0
  check_arg_err 'is not NAME=VALUE' energy --params r
  check_arg_err 'empty item' energy --params r=1,,l=2
  check_arg_err '--params needs a list' energy --params
  check_arg_err 'unknown mode "walk"' walk
  check_arg_err 'no mode given'
  check_arg_err 'unknown option "--bogus"' energy --bogus
  check_arg_err '--fixed applies to qddot only' energy --fixed
  check_arg_err 'one mode only' energy impact
  check_arg_err 'not representable in the fixed-point formats' qddot --fixed --params m=100
  # a state outside the fixed-point range is a per-line error, the others still print
  printf '0 0 0 0 0 0 0 0\n0 0 0 40 0 0 0 0\n0 0 0 0 0 0 0 0\n' | "$BIN" qddot --fixed >"$TMP/out" 2>"$TMP/err"; rc=$?
  [ $rc -eq 2 ] && grep -q 'line 2: dq1 = 40 outside the fixed-point range of Q5.26' "$TMP/err" && [ "$(wc -l <"$TMP/out")" -eq 2 ] \
    && ok "$tag qddot --fixed: out-of-range state reported by line" || fail "$tag qddot --fixed out-of-range (exit $rc)"
done

[ $fails -eq 0 ] && { echo "check_model_cli: all passed"; exit 0; }
echo "check_model_cli: $fails failed"; exit 1
