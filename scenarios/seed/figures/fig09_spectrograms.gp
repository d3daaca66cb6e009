# Fig. 9 - spectrograms of the mid-span response: linear foundation (left), nonlinear (right),
# 0-500 Hz over 0-2.88 s, logarithmic colour scale shared by both panels.
# Usage: gnuplot -e "results='DIR'; out='DIR/figures'" fig09_spectrograms.gp
# Reads DIR/{linear,nonlinear}/spectrogram_midspan.csv (time_s,frequency_Hz,magnitude; one block
# per window separated by blank lines, as written by trackdyn::analysis::write_spectrogram_csv).
# Optional -e overrides: f_max (Hz), t_end (s), decades (colour range below the common maximum),
#   spec_label (colour-bar label, default amplitude of the acceleration), font.
if (!exists("results")) { print "fig09: pass the results directory: gnuplot -e \"results='DIR'\" fig09_spectrograms.gp"; exit status 2 }
if (!exists("out")) { out = results."/figures" }
if (!exists("f_max")) { f_max = 500 }
if (!exists("t_end")) { t_end = 2.88 }
if (!exists("decades")) { decades = 4 }
if (!exists("spec_label")) { spec_label = "Amplitude (m/s^2)" }
if (!exists("font")) { font = "Sans,12" }

lin = results."/linear/spectrogram_midspan.csv"
non = results."/nonlinear/spectrogram_midspan.csv"

set terminal pngcairo size 1200,700 enhanced font font
set output out."/fig09_spectrograms.png"
set datafile separator ','

# Common colour range: [max / 10^decades, max] over both files; smaller values are clipped to the
# floor so that zeros do not punch holes into the log-scaled map.
stats lin skip 1 using 3 nooutput name "L"
stats non skip 1 using 3 nooutput name "N"
cb_max = (L_max > N_max ? L_max : N_max)
if (!(cb_max > 0)) { print "fig09: spectrogram magnitudes are all zero"; exit status 1 }
cb_min = cb_max * 10**(-decades)
clip(m) = (m > cb_min ? m : cb_min)

set view map
set pm3d map corners2color mean
set logscale cb
set cbrange [cb_min:cb_max]
set format cb "10^{%L}"
set cblabel spec_label offset 0.5,0
set palette defined (0 "#000004", 1 "#3b0f70", 2 "#8c2981", 3 "#de4968", 4 "#fe9f6d", 5 "#fcfdbf")
set xrange [0:t_end]
set yrange [0:f_max]
set xtics 0.5
set ytics 100
set xlabel "Time t (s)"
set ylabel "Frequency f (Hz)"
set tics out
unset key

# Both panels share one colour scale, so a single colour bar is drawn right of the right panel.
set multiplot title "Fig. 9: Spectrograms of the mid-span rail acceleration" font ",14"
set tmargin at screen 0.87
set bmargin at screen 0.12
set title "Linear foundation"
set lmargin at screen 0.07
set rmargin at screen 0.45
unset colorbox
# skip 1: the first line of each CSV is its header.
splot lin skip 1 using 1:2:(clip($3)) with pm3d
set title "Nonlinear foundation"
set lmargin at screen 0.52
set rmargin at screen 0.90
set colorbox user origin screen 0.915, screen 0.12 size screen 0.018, screen 0.75
splot non skip 1 using 1:2:(clip($3)) with pm3d
unset multiplot
