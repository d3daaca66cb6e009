# Fig. 7 - mid-span rail deflection, linear vs nonlinear foundation, t in [1.24, 1.64] s.
# Usage: gnuplot -e "results='DIR'; out='DIR/figures'" fig07_midspan_deflection.gp
# Reads DIR/{linear,nonlinear}/probe_midspan.csv (time_s,deflection_m,...; downward positive).
# Optional -e overrides: t_min, t_max, deflection_sign (-1 plots downward negative), font, lw,
#   color_linear, color_nonlinear.
if (!exists("results")) { print "fig07: pass the results directory: gnuplot -e \"results='DIR'\" fig07_midspan_deflection.gp"; exit status 2 }
if (!exists("out")) { out = results."/figures" }
if (!exists("t_min")) { t_min = 1.24 }
if (!exists("t_max")) { t_max = 1.64 }
if (!exists("deflection_sign")) { deflection_sign = 1 }
if (!exists("font")) { font = "Sans,14" }
if (!exists("lw")) { lw = 2.0 }
if (!exists("color_linear")) { color_linear = "#0044cc" }
if (!exists("color_nonlinear")) { color_nonlinear = "#d62020" }

lin = results."/linear/probe_midspan.csv"
non = results."/nonlinear/probe_midspan.csv"

set terminal pngcairo size 1200,700 enhanced font font
set output out."/fig07_midspan_deflection.png"
set datafile separator ','
set style line 1 lc rgb color_linear lw lw dt solid
set style line 2 lc rgb color_nonlinear lw lw dt (12,6)

set title "Fig. 7: Mid-span rail deflection"
set xlabel "Time t (s)"
set ylabel (deflection_sign > 0 ? "Rail deflection (mm, downward positive)" : "Rail deflection (mm, upward positive)")
set xrange [t_min:t_max]
set xtics 0.05
set mxtics 5
set grid xtics ytics mxtics mytics lc rgb "#dddddd", lc rgb "#f0f0f0"
set key top left box opaque samplen 4

# skip 1: the first line of each CSV is its header.
plot lin skip 1 using 1:(deflection_sign*1e3*$2) with lines ls 1 title "Linear foundation", \
     non skip 1 using 1:(deflection_sign*1e3*$2) with lines ls 2 title "Nonlinear foundation"
