# Thesis Fig 4.12 (Adams "direct generic motion"): displacement and velocity of core and sphere,
# preset adams, torque -25 N m for 10 s, in the three models overlaid.  Called by scripts/figures.sh:
#   gnuplot -c scripts/fig4_12.gp TERM OUT.png ANALYTIC.csv ARM.csv TUBES.csv
# Panels: (a) displacement along the floor of the sphere's centre x and the core's centre xc (m);
# (b) the thesis's velocity states, the sphere's rolling rate theta_dot and the core's rate in the
# tube gamma_dot (rad/s); (c) not in the thesis: the core's angle from the downward vertical phi.
# Colours: sphere blue, core red; analytic solid, arm dashed, tubes dotted.
term = ARG1; out = ARG2; an = ARG3; arm = ARG4; tub = ARG5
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
set style line 3 lc rgb "#5b9bff" lw 1.6 dt (8,4)
set style line 4 lc rgb "#ff7a5c" lw 1.6 dt (8,4)
set style line 5 lc rgb "#0b2a66" lw 1.6 dt (2,3)
set style line 6 lc rgb "#7a1014" lw 1.6 dt (2,3)

set multiplot layout 3,1 title "Fig 4.12: preset adams (Ms 45 kg, mc 15 kg), torque -25 N m for 10 s, zeta 0.8\nanalytic model (the calculated dynamics) against the Box2D arm rig (Adams' pendulum) and the free core in the tubes" font ",11"

set title "Fig 4.12 (a) Displacement of core and sphere"
set ylabel "along the floor (m)"
plot an  using "t":"x"  ls 1 title "sphere x, analytic", \
     an  using "t":"xc" ls 2 title "core xc, analytic", \
     arm using "t":"x"  ls 3 title "sphere x, arm", \
     arm using "t":"xc" ls 4 title "core xc, arm", \
     tub using "t":"x"  ls 5 title "sphere x, tubes", \
     tub using "t":"xc" ls 6 title "core xc, tubes"

set title "Fig 4.12 (b) Velocity for both core and sphere"
set ylabel "rate (rad/s)"
plot an  using "t":"theta_dot" ls 1 title "sphere d".TH."/dt, analytic", \
     an  using "t":"gamma_dot" ls 2 title "core d".GA."/dt, analytic", \
     arm using "t":"theta_dot" ls 3 title "sphere d".TH."/dt, arm", \
     arm using "t":"gamma_dot" ls 4 title "core d".GA."/dt, arm", \
     tub using "t":"theta_dot" ls 5 title "sphere d".TH."/dt, tubes", \
     tub using "t":"gamma_dot" ls 6 title "core d".GA."/dt, tubes"

set title "not in the thesis: the core's angle from the downward vertical (< 0: ahead of the contact point)"
set ylabel PH." (rad)"
plot an  using "t":"phi" ls 2 title "core ".PH.", analytic", \
     arm using "t":"phi" ls 4 title "core ".PH.", arm", \
     tub using "t":"phi" ls 6 title "core ".PH.", tubes"

unset multiplot
