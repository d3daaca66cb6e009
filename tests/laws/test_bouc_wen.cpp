// The `bouc_wen` law plugin (plugins/bouc_wen): F/l = alpha k u + (1 - alpha) k z + c v with
// dz/du = 1 - (beta sign(du z) + gamma)|z|^n. The contract suite with its defaults and other
// parameter sets; the n = 1 update against the closed-form branches coded here (virgin curve,
// unloading through z = 0, path independence of a monotone step); the n = 2 update against its own
// closed forms (atanh / atan branches), which measures the Runge-Kutta accuracy the README states;
// the hold tangent; the steady loop and its first harmonic against an independent quadrature of
// the closed-form loop; the virtual lab bench against harmonic_stiffness (the k_eq of 69.4
// and 42.2 MN/m^2 at 0.1 and 1 mm, the same at 1, 10 and 30 Hz); passivity; the example scenarios.
//
// Units: u, z m (+ = compression), F N, k N/m^2 (per unit length), beta, gamma 1/m^n.
#include <doctest/doctest.h>

#include <trackdyn/sdk/contract.hpp>

#include "fit/law_fit.hpp"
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

const Law& bouc_wen() { return registry().find("bouc_wen"); }

struct Params {
  double k = 80e6, alpha = 0.5, beta = 6e3, gamma = 4e3, n = 1.0, c = 0.0;
  double x = 0.0;
  const char* form = "incremental";
};
std::vector<double> bw_values(const Params& p) {
  const Law& law = bouc_wen();
  return values_for(law, {{"k", p.k},
                          {"alpha", p.alpha},
                          {"beta", p.beta},
                          {"gamma", p.gamma},
                          {"n", p.n},
                          {"c", p.c},
                          {"x", p.x},
                          {"form", choice_index(law, "form", p.form)}});
}

void print_report(const trackdyn::sdk::ContractReport& r, const std::string& what) {
  for (const auto& n : r.notes)
    if (n.rfind("(e) f", 0) != 0) MESSAGE(what << ": " << n);
  for (const auto& f : r.failures) MESSAGE(what << ": FAILURE " << f);
}

/// z of a support of length l from its force (c = 0, no preload map): F/l = alpha k u + (1-alpha) k z.
double z_of(const Params& p, double force, double u, double l) {
  return (force / l - p.alpha * p.k * u) / ((1.0 - p.alpha) * p.k);
}

// ---- independent closed forms, n = 1 (w = z in the direction of motion, s = distance moved)
/// Loading away from z = 0 (w >= 0): w(s) = 1/c + (w0 - 1/c) e^{-c s}, c = beta + gamma.
double load_branch(double w0, double s, double beta, double gamma) {
  const double c = beta + gamma;
  return 1.0 / c + (w0 - 1.0 / c) * std::exp(-c * s);
}
/// From w0 < 0 towards zero with c = beta - gamma, then loading from zero.
double n1_branch(double w0, double s, double beta, double gamma) {
  if (w0 >= 0.0) return load_branch(w0, s, beta, gamma);
  // dw/ds = 1 - c w with c = beta - gamma while w < 0: w = 1/c + (w0 - 1/c) e^{-c s}, zero at s0.
  const double c = beta - gamma;
  const double s0 = c > 0.0 ? std::log(1.0 - c * w0) / c : -w0;
  if (s <= s0) return c > 0.0 ? 1.0 / c + (w0 - 1.0 / c) * std::exp(-c * s) : w0 + s;
  return load_branch(0.0, s - s0, beta, gamma);
}

}  // namespace

