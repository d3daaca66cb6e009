// The `friction_zener` law plugin (plugins/friction_zener): Berg's smooth friction element
// (M. Berg, Vehicle System Dynamics 30 (1998) 197-212) + spring k_e + Maxwell branch (k2, c2), per
// unit length, optional g(P). The contract suite for several parameter sets; the friction branch
// against Berg's published formulas (virgin curve, reversal branches, hold); the steady
// displacement-controlled loops of the virtual lab bench against Berg's model evaluated here
// analytically (equivalent stiffness falling with amplitude, loop area, secant); rate independence
// of the friction loop against the rate dependence the Maxwell branch adds (its closed form);
// non-negative dissipation per cycle; the vanishing-amplitude limit K*; the preload map. Every
// expectation is coded here independently of the plugin (the paper's form of the formulas, not
// the plugin's R/b form).
//
// Units: u m (+ = compression), v m/s, F N, K* N/m (e^{+i w t}); per unit length: k N/m^2,
// friction force N/m, c2 N s/m^2, x2 m.
#include <doctest/doctest.h>

#include <trackdyn/sdk/contract.hpp>

#include "lab/harmonic_test.hpp"
#include "lab/protocol.hpp"
#include "laws/law_drivers.hpp"
#include "scenario/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <string>
#include <vector>

namespace {

using namespace trackdyn::testing::law_drivers;
using trackdyn::foundation::LawHost;
using trackdyn::plugin::Law;
namespace lab = trackdyn::lab;

const Law& friction_zener() { return registry().find("friction_zener"); }

struct Params {
  double k_e, k2, c2, F_fmax, x2;
  double x = 0.0;  // preload exponent (0: Berg's law as published)
  const char* measure = "per_unit_length";
  const char* form = "incremental";
  double P0 = 64e3;
};
std::vector<double> fz_values(const Params& p) {
  const Law& law = friction_zener();
  return values_for(law, {{"k_e", p.k_e},
                          {"k2", p.k2},
                          {"c2", p.c2},
                          {"F_fmax", p.F_fmax},
                          {"x2", p.x2},
                          {"P0", p.P0},
                          {"x", p.x},
                          {"preload_measure", choice_index(law, "preload_measure", p.measure)},
                          {"reference_length", 0.75},
                          {"form", choice_index(law, "form", p.form)}});
}

// Example parameters (scenarios/laws/friction_zener): an ERS-like support whose friction element
// doubles the small-amplitude stiffness (F_fmax/x2 = 40 MN/m^2 next to k_e = 40 MN/m^2), with the
// seed Zener's Maxwell branch (tau = 73 ms). And the friction element alone.
const Params kRef{40e6, 9.6e6, 0.7e6, 8e3, 0.2e-3};
const Params kFriction{0.0, 0.0, 1.0, 10e3, 0.4e-3};

// ------------------------------------------------------------------ Berg's model, independently
/// Berg's friction force (paper form) at x on the branch that starts at the reversal (x_s, F_s),
/// beta = F_s / F_fmax: loading (x > x_s) F_s + (x - x_s)/(x2 (1 - beta) + (x - x_s)) (F_fmax - F_s),
/// unloading (x < x_s) F_s + (x - x_s)/(x2 (1 + beta) - (x - x_s)) (F_fmax + F_s).
double berg(double Fm, double x2, double x_s, double F_s, double x) {
  const double beta = F_s / Fm, d = x - x_s;
  if (d >= 0.0) return F_s + d / (x2 * (1.0 - beta) + d) * (Fm - F_s);
  return F_s + d / (x2 * (1.0 + beta) - d) * (Fm + F_s);
}
/// d/dx of berg() (quotient rule on the paper form).
double berg_slope(double Fm, double x2, double x_s, double F_s, double x) {
  const double beta = F_s / Fm, d = x - x_s;
  if (d >= 0.0) {
    const double c = x2 * (1.0 - beta);
    return c / ((c + d) * (c + d)) * (Fm - F_s);
  }
  const double c = x2 * (1.0 + beta);
  return c / ((c - d) * (c - d)) * (Fm + F_s);
}

/// Berg's steady loop under u = a sin(w t): the loading branch from (-a, -F_a) must reach (a, F_a)
/// (the unloading branch is its mirror image), i.e. with f = F_a/F_fmax
///   2 f = 2a (1 + f) / (x2 (1 + f) + 2a)   <=>   x2 f^2 + (x2 + a) f - a = 0.
struct SteadyLoop {
  double F_a;          ///< N/m, force at the extremes
  double k_storage;    ///< N/m^2, first-harmonic k' = (2/(pi a)) int_{-pi/2}^{pi/2} F_up(a sin t) sin t dt
  double k_loss;       ///< N/m^2, k'' = W/(pi a^2)
  double W;            ///< J/m per cycle, 2 int_{-a}^{a} F_up du (closed form)
  double k_secant;     ///< N/m^2, F_a / a
  double contraction;  ///< per half cycle: d F_t / d F_b = 1 - (2a/(b + 2a))^2 at the fixed point
};
SteadyLoop berg_steady_loop(double Fm, double x2, double a) {
  SteadyLoop s{};
  const double f = (-(x2 + a) + std::sqrt((x2 + a) * (x2 + a) + 4.0 * x2 * a)) / (2.0 * x2);
  s.F_a = f * Fm;
  const auto up = [&](double u) { return berg(Fm, x2, -a, -s.F_a, u); };
  // k' by composite Simpson on [-pi/2, pi/2] (smooth integrand; 4000 intervals: error ~ 1e-13).
  const int n = 4000;
  const double h = pi / n;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double t = -0.5 * pi + i * h;
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
    sum += w * up(a * std::sin(t)) * std::sin(t);
  }
  s.k_storage = 2.0 / (pi * a) * (sum * h / 3.0);
  // W = 2 int_0^{2a} [-F_a + R y/(b + y)] dy = 2 [2a (R - F_a) - R b ln(1 + 2a/b)], R = Fm + F_a,
  // b = x2 (1 + F_a/Fm).
  const double R = Fm + s.F_a, b = x2 * (1.0 + f);
  s.W = 2.0 * (2.0 * a * (R - s.F_a) - R * b * std::log1p(2.0 * a / b));
  s.k_loss = s.W / (pi * a * a);
  s.k_secant = s.F_a / a;
  const double r = 2.0 * a / (b + 2.0 * a);
  s.contraction = 1.0 - r * r;
  return s;
}
/// Cycles for the bench's virgin start to reach Berg's steady loop: the top/bottom forces approach
/// their fixed point geometrically (two half cycles per cycle); 1e-8 of the initial offset.
int settle_cycles(const SteadyLoop& s) {
  return static_cast<int>(std::ceil(std::log(1e-8) / (2.0 * std::log(s.contraction)))) + 4;
}

