# Thesis Fig 2.6: angular locomotion, here as three runs of scripts/angular.rr (45, -90 and 15
# degrees from rest).  Called by scripts/figures.sh:
#   gnuplot -c scripts/fig2_6.gp TERM OUT.png A45.csv M90.csv A15.csv
# (a) heading (deg) against time; (b) the turner core in the shell frame, across (ht_y, along the
# axle) and along the travel (ht_x), cm, against time: the GB legs and the MM sweeps; (c) the
# shell centre on the floor (mm): where each run wanders while it turns.
term = ARG1; out = ARG2; a = ARG3; b = ARG4; c = ARG5
if (term eq "pngcairo") {
    set terminal pngcairo size 1000,1300 font "sans,10" linewidth 1.2
    set encoding utf8
} else {
    set terminal png size 1000,1300
}
set output out
set datafile separator ","
set datafile columnheaders
set grid lc rgb "#d0d0d0"
set style data lines
set key outside right top vertical box opaque spacing 1.1 width -2
set lmargin 12; set rmargin 30
set style line 1 lc rgb "#0b2a66" lw 1.8 dt 1
set style line 2 lc rgb "#d0651a" lw 1.6 dt 1
set style line 3 lc rgb "#2a8a3a" lw 1.6 dt 1
set style line 4 lc rgb "#0b2a66" lw 1.2 dt (6,3)
set style line 5 lc rgb "#d0651a" lw 1.2 dt (6,3)
set style line 6 lc rgb "#2a8a3a" lw 1.2 dt (6,3)

set multiplot layout 3,1 title "Fig 2.6: angular locomotion, default robot, model tubes + the 3D turning model\ngait angular 45, -90, 15 (each from rest)" font ",11"

set title "(a) heading against time"
set xlabel "time t (s)"
set ylabel "heading (deg)"
plot a using "t":(column("heading")*180/pi) ls 1 title "angular 45", \
     b using "t":(column("heading")*180/pi) ls 2 title "angular -90", \
     c using "t":(column("heading")*180/pi) ls 3 title "angular 15"

set title "(b) the turner core in the shell frame: along the axle (solid) and along the travel (dashed)"
set ylabel "position (cm)"
plot a using "t":(column("ht_y")*100) ls 1 title "45: along the axle", \
     a using "t":(column("ht_x")*100) ls 4 title "45: along the travel", \
     b using "t":(column("ht_y")*100) ls 2 title "-90: along the axle", \
     b using "t":(column("ht_x")*100) ls 5 title "-90: along the travel", \
     c using "t":(column("ht_y")*100) ls 3 title "15: along the axle", \
     c using "t":(column("ht_x")*100) ls 6 title "15: along the travel"

set title "(c) the shell centre on the floor"
set xlabel "X (mm)"
set ylabel "Y (mm)"
set size ratio -1
plot a using (column("X")*1000):(column("Y")*1000) ls 1 title "angular 45", \
     b using (column("X")*1000):(column("Y")*1000) ls 2 title "angular -90", \
     c using (column("X")*1000):(column("Y")*1000) ls 3 title "angular 15"
unset multiplot
