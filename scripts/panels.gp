# One thesis figure as three stacked panels, both variants of the analytic model overlaid.
# Called by scripts/figures.sh:
#   gnuplot -c scripts/panels.gp TERM OUT.png CONSISTENT.csv THESIS.csv TITLE TITLE_A TITLE_B NOTE
#   TERM     pngcairo or png (figures.sh picks what this gnuplot has)
#   *.csv    `log` output of the scenario macro: a header line, then t,theta,theta_dot,gamma,...
#   TITLE    the figure's heading (drive, friction); TITLE_A, TITLE_B: the thesis's panel captions;
#   NOTE     a second heading line (the sign convention)
# Panels: (a) displacement theta (sphere) and gamma (core, relative to the shell) = the thesis's
# states x1 and x3; (b) their rates theta_dot and gamma_dot = x2 and x4; (c), not in the thesis,
# the core's angle from the downward vertical phi = theta + gamma (wrapped to (-pi, pi]), which
# shows the swing ("constant amplitude range") or the core going over the top.
# Colours: sphere blue, core red; variant consistent solid, variant thesis dashed.

term = ARG1; out = ARG2; cons = ARG3; thes = ARG4

if (term eq "pngcairo") {
    set terminal pngcairo size 1000,1150 font "sans,10" linewidth 1.2
    set encoding utf8
    TH = "θ"; GA = "γ"; PH = "φ"; TA = "τ"; sPI = "π"
} else {
    # the libgd terminal: no Symbol font, so plain names
    set terminal png size 1000,1150
    TH = "theta"; GA = "gamma"; PH = "phi"; TA = "tau"; sPI = "pi"
}
set output out
set datafile separator ","
set key autotitle columnhead
set datafile columnheaders
set grid lc rgb "#d0d0d0"
set style data lines
set offsets 0, 0, graph 0.05, graph 0.05   # a margin above and below the curves
set key outside right top vertical box opaque spacing 1.1 width -2
set xlabel "time t (s)"
set mxtics 2
set style line 1 lc rgb "#1f4eb4" lw 1.5 dt 1
set style line 2 lc rgb "#c0282d" lw 1.5 dt 1
set style line 3 lc rgb "#5b9bff" lw 1.5 dt (8,4)
set style line 4 lc rgb "#ff7a5c" lw 1.5 dt (8,4)
set lmargin 11; set rmargin 32

wrap(p) = p - 2*pi*floor((p + pi)/(2*pi))
# phi wrapped, with the line broken (an undefined point) where it jumps by 2 pi
prev = 0
wrapped(p) = (w = wrap(p), jump = abs(w - prev) > pi, prev = w, jump ? NaN : w)

set multiplot layout 3,1 title ARG5."\n".ARG8 font ",11"

set title ARG6
set ylabel "displacement (rad)"
plot cons using "t":"theta"     ls 1 title "sphere ".TH.", consistent", \
     cons using "t":"gamma"     ls 2 title "core ".GA.", consistent", \
     thes using "t":"theta"     ls 3 title "sphere ".TH.", thesis", \
     thes using "t":"gamma"     ls 4 title "core ".GA.", thesis"

set title ARG7
set ylabel "velocity (rad/s)"
plot cons using "t":"theta_dot" ls 1 title "sphere d".TH."/dt, consistent", \
     cons using "t":"gamma_dot" ls 2 title "core d".GA."/dt, consistent", \
     thes using "t":"theta_dot" ls 3 title "sphere d".TH."/dt, thesis", \
     thes using "t":"gamma_dot" ls 4 title "core d".GA."/dt, thesis"

set title "not in the thesis: the core's angle from the downward vertical, ".PH." = ".TH." + ".GA
set ylabel PH." (rad, wrapped)"
set yrange [-pi:pi]
set ytics ("-".sPI -pi, "-".sPI."/2" -pi/2, "0" 0, sPI."/2" pi/2, sPI pi)
plot cons using "t":(wrapped(column("phi"))) ls 2 title "core ".PH.", consistent", \
     thes using "t":(wrapped(column("phi"))) ls 4 title "core ".PH.", thesis"

unset multiplot