TEST_CASE(
    "contract: bouc_wen passes check_law (defaults, sharp yield n = 2 and 6, gamma = beta, gamma < 0, "
    "preload)") {
  // The defaults (z_max = 0.1 mm) and variants through the contract's default history and harmonic
  // runs about u0 = 0, 1 and 2.5 mm with preconditioning; the working-range amplitudes (50 um,
  // 0.3 mm, 1 mm) are compared with harmonic_stiffness.
  Params sharp2, sharp6, equal, negative, preload;
  sharp2.n = 2.0;
  sharp2.beta = 6e7;  // 1/m^2: z_max = (1e8)^(-1/2) = 1e-4 m
  sharp2.gamma = 4e7;
  sharp6.n = 6.0;
  sharp6.beta = 6e23;  // 1/m^6: z_max = (1e24)^(-1/6) = 1e-4 m
  sharp6.gamma = 4e23;
  equal.gamma = equal.beta;
  negative.gamma = -2e3;
  preload.x = 0.21;
  preload.c = 2e4;
  const std::pair<Params, const char*> cases[] = {{Params{}, "defaults"},  {sharp2, "n = 2"},
                                                  {sharp6, "n = 6"},       {equal, "gamma = beta"},
                                                  {negative, "gamma < 0"}, {preload, "x = 0.21, c = 2e4"}};
  for (const auto& [p, what] : cases) {
    const std::string name = what;
    CAPTURE(name);
    trackdyn::sdk::ContractOptions opt;
    // About u0 = 0 the preload map's onset of stiffening (a kink at P = 0) makes the first harmonic
    // O(x K a / P0) stiffer than G(0) = 1 says; harmonic_stiffness, linear in the map, does not
    // describe it: the large loops are checked without the map (friction_zener does the same).
    if (p.x == 0.0) opt.harmonic_amplitudes = {0.05, 0.3, 1.0};
    if (name != "defaults") {  // the variants on fewer harmonic runs (the law is rate independent)
      opt.frequencies = {10.0};
      opt.harmonic_lengths = {0.6};
      opt.static_deflections = {0.0, 2.5};
      if (p.x == 0.0) opt.harmonic_amplitudes = {0.3};
    }
    const auto r = trackdyn::sdk::check_law(bouc_wen().raw(), bw_values(p), opt);
    print_report(r, std::string("bouc_wen ") + what);
    CHECK(r.ok());
  }
}

TEST_CASE("contract: preconditioning reaches the steady loop that plain cycling reaches, in fewer cycles") {
  // Expectation: the steady loop of a Bouc-Wen support is unique, so the runs with and without the
  // contract's preconditioning measure the same K* to the steadiness criterion's accuracy (each
  // within ~5e-5 of the limit: 1e-4 between them) -- at 50 um about 1 mm, where plain cycling from
  // the monotonically loaded state shakes down fast (by exp(-4 beta a) = 0.30 per cycle), and at
  // 1 um about 2.5 mm, where it converges by only 2.4 % per cycle from a state far from the loop;
  // there the preconditioned run needs a third of the cycles (its start is ~1e-3 off the loop:
  // each decaying cycle starts mid-branch, ~ 2 beta A^2 (1 - r) from the next loop's branch).
  const auto measured = [](const trackdyn::sdk::ContractReport& r, int& cycles) {
    for (const auto& n : r.notes) {
      const auto at = n.find("K*_meas ");
      if (n.rfind("(e) f", 0) != 0 || at == std::string::npos) continue;
      double re = 0.0, im = 0.0;
      REQUIRE(std::sscanf(n.c_str() + at + 8, "%lf%lfi", &re, &im) == 2);
      REQUIRE(std::sscanf(n.c_str() + n.rfind('(') + 1, "%d", &cycles) == 1);
      return cplx(re, im);
    }
    FAIL("no (e) run note");
    return cplx();
  };
  const auto values = bw_values(Params{});
  for (const auto& [u0, a] : {std::pair{1.0, 0.05}, std::pair{2.5, 1e-3}}) {
    CAPTURE(u0);
    CAPTURE(a);
    trackdyn::sdk::ContractOptions opt;
    opt.static_deflections = {u0};
    opt.frequencies = {10.0};
    opt.harmonic_lengths = {0.6};
    opt.amplitude = a;
    opt.max_cycles = 2000;
    const auto with = trackdyn::sdk::check_law(bouc_wen().raw(), values, opt);
    opt.precondition_cycles = 0;
    const auto without = trackdyn::sdk::check_law(bouc_wen().raw(), values, opt);
    CHECK(with.ok());
    CHECK(without.ok());
    int cw = 0, co = 0;
    const cplx Kw = measured(with, cw), Ko = measured(without, co);
    MESSAGE("cycles to steady: " << cw << " preconditioned, " << co << " plain");
    CHECK(std::abs(Kw - Ko) <= 1e-4 * std::abs(Kw));
    if (a < 0.01) CHECK(2 * cw < co);
  }
}

