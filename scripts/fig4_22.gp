# Thesis Fig 4.22: the Adams turn's 3D movement (Matlab in the thesis): the shell centre's floor
# path against time, X and Y on the floor and t upwards, for the closed-loop run of
# scripts/fig4_21.rr, with the lean as colour.  Called by scripts/figures.sh:
#   gnuplot -c scripts/fig4_22.gp TERM OUT.png CLOSED.csv OPEN.csv
term = ARG1; out = ARG2; cl = ARG3; ol = ARG4
if (term eq "pngcairo") {
    set terminal pngcairo size 1000,850 font "sans,10" linewidth 1.2
    set encoding utf8
} else {
    set terminal png size 1000,850
}
set output out
set datafile separator ","
set datafile columnheaders
set grid lc rgb "#d0d0d0"
set title "Fig 4.22: 3D movement: the floor path (X, Y) against time t, colour the lean (deg)\nclosed loop (gait heading 90) solid, open loop dashed" font ",11"
set xlabel "X (m)"
set ylabel "Y (m)"
set zlabel "t (s)" rotate parallel
set view 60, 35
set view equal xy
set ticslevel 0
set palette defined (-30 "#0b2a66", -10 "#5b9bff", 0 "#d0d0d0", 10 "#d0651a")
set cblabel "lean (deg), < 0: leaning left"
set key at screen 0.97, screen 0.18 right box opaque
splot cl using "X":"Y":"t":(column("lean")*180/pi) with lines lw 2 lc palette title "closed loop", \
      ol using "X":"Y":"t" with lines lw 1.4 dt (8,4) lc rgb "#d0651a" title "open loop", \
      cl using "X":"Y":(0) with lines lw 1 lc rgb "#808080" title "floor path (closed loop)"
