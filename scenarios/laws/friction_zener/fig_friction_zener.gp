# friction_zener: (a) Berg's steady loops at three amplitudes, (b) k_eq and (c) k'' against the
# amplitude -- Berg's model in closed form (lines) against the virtual lab bench (points, trackdyn
# lab scenarios/laws/friction_zener/lab.toml) and the law's amplitude-independent linearisation --
# and (d) the support loop at mid-span under the passing wheel (trackdyn run passage.toml).
# Usage: gnuplot -e "table='LAB/table.csv'; probe='PASSAGE/probe_midspan.csv'; out='DIR'" fig_friction_zener.gp
# Reads table.csv (per unit length of the 0.75 m sample): 2 frequency_Hz, 3 amplitude_m,
# 4 k_eq_N_per_m2, 5 c_eq_Ns_per_m2, 14 model_k_eq_N_per_m2 (the law's harmonic stiffness at the test amplitude, crosses); probe_midspan.csv: 2 deflection_m,
# 5 foundation_force_N. Without probe= panel (d) is left out. Optional -e overrides: font, lw.
if (!exists("table")) { print "fig_friction_zener: pass the lab table: gnuplot -e \"table='DIR/table.csv'\" fig_friction_zener.gp"; exit status 2 }
if (!exists("out")) { out = "." }
if (!exists("font")) { font = "Sans,12" }
if (!exists("lw")) { lw = 2 }

# Law parameters (scenarios/laws/friction_zener/lab.toml); node spacing of passage.toml.
ke = 40e6; k2 = 9.6e6; c2 = 0.7e6; Fm = 8e3; x2 = 0.2e-3   # N/m^2, N/m^2, N s/m^2, N/m, m
h = 0.1                                                    # m, tributary length of a support
tau = c2/k2
# Berg's steady loop under u = a sin(wt): x2 f^2 + (x2 + a) f - a = 0, F_a = f F_fmax; loading
# branch from (-a, -F_a), unloading branch its mirror image.
ff(a) = (-(x2 + a) + sqrt((x2 + a)**2 + 4*x2*a))/(2*x2)
Fa(a) = ff(a)*Fm
up(u, a) = -Fa(a) + (u + a)/(x2*(1 + ff(a)) + (u + a))*(Fm + Fa(a))
dn(u, a) = -up(-u, a)
# First harmonic of the friction loop: k' by the midpoint rule (400 points), k'' = W/(pi a^2) with
# W = 2 [2 a F_fmax - R b ln(1 + 2a/b)], R = F_fmax + F_a, b = x2 (1 + f).
nq = 400
kf1(a) = 2/(pi*a) * sum [i=0:nq-1] (up(a*sin(-pi/2 + (i + 0.5)*pi/nq), a)*sin(-pi/2 + (i + 0.5)*pi/nq)*pi/nq)
kf2(a) = 2*(2*a*Fm - (Fm + Fa(a))*x2*(1 + ff(a))*log(1 + 2*a/(x2*(1 + ff(a)))))/(pi*a**2)
# Maxwell branch K* (continuous; the bench's trapezoidal update differs by (w dt)^2/12 = 2e-5).
mre(f) = k2*(2*pi*f*tau)**2/(1 + (2*pi*f*tau)**2)
mim(f) = k2*(2*pi*f*tau)/(1 + (2*pi*f*tau)**2)

have_probe = exists("probe")
set terminal pngcairo size 1200,900 enhanced font font
set output out."/fig_friction_zener.png"
set datafile separator ','
set datafile commentschars '#'
set grid lc rgb "#dddddd"
sel(f, v) = (abs($2 - f) < 1e-9 ? v : 1/0)
c1 = "#1f77b4"; c2c = "#d62728"; c3 = "#2ca02c"

set multiplot layout 2,2 title "friction\\_zener: Berg's friction element (F_{fmax} = 8 kN/m, x_2 = 0.2 mm) + spring k_e = 40 MN/m^2 + Maxwell (9.6 MN/m^2, 73 ms)"