TEST_CASE("laws: bouc_wen n = 1 follows the closed-form branches, one step or many") {
  // Expectation: from the virgin state, z(u) = (1 - e^{-(beta+gamma) u})/(beta+gamma); unloading
  // from u_r runs towards zero with beta - gamma and then loads the other way with beta + gamma.
  // The update is exact, so one step or 100 steps along a monotone path give the same z (to
  // rounding), and both equal the closed form.
  const Params p;
  const auto inst = bouc_wen().create(bw_values(p));
  const double l = 0.6, ur = 0.3e-3;
  for (const int steps : {1, 7, 100}) {
    CAPTURE(steps);
    LawHost h(inst, {l});
    for (int i = 1; i <= steps; ++i) {
      h.u()[0] = ur * i / steps;
      h.v()[0] = 0.0;
      step(h, 1e-3);
    }
    const double zr = z_of(p, h.force()[0], ur, l);
    CHECK(zr == doctest::Approx(load_branch(0.0, ur, p.beta, p.gamma)).epsilon(1e-12));
    // unload to -0.2 mm: z crosses zero on the way
    const double ue = -0.2e-3;
    for (int i = 1; i <= steps; ++i) {
      h.u()[0] = ur + (ue - ur) * i / steps;
      step(h, 1e-3);
    }
    const double ze = z_of(p, h.force()[0], ue, l);
    const double expected = -n1_branch(-zr, ur - ue, p.beta, p.gamma);  // w = -z while moving down
    CHECK(ze < 0.0);
    CHECK(ze == doctest::Approx(expected).epsilon(1e-11));
  }
}

TEST_CASE("laws: bouc_wen n = 2 is within 1e-9 z_max of its closed-form branches") {
  // Expectation: for n = 2 the branches are closed forms, the virgin curve
  // u = atanh(sqrt(c) z)/sqrt(c) (c = beta + gamma) and, towards zero, u = atan(sqrt(c') |z|)/sqrt(c')
  // (c' = beta - gamma). The Runge-Kutta update (substeps <= 0.02 z_max / n) is within 1e-9 z_max
  // of them at every step of a load-unload path in 1 and in 40 steps (the README's stated accuracy).
  Params p;
  p.n = 2.0;
  p.beta = 6e7;  // 1/m^2: z_max = (1e8)^(-1/2) = 0.1 mm
  p.gamma = 4e7;
  const double c = p.beta + p.gamma, cu = p.beta - p.gamma, zmax = 1.0 / std::sqrt(c);
  const auto inst = bouc_wen().create(bw_values(p));
  const double l = 1.0;
  double worst = 0.0;
  for (const int steps : {1, 40}) {
    LawHost h(inst, {l});
    // virgin loading to 0.15 mm: z = tanh(sqrt(c) u)/sqrt(c)
    const double ur = 0.15e-3;
    for (int i = 1; i <= steps; ++i) {
      const double u = ur * i / steps;
      h.u()[0] = u;
      step(h, 1e-3);
      worst =
          std::max(worst, std::abs(z_of(p, h.force()[0], u, l) - std::tanh(std::sqrt(c) * u) / std::sqrt(c)));
    }
    const double zr = z_of(p, h.force()[0], ur, l);
    // unload: |z| falls along atan until zero, at s0 = atan(sqrt(cu) zr)/sqrt(cu), then loads down.
    const double s0 = std::atan(std::sqrt(cu) * zr) / std::sqrt(cu);
    for (int i = 1; i <= steps; ++i) {
      const double s = 2.0 * ur * i / steps, u = ur - s;
      h.u()[0] = u;
      step(h, 1e-3);
      const double z_exact = s <= s0 ? std::tan(std::sqrt(cu) * (s0 - s)) / std::sqrt(cu)
                                     : -std::tanh(std::sqrt(c) * (s - s0)) / std::sqrt(c);
      worst = std::max(worst, std::abs(z_of(p, h.force()[0], u, l) - z_exact));
    }
  }
  MESSAGE("worst |z - z_exact| / z_max = " << worst / zmax);
  CHECK(worst <= 1e-9 * zmax);
}

