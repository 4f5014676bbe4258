# Thesis Fig 4.21 (b): the circular locomotion's coordinates, here the floor path of the Adams turn
# (scripts/fig4_21.rr): drive forward, turn 90 degrees to the left, drive on.  Called by
# scripts/figures.sh:
#   gnuplot -c scripts/fig4_21.gp TERM OUT.png CLOSED.csv OPEN.csv
# (a) the shell centre's path on the floor, X against Y (m), closed loop (gait heading 90) and open
# loop (the core held at the axle end for 1.94 s); (b) heading (deg) and the turner core's GB
# offset (cm) against time.
term = ARG1; out = ARG2; cl = ARG3; ol = ARG4
if (term eq "pngcairo") {
    set terminal pngcairo size 1000,1100 font "sans,10" linewidth 1.2
    set encoding utf8
} else {
    set terminal png size 1000,1100
}
set output out
set datafile separator ","
set datafile columnheaders
set grid lc rgb "#d0d0d0"
set style data lines
set key outside right top vertical box opaque spacing 1.1 width -2
set lmargin 12; set rmargin 34
set style line 1 lc rgb "#0b2a66" lw 1.8 dt 1
set style line 2 lc rgb "#d0651a" lw 1.6 dt (8,4)
set style line 7 lc rgb "#808080" lw 1.2 dt (4,4)

set multiplot layout 2,1 title "Fig 4.21: the turn, default robot, model tubes + the 3D turning model\nforward gait for 6 s, then a 90-degree turn to the left, then on" font ",11"

set title "Fig 4.21 (b) Circular locomotion coordinates: the floor path of the shell centre"
set xlabel "X (m), the first direction of travel"
set ylabel "Y (m), to the left"
set size ratio -1
plot cl using "X":"Y" ls 1 title "closed loop (gait heading 90)", \
     ol using "X":"Y" ls 2 title "open loop (core at the axle end 1.94 s)"
set size noratio

set title "heading and turner core offset against time"
set xlabel "time t (s)"
set ylabel "heading (deg); core offset ht_s (cm)"
plot cl using "t":(column("heading")*180/pi) ls 1 title "heading, closed loop", \
     ol using "t":(column("heading")*180/pi) ls 2 title "heading, open loop", \
     cl using "t":(100*column("ht_s")) lc rgb "#5b9bff" lw 1 title "ht_s (cm), closed loop", \
     90 ls 7 title "target 90 deg"
unset multiplot
