# Fig. 10 - wheelset (wheelset_0) vertical displacement, linear vs nonlinear foundation, full run.
# Usage: gnuplot -e "results='DIR'; out='DIR/figures'" fig10_wheelset_displacement.gp
# Reads DIR/{linear,nonlinear}/wheelset_0.csv (column 3: displacement_m, downward positive).
# Optional -e overrides: t_end, displacement_sign (-1 plots downward negative), font, lw,
#   color_linear, color_nonlinear.
if (!exists("results")) { print "fig10: pass the results directory: gnuplot -e \"results='DIR'\" fig10_wheelset_displacement.gp"; exit status 2 }
if (!exists("out")) { out = results."/figures" }
if (!exists("t_end")) { t_end = 2.88 }
if (!exists("displacement_sign")) { displacement_sign = 1 }
if (!exists("font")) { font = "Sans,14" }
if (!exists("lw")) { lw = 1.5 }
if (!exists("color_linear")) { color_linear = "#0044cc" }
if (!exists("color_nonlinear")) { color_nonlinear = "#d62020" }

lin = results."/linear/wheelset_0.csv"
non = results."/nonlinear/wheelset_0.csv"

set terminal pngcairo size 1200,700 enhanced font font
set output out."/fig10_wheelset_displacement.png"
set datafile separator ','
set style line 1 lc rgb color_linear lw lw dt solid
set style line 2 lc rgb color_nonlinear lw lw dt (12,6)

set title "Fig. 10: Wheelset vertical displacement"
set xlabel "Time t (s)"
set ylabel (displacement_sign > 0 ? "Wheelset displacement (mm, downward positive)" : "Wheelset displacement (mm, upward positive)")
set xrange [0:t_end]
set xtics 0.24
set mxtics 2
set grid xtics ytics lc rgb "#dddddd"
set key bottom right box opaque samplen 4

# skip 1: the first line of each CSV is its header.
plot lin skip 1 using 1:(displacement_sign*1e3*$3) with lines ls 1 title "Linear foundation", \
     non skip 1 using 1:(displacement_sign*1e3*$3) with lines ls 2 title "Nonlinear foundation"
