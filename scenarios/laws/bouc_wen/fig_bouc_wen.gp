# bouc_wen: (a) k_eq and (b) the loss stiffness w c_eq against the amplitude -- the virtual lab bench
# (points, trackdyn lab scenarios/laws/bouc_wen/lab.toml, 1 and 30 Hz) against the law's
# harmonic_stiffness (the table's model_* columns, crosses) -- and (c) the mid-span support's loop
# under the passing wheel (trackdyn run scenarios/laws/bouc_wen/passage.toml).
# Usage: gnuplot -e "table='LAB/table.csv'; probe='PASSAGE/probe_midspan.csv'; out='DIR'" fig_bouc_wen.gp
# Reads table.csv (per unit length of the 0.75 m sample; '#' lines are comments): 2 frequency_Hz,
# 3 amplitude_m, 4 k_eq_N_per_m2, 5 c_eq_Ns_per_m2, 14 model_k_eq_N_per_m2, 15 model_c_eq_Ns_per_m2;
# probe_midspan.csv: 2 deflection_m, 5 foundation_force_N. Without probe= panel (c) is left out.
if (!exists("table")) { print "fig_bouc_wen: pass the lab table: gnuplot -e \"table='DIR/table.csv'\" fig_bouc_wen.gp"; exit status 2 }
if (!exists("out")) { out = "." }
if (!exists("font")) { font = "Sans,12" }
if (!exists("lw")) { lw = 2 }
h = 0.1                       # m, tributary length of a support in passage.toml
k = 80e6; alpha = 0.5         # N/m^2, - (lab.toml)
set datafile separator ","
set datafile commentschars "#"
np = exists("probe") ? 3 : 2
set terminal pngcairo size 400*np + 200, 480 font font
set output out."/fig_bouc_wen.png"
set multiplot layout 1, np title 'bouc\_wen: k = 80 MN/m^2, alpha = 0.5, beta = 6000 1/m, gamma = 4000 1/m, n = 1 (z_{max} = 0.1 mm)'
sel(f, y) = (abs($2 - f) < 1e-9 ? y : 1/0)
set logscale x
set xlabel "displacement amplitude a (mm)"
set key top right
set title "(a) k_{eq} = Re K*/L"
set ylabel "k_{eq} (MN/m^2)"
set yrange [35:85]
plot table skip 1 using ($3*1e3):(sel(1, $14/1e6)) with points pt 2 ps 3 lw 2 lc rgb "black" title "harmonic stiffness (model_* columns)" noenhanced, \
     table skip 1 using ($3*1e3):(sel(1, $4/1e6)) with points pt 7 ps 1.3 lc rgb "#1f77b4" title "bench, 1 Hz", \
     table skip 1 using ($3*1e3):(sel(30, $4/1e6)) with points pt 6 ps 2 lc rgb "#d62728" title "bench, 30 Hz", \
     k/1e6 with lines dt 2 lc rgb "gray" title "k (small-signal K*)", \
     alpha*k/1e6 with lines dt 3 lc rgb "gray" title "alpha k"
set title "(b) loss stiffness k'' = omega c_{eq}"
set ylabel "k'' (MN/m^2)"
set yrange [0:14]
set key top left Left reverse
plot table skip 1 using ($3*1e3):(sel(1, 2*pi*$2*$15/1e6)) with points pt 2 ps 3 lw 2 lc rgb "black" title "harmonic stiffness (model_* columns)" noenhanced, \
     table skip 1 using ($3*1e3):(sel(1, 2*pi*$2*$5/1e6)) with points pt 7 ps 1.3 lc rgb "#1f77b4" title "bench, 1 Hz", \
     table skip 1 using ($3*1e3):(sel(30, 2*pi*$2*$5/1e6)) with points pt 6 ps 2 lc rgb "#d62728" title "bench, 30 Hz"
if (exists("probe")) {
  unset logscale x
  set title "(c) passage, 200 km/h: the mid-span support"
  set xlabel "rail deflection u (mm)"
  set ylabel "support force per unit length (kN/m)"
  set autoscale y
  set key top left
  plot probe skip 1 using ($2*1e3):($5/h/1e3) with lines lw lw lc rgb "#1f77b4" title "bouc_wen (loading, unloading)" noenhanced, \
       [0:0.75] k*x*1e-3/1e3 with lines dt 2 lc rgb "gray" title "slope k"
}
unset multiplot
