# Thesis Fig 4.6 as the thesis lays it out: (a) velocity after a 2 N m pulse, (b) after 6 N m.
#   gnuplot -c scripts/fig4_6.gp TERM OUT.png A_CONSISTENT.csv A_THESIS.csv B_CONSISTENT.csv B_THESIS.csv
# Sphere theta_dot blue, core gamma_dot (relative to the shell) red; consistent solid, thesis dashed.
term = ARG1; out = ARG2
if (term eq "pngcairo") {
    set terminal pngcairo size 1000,800 font "sans,10" linewidth 1.2
    set encoding utf8
    TH = "θ"; GA = "γ"; PH = "φ"; TA = "τ"; sPI = "π"
} else {
    # the libgd terminal: no Symbol font, so plain names
    set terminal png size 1000,800
    TH = "theta"; GA = "gamma"; PH = "phi"; TA = "tau"; sPI = "pi"
}
set output out
set datafile separator ","
set key autotitle columnhead
set datafile columnheaders
set style data lines
set offsets 0, 0, graph 0.05, graph 0.05   # a margin above and below the curves
set grid lc rgb "#d0d0d0"
set key outside right top vertical box opaque spacing 1.1 width -2
set lmargin 11; set rmargin 32
set xlabel "time t (s)"
set ylabel "velocity (rad/s)"
set style line 1 lc rgb "#1f4eb4" lw 1.5 dt 1
set style line 2 lc rgb "#c0282d" lw 1.5 dt 1
set style line 3 lc rgb "#5b9bff" lw 1.5 dt (8,4)
set style line 4 lc rgb "#ff7a5c" lw 1.5 dt (8,4)

set multiplot layout 2,1 title "Fig 4.6 (analytic model, no friction; a positive ".TA." rolls the ball to -x, so the sphere's speed is negative)" font ",11"
do for [k = 0:1] {
    c = ARGV[3 + 2*k]; t = ARGV[4 + 2*k]
    if (k == 0) {
        set title "Fig 4.6 (a) Velocity response of sphere and core states with double pulse input to system (2".TA." = 2 N m for 1 s)"
    } else {
        set title "Fig 4.6 (b) Velocity response of sphere and core states with higher pulse input to system (6".TA." = 6 N m for 1 s)"
    }
    plot c using "t":"theta_dot" ls 1 title "sphere d".TH."/dt, consistent", \
         c using "t":"gamma_dot" ls 2 title "core d".GA."/dt, consistent", \
         t using "t":"theta_dot" ls 3 title "sphere d".TH."/dt, thesis", \
         t using "t":"gamma_dot" ls 4 title "core d".GA."/dt, thesis"
}
unset multiplot
