#!/bin/sh
# Draws the thesis's ch. 4.1 figures (Figs 4.4-4.8) and the ch. 4.2.1 Adams figures (Figs 4.12,
# 4.13) from the scenario macros, as PNG.
#
#   scripts/figures.sh BIN OUTDIR        (make figures: scripts/figures.sh build/rollroller build/figures)
#
# For each scenario scripts/fig4_*.rr it runs the macro headless with a `log` line added after each
# top-level `set variant V` line, so each variant goes to its own CSV, OUTDIR/FIG_V.csv (a header,
# then a row every 5 ms).  The macro's own `expect` lines still run: a figure whose scenario fails
# is not drawn (its messages give stdin line numbers: one more per `log` line added above).  The
# macro's echo output goes to OUTDIR/FIG.txt.  gnuplot then draws:
#   fig4_4.png   (a) displacement, (b) velocity of sphere and core, 1 N m for 1 s, zeta = 0
#   fig4_5.png   the pulse input tau(t)
#   fig4_6a.png  as fig4_4, 2 N m        fig4_6b.png  as fig4_4, 6 N m
#   fig4_6.png   the thesis's Fig 4.6 layout: (a) velocity at 2 N m, (b) velocity at 6 N m
#   fig4_8.png   as fig4_4, 1 N m for 1 s, zeta = 0.8
# Both variants of the analytic model are overlaid (consistent solid, thesis dashed).  Displacement
# is the thesis's state x1 = theta (sphere) and x3 = gamma (core, relative to the shell), velocity
# x2 = theta_dot and x4 = gamma_dot, all in rad and rad/s; a third panel adds the core's angle from
# the vertical, phi = theta + gamma.
# The Adams scenarios run in the three models instead: their macros get a `log` line after each
# top-level `model M` line, so each model goes to OUTDIR/FIG_M.csv:
#   fig4_12.png  (a) displacement, (b) velocity of sphere and core, preset adams, -25 N m for 10 s;
#                analytic solid, arm dashed, tubes dotted
#   fig4_13.png  (a) height y and (b) vertical momentum Ms vy of the sphere in that run (arm, tubes)
# The ch. 4.2.2 gait scenarios get a `log` line after the first top-level `gait NAME` line of each
# gait, so each gait goes to OUTDIR/FIG_NAME.csv, and a `log off` before each top-level `reset`:
#   fig4_18.png  (a) locomotion, (b) speed of core and sphere with the algorithm (gait forward)
#   fig4_19.png  (a) core, (b) sphere displacement, rectified (forward) against normal (circulate)
#   fig4_20.png  (a) Y displacement, (b) Y momentum of the sphere in the runs of Fig 4.19
# The Adams turn (ch. 4.2.3) runs twice in the tube model with the 3D turning model, closed loop and
# open loop: its macro gets a `log` line after each `# figure-log RUN` line, OUTDIR/fig4_21_RUN.csv:
#   fig4_21.png  the floor path X vs Y, and heading and turner core offset against time
#   fig4_22.png  a 3D view of the path: X, Y and t, coloured by the lean
# Angular locomotion (ch. 2.2.3) runs three times (scripts/angular.rr), `# figure-log RUN` lines:
#   fig2_6.png   heading, the turner core's position and the floor path against time
# The sweep of README "Sweeps" (scripts/sweep.sh over scripts/sweep_jump.rr, every core):
#   sweep_jump.png  the jump's rise against the push, one line per core mass (sweep_jump.csv)
set -eu

die() { echo "figures.sh: $*" >&2; exit 1; }