TEST_CASE("laws: bouc_wen hold keeps z and returns the mean of the one-sided tangents") {
  // Expectation: at u = u_n, z is unchanged and dF/du = l k (alpha + (1 - alpha)(1 - gamma |z|^n)),
  // the mean of the loading and unloading slopes l k (alpha + (1 - alpha)(1 - (gamma +- beta)|z|)).
  const Params p;
  const auto inst = bouc_wen().create(bw_values(p));
  const double l = 0.6, u1 = 0.12e-3;
  LawHost h(inst, {l});
  h.u()[0] = u1;
  step(h, 1e-3);
  const double z1 = z_of(p, h.force()[0], u1, l);
  const double F1 = h.force()[0];
  h.u()[0] = u1;
  h.v()[0] = 0.0;
  REQUIRE(h.evaluate(1e-3) == TD_OK);
  CHECK(h.force()[0] == F1);
  const double mean = l * p.k * (p.alpha + (1.0 - p.alpha) * (1.0 - p.gamma * std::abs(z1)));
  CHECK(h.dfdu()[0] == doctest::Approx(mean).epsilon(1e-14));
  const double up = l * p.k * (p.alpha + (1.0 - p.alpha) * (1.0 - (p.beta + p.gamma) * z1));
  const double down = l * p.k * (p.alpha + (1.0 - p.alpha) * (1.0 + (p.beta - p.gamma) * z1));
  CHECK(mean == doctest::Approx(0.5 * (up + down)).epsilon(1e-14));
}

TEST_CASE(
    "laws: bouc_wen harmonic_stiffness is the closed-form loop's first harmonic (independent quadrature)") {
  // Expectation: the steady loop under u = a sin(theta) has z_a with
  // ln(1 + (beta - gamma) z_a)/(beta - gamma) - ln(1 - (beta + gamma) z_a)/(beta + gamma) = 2a (solved
  // here by bisection); its first harmonic, by the midpoint rule over 20 000 points of the closed-
  // form loop (error ~ 1e-8, the loop is smooth but for one kink per half), gives
  // K = l [alpha k + (1 - alpha) k K_z]; the plugin (Gauss-Legendre) agrees to 1e-7. Its a -> 0
  // end is K* = l k, and its loss part is the loop's area: W = pi a^2 Im K.
  const Params p;
  const auto inst = bouc_wen().create(bw_values(p));
  const double l = 0.75, b = p.beta, g = p.gamma;
  for (const double a : {1e-6, 2e-5, 1e-4, 3e-4, 1e-3, 5e-3}) {
    CAPTURE(a);
    const auto S = [&](double z) {
      return std::log1p((b - g) * z) / (b - g) - std::log1p(-(b + g) * z) / (b + g);
    };
    double lo = 0.0, hi = 1.0 / (b + g);
    for (int i = 0; i < 200; ++i) (S(0.5 * (lo + hi)) < 2.0 * a ? lo : hi) = 0.5 * (lo + hi);
    const double za = 0.5 * (lo + hi);
    const int N = 20000;
    cplx Kz = 0.0;
    double W = 0.0;  // loop area of z: 2 int_{-a}^{a} z_load du
    for (int i = 0; i < N; ++i) {
      const double t = -0.5 * pi + (i + 0.5) * pi / N;
      const double z = n1_branch(-za, a * (1.0 + std::sin(t)), b, g);
      Kz += z * cplx(std::sin(t), std::cos(t)) * (pi / N);
      W += 2.0 * z * a * std::cos(t) * (pi / N);
    }
    Kz *= 2.0 / (pi * a);
    const cplx expected = l * (p.alpha * p.k + (1.0 - p.alpha) * p.k * Kz);
    const cplx K = *inst->harmonic_stiffness(2.0 * pi * 10.0, 0.0, a, l);
    CHECK(std::abs(K - expected) <= 1e-7 * std::abs(expected));
    CHECK(K.imag() == doctest::Approx(l * (1.0 - p.alpha) * p.k * W / (pi * a * a)).epsilon(1e-6));
  }
  const cplx K0 = *inst->harmonic_stiffness(1.0, 0.0, 1e-12, l);
  CHECK(std::abs(K0 - cplx(l * p.k, 0.0)) <= 1e-7 * l * p.k);
}

