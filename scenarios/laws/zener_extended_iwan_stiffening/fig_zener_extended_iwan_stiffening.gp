# zener_extended with the elements of plugin 1.2.0 (seed Zener + Iwan element + deflection-stiffening
# spring): the virtual lab bench (points, trackdyn lab scenarios/laws/zener_extended_iwan_stiffening/lab.toml,
# force control) against the law's first-harmonic stiffness (lines: harmonic_stiffness, written out
# here from the plugin README's formulas). Left and middle: k_eq and c_eq per unit length against
# the displacement amplitude |U1| at 1 Hz, four preloads (the Iwan element's Payne-type softening
# and its loss peak). Right: k_eq at the smallest force amplitude against the preload, the law
# against the same law without the stiffening spring (g(P) alone).
# Usage: gnuplot -e "table='DIR/table.csv'; out='DIR'" fig_zener_extended_iwan_stiffening.gp
# Reads table.csv (per unit length of the 0.75 m sample): 1 preload_N, 2 frequency_Hz,
# 3 amplitude_N, 4 k_eq_N_per_m2, 5 c_eq_Ns_per_m2, 11 displacement_amplitude_m. Optional -e
# overrides: font, lw.
if (!exists("table")) { print "fig_zener_extended_iwan_stiffening: pass the lab table: gnuplot -e \"table='DIR/table.csv'\" fig_zener_extended_iwan_stiffening.gp"; exit status 2 }
if (!exists("out")) { out = "." }
if (!exists("font")) { font = "Sans,12" }
if (!exists("lw")) { lw = 2 }

# Parameters of lab.toml (N/m^2, N s/m^2, m, -, 1/m); the preload per unit length p = F/L.
k1 = 62e6; k2 = 9.6e6; c2 = 0.7e6; kI = 20e6; dI = 20e-6; mI = 0.5; kap = 1e3
P0 = 64e3; xx = 0.21; L = 0.75
I = {0,1}
G(p) = (1 + p/P0)**xx
br(k, c, w) = k*I*w*c/(k + I*w*c)
# Iwan element: 16 Jenkins elements, k_j = kI W_j/2, delta_j = dI ((1+X_j)/(1-X_j))^(1/(2 mI)).
array X[16] = [-0.9894009349916499, -0.9445750230732326, -0.8656312023878317, -0.7554044083550030, \
               -0.6178762444026437, -0.4580167776572274, -0.2816035507792589, -0.0950125098376374, \
                0.0950125098376374,  0.2816035507792589,  0.4580167776572274,  0.6178762444026437, \
                0.7554044083550030,  0.8656312023878317,  0.9445750230732326,  0.9894009349916499]
array W[16] = [0.0271524594117541, 0.0622535239386479, 0.0951585116824928, 0.1246289712555339, \
               0.1495959888165767, 0.1691565193950025, 0.1826034150449236, 0.1894506104550685, \
               0.1894506104550685, 0.1826034150449236, 0.1691565193950025, 0.1495959888165767, \
               0.1246289712555339, 0.0951585116824928, 0.0622535239386479, 0.0271524594117541]
dj(j) = dI*((1 + X[j])/(1 - X[j]))**(0.5/mI)
kj(j) = 0.5*kI*W[j]
# Caughey's describing function of one Jenkins element (r = delta/a): k' = (phi - sin(2 phi)/2)/pi,
# phi = 2 asin(sqrt r); k'' = (4/pi) r (1 - r); k' = 1, k'' = 0 for a <= delta.
jr(r) = r >= 1 ? 1 : (2*asin(sqrt(r)) - 2*sqrt(r*(1 - r))*(1 - 2*r))/pi
ji(r) = r >= 1 ? 0 : 4/pi*r*(1 - r)
iwan(a) = sum [j=1:16] kj(j)*(jr(dj(j)/a) + I*ji(dj(j)/a))
clampd(u, d) = u > d ? d : (u < -d ? -d : u)
iwan_virgin(u) = sum [j=1:16] kj(j)*clampd(u, dj(j))
# Static reference force: p_ref0 = Psi^-1(p) = P0/(1-x) ((1 + p/P0)^(1-x) - 1) (incremental form).
pref(p) = P0/(1 - xx)*((1 + p/P0)**(1 - xx) - 1)
# The cycle's mean deflection u0 (the loops stay in compression, u0 >= a): the mean force balance
# k1 (u0 + kap^2 (u0^3 + 1.5 u0 a^2)/3) + F_I,virgin(u0) = p_ref0, by bisection on [0, p_ref0/k1].
R(u, a, y) = k1*(u + kap**2*(u**3 + 1.5*u*a**2)/3) + iwan_virgin(u) - y
mid(lo, hi) = 0.5*(lo + hi)
bis(lo, hi, a, y, n) = n <= 0 ? mid(lo, hi) : (R(mid(lo, hi), a, y) < 0 ? bis(mid(lo, hi), hi, a, y, n - 1) : bis(lo, mid(lo, hi), a, y, n - 1))
u0(p, a) = bis(0, pref(p)/k1, a, pref(p), 60)
# The stiffened spring's first harmonic k1 (1 + kap^2 (u0^2 + a^2/4)), and harmonic_stiffness / L.
spring(p, a, kp) = k1*(1 + kp**2*(u0(p, a)**2 + a**2/4))
H(f, F, a) = G(F/L)*(spring(F/L, a, kap) + br(k2, c2, 2*pi*f) + iwan(a))
H0(f, F, a) = G(F/L)*(k1 + br(k2, c2, 2*pi*f) + iwan(a))   # the same law without the stiffening

