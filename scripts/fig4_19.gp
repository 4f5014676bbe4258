# Thesis Fig 4.19 (ch. 4.2.2): (a) core locomotion and (b) sphere displacement, the rectified
# algorithm (closed-loop forward, trimmed to the same mean speed) against the normal method
# (`circulate`: the core circles the ring), p_supply = p_suction = 8 kPa (scripts/fig4_19.rr).
# Called by scripts/figures.sh:
#   gnuplot -c scripts/fig4_19.gp TERM OUT.png FORWARD.csv CIRCULATE.csv
# Panels: (a) the core's centre along the floor xc (m); (b) the sphere's centre x (m); (c) not in
# the thesis: the sphere's rolling rate theta_dot (rad/s), whose ripple the claim compares.
term = ARG1; out = ARG2; fw = ARG3; ci = ARG4
if (term eq "pngcairo") {
    set terminal pngcairo size 1000,1150 font "sans,10" linewidth 1.2
    set encoding utf8
    TH = "θ"
} else {
    set terminal png size 1000,1150
    TH = "theta"
}
set output out
set datafile separator ","
set datafile columnheaders
set grid lc rgb "#d0d0d0"
set style data lines
set key outside right top vertical box opaque spacing 1.1 width -2
set xlabel "time t (s)"
set lmargin 11; set rmargin 34
set style line 1 lc rgb "#1f4eb4" lw 1.6 dt 1
set style line 2 lc rgb "#c0282d" lw 1.6 dt 1
set style line 3 lc rgb "#5b9bff" lw 1.6 dt (8,4)
set style line 4 lc rgb "#ff7a5c" lw 1.6 dt (8,4)

set multiplot layout 3,1 title "Fig 4.19: rectified (gait forward speed 0.693) against the normal method (gait circulate)\nsupply and suction 8 kPa, default robot; both 0.69-0.70 rad/s on average over 6-11 s" font ",11"

set title "Fig 4.19 (a) Core locomotion comparison"
set ylabel "core xc (m)"
plot fw using "t":"xc" ls 2 title "core, rectified (forward)", \
     ci using "t":"xc" ls 4 title "core, normal (circulate)"

set title "Fig 4.19 (b) Sphere displacement comparison"
set ylabel "sphere x (m)"
plot fw using "t":"x" ls 1 title "sphere, rectified (forward)", \
     ci using "t":"x" ls 3 title "sphere, normal (circulate)"

set title "not in the thesis: the sphere's speed (ripple std/mean over 6-11 s: forward 0.074, circulate 1.33)"
set ylabel "d".TH."/dt (rad/s)"
plot fw using "t":"theta_dot" ls 1 title "rectified (forward)", \
     ci using "t":"theta_dot" ls 3 title "normal (circulate)"

unset multiplot
