# The seed passage at -10, 20 and 40 C: mid-span deflection and acceleration.
#   build/app/trackdyn run scenarios/temperature/passage_cold_warm.toml --out results/temperature
#   gnuplot -e "r='results/temperature'" scenarios/temperature/fig_cold_warm.gp
if (!exists("r")) r = "results/temperature"
set terminal pngcairo size 1100,440 font ",10"
set output "scenarios/temperature/fig_cold_warm.png"
set datafile separator ","
set multiplot layout 1,2
set grid
set xlabel "time (s)"
set title "mid-span deflection (+ down)"
set ylabel "deflection (mm)"
plot r."/cold_-10C/probe_midspan.csv" every ::1 using 1:($2*1e3) with lines lw 1.5 title "-10 C (a_T = 5.2e3)", \
     r."/reference_20C/probe_midspan.csv" every ::1 using 1:($2*1e3) with lines lw 1.5 title "20 C (reference)", \
     r."/warm_40C/probe_midspan.csv" every ::1 using 1:($2*1e3) with lines lw 1.5 title "40 C (a_T = 0.035)"
set title "mid-span acceleration"
set ylabel "acceleration (m/s^2)"
plot r."/cold_-10C/probe_midspan.csv" every ::1 using 1:4 with lines lw 1 title "-10 C", \
     r."/reference_20C/probe_midspan.csv" every ::1 using 1:4 with lines lw 1 title "20 C", \
     r."/warm_40C/probe_midspan.csv" every ::1 using 1:4 with lines lw 1 title "40 C"
unset multiplot