[ $# -eq 2 ] || die "usage: scripts/figures.sh BIN OUTDIR   (e.g. build/rollroller build/figures)"
bin=$1; out=$2
here=$(dirname "$0")
[ -x "$bin" ] || die "'$bin' is not an executable: build it first (make)"
command -v gnuplot >/dev/null 2>&1 ||
    die "gnuplot not found: install it (Debian: apt-get install gnuplot-nox, or run scripts/deps.sh)"
# The path goes into a macro line: no blanks, no '#' (a comment), no braces.
case $out in
    *[[:space:]#\{\}]*) die "OUTDIR '$out' must not contain blanks, '#' or braces" ;;
esac
mkdir -p "$out" || die "cannot create '$out'"

# pngcairo where this gnuplot has it (gnuplot-nox does), else the libgd png terminal.
if gnuplot -e 'set terminal pngcairo' >/dev/null 2>&1; then term=pngcairo
elif gnuplot -e 'set terminal png' >/dev/null 2>&1; then term=png
else die "this gnuplot has neither the pngcairo nor the png terminal"; fi

gp() { gnuplot -c "$@" || die "gnuplot failed on $1 (drawing $3)"; echo "$3"; }

# figure_log_runs MACRO FIG EVERY RUN...: runs scripts/MACRO headless with a `log` line after each
# `# figure-log RUN` line, so each run goes to OUTDIR/FIG_RUN.csv (a row every EVERY s), its echo
# output to OUTDIR/FIG.txt; checks that every RUN's CSV was written.
figure_log_runs() {
    local macro=$here/$1 fig=$2 every=$3 run
    shift 3
    [ -r "$macro" ] || die "missing $macro"
    for run in "$@"; do rm -f "$out/${fig}_$run.csv"; done
    awk -v out="$out" -v fig="$fig" -v every="$every" '
        { print }
        $1 == "#" && $2 == "figure-log" { print "log " out "/" fig "_" $3 ".csv every " every }
    ' "$macro" | "$bin" --headless - >"$out/$fig.txt" ||
        { cat "$out/$fig.txt"; die "the scenario $macro failed (its messages are above); not drawing $fig"; }
    for run in "$@"; do
        [ -s "$out/${fig}_$run.csv" ] || die "$macro wrote no $out/${fig}_$run.csv"
        echo "$out/${fig}_$run.csv"
    done
    echo "$out/$fig.txt"
}

for fig in fig4_4 fig4_6a fig4_6b fig4_8; do
    macro=$here/$fig.rr
    [ -r "$macro" ] || die "missing $macro"
    rm -f "$out/${fig}_consistent.csv" "$out/${fig}_thesis.csv"
    awk -v out="$out" -v fig="$fig" '
        { print }
        $1 == "set" && $2 == "variant" && /^set/ { print "log " out "/" fig "_" $3 ".csv every 0.005" }
    ' "$macro" | "$bin" --headless - >"$out/$fig.txt" ||
        { cat "$out/$fig.txt"; die "the scenario $macro failed (its messages are above); not drawing $fig"; }
    for v in consistent thesis; do
        [ -s "$out/${fig}_$v.csv" ] || die "$macro wrote no $out/${fig}_$v.csv"
        echo "$out/${fig}_$v.csv"
    done
    echo "$out/$fig.txt"
done

# Fig 4.8: when the sphere's speed last exceeds 0.01 rad/s.
for v in consistent thesis; do
    awk -F, -v v="$v" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
        { s = $c["theta_dot"]; if (s > 0.01 || s < -0.01) last = $c["t"] }
        END { printf "fig4_8 %s: |theta_dot| < 0.01 rad/s from t = %.3f s\n", v, last + 0.005 }' \
        "$out/fig4_8_$v.csv" >>"$out/fig4_8.txt"
done

# Greek where the terminal has the glyphs (the libgd png terminal gets plain names).
if [ "$term" = pngcairo ]; then tau="τ"; zeta="ζ"; dth="dθ/dt"; else tau=tau; zeta=zeta; dth="dtheta/dt"; fi
sign="sign: a positive $tau rolls the ball to -x, so $dth < 0 (the thesis calls the sphere's speed positive)"
gp "$here/panels.gp" "$term" "$out/fig4_4.png" "$out/fig4_4_consistent.csv" "$out/fig4_4_thesis.csv" \
    "Fig 4.4: $tau = 1 N m for 1 s, no friction ($zeta = 0)" \
    "Fig 4.4 (a) Displacement of core and sphere" \
    "Fig 4.4 (b) Velocity for both core and sphere" \
    "$sign"
gp "$here/fig4_5.gp" "$term" "$out/fig4_5.png" "$out/fig4_4_consistent.csv"
gp "$here/panels.gp" "$term" "$out/fig4_6a.png" "$out/fig4_6a_consistent.csv" "$out/fig4_6a_thesis.csv" \
    "Fig 4.6 (a): double pulse, $tau = 2 N m for 1 s, no friction" \
    "displacement of core and sphere (for Fig 4.6 the thesis shows only the velocity)" \
    "Fig 4.6 (a) Velocity response of sphere and core states with double pulse input to system (2$tau)" \
    "$sign"
gp "$here/panels.gp" "$term" "$out/fig4_6b.png" "$out/fig4_6b_consistent.csv" "$out/fig4_6b_thesis.csv" \
    "Fig 4.6 (b): higher pulse, $tau = 6 N m for 1 s, no friction" \
    "displacement of core and sphere (for Fig 4.6 the thesis shows only the velocity)" \
    "Fig 4.6 (b) Velocity response of sphere and core states with higher pulse input to system (6$tau)" \
    "$sign"
gp "$here/fig4_6.gp" "$term" "$out/fig4_6.png" "$out/fig4_6a_consistent.csv" "$out/fig4_6a_thesis.csv" \
    "$out/fig4_6b_consistent.csv" "$out/fig4_6b_thesis.csv"
gp "$here/panels.gp" "$term" "$out/fig4_8.png" "$out/fig4_8_consistent.csv" "$out/fig4_8_thesis.csv" \
    "Fig 4.8: $tau = 1 N m for 1 s, viscous friction $zeta = 0.8" \
    "Fig 4.8 (a) Displacement of core and sphere with friction" \
    "Fig 4.8 (b) Velocity for both core and sphere with friction" \
    "$sign"

# Thesis Figs 4.12 and 4.13 (ch. 4.2.1): the Adams run in the analytic, arm and tube models.
for fig in fig4_12 fig4_13; do
    macro=$here/$fig.rr
    [ -r "$macro" ] || die "missing $macro"
    rm -f "$out/${fig}_analytic.csv" "$out/${fig}_arm.csv" "$out/${fig}_tubes.csv"
    awk -v out="$out" -v fig="$fig" '
        { print }
        $1 == "model" && /^model/ { print "log " out "/" fig "_" $2 ".csv every 0.005" }
    ' "$macro" | "$bin" --headless - >"$out/$fig.txt" ||
        { cat "$out/$fig.txt"; die "the scenario $macro failed (its messages are above); not drawing $fig"; }
    for m in analytic arm tubes; do
        [ -s "$out/${fig}_$m.csv" ] || die "$macro wrote no $out/${fig}_$m.csv"
        echo "$out/${fig}_$m.csv"
    done
    echo "$out/$fig.txt"
done
gp "$here/fig4_12.gp" "$term" "$out/fig4_12.png" "$out/fig4_12_analytic.csv" "$out/fig4_12_arm.csv" \
    "$out/fig4_12_tubes.csv"
gp "$here/fig4_13.gp" "$term" "$out/fig4_13.png" "$out/fig4_13_arm.csv" "$out/fig4_13_tubes.csv"

# Thesis Figs 4.21 and 4.22 (ch. 4.2.3): the turn, closed loop (gait heading 90) and open loop.
figure_log_runs fig4_21.rr fig4_21 0.02 closed open
gp "$here/fig4_21.gp" "$term" "$out/fig4_21.png" "$out/fig4_21_closed.csv" "$out/fig4_21_open.csv"
gp "$here/fig4_22.gp" "$term" "$out/fig4_22.png" "$out/fig4_21_closed.csv" "$out/fig4_21_open.csv"

# Thesis Fig 2.6 (ch. 2.2.3): angular locomotion, three runs (scripts/angular.rr).
figure_log_runs angular.rr fig2_6 0.01 45 m90 15
gp "$here/fig2_6.gp" "$term" "$out/fig2_6.png" "$out/fig2_6_45.csv" "$out/fig2_6_m90.csv" "$out/fig2_6_15.csv"

# Thesis Figs 4.18-4.20 (ch. 4.2.2): the gaits.
for fig in fig4_18 fig4_19 fig4_20; do
    macro=$here/$fig.rr
    [ -r "$macro" ] || die "missing $macro"
    rm -f "$out/${fig}_forward.csv" "$out/${fig}_circulate.csv"
    awk -v out="$out" -v fig="$fig" '
        $1 == "reset" && /^reset/ { print "log off" }
        { print }
        $1 == "gait" && /^gait/ && $2 != "stop" && !seen[$2]++ { print "log " out "/" fig "_" $2 ".csv every 0.005" }
    ' "$macro" | "$bin" --headless - >"$out/$fig.txt" ||
        { cat "$out/$fig.txt"; die "the scenario $macro failed (its messages are above); not drawing $fig"; }
    gaits=forward
    [ "$fig" = fig4_18 ] || gaits="forward circulate"
    for g in $gaits; do
        [ -s "$out/${fig}_$g.csv" ] || die "$macro wrote no $out/${fig}_$g.csv"
        echo "$out/${fig}_$g.csv"
    done
    echo "$out/$fig.txt"
done
gp "$here/fig4_18.gp" "$term" "$out/fig4_18.png" "$out/fig4_18_forward.csv"
gp "$here/fig4_19.gp" "$term" "$out/fig4_19.png" "$out/fig4_19_forward.csv" "$out/fig4_19_circulate.csv"
gp "$here/fig4_20.gp" "$term" "$out/fig4_20.png" "$out/fig4_20_forward.csv" "$out/fig4_20_circulate.csv"

# README "Sweeps": the jump's rise against the push and the core's mass.
"$here/sweep.sh" -b "$bin" -o "$out/sweep_jump.csv" "$here/sweep_jump.rr" \
    p_supply+p_suction=6000:16000:1000 mc=0.5,0.75,1,1.25,1.5 || die "the jump sweep failed"
echo "$out/sweep_jump.csv"
gp "$here/sweep_jump.gp" "$term" "$out/sweep_jump.png" "$out/sweep_jump.csv"
