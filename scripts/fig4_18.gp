# Thesis Fig 4.18 (ch. 4.2.2): (a) locomotion and (b) speed of core and sphere with the algorithm:
# the closed-loop forward gait on the default robot (scripts/fig4_18.rr).  Called by
# scripts/figures.sh:
#   gnuplot -c scripts/fig4_18.gp TERM OUT.png FORWARD.csv
# Panels: (a) displacement along the floor of the sphere's centre x and the core's centre xc (m);
# (b) the sphere's rolling rate theta_dot and the core's rate in the tube gamma_dot (rad/s);
# (c) not in the thesis: the core's angle from the downward vertical phi, and the Table 2.2 mode.
term = ARG1; out = ARG2; fw = ARG3
if (term eq "pngcairo") {
    set terminal pngcairo size 1000,1150 font "sans,10" linewidth 1.2
    set encoding utf8
    TH = "θ"; GA = "γ"; PH = "φ"
} else {
    set terminal png size 1000,1150
    TH = "theta"; GA = "gamma"; PH = "phi"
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
set style line 7 lc rgb "#808080" lw 1.2 dt (4,4)

set multiplot layout 3,1 title "Fig 4.18: the closed-loop forward gait (Table 2.2 on the sensors), default robot, supply 6 kPa\n(gait forward from rest at t = 0; the ripple and bounce are measured over 6-11 s)" font ",11"

set title "Fig 4.18 (a) Locomotion of RollRoller with the algorithm"
set ylabel "along the floor (m)"
plot fw using "t":"x"  ls 1 title "sphere x", \
     fw using "t":"xc" ls 2 title "core xc"

set title "Fig 4.18 (b) Speed of RollRoller with the algorithm"
set ylabel "rate (rad/s)"
plot fw using "t":"theta_dot" ls 1 title "sphere d".TH."/dt", \
     fw using "t":"gamma_dot" ls 2 title "core d".GA."/dt (in the tube)"

set title "not in the thesis: the core held ahead of the contact point (".PH." < 0), and the mode"
set ylabel PH." (rad)"
set y2label "Table 2.2 mode (1 a, 2 b, 3 c, 5 e)"
set y2range [0:6]; set y2tics 1; set ytics nomirror
plot fw using "t":"phi" ls 2 title "core ".PH, \
     fw using "t":"mode" axes x1y2 ls 7 title "mode"

unset multiplot