/// Maxwell branch K* per unit length, continuous and for the trapezoidal update at step dt (the
/// exact discrete transfer function: w -> (2/dt) tan(w dt/2)).
cplx maxwell(double k2, double c2, double w) {
  if (k2 == 0.0) return 0.0;
  const cplx iwc(0.0, w * c2);
  return k2 * iwc / (k2 + iwc);
}
cplx maxwell_discrete(double k2, double c2, double w, double dt) {
  return maxwell(k2, c2, 2.0 / dt * std::tan(0.5 * w * dt));
}

/// The bench's time step at f (Hz): 400 steps per cycle.
double dt_of(double f) { return 1.0 / (400.0 * f); }

/// Incremental-form preload map p = (P0/m)[(1 + (1-x) m p_ref/P0)^(1/(1-x)) - 1] (p_ref > 0).
double psi(double p_ref, double m, double x, double P0) {
  if (p_ref <= 0.0) return p_ref;
  return P0 / m * (std::pow(1.0 + (1.0 - x) * m * p_ref / P0, 1.0 / (1.0 - x)) - 1.0);
}

/// One displacement-controlled bench test of a sample of length 0.75 m at zero preload.
lab::HarmonicResult bench(const Params& p, double a, double f, int settle) {
  const auto inst = friction_zener().create(fz_values(p));
  lab::HarmonicTest t;
  t.sample_length = 0.75;
  t.control = lab::Control::displacement;
  t.preload = 0.0;
  t.amplitude = a;
  t.frequency = f;
  t.settle_cycles = settle;
  t.cycles = 4;
  t.max_cycles = settle + 8;
  t.preload_ramp = 0.1;
  t.preload_hold = 0.0;
  return lab::run_harmonic_test(*inst, t);
}

void print_report(const trackdyn::sdk::ContractReport& r, const std::string& what) {
  for (const auto& n : r.notes)
    if (n.rfind("(e) f", 0) != 0 && n.rfind("(c) kink", 0) != 0) MESSAGE(what << ": " << n);
  for (const auto& f : r.failures) MESSAGE(what << ": FAILURE " << f);
}

}  // namespace

TEST_CASE("contract: friction_zener passes check_law (reference, friction only, sharp, with preload)") {
  // The contract's history reaches 2.5 mm and -0.6 mm with reversals of 5..30 um and holds; x2 of
  // 0.05..0.4 mm puts it on both the nearly linear start and the saturated part of Berg's branches.
  // Holds (u = u_n) are kinks of the friction force: the law's tangent there is the mean of the two
  // one-sided slopes, which is what the central difference of check (c) sees.
  // Check (e) compares small loops with the vanishing-amplitude K* (k_e + F_fmax/x2 + Maxwell). The
  // friction element deviates from it by ~ 2.2 a/x2 (measured below): 0.55 % at the default 1 um for
  // x2 = 0.4 mm, so the loops here are 0.1 um (0.05 %). About u0 = 0 only: about a preload Berg's
  // element has no closed small loop -- the top and bottom forces drift towards the symmetric loop
  // by a fraction ~ (2a/(x2 (1 - beta)))^2 per half cycle, over ~1e5..1e7 cycles at these amplitudes
  // -- so the contract's steady-state detection cannot settle there.
  const Params kSharp{10e6, 20e6, 2e5, 30e3, 0.1e-3};
  Params preload_total = kRef;
  preload_total.x = 0.21;
  preload_total.measure = "per_support";
  preload_total.form = "total";
  Params preload_incremental = kRef;
  preload_incremental.x = 0.21;
  const std::pair<Params, const char*> cases[] = {{kRef, "reference"},
                                                  {kFriction, "friction only"},
                                                  {kSharp, "sharp friction (x2 = 0.1 mm)"},
                                                  {preload_incremental, "reference, x 0.21 incremental"},
                                                  {preload_total, "reference, x 0.21 per_support total"}};
  for (const auto& [p, what] : cases) {
    const std::string name = what;
    CAPTURE(name);
    trackdyn::sdk::ContractOptions opt;
    opt.static_deflections = {0.0};
    opt.amplitude = 1e-4;  // 0.1 um: the friction element's own O(a/x2) deviation, ~2.2 a/x2, is 0.05 %
    // harmonic_stiffness also at 50 and 200 um loops (they shake down in tens of cycles); not with
    // the preload map, whose onset of stiffening at u0 = 0 it does not describe (README).
    if (p.x == 0.0) opt.harmonic_amplitudes = {0.05, 0.2};
    const auto r = trackdyn::sdk::check_law(friction_zener().raw(), fz_values(p), opt);
    print_report(r, std::string("friction_zener ") + what);
    CHECK(r.ok());
  }
}

