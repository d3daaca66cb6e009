# Fig. 8 - mid-span rail acceleration, linear vs nonlinear foundation, in three stacked panels
# 0-0.96 s, 0.96-1.92 s, 1.92-2.88 s.
# Usage: gnuplot -e "results='DIR'; out='DIR/figures'" fig08_midspan_acceleration.gp
# Reads DIR/{linear,nonlinear}/probe_midspan.csv (column 4: acceleration_m_per_s2).
# Optional -e overrides: t_end (default 2.88, split into thirds), font, lw, color_linear,
#   color_nonlinear.
if (!exists("results")) { print "fig08: pass the results directory: gnuplot -e \"results='DIR'\" fig08_midspan_acceleration.gp"; exit status 2 }
if (!exists("out")) { out = results."/figures" }
if (!exists("t_end")) { t_end = 2.88 }
if (!exists("font")) { font = "Sans,12" }
if (!exists("lw")) { lw = 1.2 }
if (!exists("color_linear")) { color_linear = "#0044cc" }
if (!exists("color_nonlinear")) { color_nonlinear = "#d62020" }

lin = results."/linear/probe_midspan.csv"
non = results."/nonlinear/probe_midspan.csv"

set terminal pngcairo size 1200,700 enhanced font font
set output out."/fig08_midspan_acceleration.png"
set datafile separator ','
set style line 1 lc rgb color_linear lw lw dt solid
set style line 2 lc rgb color_nonlinear lw lw dt (8,4)
set grid lc rgb "#dddddd"
set ylabel "Acc. (m/s^2)"
set ytics nomirror
set lmargin 12
set rmargin 3

set multiplot layout 3,1 title "Fig. 8: Mid-span rail acceleration" font ",14" \
    margins 0.08,0.98,0.08,0.91 spacing 0,0.07
do for [p = 0:2] {
  t0 = p*t_end/3.0
  t1 = (p+1)*t_end/3.0
  set xrange [t0:t1]
  # legend once, in the title band above the top panel, so it hides no data
  if (p == 0) { set key vertical at screen 0.985, screen 0.995 right top samplen 4 spacing 0.9 } else { unset key }
  set xlabel "Time t (s)" offset 0,0.6
  # skip 1: the first line of each CSV is its header.
  plot lin skip 1 using 1:4 with lines ls 1 title "Linear foundation", \
       non skip 1 using 1:4 with lines ls 2 title "Nonlinear foundation"
}
unset multiplot
