# Thesis Fig 4.5: the pulse input tau(t) of the Fig 4.4 run (both variants get the same drive).
#   gnuplot -c scripts/fig4_5.gp TERM OUT.png FIG4_4_CONSISTENT.csv
term = ARG1; out = ARG2; csv = ARG3
if (term eq "pngcairo") {
    set terminal pngcairo size 800,380 font "sans,10" linewidth 1.2
    set encoding utf8
    TH = "θ"; GA = "γ"; PH = "φ"; TA = "τ"; sPI = "π"
} else {
    # the libgd terminal: no Symbol font, so plain names
    set terminal png size 800,380
    TH = "theta"; GA = "gamma"; PH = "phi"; TA = "tau"; sPI = "pi"
}
set output out
set datafile separator ","
set key autotitle columnhead
set datafile columnheaders
set style data lines
set grid lc rgb "#d0d0d0"
set title "Fig 4.5 Pulse input to system (".TA."): 1 N m for 1 s, as in the Fig 4.4 run"
set xlabel "time t (s)"
set ylabel "drive torque ".TA." (N m)"
set yrange [-0.1:1.2]
set xrange [-0.25:3]
# A row at t holds the torque of the step that ended at t: fsteps draws it over (t_prev, t].
plot csv using "t":"tau" with fsteps lc rgb "#1f4eb4" lw 2 title TA