TEST_CASE("laws: friction_zener friction branch follows Berg's virgin curve and reversal branches exactly") {
  // Physical expectation (Berg 1998): from the virgin state F_f = F_fmax u/(x2 + |u|) (half of
  // F_fmax at u = x2, -> F_fmax); after a reversal at (x_s, F_s) the paper's loading/unloading
  // formula with beta = F_s/F_fmax. The update is exact (no time-step error), so the plugin must
  // match to rounding (1e-13 relative) at every step, whatever the step size and time step, with
  // reversal points that the test takes from its own evaluation of the formula. The tangent is
  // the formula's derivative (1e-12). A hold continues the branch (no reversal).
  const double Fm = kFriction.F_fmax, x2 = kFriction.x2, l = 0.6;
  const auto inst = friction_zener().create(fz_values(kFriction));
  LawHost host(inst, {l});
  host.reset();
  double u_prev = 0.0, worst = 0.0, worst_k = 0.0;
  double x_s = 0.0, F_s = 0.0, dir = 0.0;  // the test's own bookkeeping of Berg's reversal point
  int reversals = 0;
  const auto go = [&](double target, int n, double dt) {
    for (int i = 1; i <= n; ++i) {
      const double u = u_prev + (target - u_prev) / (n - i + 1);
      const double du = u - u_prev;
      if (du != 0.0 && (du > 0.0 ? 1.0 : -1.0) != dir) {
        F_s = berg(Fm, x2, x_s, F_s, u_prev);  // the force where the motion reverses
        x_s = u_prev;
        dir = du > 0.0 ? 1.0 : -1.0;
        ++reversals;
      }
      step_to(host, std::vector<double>{u}, std::vector<double>{du / dt}, dt);
      const double expected = l * berg(Fm, x2, x_s, F_s, u);
      const double err = std::abs(host.force()[0] - expected) / std::max(std::abs(expected), 1e-300);
      worst = std::max(worst, err);
      CHECK_MESSAGE(err <= 1e-13, "u " << u << ": F " << host.force()[0] << " vs Berg " << expected);
      if (du != 0.0) {
        const double k = l * berg_slope(Fm, x2, x_s, F_s, u);
        const double err_k = std::abs(host.dfdu()[0] - k) / k;
        worst_k = std::max(worst_k, err_k);
        CHECK_MESSAGE(err_k <= 1e-12, "u " << u << ": dF/du " << host.dfdu()[0] << " vs " << k);
      }
      u_prev = u;
    }
  };
  // The virgin curve, in coarse and fine steps and two time steps.
  go(0.4e-3, 1, 1e-3);
  CHECK(host.force()[0] == doctest::Approx(0.5 * l * Fm).epsilon(1e-14));  // half F_fmax at x2
  go(1.5e-3, 37, 1e-4);
  go(1.5e-3, 5, 1e-4);    // hold
  go(2.0e-3, 10, 1e-2);   // continues: no reversal
  CHECK(reversals == 1);  // only the virgin start
  // Unloading through zero into tension, reloading, inner reversals, a large excursion.
  go(-0.8e-3, 40, 1e-4);
  go(0.6e-3, 3, 1e-3);
  go(0.2e-3, 25, 1e-4);
  go(0.25e-3, 2, 1e-4);
  go(-5e-3, 60, 1e-4);
  go(5e-3, 80, 1e-4);
  CHECK(reversals == 7);
  // Saturation: far from the reversal the force tends to F_fmax.
  go(1.0, 1, 1e-4);
  CHECK(host.force()[0] / l == doctest::Approx(Fm).epsilon(2e-3));
  CHECK(host.force()[0] / l < Fm);
  MESSAGE("friction branch vs Berg's formulas: worst relative error force "
          << worst << ", tangent " << worst_k << " over " << reversals << " reversals");
  // The negative virgin curve is the mirror image.
  host.reset();
  step_to(host, std::vector<double>{-0.7e-3}, std::vector<double>{0.0}, 1e-3);
  CHECK(host.force()[0] == doctest::Approx(-l * Fm * 0.7e-3 / (x2 + 0.7e-3)).epsilon(1e-14));
}