# (a) steady loops of the rate-independent part, k_e u + F_f(u)
set title "(a) steady loops, spring + friction (rate independent part)"
set xlabel "deflection u (mm)"
set ylabel "force per unit length (kN/m)"
set key top left
set parametric
set trange [0:1]
set samples 300
a1 = 0.1e-3; a2 = 0.3e-3; a3 = 1e-3
uu(t, a) = -a + 2*a*t
plot uu(t,a1)*1e3, (ke*uu(t,a1) + up(uu(t,a1),a1))/1e3 with lines lw lw lc rgb c1 title "a = 0.1 mm", \
     uu(t,a1)*1e3, (ke*uu(t,a1) + dn(uu(t,a1),a1))/1e3 with lines lw lw lc rgb c1 notitle, \
     uu(t,a2)*1e3, (ke*uu(t,a2) + up(uu(t,a2),a2))/1e3 with lines lw lw lc rgb c3 title "a = 0.3 mm", \
     uu(t,a2)*1e3, (ke*uu(t,a2) + dn(uu(t,a2),a2))/1e3 with lines lw lw lc rgb c3 notitle, \
     uu(t,a3)*1e3, (ke*uu(t,a3) + up(uu(t,a3),a3))/1e3 with lines lw lw lc rgb c2c title "a = 1 mm", \
     uu(t,a3)*1e3, (ke*uu(t,a3) + dn(uu(t,a3),a3))/1e3 with lines lw lw lc rgb c2c notitle, \
     uu(t,a3)*1e3, (ke + Fm/x2)*uu(t,a3)/1e3 with lines lw 1 dt 2 lc rgb "#7f7f7f" title "slope k_e + F_{fmax}/x_2"
unset parametric

# (b) k_eq against the amplitude
set title "(b) equivalent stiffness k_{eq} = Re K*/L"
set logscale x
set xrange [0.005:5]
set xlabel "displacement amplitude a (mm)"
set ylabel "k_{eq} (MN/m^2)"
set key bottom left Left reverse
set yrange [40:100]
set label 1 "law's K* (small-amplitude linearisation, dashed); +: the law's harmonic stiffness" at graph 0.98, graph 0.93 right font ",10"
set samples 60
plot ke/1e6 + kf1(x*1e-3)/1e6 + mre(0.1)/1e6 with lines lw lw lc rgb c1 title "Berg + k_e + Maxwell, 0.1 Hz", \
     ke/1e6 + kf1(x*1e-3)/1e6 + mre(10)/1e6 with lines lw lw lc rgb c2c title "Berg + k_e + Maxwell, 10 Hz", \
     table skip 1 using ($3*1e3):(sel(0.1, $4/1e6)) with points pt 7 ps 1.3 lc rgb c1 title "bench, 0.1 Hz", \
     table skip 1 using ($3*1e3):(sel(10, $4/1e6)) with points pt 5 ps 1.3 lc rgb c2c title "bench, 10 Hz", \
     table skip 1 using ($3*1e3):(sel(0.1, $14/1e6)) with points pt 1 ps 1 lc rgb c1 notitle, \
     table skip 1 using ($3*1e3):(sel(10, $14/1e6)) with points pt 1 ps 1 lc rgb c2c notitle, \
     (ke + Fm/x2 + mre(0.1))/1e6 with lines lw 1 dt 2 lc rgb c1 notitle, \
     (ke + Fm/x2 + mre(10))/1e6 with lines lw 1 dt 2 lc rgb c2c notitle

# (c) loss stiffness k'' = Im K*/L = w c_eq against the amplitude
set title "(c) loss stiffness k'' = Im K*/L = W/({/Symbol p} a^2 L)"
unset label 1
set ylabel "k'' (MN/m^2)"
set key top right
set yrange [0:12]
plot kf2(x*1e-3)/1e6 + mim(0.1)/1e6 with lines lw lw lc rgb c1 title "Berg + Maxwell, 0.1 Hz", \
     kf2(x*1e-3)/1e6 + mim(10)/1e6 with lines lw lw lc rgb c2c title "Berg + Maxwell, 10 Hz", \
     kf2(x*1e-3)/1e6 with lines lw 1 dt 2 lc rgb "#7f7f7f" title "friction alone (any rate)", \
     table skip 1 using ($3*1e3):(sel(0.1, $5*2*pi*0.1/1e6)) with points pt 7 ps 1.3 lc rgb c1 title "bench, 0.1 Hz", \
     table skip 1 using ($3*1e3):(sel(10, $5*2*pi*10/1e6)) with points pt 5 ps 1.3 lc rgb c2c title "bench, 10 Hz"
unset logscale x
unset xrange

# (d) the mid-span support under the passing wheel
if (have_probe) {
  set title "(d) passage, 200 km/h: the mid-span support"
  set xlabel "rail deflection u (mm)"
  set ylabel "support force per unit length (kN/m)"
  set key top left
  set autoscale
  plot probe skip 1 using ($2*1e3):($5/h/1e3) with lines lw lw lc rgb c1 title "friction\\_zener (loading, unloading)", \
       probe skip 1 using ($2*1e3):((ke + Fm/x2 + k2)*$2/1e3) with lines lw 1 dt 2 lc rgb "#7f7f7f" title "slope k_e + F_{fmax}/x_2 + k_2"
}
unset multiplot
