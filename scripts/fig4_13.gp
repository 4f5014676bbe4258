# Thesis Fig 4.13: the sphere's translational momentum and displacement along Y (the vertical) in
# the Fig 4.12 run, for the two models where the shell can leave the floor.  Called by
# scripts/figures.sh:
#   gnuplot -c scripts/fig4_13.gp TERM OUT.png ARM.csv TUBES.csv
# Panels: (a) the shell centre's height y (m); (b) its vertical momentum py = Ms vy (kg m/s);
# (c) not in the thesis: the floor's normal force fn (N, tube model) against the weight.
term = ARG1; out = ARG2; arm = ARG3; tub = ARG4
if (term eq "pngcairo") {
    set terminal pngcairo size 1000,1000 font "sans,10" linewidth 1.2
    set encoding utf8
} else {
    set terminal png size 1000,1000
}
set output out
set datafile separator ","
set datafile columnheaders
set grid lc rgb "#d0d0d0"
set style data lines
set key outside right top vertical box opaque spacing 1.1 width -2
set xlabel "time t (s)"
set lmargin 12; set rmargin 30
set style line 3 lc rgb "#5b9bff" lw 1.6 dt (8,4)
set style line 5 lc rgb "#0b2a66" lw 1.6 dt 1
set style line 7 lc rgb "#808080" lw 1.2 dt (4,4)

set multiplot layout 3,1 title "Fig 4.13: preset adams, torque -25 N m for 10 s: the sphere along the vertical\n(Adams showed it jumping up and down; here the shell stays on the floor)" font ",11"

set title "Fig 4.13 (a) Displacement in Y (the shell centre's height)"
set ylabel "y (m)"
set yrange [0.355:0.365]
plot arm using "t":"y" ls 3 title "arm", tub using "t":"y" ls 5 title "tubes", 0.36 ls 7 title "R"
unset yrange

set title "Fig 4.13 (b) Translational momentum along Y"
set ylabel "Ms vy (kg m/s)"
set yrange [-1:1]
plot arm using "t":"py" ls 3 title "arm", tub using "t":"py" ls 5 title "tubes"
unset yrange

set title "not in the thesis: the floor's normal force on the shell (a jump needs it at 0)"
set ylabel "fn (N)"
plot tub using "t":"fn" ls 5 title "tubes", 588 ls 7 title "weight (Ms + mc) g"

unset multiplot