TEST_CASE("laws: friction_zener hold keeps the state and returns the mean one-sided tangent") {
  // Expectation: u = u_n is a hold: the trial state equals the committed one bit for bit and the
  // force is unchanged. F is not differentiable there: on one side the branch continues (slope of
  // Berg's formula at u_n), on the other a new branch starts with slope F_fmax/x2. The law returns
  // the mean (the derivative a central difference sees), coded here from the formula; and the
  // one-sided difference quotients of the plugin's own update equal the two slopes.
  const Params& p = kRef;
  const double l = 0.75, dt = 1e-4;
  const auto inst = friction_zener().create(fz_values(p));
  LawHost host(inst, {l});
  host.reset();
  for (const double u : {0.1e-3, 0.3e-3, 0.45e-3})
    step_to(host, std::vector<double>{u}, std::vector<double>{1.0}, dt);
  // Committed: loading branch from the virgin state (0, 0) at u_n = 0.45 mm, Maxwell force f2_n.
  const double u_n = 0.45e-3;
  const double F_n = host.force()[0];
  host.u()[0] = u_n;
  host.v()[0] = 0.0;
  REQUIRE(host.evaluate(dt) == TD_OK);
  const double a = 0.5 * p.k2 * dt / p.c2;
  const double k_cont = berg_slope(p.F_fmax, p.x2, 0.0, 0.0, u_n);
  const double k_rev = p.F_fmax / p.x2;
  const double expected = l * (p.k_e + 0.5 * (k_cont + k_rev) + p.k2 / (1.0 + a));
  CHECK(host.dfdu()[0] == doctest::Approx(expected).epsilon(1e-12));
  // The Maxwell branch relaxes during the hold: F = l (k_e u + F_f + (1-a)/(1+a) f2_n).
  const double h = 1e-10;
  const auto F_at = [&](double u) {
    host.u()[0] = u;
    REQUIRE(host.evaluate(dt) == TD_OK);
    return host.force()[0];
  };
  const double F0 = F_at(u_n);
  const double right = (F_at(u_n + h) - F0) / h, left = (F0 - F_at(u_n - h)) / h;
  CHECK(right == doctest::Approx(l * (p.k_e + k_cont + p.k2 / (1.0 + a))).epsilon(1e-5));
  CHECK(left == doctest::Approx(l * (p.k_e + k_rev + p.k2 / (1.0 + a))).epsilon(1e-5));
  MESSAGE("hold at u_n = 0.45 mm: one-sided slopes " << left << " | " << right << " N/m, tangent "
                                                     << host.dfdu()[0] << " N/m, F_n " << F_n << " N");
  // A friction-only law holds its force exactly and leaves the state bit for bit.
  const auto fr = friction_zener().create(fz_values(kFriction));
  LawHost h2(fr, {l});
  h2.reset();
  for (const double u : {0.2e-3, 0.5e-3, 0.3e-3})
    step_to(h2, std::vector<double>{u}, std::vector<double>{0.0}, dt);
  const double F_hold = h2.force()[0];
  for (int k = 0; k < 3; ++k) {
    step_to(h2, std::vector<double>{0.3e-3}, std::vector<double>{0.0}, dt);
    CHECK(h2.force()[0] == F_hold);
  }
}

TEST_CASE("laws: friction_zener steady loops: k_eq falls with amplitude as Berg's model predicts") {
  // Physical expectation: under u = a sin(w t) Berg's friction element settles on the loop whose
  // loading branch from (-a, -F_a) reaches (a, F_a): x2 f^2 + (x2 + a) f - a = 0, f = F_a/F_fmax.
  // Its first-harmonic stiffness k' (Simpson quadrature of Berg's branch), loss k'' = W/(pi a^2)
  // with the closed-form loop area W, and secant F_a/a fall from F_fmax/x2 (a -> 0) towards
  // F_fmax/a (a >> x2). The virtual lab bench (displacement control, 400 steps per cycle, the
  // least-squares first harmonic of lab/periodic_fit) drives the friction element alone from the
  // virgin state for enough cycles that the reversal forces have converged to 1e-8 (Berg's loops
  // are not closed: the approach is geometric, by 1 - (2a/(b + 2a))^2 per half cycle).
  // Tolerance: 0.5 % (the issue's); the measured errors are printed. The secant is taken from the
  // recorded samples (the reversal falls on a sample); the bench's k_secant, from its 9-harmonic
  // fit, rounds the loop's corner (printed, not checked: 0.8 % low at a = 5 x2).
  const double Fm = kFriction.F_fmax, x2 = kFriction.x2, L = 0.75;
  double previous = 2.0 * Fm / x2, worst = 0.0;
  for (const double ratio : {0.05, 0.2, 0.5, 1.0, 2.0, 5.0}) {
    const double a = ratio * x2;
    CAPTURE(ratio);
    const SteadyLoop s = berg_steady_loop(Fm, x2, a);
    const auto r = bench(kFriction, a, 1.0, settle_cycles(s));
    const double e_k = std::abs(r.k_eq / L - s.k_storage) / s.k_storage;
    const double e_l = std::abs(r.k_loss / L - s.k_loss) / s.k_loss;
    const double e_w = std::abs(r.loop_energy / L - s.W) / s.W;
    const auto [u_lo, u_hi] = std::minmax_element(r.u.begin(), r.u.end());
    const auto [f_lo, f_hi] = std::minmax_element(r.f.begin(), r.f.end());
    const double secant = (*f_hi - *f_lo) / (*u_hi - *u_lo) / L;
    const double e_s = std::abs(secant - s.k_secant) / s.k_secant;
    const double e_fit = std::abs(r.k_secant / L - s.k_secant) / s.k_secant;
    worst = std::max({worst, e_k, e_l, e_w, e_s});
    char text[300];
    std::snprintf(text, sizeof text,
                  "a/x2 %4.2f (%d cycles): k_eq %.6g (Berg %.6g, err %.1e), k'' %.6g (err %.1e), W %.6g J/m "
                  "(err %.1e), secant %.6g (err %.1e; bench fit %.1e) N/m^2; k_eq/(F_fmax/x2) %.4f",
                  ratio, r.harmonic_cycles, r.k_eq / L, s.k_storage, e_k, r.k_loss / L, e_l,
                  r.loop_energy / L, e_w, secant, e_s, e_fit, s.k_storage / (Fm / x2));
    MESSAGE(text);
    CHECK(e_k <= 5e-3);
    CHECK(e_l <= 5e-3);
    CHECK(e_w <= 5e-3);
    CHECK(e_s <= 5e-3);
    CHECK(r.k_eq / L < previous);  // falls with amplitude
    previous = r.k_eq / L;
  }
  // The limits: a -> 0 gives the initial slope F_fmax/x2 of every branch; a >> x2 the Coulomb
  // limit, k' -> 4 F_fmax/(pi a) (first harmonic of a square wave of height F_fmax).
  CHECK(berg_steady_loop(Fm, x2, 1e-6 * x2).k_storage == doctest::Approx(Fm / x2).epsilon(1e-5));
  const double big = 1e5 * x2;
  const SteadyLoop coulomb = berg_steady_loop(Fm, x2, big);
  CHECK(coulomb.k_loss == doctest::Approx(4.0 * Fm / (pi * big)).epsilon(1e-3));
  CHECK(coulomb.k_storage < 1e-2 * coulomb.k_loss);
  MESSAGE("steady loops vs Berg's model: worst relative error " << worst);
}