set terminal pngcairo size 1500,500 enhanced font font
set output out."/fig_zener_extended_iwan_stiffening.png"
set datafile separator ','
set datafile commentschars '#'
set grid lc rgb "#dddddd"
set samples 60
sel(P, f, v) = (abs($1 - P) < 1 && abs($2 - f) < 1e-6 ? v : 1/0)
array C[4] = ["#1f77b4", "#2ca02c", "#ff7f0e", "#d62728"]
array PL[4] = [6e3, 20e3, 37e3, 55e3]

set multiplot layout 1,3 title "zener\\_extended 1.2.0: seed Zener + Iwan element (20 MN/m^2, 20 um, m = 0.5) + stiffening spring (kappa_u = 1000 1/m), force control, 0.75 m"
set logscale x
set xrange [5:120]
set xlabel "displacement amplitude |U_1| (um)"
set ylabel "k_{eq} = Re K/L (MN/m^2), 1 Hz"
set key top right font ",9"
plot for [i=1:4] real(H(1.0, PL[i], x*1e-6))/1e6 with lines lw lw lc rgb C[i] title sprintf("law, %g kN", PL[i]/1e3), \
     for [i=1:4] table skip 1 using ($11*1e6):(sel(PL[i], 1.0, $4/1e6)) with points pt 7 ps 1.3 lc rgb C[i] title sprintf("bench, %g kN", PL[i]/1e3)
set ylabel "c_{eq} = Im K/({/Symbol w} L) (MN s/m^2), 1 Hz"
set key top left font ",9"
plot for [i=1:4] imag(H(1.0, PL[i], x*1e-6))/(2*pi*1.0)/1e6 with lines lw lw lc rgb C[i] title sprintf("law, %g kN", PL[i]/1e3), \
     for [i=1:4] table skip 1 using ($11*1e6):(sel(PL[i], 1.0, $5/1e6)) with points pt 7 ps 1.3 lc rgb C[i] title sprintf("bench, %g kN", PL[i]/1e3)
unset logscale x
set xrange [0:60]
set xlabel "preload (kN)"
set ylabel "k_{eq} at +-0.5 kN (MN/m^2)"
set key top left font ",9"
# the law at each preload at the bench's |U1| of the 0.5 kN tests (the amplitude barely moves here)
a05 = 8e-6
plot real(H(1.0, x*1e3, a05))/1e6 with lines lw lw lc rgb "#1f77b4" title "law, 1 Hz", \
     real(H(10.0, x*1e3, a05))/1e6 with lines lw lw lc rgb "#d62728" title "law, 10 Hz", \
     real(H0(1.0, x*1e3, a05))/1e6 with lines lw 1 dt 2 lc rgb "#1f77b4" title "without the stiffening (g(P) alone), 1 Hz", \
     real(H0(10.0, x*1e3, a05))/1e6 with lines lw 1 dt 2 lc rgb "#d62728" title "without the stiffening, 10 Hz", \
     table skip 1 using ($1/1e3):(abs($3 - 500) < 1 && abs($2 - 1) < 1e-6 ? $4/1e6 : 1/0) with points pt 7 ps 1.3 lc rgb "#1f77b4" title "bench, 1 Hz", \
     table skip 1 using ($1/1e3):(abs($3 - 500) < 1 && abs($2 - 10) < 1e-6 ? $4/1e6 : 1/0) with points pt 5 ps 1.3 lc rgb "#d62728" title "bench, 10 Hz"
unset multiplot
