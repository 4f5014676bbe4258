# Thesis Fig 4.20 (ch. 4.2.2): (a) Y axis displacement and (b) translational momentum along Y of
# the sphere, rectified against the normal method, in the runs of Fig 4.19 (scripts/fig4_20.rr).
# Called by scripts/figures.sh:
#   gnuplot -c scripts/fig4_20.gp TERM OUT.png FORWARD.csv CIRCULATE.csv
# Panels: (a) the shell's lowest point above the floor, y - R (mm); (b) py = Ms vy (kg m/s);
# (c) not in the thesis: the floor's normal force fn (N) against the weight (Ms + mc) g.
term = ARG1; out = ARG2; fw = ARG3; ci = ARG4
if (term eq "pngcairo") {
    set terminal pngcairo size 1000,1150 font "sans,10" linewidth 1.2
    set encoding utf8
} else {
    set terminal png size 1000,1150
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
set style line 3 lc rgb "#ff7a5c" lw 1.4 dt 1
set style line 7 lc rgb "#808080" lw 1.2 dt (4,4)
R = 0.36

set multiplot layout 3,1 title "Fig 4.20: rectified (gait forward speed 0.693) against the normal method (gait circulate)\nsupply and suction 8 kPa, default robot" font ",11"

set title "Fig 4.20 (a) Y axis displacement (the shell's lowest point above the floor; circulate's steps: brief losses of\ncontact (fn = 0, py > 0) after which the shell re-seats at another depth within Box2D's contact slop)"
set ylabel "y - R (mm)"
plot ci using "t":(1e3 * (column("y") - R)) ls 3 title "normal (circulate)", \
     fw using "t":(1e3 * (column("y") - R)) ls 1 title "rectified (forward)"

set title "Fig 4.20 (b) Translational momentum along Y"
set ylabel "py = Ms vy (kg m/s)"
plot ci using "t":"py" ls 3 title "normal (circulate)", \
     fw using "t":"py" ls 1 title "rectified (forward)"

set title "not in the thesis: the floor's normal force (0: the shell is off the floor)"
set ylabel "fn (N)"
plot ci using "t":"fn" ls 3 title "normal (circulate)", \
     fw using "t":"fn" ls 1 title "rectified (forward)", \
     39.2 ls 7 title "(Ms + mc) g"

unset multiplot