TEST_CASE("laws: friction_zener friction loop is rate independent, the Maxwell branch adds rate dependence") {
  // Physical expectation: Berg's friction force depends on the path of u only, so the loop of the
  // friction element alone is the same at 0.1 Hz and 10 Hz (<= 0.5 %; the update has no time step
  // in it, so to rounding). In the full law the branches are in parallel and add: the loop area
  // is W_friction (Berg, closed form above) + pi a^2 Im K*_Maxwell(w) (the trapezoidal update's
  // exact discrete K*), and k_eq = k_e + k'_friction + Re K*_Maxwell: now the area depends on the
  // rate (by a factor 1.24 between 0.1 and 10 Hz here).
  const double L = 0.75;
  const double a = kFriction.x2;  // friction-only: a/x2 = 1
  const SteadyLoop s = berg_steady_loop(kFriction.F_fmax, kFriction.x2, a);
  const auto slow = bench(kFriction, a, 0.1, settle_cycles(s));
  const auto fast = bench(kFriction, a, 10.0, settle_cycles(s));
  const double dW = std::abs(slow.loop_energy - fast.loop_energy) / slow.loop_energy;
  const double dk = std::abs(slow.k_eq - fast.k_eq) / slow.k_eq;
  MESSAGE("friction only, a = x2: loop energy 0.1 Hz " << slow.loop_energy << " J, 10 Hz " << fast.loop_energy
                                                       << " J (relative difference " << dW
                                                       << "), k_eq difference " << dk);
  CHECK(dW <= 5e-3);
  CHECK(dk <= 5e-3);
  CHECK(dW <= 1e-9);  // what the exact update gives
  // The reference law (k_e, Maxwell k2 c2, friction) at a = x2 = 0.2 mm.
  const Params& p = kRef;
  const double ar = p.x2;
  const SteadyLoop sr = berg_steady_loop(p.F_fmax, p.x2, ar);
  std::vector<double> W;
  for (const double f : {0.1, 10.0}) {
    const auto r = bench(p, ar, f, std::max(settle_cycles(sr), 60));
    const double w = 2.0 * pi * f, dt = 1.0 / (f * 400);
    const cplx KM = maxwell_discrete(p.k2, p.c2, w, dt);
    const double W_expected = sr.W + pi * ar * ar * KM.imag();
    const double k_expected = p.k_e + sr.k_storage + KM.real();
    const double e_w = std::abs(r.loop_energy / L - W_expected) / W_expected;
    const double e_k = std::abs(r.k_eq / L - k_expected) / k_expected;
    MESSAGE("reference law, a = x2, " << f << " Hz: W " << r.loop_energy / L << " J/m (friction " << sr.W
                                      << " + Maxwell " << pi * ar * ar * KM.imag() << ", err " << e_w
                                      << "), k_eq " << r.k_eq / L << " N/m^2 (expected " << k_expected
                                      << ", err " << e_k << ")");
    CHECK(e_w <= 5e-3);
    CHECK(e_k <= 5e-3);
    W.push_back(r.loop_energy);
  }
  CHECK(W[1] / W[0] > 1.2);  // rate dependent
}