TEST_CASE(
    "laws: bouc_wen on the lab bench: k_eq 69.4 and 42.2 MN/m^2 at 0.1 and 1 mm, the same at 1, 10 and 30 "
    "Hz") {
  // Expectation (the out-of-tree pad, here the library law with its defaults): the
  // displacement-controlled bench's steady k_eq = Re K*/L equals harmonic_stiffness at the test's
  // amplitude (to the bench's time discretisation, <= 2e-4), and the law is rate independent: with
  // c = 0 the same k_eq and c_eq omega at every frequency (to 1e-6).
  const Params p;
  const auto inst = bouc_wen().create(bw_values(p));
  lab::HarmonicTest t;
  t.sample_length = 0.75;
  t.control = lab::Control::displacement;
  t.preload = 0.0;
  t.preload_ramp = 0.1;
  t.preload_hold = 0.0;
  t.settle_cycles = 20;
  t.cycles = 4;
  for (const double a : {1e-4, 1e-3}) {
    cplx first;
    for (const double f : {1.0, 10.0, 30.0}) {
      CAPTURE(a);
      CAPTURE(f);
      t.amplitude = a;
      t.frequency = f;
      const auto r = lab::run_harmonic_test(*inst, t);
      const cplx H = *inst->harmonic_stiffness(2.0 * pi * f, 0.0, a, t.sample_length);
      CHECK(r.k_eq == doctest::Approx(H.real()).epsilon(2e-4));
      CHECK(r.c_eq * 2.0 * pi * f == doctest::Approx(H.imag()).epsilon(2e-4));
      const cplx measured(r.k_eq, r.c_eq * 2.0 * pi * f);
      if (f == 1.0) first = measured;
      CHECK(std::abs(measured - first) <= 1e-6 * std::abs(first));
      MESSAGE("a = " << a << " m, f = " << f << " Hz: k_eq = " << r.k_eq / t.sample_length / 1e6
                     << " MN/m^2");
    }
    CHECK(first.real() / t.sample_length / 1e6 == doctest::Approx(a == 1e-4 ? 69.43 : 42.15).epsilon(1e-3));
  }
}

TEST_CASE("laws: bouc_wen dissipates a non-negative energy per cycle, on every steady loop") {
  // Expectation: with |gamma| <= beta, oint F du = (1 - alpha) k [Delta(z^2/2) + oint (beta |z|^n |z du|
  // + gamma |z|^n z du)] and the integral is >= (beta - |gamma|) oint |z|^(n+1) |du| >= 0, so every
  // steady loop (Delta(z^2/2) = 0) dissipates: W > 0 about zero, about a preloaded state and in
  // tension, measured by the trapezoidal rule on the last of 10 cycles at the amplitude after 30
  // cycles falling from 0.3 mm to it (the steady loop is reached).
  const Params p;
  const auto inst = bouc_wen().create(bw_values(p));
  for (const double u0 : {0.0, 0.8e-3, -0.3e-3}) {
    for (const double a : {5e-6, 5e-5, 0.5e-3}) {
      LawHost h(inst, {0.6});
      const int N = 400;
      double W = 0.0, u_prev = 0.0, F_prev = 0.0;
      for (int n = 1; n <= N; ++n) {  // ramp to u0
        h.u()[0] = u0 * n / N;
        step(h, 1e-3);
      }
      for (int c = 0; c < 40; ++c) {
        const double A = c < 30 ? std::max(a, 0.3e-3) * std::pow(a / std::max(a, 0.3e-3), (c + 1) / 30.0) : a;
        W = 0.0;
        u_prev = u0;
        F_prev = h.force()[0];
        for (int n = 1; n <= N; ++n) {
          const double u = u0 + A * std::sin(2.0 * pi * n / N);
          h.u()[0] = u;
          step(h, 1e-3);
          W += 0.5 * (h.force()[0] + F_prev) * (u - u_prev);
          u_prev = u;
          F_prev = h.force()[0];
        }
      }
      CAPTURE(u0);
      CAPTURE(a);
      const cplx K = *inst->harmonic_stiffness(1.0, 0.0, a, 0.6);
      CHECK(W > 0.0);
      CHECK(W == doctest::Approx(pi * a * a * K.imag()).epsilon(1e-3));
    }
  }
}

