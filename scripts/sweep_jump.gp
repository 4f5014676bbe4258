# The jump sweep (README "Sweeps"): the height the shell's lowest point rose, against the push,
# one line per core mass.
#   gnuplot -c scripts/sweep_jump.gp TERM OUT.png TABLE.csv
term = ARG1; out = ARG2; csv = ARG3
if (term eq "pngcairo") {
    set terminal pngcairo size 800,480 font "sans,10" linewidth 1.2
} else {
    set terminal png size 800,480
}
set output out
set datafile separator ","
set title "gait jump: the rise of the shell's lowest point against the push (p_supply = p_suction)"
set xlabel "push p_supply = p_suction (kPa)"
set ylabel "rise max(y) - R (mm)"
set grid lc rgb "#d0d0d0"
set key top left title "core mass mc"
set yrange [0:*]
set termoption noenhanced
# one line per distinct core mass (column 2), in the table's order
masses = system(sprintf("awk -F, 'NR > 1 && !seen[$2]++ { printf \"%%s \", $2 }' %s", csv))
plot for [m in masses] sprintf("< awk -F, 'NR > 1 && $2 == %s' %s", m, csv) using ($1 / 1000):($3 * 1000) \
     with linespoints pt 7 ps 0.8 title sprintf("%g kg", real(m))