TEST_CASE("laws: friction_zener dissipates a non-negative energy per cycle") {
  // Physical expectation: a passive support absorbs work over every steady cycle, W = closed
  // integral of F du >= 0. Periodic displacement paths with inner reversals (0 -> a -> -0.3a ->
  // 0.5a -> 0.1a -> -a -> 0, and the plain +-a loop), amplitudes from 0.02 x2 to 10 x2, rates 1 and
  // 20 Hz, about zero and about a preload, for every parameter set including the preload map (x =
  // 0.21, both forms); W by the trapezoidal rule over the last of 40 periods of 600 steps.
  Params inc = kRef, tot = kRef;
  inc.x = 0.21;
  tot.x = 0.21;
  tot.form = "total";
  tot.measure = "per_support";
  const Params kSharp{10e6, 20e6, 2e5, 30e3, 0.05e-3};  // saturates within 1 mm
  const std::vector<double> inner{0.0, 1.0, -0.3, 0.5, 0.1, -1.0, 0.0};
  const std::vector<double> plain{0.0, 1.0, -1.0, 0.0};
  double least = HUGE_VAL;
  int runs = 0;
  for (const Params& p : {kRef, kFriction, kSharp, inc, tot}) {
    const auto inst = friction_zener().create(fz_values(p));
    for (const double ratio : {0.02, 0.3, 1.0, 10.0}) {
      for (const double u0 : {0.0, 1e-3}) {
        for (const auto* shape : {&inner, &plain}) {
          for (const double f : {1.0, 20.0}) {
            const double a = ratio * p.x2, l = 0.6;
            LawHost host(inst, {l});
            host.reset();
            const int per_seg = 600 / static_cast<int>(shape->size() - 1),
                      steps = per_seg * int(shape->size() - 1);
            const double dt = 1.0 / (f * steps);
            double u_prev = 0.0, F_prev = 0.0, W = 0.0;
            // ramp to u0 (not part of the periodic path)
            for (int i = 1; i <= 100; ++i) {
              const double u = u0 * i / 100.0;
              step_to(host, std::vector<double>{u}, std::vector<double>{(u - u_prev) / dt}, dt);
              u_prev = u;
            }
            F_prev = host.force()[0];
            for (int period = 0; period < 40; ++period) {
              W = 0.0;
              for (std::size_t seg = 0; seg + 1 < shape->size(); ++seg)
                for (int i = 1; i <= per_seg; ++i) {
                  const double u =
                      u0 + a * ((*shape)[seg] + ((*shape)[seg + 1] - (*shape)[seg]) * i / per_seg);
                  step_to(host, std::vector<double>{u}, std::vector<double>{(u - u_prev) / dt}, dt);
                  const double F = host.force()[0];
                  W += 0.5 * (F + F_prev) * (u - u_prev);
                  u_prev = u;
                  F_prev = F;
                }
            }
            const double scale = std::max(std::abs(F_prev), 1.0) * a;  // J
            least = std::min(least, W / scale);
            ++runs;
            CHECK_MESSAGE(W >= -1e-12 * scale, "W " << W << " J, a " << a << ", u0 " << u0 << ", f " << f);
          }
        }
      }
    }
  }
  MESSAGE(runs << " periodic runs: smallest W / (|F| a) " << least);
}

TEST_CASE("laws: friction_zener K* is the vanishing-amplitude limit of the loops") {
  // Expectation: every Berg branch starts with the slope F_fmax/x2, with no loss, so as a -> 0 the
  // loops tend to K* = l G(P) [k_e + F_fmax/x2 + K*_Maxwell(w)] (G = 1 without preload dependence,
  // whatever the static force); the error of a loop of amplitude a is O(a/x2). Measured through
  // the law host about u0 = 0 at 5 Hz: the error falls ~ 10x per decade of amplitude and is below
  // 3 a/x2. And the plugin's K* is that formula (1e-14), also with a preload factor.
  const Params& p = kRef;
  const double l = 0.6, f = 5.0, w = 2.0 * pi * f;
  const auto inst = friction_zener().create(fz_values(p));
  const cplx K_law = *inst->complex_stiffness(w, 0.0, l);
  const cplx K_closed = l * (p.k_e + p.F_fmax / p.x2 + maxwell(p.k2, p.c2, w));
  CHECK(std::abs(K_law - K_closed) <= 1e-14 * std::abs(K_closed));
  CHECK(std::abs(*inst->complex_stiffness(w, 30e3, l) - K_closed) <= 1e-14 * std::abs(K_closed));
  std::vector<double> errs;
  for (const double ratio : {1e-2, 1e-3}) {
    LawHost host(inst, {l});
    host.reset();
    const auto K = harmonic(host, std::vector<double>{0.0}, ratio * p.x2, f, 400, 1.0);
    const cplx K_disc = l * (p.k_e + p.F_fmax / p.x2 + maxwell_discrete(p.k2, p.c2, w, 1.0 / (f * 400)));
    const double err = std::abs(K[0] - K_disc) / std::abs(K_disc);
    MESSAGE("a/x2 = " << ratio << ": K*_meas " << K[0] << " vs K* " << K_disc << " N/m: error " << err);
    CHECK(err <= 3.0 * ratio);
    errs.push_back(err);
  }
  CHECK(errs[0] / errs[1] == doctest::Approx(10.0).epsilon(0.2));
  // With the preload map (incremental, per_unit_length): G = g(P), P = F0/l.
  Params q = kRef;
  q.x = 0.21;
  const auto pre = friction_zener().create(fz_values(q));
  const double F0 = 30e3, P = F0 / l;
  const double g = std::pow(1.0 + P / q.P0, q.x);
  CHECK(std::abs(*pre->complex_stiffness(w, F0, l) - g * K_closed) <= 1e-13 * std::abs(g * K_closed));
}