TEST_CASE(
    "laws: a bouc_wen fit with beta and gamma free keeps gamma <= beta, from a start that violates it") {
  // Expectation: an amplitude sweep (10 um .. 2 mm, 10 Hz, 0.75 m sample) of the defaults, fitted
  // with beta and gamma free from a start with gamma = 5000 > beta = 3000: the start is moved inside
  // the relation (every start satisfies it), every start converges, and the fit finds the truth
  // (6000, 4000 1/m) to 1e-6; no model evaluation ever sees gamma > beta (the law would refuse it).
  const Law& law = bouc_wen();
  const auto truth = law.create(bw_values(Params{}));
  trackdyn::lab::MeasuredTable table;
  table.sample_length = 0.75;
  for (const double a : {1e-5, 3e-5, 1e-4, 3e-4, 1e-3, 2e-3}) {
    trackdyn::lab::MeasuredPoint pt;
    pt.frequency = 10.0;
    pt.amplitude = a;
    pt.force_amplitude = false;
    const cplx K = *truth->harmonic_stiffness(2.0 * pi * 10.0, 0.0, a, 0.75) / 0.75;
    pt.k_eq = K.real();
    pt.c_eq = K.imag() / (2.0 * pi * 10.0);
    table.points.push_back(pt);
  }
  trackdyn::fit::FitSetup setup;
  setup.law = &law;
  setup.values = bw_values(Params{});
  setup.objective = trackdyn::fit::Objective::relative;
  setup.damping_weight = 1.0;
  setup.starts = 4;
  const auto index = [&](const char* name) {
    for (std::size_t i = 0; i < law.schema().size(); ++i)
      if (std::string(law.schema()[i].name) == name) return i;
    FAIL("no parameter " << name);
    return std::size_t{0};
  };
  const std::size_t ib = index("beta"), ig = index("gamma");
  setup.free = {{ib, false, 3e3, 0.0, 1e6, 0.0}, {ig, false, 5e3, -1e6, 1e6, 0.0}};
  const auto out = trackdyn::fit::fit_law(setup, table);
  for (const auto& start : out.starts) {
    CHECK(start.start[1] <= start.start[0]);  // gamma <= beta at every start
    CHECK(start.usable);
  }
  CHECK(out.values[ib] == doctest::Approx(6e3).epsilon(1e-6));
  CHECK(out.values[ig] == doctest::Approx(4e3).epsilon(1e-6));
}

TEST_CASE("laws: bouc_wen batch evaluation equals point-by-point evaluation bit for bit") {
  // The SIMD batch path (4 points at a time, n = 1) must reproduce the per-point update exactly
  // along histories with holds and reversals, amplitudes from 0.1 um (short steps: the lanes) to
  // 0.3 mm (long steps, crossings of z = 0: per point), tension and large loads, with and without
  // the preload map (both forms) and a dashpot; n = 2 takes the per-point path throughout.
  for (int variant = 0; variant < 4; ++variant) {
    Params prm;
    if (variant >= 1) {
      prm.c = 3e4;
      prm.x = 0.21;
    }
    if (variant == 2) prm.form = "total";
    if (variant == 3) prm.n = 2.0;
    CAPTURE(variant);
    const auto inst = bouc_wen().create(bw_values(prm));
    long checked = 0;
    CHECK(batch_mismatches(*inst, 37, 2e-5, 60, 1e-4, &checked) == 0);
    CHECK(checked == 37L * 60L * 6L);
  }
}

TEST_CASE("laws: the bouc_wen example scenarios load") {
  const auto protocol =
      lab::load_lab_protocol(TRACKDYN_SOURCE_DIR "/scenarios/laws/bouc_wen/lab.toml", registry());
  CHECK(protocol.law.name == "bouc_wen");
  const auto study =
      trackdyn::scenario::load_study(TRACKDYN_SOURCE_DIR "/scenarios/laws/bouc_wen/passage.toml", registry());
  CHECK(study.runs.size() == 1);
}
