# zener_extended (seed Zener + second Maxwell branch + Berg friction + dx_c): k_eq and c_eq per unit
# length against frequency at two preloads and two force amplitudes -- the virtual lab bench
# (points, trackdyn lab scenarios/laws/zener_extended/lab.toml) against the law's first-harmonic
# stiffness (solid: harmonic_stiffness at the amplitudes a = 25 and 80 um, about what 2 and 6 kN
# give; crosses: at each case's measured |U1|) and its small-amplitude linearisation K* (dashed,
# the table's model_* columns), written out here from the plugin README's formulas.
# Usage: gnuplot -e "table='DIR/table.csv'; out='DIR'" fig_zener_extended.gp
# Reads table.csv (per unit length of the 0.75 m sample): 1 preload_N, 2 frequency_Hz,
# 3 amplitude_N, 4 k_eq_N_per_m2, 5 c_eq_Ns_per_m2, 11 displacement_amplitude_m. Optional -e
# overrides: font, lw.
if (!exists("table")) { print "fig_zener_extended: pass the lab table: gnuplot -e \"table='DIR/table.csv'\" fig_zener_extended.gp"; exit status 2 }
if (!exists("out")) { out = "." }
if (!exists("font")) { font = "Sans,12" }
if (!exists("lw")) { lw = 2 }

# Parameters of lab.toml (N/m^2, N s/m^2, N/m, m, -); the preload per unit length P = F/L.
k1 = 62e6; k2 = 9.6e6; c2 = 0.7e6; k3 = 6e6; c3 = 6e4; Fm = 8e3; x2 = 0.2e-3; dxc = 0.3
P0 = 64e3; xx = 0.21; L = 0.75
I = {0,1}
G(P) = (1 + P/P0)**xx
h(P) = (1 + P/P0)**dxc
br(k, c, w) = k*I*w*c/(k + I*w*c)
# Berg's steady loop of amplitude a: x2 f^2 + (x2 + a) f - a = 0, b = x2 (1+f), s = sqrt(b (b+2a)),
# k' = 2 (Fm/x2) b^2/(s (a+b+s)), k'' = W/(pi a^2), W = 2 [2 a Fm - Fm (1+f) b ln(1 + 2a/b)].
ff(a) = 2*a/((x2 + a) + sqrt((x2 + a)**2 + 4*x2*a))
bb(a) = x2*(1 + ff(a))
ss(a) = sqrt(bb(a)*(bb(a) + 2*a))
berg(a) = 2*(Fm/x2)*bb(a)**2/(ss(a)*(a + bb(a) + ss(a))) + I*2*(2*a*Fm - Fm*(1 + ff(a))*bb(a)*log(1 + 2*a/bb(a)))/(pi*a**2)
Kref(f, P, kf) = k1 + br(k2, c2*h(P), 2*pi*f) + br(k3, c3*h(P), 2*pi*f) + kf
H(f, F, a) = G(F/L)*Kref(f, F/L, berg(a))     # harmonic_stiffness / L
K0(f, F) = G(F/L)*Kref(f, F/L, Fm/x2)         # complex_stiffness / L

set terminal pngcairo size 1200,520 enhanced font font
set output out."/fig_zener_extended.png"
set datafile separator ','
set datafile commentschars '#'
set grid lc rgb "#dddddd"
set logscale x
set xrange [0.7:45]
set samples 200
set xlabel "frequency (Hz)"
sel(P, A, v) = (abs($1 - P) < 1 && abs($3 - A) < 1 ? v : 1/0)
c6 = "#1f77b4"; c37 = "#d62728"

set multiplot layout 1,2 title "zener\\_extended: seed Zener + 2nd branch (10 ms) + Berg friction (8 kN/m, 0.2 mm) + dx_c = 0.3"
set ylabel "k_{eq} = Re K/L (MN/m^2)"
set key top left font ",9" maxrows 6
set yrange [85:150]
plot real(K0(x, 6e3))/1e6 with lines lw 1 dt 2 lc rgb c6 title "K*, 6 kN", \
     real(K0(x, 37e3))/1e6 with lines lw 1 dt 2 lc rgb c37 title "K*, 37 kN", \
     real(H(x, 6e3, 25e-6))/1e6 with lines lw lw lc rgb c6 title "K(a = 25 um), 6 kN", \
     real(H(x, 6e3, 80e-6))/1e6 with lines lw lw dt 4 lc rgb c6 title "K(a = 80 um), 6 kN", \
     real(H(x, 37e3, 25e-6))/1e6 with lines lw lw lc rgb c37 title "K(a = 25 um), 37 kN", \
     real(H(x, 37e3, 80e-6))/1e6 with lines lw lw dt 4 lc rgb c37 title "K(a = 80 um), 37 kN", \
     table skip 1 using 2:(sel(6e3, 2e3, $4/1e6)) with points pt 7 ps 1.4 lc rgb c6 title "bench 6 kN +- 2 kN", \
     table skip 1 using 2:(sel(6e3, 6e3, $4/1e6)) with points pt 6 ps 1.4 lc rgb c6 title "bench 6 kN +- 6 kN", \
     table skip 1 using 2:(sel(37e3, 2e3, $4/1e6)) with points pt 5 ps 1.4 lc rgb c37 title "bench 37 kN +- 2 kN", \
     table skip 1 using 2:(sel(37e3, 6e3, $4/1e6)) with points pt 4 ps 1.4 lc rgb c37 title "bench 37 kN +- 6 kN", \
     table skip 1 using 2:(real(H($2, $1, $11))/1e6) with points pt 2 ps 1.6 lc rgb "black" title "law at the bench's |U_1|"
set ylabel "c_{eq} = Im K/({/Symbol w} L) (MN s/m^2)"
set autoscale y
set logscale y
set format y "10^{%L}"
set key top right font ",9"
plot imag(K0(x, 6e3))/(2*pi*x)/1e6 with lines lw 1 dt 2 lc rgb c6 title "K*, 6 kN", \
     imag(K0(x, 37e3))/(2*pi*x)/1e6 with lines lw 1 dt 2 lc rgb c37 title "K*, 37 kN", \
     imag(H(x, 6e3, 25e-6))/(2*pi*x)/1e6 with lines lw lw lc rgb c6 notitle, \
     imag(H(x, 6e3, 80e-6))/(2*pi*x)/1e6 with lines lw lw dt 4 lc rgb c6 notitle, \
     imag(H(x, 37e3, 25e-6))/(2*pi*x)/1e6 with lines lw lw lc rgb c37 notitle, \
     imag(H(x, 37e3, 80e-6))/(2*pi*x)/1e6 with lines lw lw dt 4 lc rgb c37 notitle, \
     table skip 1 using 2:(sel(6e3, 2e3, $5/1e6)) with points pt 7 ps 1.4 lc rgb c6 notitle, \
     table skip 1 using 2:(sel(6e3, 6e3, $5/1e6)) with points pt 6 ps 1.4 lc rgb c6 notitle, \
     table skip 1 using 2:(sel(37e3, 2e3, $5/1e6)) with points pt 5 ps 1.4 lc rgb c37 notitle, \
     table skip 1 using 2:(sel(37e3, 6e3, $5/1e6)) with points pt 4 ps 1.4 lc rgb c37 notitle, \
     table skip 1 using 2:(imag(H($2, $1, $11))/(2*pi*$2)/1e6) with points pt 2 ps 1.6 lc rgb "black" notitle
unset multiplot