TEST_CASE("laws: friction_zener preload dependence maps the whole reference force") {
  // Expectation (sdk/preload.hpp, as zener_preload): with x != 0 the law's force per unit length is
  // p = Psi(p_ref) (incremental) or solves p = g(m p) p_ref (total), where p_ref is the force of the
  // same law with x = 0 along the same path -- friction, spring and Maxwell branch alike. Checked
  // along a path with reversals, in compression and tension (p_ref < 0: p = p_ref), 1e-12.
  const double l = 0.6, dt = 2e-4;
  Params base = kRef, inc = kRef, tot = kRef;
  inc.x = 0.21;
  tot.x = 0.21;
  tot.form = "total";
  tot.measure = "per_support";
  LawHost h0(friction_zener().create(fz_values(base)), {l});
  LawHost hi(friction_zener().create(fz_values(inc)), {l});
  LawHost ht(friction_zener().create(fz_values(tot)), {l});
  for (LawHost* h : {&h0, &hi, &ht}) h->reset();
  const std::vector<double> targets{1.2e-3, 0.3e-3, 2.5e-3, -0.5e-3, 0.8e-3};
  double u_prev = 0.0, worst = 0.0;
  for (const double target : targets) {
    for (int i = 1; i <= 30; ++i) {
      const double u = u_prev + (target - u_prev) / (31 - i);
      for (LawHost* h : {&h0, &hi, &ht}) step_to(*h, std::vector<double>{u}, std::vector<double>{0.0}, dt);
      const double p_ref = h0.force()[0] / l;
      const double p_inc = hi.force()[0] / l, p_tot = ht.force()[0] / l;
      const double e_i = std::abs(p_inc - psi(p_ref, 1.0, inc.x, inc.P0)) / std::max(std::abs(p_inc), 1.0);
      const double g = std::pow(1.0 + std::max(l * p_tot, 0.0) / tot.P0, tot.x);
      const double e_t = std::abs(p_tot - g * p_ref) / std::max(std::abs(p_tot), 1.0);
      worst = std::max({worst, e_i, e_t});
      CHECK(e_i <= 1e-12);
      CHECK(e_t <= 1e-12);
      u_prev = u;
    }
  }
  MESSAGE("preload map vs the x = 0 law: worst relative error " << worst);
}

TEST_CASE("laws: friction_zener refuses bad parameters and its example scenarios load") {
  const Law& law = friction_zener();
  auto v = fz_values(kRef);
  v[4] = 0.0;  // x2 below its bound
  CHECK_THROWS((void)law.create(v));
  v = fz_values(kRef);
  v[2] = 0.0;  // c2 below its bound
  CHECK_THROWS((void)law.create(v));
  const std::string dir = std::string(TRACKDYN_SOURCE_DIR) + "/scenarios/laws/friction_zener/";
  const auto protocol = lab::load_lab_protocol(dir + "lab.toml", registry());
  CHECK(protocol.law.name == "friction_zener");
  CHECK(protocol.amplitudes.size() >= 3);
  const auto study = trackdyn::scenario::load_study(dir + "passage.toml", registry());
  CHECK(study.runs.size() == 1);
}

TEST_CASE("laws: friction_zener harmonic_stiffness is Berg's steady loop (closed form vs quadrature)") {
  // Expectation: for the friction element alone (k_e = k2 = 0, x = 0), harmonic_stiffness / l is
  // the first harmonic of Berg's steady loop: k' equal to the Simpson quadrature of the loading
  // branch above and k'' = W/(pi a^2) with W in the log form above, from a = 0.01 x2 to 1000 x2,
  // to 1e-12 of F_fmax/x2 (measured 1.1e-14). At a -> 0 it is the lossless K* = F_fmax/x2 with
  // k'' = (8/(3 pi)) k0 (a/x2) (1 - 4 a/x2 + O(a^2)) (from f = a/x2 - 2 (a/x2)^2 and
  // h = (4/3) f^3; the log form cancels there, so the expansion is checked instead), and far above
  // x2 Coulomb's 4 F_fmax/(pi a) (to O((x2/a) ln(a/x2))). The plugin switches from the series of
  // h(f) to its closed form at f = 1/4 (a = 5 x2/12): no step across it beyond rounding (1e-13).
  // The same about a static force (the element shakes down to the symmetric loop) and at every
  // frequency.
  const double Fm = kFriction.F_fmax, x2 = kFriction.x2, l = 0.6, k0 = Fm / x2;
  const auto inst = friction_zener().create(fz_values(kFriction));
  const auto K = [&](double a, double F0 = 0.0, double w = 10.0) {
    return *inst->harmonic_stiffness(w, F0, a, l) / l;
  };
  double worst = 0.0;
  for (const double ratio : {0.01, 0.05, 0.2, 0.5, 1.0, 2.0, 5.0, 20.0, 1000.0}) {
    const SteadyLoop s = berg_steady_loop(Fm, x2, ratio * x2);
    const cplx k = K(ratio * x2);
    const double e_s = std::abs(k.real() - s.k_storage) / k0, e_l = std::abs(k.imag() - s.k_loss) / k0;
    worst = std::max({worst, e_s, e_l});
    CHECK_MESSAGE(e_s <= 1e-12, "a/x2 " << ratio << ": k' " << k.real() << " vs " << s.k_storage);
    CHECK_MESSAGE(e_l <= 1e-12, "a/x2 " << ratio << ": k'' " << k.imag() << " vs " << s.k_loss);
    CHECK(K(ratio * x2, 30e3, 1000.0) == k);
  }
  MESSAGE("harmonic_stiffness vs Berg's loop by quadrature: worst error " << worst << " of F_fmax/x2");
  CHECK(K(0.0) == cplx(k0, 0.0));
  for (const double ratio : {1e-9, 1e-6, 1e-4}) {
    const cplx k = K(ratio * x2);
    CHECK(k.real() == doctest::Approx(k0).epsilon(2.0 * ratio));
    CHECK(k.imag() == doctest::Approx(8.0 / (3.0 * pi) * k0 * ratio * (1.0 - 4.0 * ratio)).epsilon(1e-6));
  }
  CHECK(K(1e5 * x2).imag() == doctest::Approx(4.0 * Fm / (pi * 1e5 * x2)).epsilon(1e-3));
  // Across the switch in steps of 1e-15 a: each step moves K by ~1e-15 |K| (smoothly), a branch
  // mismatch would show as a larger jump.
  const double a_switch = 5.0 * x2 / 12.0;
  double jump = 0.0;
  for (int k = -8; k < 8; ++k)
    jump = std::max(jump, std::abs(K(a_switch * (1.0 + (k + 1) * 1e-15)) - K(a_switch * (1.0 + k * 1e-15))) /
                              std::abs(K(a_switch)));
  MESSAGE("largest step across the series/closed-form switch: " << jump << " of |K|");
  CHECK(jump <= 1e-13);
}

TEST_CASE("laws: friction_zener harmonic_stiffness against the lab bench, about zero and two preloads") {
  // Expectation: the reference law (k_e, Maxwell, friction) on a 0.75 m sample, displacement
  // control u_P + a sin(w t) after a force-controlled preload (0, 6 and 37 kN), run to a steady
  // state (K* and U1 change by < 1e-9 between 4-cycle windows), a = 0.05, 0.5 and 2 x2, 1 and 10 Hz.
  // With x = 0 harmonic_stiffness(w_d, P, a), w_d = (2/dt) tan(w dt/2) the frequency the
  // trapezoidal Maxwell update responds to, is the steady K at the nominal preload: about a preload
  // the friction element shakes down to the same symmetric loop as about zero (measured <= 8e-8;
  // tolerance 1e-6, the steady-state criterion's reach at a = 0.05 x2, where the reversal forces
  // converge by 1 - 0.008 per half cycle). Under force control (2 kN about the preloads,
  // x = 0.21) harmonic_stiffness(w, P, |U1|) is the first harmonic to the distortion of u that a
  // sinusoidal force gives (the describing function assumes a sinusoidal u): measured <= 6.6e-4 at
  // |U1| ~ 0.17 x2, tolerance 1e-3. (Displacement control about a preload with x != 0 moves the mean force:
  // see tests/laws/test_zener_extended.cpp and README.md.)
  const double L = 0.75;
  const auto inst = friction_zener().create(fz_values(kRef));
  double worst = 0.0;
  for (const double P : {0.0, 6e3, 37e3}) {
    for (const double ratio : {0.05, 0.5, 2.0}) {
      for (const double f : {1.0, 10.0}) {
        const double a = ratio * kRef.x2, w = 2.0 * pi * f;
        const auto r = lab::run_harmonic_test(*inst, {.preload = P,
                                                      .amplitude = a,
                                                      .control = lab::Control::displacement,
                                                      .frequency = f,
                                                      .settle_cycles = 4,
                                                      .steady_tolerance = 1e-9,
                                                      .max_cycles = 20000});
        const cplx H = *inst->harmonic_stiffness(2.0 / (dt_of(f)) * std::tan(0.5 * w * dt_of(f)), P, a, L);
        const double err = std::abs(cplx(r.k_storage, r.k_loss) - H) / std::abs(H);
        worst = std::max(worst, err);
        CHECK_MESSAGE(err <= 1e-6, "P " << P << " N, a/x2 " << ratio << ", " << f
                                        << " Hz: " << r.harmonic_cycles << " cycles, |K - H|/|H| " << err);
      }
    }
  }
  MESSAGE("displacement control, x = 0: worst |K - harmonic_stiffness|/|H| " << worst);
  Params pre = kRef;
  pre.x = 0.21;
  const auto preloaded = friction_zener().create(fz_values(pre));
  worst = 0.0;
  for (const double P : {6e3, 37e3}) {
    for (const double f : {1.0, 10.0}) {
      const auto r = lab::run_harmonic_test(
          *preloaded,
          {.preload = P, .amplitude = 2e3, .frequency = f, .settle_cycles = 4, .steady_tolerance = 1e-9});
      const cplx H = *preloaded->harmonic_stiffness(2.0 * pi * f, P, r.displacement_amplitude, L);
      const double err = std::abs(cplx(r.k_storage, r.k_loss) - H) / std::abs(H);
      worst = std::max(worst, err);
      CHECK_MESSAGE(err <= 1e-3, "force control, P " << P << " N, " << f << " Hz: |U1| "
                                                     << r.displacement_amplitude << " m, |K - H|/|H| "
                                                     << err);
    }
  }
  MESSAGE("force control, x = 0.21: worst |K - harmonic_stiffness|/|H| " << worst);
}

TEST_CASE("laws: friction_zener batch evaluation equals point-by-point evaluation bit for bit") {
  // Expectation: the batch path (four points at a time: BergFriction::update4 and the preload
  // map's series, PreloadDependence::map4) performs the per-point update's operations lane by
  // lane, so along histories with virgin starts, reversals, holds, tension and loads inside and
  // far beyond the map's series every output and every state entry is identical to the bit --
  // with and without friction, x = 0 and 0.21, every preload measure and both forms. 43 points:
  // ten groups of four and a remainder of three (the per-point loop).
  for (const Params& base : {kRef, kFriction, Params{40e6, 9.6e6, 0.7e6, 0.0, 0.2e-3}}) {
    for (const double x : {0.0, 0.21}) {
      for (const char* measure : {"per_unit_length", "per_support", "per_reference_length"}) {
        for (const char* form : {"incremental", "total"}) {
          Params p = base;
          p.x = x;
          p.measure = measure;
          p.form = form;
          CAPTURE(p.F_fmax);
          CAPTURE(x);
          CAPTURE(std::string(measure) + " " + form);
          long checked = 0;
          const long differ =
              batch_mismatches(*friction_zener().create(fz_values(p)), 43, 2e-5, 60, 1e-3, &checked);
          CHECK(checked == 43L * 60 * 10);
          CHECK(differ == 0);
        }
      }
    }
  }
}
