// The `zener_extended` law plugin (plugins/zener_extended): the seed preload-dependent Zener law
// with five optional extensions -- a second Maxwell branch (k3_0, c3_0), Berg's friction element
// (F_fmax, x2), preload-dependent relaxation times (dx_c), an Iwan element (k_iwan, delta_iwan,
// m_iwan) and a deflection-stiffening parallel spring (kappa_u). The contract suite for several
// parameter sets; with the defaults it is zener_preload bit for bit, with the friction on and
// k1_0 = k_e it is friction_zener bit for bit; its complex_stiffness and harmonic_stiffness
// against the virtual lab bench (displacement control to a steady state, and force control) for
// each extension alone and combined, about two preloads; the lagged relaxation time's O(dt); the
// contract's harmonic_stiffness check catches a wrong one.
//
// Units: u m (+ = compression), v m/s, F N, K* N/m (e^{+i w t}); per unit length: k N/m^2,
// c N s/m^2, friction force N/m, x2 m.
#include <doctest/doctest.h>

#include <trackdyn/sdk/berg_friction.hpp>
#include <trackdyn/sdk/contract.hpp>
#include <trackdyn/sdk/preload.hpp>

#include "lab/harmonic_test.hpp"
#include "lab/protocol.hpp"
#include "laws/law_drivers.hpp"
#include "scenario/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

namespace {

using namespace trackdyn::testing::law_drivers;
using trackdyn::foundation::LawHost;
using trackdyn::plugin::Law;
namespace lab = trackdyn::lab;

const Law& zener_extended() { return registry().find("zener_extended"); }

struct Params {
  double k1_0 = 62e6, k2_0 = 9.6e6, c2_0 = 0.7e6;        // the seed ERS Zener (tau2 = 73 ms)
  double k3_0 = 0.0, c3_0 = 1e6;                         // second branch (off)
  double F_fmax = 0.0, x2 = 1e-4;                        // friction (off)
  double dx_c = 0.0;                                     // relaxation times' preload exponent (off)
  double k_iwan = 0.0, delta_iwan = 1e-4, m_iwan = 0.5;  // Iwan element (off)
  double kappa_u = 0.0;                                  // deflection stiffening (off)
  double P0 = 64e3, x = 0.21;
  const char* measure = "per_unit_length";
  const char* form = "incremental";
  double reference_length = 0.75;
};
std::vector<double> zx_values(const Params& p) {
  const Law& law = zener_extended();
  return values_for(law, {{"k1_0", p.k1_0},
                          {"k2_0", p.k2_0},
                          {"c2_0", p.c2_0},
                          {"k3_0", p.k3_0},
                          {"c3_0", p.c3_0},
                          {"F_fmax", p.F_fmax},
                          {"x2", p.x2},
                          {"dx_c", p.dx_c},
                          {"k_iwan", p.k_iwan},
                          {"delta_iwan", p.delta_iwan},
                          {"m_iwan", p.m_iwan},
                          {"kappa_u", p.kappa_u},
                          {"P0", p.P0},
                          {"x", p.x},
                          {"preload_measure", choice_index(law, "preload_measure", p.measure)},
                          {"reference_length", p.reference_length},
                          {"form", choice_index(law, "form", p.form)}});
}

// The extensions, each alone and all together (example values of scenarios/laws/zener_extended):
// a second branch of 6 MN/m^2 with tau3 = 10 ms (a corner at 16 Hz, next to the seed's 2.2 Hz),
// Berg friction with F_fmax/x2 = 40 MN/m^2, relaxation times growing like (1 + P/P0)^0.3.
Params with_branch(Params p) {
  p.k3_0 = 6e6;
  p.c3_0 = 6e4;
  return p;
}
Params with_friction(Params p) {
  p.F_fmax = 8e3;
  p.x2 = 0.2e-3;
  return p;
}
Params with_dx_c(Params p) {
  p.dx_c = 0.3;
  return p;
}
// The elements of 1.2.0 (example values of scenarios/laws/zener_extended_iwan_stiffening): an Iwan element
// of 20 MN/m^2 (~25 % of the seed ERS's small-amplitude stiffness) whose storage halves at ~46 um,
// inside the 20-100 um a 1-5 kN test gives on 0.75 m; a parallel spring that doubles its stiffness
// at u = 1 mm (the seed's static deflections under 6-55 kN are 0.1-0.8 mm).
Params with_iwan(Params p) {
  p.k_iwan = 20e6;
  p.delta_iwan = 20e-6;
  p.m_iwan = 0.5;
  return p;
}
Params with_stiffening(Params p) {
  p.kappa_u = 1e3;
  return p;
}
const Params kSeed{};
const Params kAll = with_dx_c(with_friction(with_branch(kSeed)));
const Params kFive = with_stiffening(with_iwan(kAll));

void print_report(const trackdyn::sdk::ContractReport& r, const std::string& what) {
  for (const auto& n : r.notes)
    if (n.rfind("(e) f", 0) != 0 && n.rfind("(c) kink", 0) != 0) MESSAGE(what << ": " << n);
  for (const auto& f : r.failures) MESSAGE(what << ": FAILURE " << f);
}

/// A path with ramps, holds, tension and reversals for every point (the prony test's): -0.4..2 mm.
template <class Step>
void drive(std::size_t points, Step&& step) {
  std::vector<double> u(points), v(points), u_prev(points, 0.0);
  for (int n = 1; n <= 3000; ++n) {
    const double dt = (n / 250) % 2 == 0 ? 1e-4 : 2e-3;
    for (std::size_t i = 0; i < points; ++i) {
      const double t = 1e-3 * n;
      const double target =
          1e-3 * (0.9 * std::sin(1.3 * t + static_cast<double>(i)) + 0.8 + 0.3 * std::sin(17.0 * t));
      u[i] = (n / 100) % 3 == 2 ? u_prev[i] : target;  // holds every third block
      v[i] = (u[i] - u_prev[i]) / dt;
    }
    step(u, v, dt);
    u_prev = u;
  }
}

/// Two hosts driven through the same path: outputs (force, dF/du, dF/dv) that differ in any bit,
/// and the worst difference relative to the force scale |F| + |dF/du| 1 mm (tangent: to |dF/du|).
struct Agreement {
  long differing = 0;
  double worst = 0.0;
};
Agreement compare(LawHost& a, LawHost& b, std::size_t points) {
  Agreement r;
  a.reset();
  b.reset();
  drive(points, [&](const std::vector<double>& u, const std::vector<double>& v, double dt) {
    step_to(a, u, v, dt);
    step_to(b, u, v, dt);
    for (std::size_t i = 0; i < points; ++i) {
      r.differing +=
          (a.force()[i] != b.force()[i]) + (a.dfdu()[i] != b.dfdu()[i]) + (a.dfdv()[i] != b.dfdv()[i]);
      const double scale = std::abs(a.force()[i]) + std::abs(a.dfdu()[i]) * 1e-3;
      r.worst = std::max({r.worst, std::abs(a.force()[i] - b.force()[i]) / scale,
                          std::abs(a.dfdu()[i] - b.dfdu()[i]) / std::abs(a.dfdu()[i]),
                          std::abs(a.dfdv()[i] - b.dfdv()[i]) / std::max(std::abs(a.dfdv()[i]), 1.0)});
    }
  });
  return r;
}

/// The trapezoidal rule's exact discrete transfer function: the Maxwell branches at step dt see
/// the frequency (2/dt) tan(w dt/2) (friction is rate independent, so the whole law does).
double discrete_omega(double w, double dt) { return 2.0 / dt * std::tan(0.5 * w * dt); }

/// One bench test of a 0.75 m sample to a steady state (windows of 4 cycles until K* and U1
/// change by < 1e-9 between windows).
lab::HarmonicResult bench(const trackdyn::plugin::LawInstance& inst, lab::Control control, double preload,
                          double amplitude, double f) {
  lab::HarmonicTest t;
  t.sample_length = 0.75;
  t.control = control;
  t.preload = preload;
  t.amplitude = amplitude;
  t.frequency = f;
  t.cycles = 4;
  t.settle_cycles = 4;
  t.steady_tolerance = 1e-9;
  t.max_cycles = 4000;
  return lab::run_harmonic_test(inst, t);
}
double mean(const std::vector<double>& x) {
  return std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
}

/// A bench test (0.75 m) to a steady state against harmonic_stiffness where it applies: under
/// displacement control at the test's mean force and the trapezoidal rule's frequency
/// (2/dt) tan(w dt/2); under force control at the nominal preload, the continuous frequency and the
/// measured |U1|. K, the mean force, H and |K - H|/|H|.
struct BenchVsLaw {
  lab::HarmonicResult r;
  cplx K;
  double F_mean;
  cplx H;
  double err;
};
BenchVsLaw bench_vs_law(const trackdyn::plugin::LawInstance& inst, lab::Control control, double P,
                        double amplitude, double f) {
  BenchVsLaw out;
  out.r = bench(inst, control, P, amplitude, f);
  out.K = {out.r.k_storage, out.r.k_loss};
  out.F_mean = mean(out.r.f);
  const double w = 2.0 * pi * f;
  out.H = control == lab::Control::displacement
              ? *inst.harmonic_stiffness(discrete_omega(w, 1.0 / (400.0 * f)), out.F_mean, amplitude, 0.75)
              : *inst.harmonic_stiffness(w, P, out.r.displacement_amplitude, 0.75);
  out.err = std::abs(out.K - out.H) / std::abs(out.H);
  return out;
}

}  // namespace

TEST_CASE("contract: zener_extended passes check_law (seed, each extension, combined, both forms)") {
  // The friction element has no closed small loop about a preload from a virgin start (see
  // plugins/friction_zener), so with friction the harmonic check runs about u0 = 0, with 0.1 um
  // loops (the K* comparison; O(a/x2) = 5e-4 from the vanishing-amplitude K*) and with 50 and
  // 200 um loops compared with harmonic_stiffness alone (they shake down in tens of cycles).
  Params total = with_dx_c(with_branch(kSeed));
  total.measure = "per_support";
  total.form = "total";
  Params friction_x0 = with_friction(kSeed), all_x0 = kAll;
  friction_x0.x = 0.0;
  all_x0.x = 0.0;
  Params iwan_x0 = with_iwan(kSeed), five_x0 = kFive, stiff_total = with_stiffening(with_branch(kSeed));
  iwan_x0.x = 0.0;
  five_x0.x = 0.0;
  stiff_total.measure = "per_support";
  stiff_total.form = "total";
  const std::pair<Params, const char*> cases[] = {{kSeed, "defaults (zener_preload)"},
                                                  {with_branch(kSeed), "second branch"},
                                                  {with_dx_c(kSeed), "dx_c 0.3"},
                                                  {total, "branch + dx_c, per_support total"},
                                                  {with_friction(kSeed), "friction"},
                                                  {kAll, "all three"},
                                                  {friction_x0, "friction, x = 0"},
                                                  {all_x0, "all three, x = 0"},
                                                  {with_iwan(kSeed), "iwan"},
                                                  {iwan_x0, "iwan, x = 0"},
                                                  {with_stiffening(kSeed), "stiffening"},
                                                  {stiff_total, "stiffening + branch, per_support total"},
                                                  {with_stiffening(with_iwan(kSeed)), "iwan + stiffening"},
                                                  {kFive, "all five"},
                                                  {five_x0, "all five, x = 0"}};
  for (const auto& [p, what] : cases) {
    const std::string name = what;
    CAPTURE(name);
    trackdyn::sdk::ContractOptions opt;
    if (p.k_iwan > 0.0) {
      // The Iwan element's smallest slip displacements (0.1 and 0.6 um) slip in 1 um loops: the K*
      // comparison runs at 0.1 um, where all 16 elements stick. Its loops shake down in one cycle
      // about any preload, so the large loops (20, 50, 200 um) run about every static deflection --
      // with x = 0 only: about u0 = 0 the map's kink at P = 0 (as for friction, below), and about a
      // preload the mean force the sliding elements give up in the first cycle (g(P) of the
      // pre-cycling force, not of the cycle's), are not what harmonic_stiffness describes.
      opt.amplitude = 1e-4;
      if (p.x == 0.0 && p.F_fmax == 0.0) opt.harmonic_amplitudes = {0.02, 0.05, 0.2};
    }
    if (p.F_fmax > 0.0) {
      opt.static_deflections = {0.0};
      opt.amplitude = 1e-4;
      // Large loops (50 and 200 um) shake down in tens of cycles; compared with harmonic_stiffness
      // only without the preload map: about u0 = 0 its onset of stiffening (a kink at P = 0) makes
      // the first harmonic O(x K a / P0) stiffer than G(0) = 1 says (1.2 % at 0.2 mm), which
      // harmonic_stiffness, linear in the map, does not describe (README).
      if (p.x == 0.0) opt.harmonic_amplitudes = {0.05, 0.2};
    }
    // The stiffening spring's large loops: the contract compares them with harmonic_stiffness at the
    // pre-cycling static force, while this law takes the static force as the cycle's mean force
    // (README): under displacement control the cubic spring raises the mean force by
    // l g k1_0 kappa_u^2 u0 a^2/2, so only small loops (the default 1 um) are compared here; the
    // large ones are checked against the bench below, at the test's mean force.
    if (p.kappa_u > 0.0) opt.harmonic_amplitudes.clear();
    // With the Iwan element and the stiffening spring about a preload, the contract's decaying
    // preconditioning cycles (0.3 mm down to the run's amplitude) leave residual forces in the
    // Iwan elements, so the relaxed force F0 is no longer the static curve's force at u0, from which
    // harmonic_stiffness infers the cubic spring's deflection (README: about the static force):
    // 0.6 % stiffer at 0.1 um. At 0.1 um every Iwan element sticks (nothing to shake down), so this
    // case runs from the monotone static loading the law's model describes.
    if (p.k_iwan > 0.0 && p.kappa_u > 0.0 && p.F_fmax == 0.0) opt.precondition_cycles = 0;
    const auto r = trackdyn::sdk::check_law(zener_extended().raw(), zx_values(p), opt);
    print_report(r, std::string("zener_extended ") + what);
    CHECK(r.ok());
  }
  // dx_c < 0 too (relaxation times shortening with the preload).
  Params neg = with_branch(kSeed);
  neg.dx_c = -0.4;
  CHECK(trackdyn::sdk::check_law(zener_extended().raw(), zx_values(neg)).ok());
}

TEST_CASE("laws: zener_extended with its defaults is zener_preload bit for bit") {
  // Expectation: every extension off (k3_0 = 0, F_fmax = 0, dx_c = 0) leaves zener_preload's
  // update operation for operation (same state, same order of the floating-point operations), so
  // along a history with ramps, holds, tension and reversals (dt 0.1 and 2 ms, three lengths) the
  // force, tangents and state are identical to the bit -- in every preload measure and both forms.
  // K* and the first-harmonic stiffness are zener_preload's K* (no amplitude dependence) exactly.
  const Law& zener = registry().find("zener_preload");
  const std::vector<double> lengths{0.3, 0.6, 1.5};
  for (const char* measure : {"per_unit_length", "per_support", "per_reference_length"}) {
    for (const char* form : {"incremental", "total"}) {
      const std::string what = std::string(measure) + " " + form;
      CAPTURE(what);
      Params p;
      p.measure = measure;
      p.form = form;
      p.reference_length = 0.6;
      const auto zp = zener.create(
          values_for(zener, {{"k1_0", p.k1_0},
                             {"k2_0", p.k2_0},
                             {"c2_0", p.c2_0},
                             {"P0", p.P0},
                             {"x", p.x},
                             {"preload_measure", choice_index(zener, "preload_measure", measure)},
                             {"reference_length", 0.6},
                             {"form", choice_index(zener, "form", form)}}));
      const auto zx = zener_extended().create(zx_values(p));
      REQUIRE(zx->state_size() == zp->state_size());
      LawHost hp(zp, lengths), hx(zx, lengths);
      const Agreement d = compare(hp, hx, lengths.size());
      MESSAGE("defaults vs zener_preload, " << what << ": " << d.differing
                                            << " of 27000 outputs not bit-identical, worst relative "
                                            << d.worst);
      CHECK(d.worst <= 1e-14);
      for (const double f : {1.0, 10.0, 100.0}) {
        for (const double F0 : {0.0, 3e4}) {
          const double w = 2.0 * pi * f;
          const cplx kp = *zp->complex_stiffness(w, F0, 0.6);
          CHECK(*zx->complex_stiffness(w, F0, 0.6) == kp);
          CHECK(*zx->harmonic_stiffness(w, F0, 1e-4, 0.6) == kp);
        }
      }
    }
  }
}

TEST_CASE(
    "laws: zener_extended with friction, k1_0 = k_e and no second branch is friction_zener bit for bit") {
  // Expectation: the same Berg element (trackdyn/sdk/berg_friction.hpp), the same Maxwell update
  // and p_ref = (k1_0 u + F_f) + f2 in friction_zener's order: identical forces, tangents, at every
  // step of a history with reversals and holds (where the friction tangent is the mean of the
  // one-sided slopes), with and without the preload map. K* and the first-harmonic stiffness agree
  // to rounding (the terms are summed in another order: 1e-15).
  const Law& fz = registry().find("friction_zener");
  const std::vector<double> lengths{0.3, 0.6, 1.5};
  for (const double x : {0.0, 0.21}) {
    for (const char* form : {"incremental", "total"}) {
      if (x == 0.0 && std::string(form) == "total") continue;
      const std::string what = std::string(form);
      CAPTURE(x);
      CAPTURE(what);
      Params p = with_friction(kSeed);
      p.k1_0 = 40e6;
      p.x = x;
      p.form = form;
      p.measure = "per_support";
      const auto zf =
          fz.create(values_for(fz, {{"k_e", p.k1_0},
                                    {"k2", p.k2_0},
                                    {"c2", p.c2_0},
                                    {"F_fmax", p.F_fmax},
                                    {"x2", p.x2},
                                    {"P0", p.P0},
                                    {"x", x},
                                    {"preload_measure", choice_index(fz, "preload_measure", "per_support")},
                                    {"form", choice_index(fz, "form", form)}}));
      const auto zx = zener_extended().create(zx_values(p));
      LawHost hf(zf, lengths), hx(zx, lengths);
      const Agreement d = compare(hf, hx, lengths.size());
      MESSAGE("friction on vs friction_zener, x " << x << " " << what << ": " << d.differing
                                                  << " of 27000 outputs not bit-identical, worst relative "
                                                  << d.worst);
      CHECK(d.worst <= 1e-14);
      for (const double f : {1.0, 10.0, 100.0}) {
        for (const double a : {1e-6, 1e-4, 1e-3}) {
          const double w = 2.0 * pi * f;
          const cplx kf = *zf->harmonic_stiffness(w, 3e4, a, 0.6);
          CHECK(std::abs(*zx->harmonic_stiffness(w, 3e4, a, 0.6) - kf) <= 1e-15 * std::abs(kf));
          const cplx k0 = *zf->complex_stiffness(w, 3e4, 0.6);
          CHECK(std::abs(*zx->complex_stiffness(w, 3e4, 0.6) - k0) <= 1e-15 * std::abs(k0));
        }
      }
    }
  }
}

namespace {

struct BenchCase {
  Params p;
  const char* what;
};
/// Each extension alone and all three together, with the seed preload dependence (x = 0.21).
const BenchCase kBenchCases[] = {{with_branch(kSeed), "second branch"},
                                 {with_dx_c(kSeed), "dx_c 0.3"},
                                 {with_friction(kSeed), "friction"},
                                 {kAll, "all three"}};

struct BenchErrors {
  double discrete = 0.0, continuous = 0.0, nominal = 0.0;
};

}  // namespace

TEST_CASE("laws: zener_extended on the lab bench, displacement control: harmonic_stiffness is the steady K") {
  // Expectation: u = u_P + a sin(w t) about the displacement u_P a force-controlled preload P left
  // (0.75 m sample, 6 and 37 kN, 1 and 10 Hz, a = 20 um = 0.1 x2), run until K* and U1 change by
  // < 1e-9 between 4-cycle windows (the friction element's reversal forces converge geometrically:
  // ~300 cycles here). harmonic_stiffness describes that steady state when given the test's mean
  // force and the frequency the trapezoidal Maxwell update responds to, (2/dt) tan(w dt/2). What
  // is left is the amplitude dependence of the preload map, which harmonic_stiffness linearises
  // (G(P)): the first harmonic of Psi(p_ref + A sin) has the relative correction
  // (Psi'''/Psi') A^2/8 = x (2x - 1) g^2 (A/(P0 + P))^2 / 8, about -7e-6 at 6 kN (A ~ 1.6 kN/m),
  // and the same curvature mixes the friction loop's harmonics (measured <= 2.8e-5 with x = 0.21:
  // tolerance 5e-5). With x = 0 there is no map: the branches and the friction element alone agree
  // to 1e-13 and 1.2e-8 (the steady state's convergence); with dx_c the relaxation times follow
  // the force around the cycle, tau(P(t)), another O((A/(P0 + P))^2) effect (measured <= 2.4e-6;
  // tolerance 5e-6). With the continuous frequency the bench's (w dt)^2/12 = 2e-5 on the Maxwell
  // branches adds (tolerance 1e-4).
  // The mean force: without friction it stays the preload (+ O(a^2): 0.03 %), so K at the nominal
  // preload and complex_stiffness agree within 1e-4 too. With friction it does not: the element
  // shakes down to its symmetric loop with mean friction force 0 (checked exactly: with x = 0 the
  // mean force becomes l k1_0 u_P), so the mean force drops by the friction force the preload had
  // mobilised (6 kN -> 4.1 kN, 37 kN -> 32 kN here), and with x = 0.21 the steady K is lower than
  // harmonic_stiffness at the nominal preload by about G(P_mean)/G(P): 0.7 and 1.3 %. The test's
  // mean force moved, not the describing function: at the nominal P it is exact under force
  // control (next test).
  const double L = 0.75, a = 20e-6;
  for (const double x : {0.21, 0.0}) {
    for (const auto& c : kBenchCases) {
      Params p = c.p;
      p.x = x;
      const auto inst = zener_extended().create(zx_values(p));
      const double tolerance = x == 0.0 ? 5e-6 : 5e-5;
      BenchErrors worst;
      for (const double P : {6e3, 37e3}) {
        for (const double f : {1.0, 10.0}) {
          const std::string what = c.what;
          CAPTURE(what);
          CAPTURE(x);
          CAPTURE(P);
          CAPTURE(f);
          const auto [r, K, F_mean, H_d, e_d] = bench_vs_law(*inst, lab::Control::displacement, P, a, f);
          const double w = 2.0 * pi * f;
          const cplx H_c = *inst->harmonic_stiffness(w, F_mean, a, L);
          const cplx H_P = *inst->harmonic_stiffness(w, P, a, L);
          const double e_c = std::abs(K - H_c) / std::abs(H_c);
          const double e_P = std::abs(K - H_P) / std::abs(H_P);
          worst.discrete = std::max(worst.discrete, e_d);
          worst.continuous = std::max(worst.continuous, e_c);
          worst.nominal = std::max(worst.nominal, e_P);
          CHECK(e_d <= tolerance);
          CHECK(e_c <= 1e-4);
          CHECK(K.imag() > 0.0);
          if (p.F_fmax == 0.0) {
            CHECK(std::abs(F_mean - P) <= 1e-3 * P);  // the preload stays (to O(a^2))
            CHECK(e_P <= 1e-4);
            // ... and so does complex_stiffness (its amplitude-independent K*), within the same 1e-4.
            const cplx K0 = *inst->complex_stiffness(w, P, L);
            CHECK(std::abs(K - K0) <= 1e-4 * std::abs(K0));
          } else {
            CHECK(F_mean < 0.9 * P);  // shaken down
            if (x > 0.0) CHECK(e_P > 5e-3);
          }
          MESSAGE(std::string(c.what)
                  << ", x " << x << ", P " << P << " N, " << f << " Hz: " << r.harmonic_cycles
                  << " cycles, mean force " << F_mean << " N; |K - H|/|H| " << e_d << " (discrete w), " << e_c
                  << " (continuous), " << e_P << " (continuous, nominal preload)");
        }
      }
      MESSAGE(std::string(c.what) << ", x " << x << ": worst " << worst.discrete
                                  << " (discrete w, mean force; tolerance " << tolerance << "), "
                                  << worst.continuous << " (continuous w), " << worst.nominal
                                  << " (nominal preload)");
    }
  }
  // Shakedown: with x = 0 the mean force of the steady state tends to l k1_0 u_P (the friction
  // and Maxwell means vanish). The offset decays by 1 - (2a/(b + 2a))^2 = 0.976 per half cycle (K,
  // even in it, converges much sooner): after the ~210 cycles run it is below 1e-4 of the friction
  // force the preload mobilised (measured 3.3e-5).
  Params p0 = with_friction(kSeed);
  p0.x = 0.0;
  const auto inst = zener_extended().create(zx_values(p0));
  for (const double P : {6e3, 37e3}) {
    const auto r = bench(*inst, lab::Control::displacement, P, a, 10.0);
    const double elastic = L * p0.k1_0 * r.static_displacement, mobilised = P - elastic;
    const double left = (mean(r.f) - elastic) / mobilised;
    MESSAGE("friction, x = 0, P " << P << " N: mean force " << mean(r.f) << " N, l k1_0 u_P " << elastic
                                  << " N: friction force " << mobilised << " N after the preload, " << left
                                  << " of it left after " << r.harmonic_cycles << " cycles");
    CHECK(std::abs(left) <= 1e-4);
  }
}

TEST_CASE("laws: zener_extended on the lab bench, force control: harmonic_stiffness at the preload") {
  // Expectation: F_a = P + F_amp sin(w t), F_amp = 2 kN, about 6 and 37 kN at 1 and 10 Hz, to a
  // steady state (< 1e-9 between windows). The mean force is the preload, so harmonic_stiffness
  // (w, P, |U1|) applies at the nominal preload. Without friction the law is linear about P up to
  // the preload map's curvature, O((F_amp/(l (P0 + P)))^2) -- measured <= 4.7e-5 at the
  // continuous frequency with the bench's 2e-5: tolerance 1e-4; complex_stiffness the same. With
  // friction the displacement is not sinusoidal under a sinusoidal force (the loop's harmonics),
  // while the describing function assumes it is: measured <= 3.1e-4 at |U1| ~ 0.12 x2, tolerance
  // 6e-4.
  const double L = 0.75, F_amp = 2e3;
  for (const auto& c : kBenchCases) {
    const auto inst = zener_extended().create(zx_values(c.p));
    const double tolerance = c.p.F_fmax > 0.0 ? 6e-4 : 1e-4;
    double worst = 0.0;
    for (const double P : {6e3, 37e3}) {
      for (const double f : {1.0, 10.0}) {
        const std::string what = c.what;
        CAPTURE(what);
        CAPTURE(P);
        CAPTURE(f);
        const auto [r, K, F_mean, H, err] = bench_vs_law(*inst, lab::Control::force, P, F_amp, f);
        const double w = 2.0 * pi * f, a = r.displacement_amplitude;
        worst = std::max(worst, err);
        CHECK(err <= tolerance);
        CHECK(F_mean == doctest::Approx(P).epsilon(1e-9));
        if (c.p.F_fmax == 0.0) {
          const cplx K0 = *inst->complex_stiffness(w, P, L);
          CHECK(std::abs(K - K0) <= tolerance * std::abs(K0));
        }
        MESSAGE(std::string(c.what) << ", P " << P << " N, " << f << " Hz: |U1| " << a << " m, "
                                    << r.harmonic_cycles << " cycles; |K - H|/|H| " << err);
      }
    }
    MESSAGE(std::string(c.what) << ", force control: worst " << worst << " (tolerance " << tolerance << ")");
  }
}

TEST_CASE("laws: zener_extended dx_c: the damping moves against the stiffness with the preload") {
  // Expectation: with dx_c the relaxation times are tau_i0 (1 + P/P0)^dx_c, so between 6 and 37 kN
  // on the 0.75 m sample (per unit length, 1 + P/P0 = 1.125 and 1.77) tau grows by 1.036 and 1.19
  // for dx_c = 0.3. The bench (displacement control, 20 um, steady) must resolve it: the measured
  // K differs from the dx_c = 0 law's by 0.16..1.1 %, over 50 times the agreement with the law's
  // own K (the displacement-control test's 5e-5), and at the higher preload by more (the effect
  // grows with P).
  const double L = 0.75, a = 20e-6;
  const auto with = zener_extended().create(zx_values(with_branch(with_dx_c(kSeed))));
  const auto without = zener_extended().create(zx_values(with_branch(kSeed)));
  for (const double f : {1.0, 10.0}) {
    std::vector<double> effect;
    for (const double P : {6e3, 37e3}) {
      const auto r = bench(*with, lab::Control::displacement, P, a, f);
      const double wd = discrete_omega(2.0 * pi * f, 1.0 / (400.0 * f));
      const cplx K(r.k_storage, r.k_loss);
      const cplx H = *with->harmonic_stiffness(wd, mean(r.f), a, L);
      const cplx H0 = *without->harmonic_stiffness(wd, mean(r.f), a, L);
      const double err = std::abs(K - H) / std::abs(H), off = std::abs(K - H0) / std::abs(H0);
      MESSAGE("dx_c 0.3, " << f << " Hz, P " << P << " N: |K - H|/|H| " << err
                           << "; the dx_c = 0 law is off by " << off << " (k_eq " << K.real() / L << " vs "
                           << H0.real() / L << ", c_eq " << K.imag() / (2.0 * pi * f * L) << " vs "
                           << H0.imag() / (2.0 * pi * f * L) << " N s/m^2)");
      CHECK(err <= 5e-5);
      CHECK(off >= 1e-3);
      CHECK(off >= 50.0 * err);
      effect.push_back(off);
    }
    CHECK(effect[1] > 2.0 * effect[0]);
  }
}

TEST_CASE("laws: zener_extended lagged relaxation time is first order in dt only where P changes") {
  // Expectation (README): tau_i is taken at the committed preload P_n, so with dx_c != 0 the update
  // differs from the trapezoidal rule by O(dt (dP/dt)/(P0 + P)) per step: first order in dt while the
  // preload moves, and the trapezoidal rule's second order otherwise (dx_c = 0). Measured on a fast
  // load ramp (0 -> 2 mm in 20 ms, ~100 kN on 0.6 m) against a dt/64 reference: the force error at
  // the end of the ramp halves with dt (ratio ~2) with dx_c = 0.3 and quarters (~4) with dx_c = 0;
  // at dt = 1 ms it is 3e-4 of the force (so ~6e-6 at the track's 2e-5 s).
  const double l = 0.6;
  for (const double dx_c : {0.0, 0.3}) {
    Params p = with_branch(kSeed);
    p.dx_c = dx_c;
    const auto inst = zener_extended().create(zx_values(p));
    const auto end_force = [&](double dt) {
      LawHost h(inst, {l});
      h.reset();
      const int n_ramp = static_cast<int>(std::lround(0.02 / dt));
      for (int n = 1; n <= n_ramp; ++n)
        step_to(h, std::vector<double>{2e-3 * n / n_ramp}, std::vector<double>{0.1}, dt);
      return h.force()[0];
    };
    const double dt0 = 1e-3, reference = end_force(dt0 / 64.0);
    std::vector<double> err;
    for (const double dt : {dt0, dt0 / 2.0, dt0 / 4.0}) err.push_back(std::abs(end_force(dt) - reference));
    const double ratio1 = err[0] / err[1], ratio2 = err[1] / err[2];
    MESSAGE("dx_c " << dx_c << ": end-of-ramp force error " << err[0] << ", " << err[1] << ", " << err[2]
                    << " N of " << reference << " N (dt 1, 0.5, 0.25 ms; ratios " << ratio1 << ", " << ratio2
                    << ")");
    if (dx_c == 0.0) {
      CHECK(ratio2 == doctest::Approx(4.0).epsilon(0.1));
    } else {
      CHECK(ratio2 == doctest::Approx(2.0).epsilon(0.15));
    }
  }
}

namespace {
// A zener_extended descriptor whose harmonic_stiffness is 2 % off: the contract must catch it.
const td_law* g_real = nullptr;
int32_t wrong_harmonic(const void* instance, double omega, double static_force, double amplitude,
                       double length, double* re, double* im, td_message* message) {
  const int32_t st =
      g_real->harmonic_stiffness(instance, omega, static_force, amplitude, length, re, im, message);
  *re *= 1.02;
  return st;
}
}  // namespace

TEST_CASE("contract: check_law catches a harmonic_stiffness that disagrees with the steady run") {
  // Expectation: check (e) compares harmonic_stiffness with the steady harmonic runs (and with K* as
  // a -> 0); a 2 % error in its real part is a failure of (e), the correct one passes.
  const td_law& real = zener_extended().raw();
  g_real = &real;
  td_law broken = real;
  broken.harmonic_stiffness = &wrong_harmonic;
  trackdyn::sdk::ContractOptions opt;
  opt.static_deflections = {0.0, 1.0};
  opt.frequencies = {10.0};
  opt.harmonic_lengths = {0.6};
  const auto values = zx_values(with_branch(kSeed));
  CHECK(trackdyn::sdk::check_law(real, values, opt).ok());
  const auto r = trackdyn::sdk::check_law(broken, values, opt);
  CHECK_FALSE(r.ok());
  CHECK(std::any_of(r.failures.begin(), r.failures.end(), [](const std::string& f) {
    return f.rfind("(e) harmonic", 0) == 0 && f.find("harmonic_stiffness") != std::string::npos;
  }));
}

TEST_CASE("laws: zener_extended schema, state size, refused parameters, example scenarios") {
  // The schema order and defaults are the documented ones; the state holds 3 doubles plus one per
  // second branch and four for the friction element; bad values are refused by the bounds.
  const Law& law = zener_extended();
  const char* names[] = {"k1_0",
                         "k2_0",
                         "c2_0",
                         "k3_0",
                         "c3_0",
                         "F_fmax",
                         "x2",
                         "dx_c",
                         "k_iwan",
                         "delta_iwan",
                         "m_iwan",
                         "kappa_u",
                         "P0",
                         "x",
                         "preload_measure",
                         "reference_length",
                         "form"};
  REQUIRE(law.schema().size() == std::size(names));
  for (std::size_t i = 0; i < std::size(names); ++i) CHECK(std::string(law.schema()[i].name) == names[i]);
  CHECK(law.schema()[3].default_value == 0.0);
  CHECK(law.schema()[4].default_value == 1e6);
  CHECK(law.schema()[5].default_value == 0.0);
  CHECK(law.schema()[6].default_value == 1e-4);
  CHECK(law.schema()[7].default_value == 0.0);
  CHECK(law.schema()[7].lower == -1.0);
  CHECK(law.schema()[7].upper == 1.0);
  CHECK(law.has_harmonic_stiffness());
  CHECK(law.plugin().version == "1.2.0");
  CHECK(law.create(zx_values(kSeed))->state_size() == 3);
  CHECK(law.create(zx_values(with_branch(kSeed)))->state_size() == 4);
  CHECK(law.create(zx_values(with_friction(kSeed)))->state_size() == 7);
  CHECK(law.create(zx_values(kAll))->state_size() == 8);
  auto v = zx_values(kAll);
  v[4] = 0.0;  // c3_0 below its bound
  CHECK_FALSE(create_error(law, v).empty());
  v = zx_values(kAll);
  v[6] = 0.0;  // x2 below its bound
  CHECK_FALSE(create_error(law, v).empty());
  v = zx_values(kAll);
  v[7] = 1.5;  // dx_c outside [-1, 1]
  CHECK_FALSE(create_error(law, v).empty());
  CHECK(law.schema()[8].default_value == 0.0);   // k_iwan: off
  CHECK(law.schema()[11].default_value == 0.0);  // kappa_u: off
  CHECK(law.schema()[10].lower == 0.2);
  CHECK(law.schema()[10].upper == 5.0);
  CHECK(law.create(zx_values(with_iwan(kSeed)))->state_size() == 3 + 16);
  CHECK(law.create(zx_values(with_stiffening(kSeed)))->state_size() == 3);
  CHECK(law.create(zx_values(kFive))->state_size() == 8 + 16);
  v = zx_values(kFive);
  v[9] = 0.0;  // delta_iwan below its bound
  CHECK_FALSE(create_error(law, v).empty());
  v = zx_values(kFive);
  v[10] = 0.1;  // m_iwan below its bound
  CHECK_FALSE(create_error(law, v).empty());
  v = zx_values(kFive);
  v[11] = -1.0;  // kappa_u < 0
  CHECK_FALSE(create_error(law, v).empty());
  for (const char* folder : {"zener_extended", "zener_extended_iwan_stiffening"}) {
    CAPTURE(folder);
    const std::string dir = std::string(TRACKDYN_SOURCE_DIR) + "/scenarios/laws/" + folder + "/";
    const auto protocol = lab::load_lab_protocol(dir + "lab.toml", registry());
    CHECK(protocol.law.name == "zener_extended");
    const auto study = trackdyn::scenario::load_study(dir + "passage.toml", registry());
    CHECK(study.runs.size() >= 1);
  }
}

namespace {

/// Every combination of the extensions (each off or on; dx_c = 0, 0.3 and -0.4) at x = 0.21, and
/// the seed and all three at x = 0, in every preload measure and both forms.
std::vector<Params> extension_grid() {
  std::vector<Params> out;
  for (const bool branch : {false, true})
    for (const bool friction : {false, true})
      for (const double dx_c : {0.0, 0.3, -0.4})
        for (const double x : {0.21, 0.0})
          for (const char* measure : {"per_unit_length", "per_support", "per_reference_length"})
            for (const char* form : {"incremental", "total"}) {
              if (x == 0.0 && branch != friction) continue;
              Params p = kSeed;
              if (branch) p = with_branch(p);
              if (friction) p = with_friction(p);
              p.dx_c = dx_c;
              p.x = x;
              p.measure = measure;
              p.form = form;
              out.push_back(p);
            }
  return out;
}
std::string describe(const Params& p) {
  char text[200];
  std::snprintf(text, sizeof text, "k3_0 %g F_fmax %g dx_c %g k_iwan %g kappa_u %g x %g %s %s", p.k3_0,
                p.F_fmax, p.dx_c, p.k_iwan, p.kappa_u, p.x, p.measure, p.form);
  return text;
}

/// zener_extended 1.0.0's per-point update, h = (1 + max(P_n,0)/P0)^dx_c by std::pow: the
/// reference for the series h of 1.0.1. Writes the trial state t and returns {F, dF/du}.
std::pair<double, double> reference_update(const Params& p, const double* c, double u, double l, double dt,
                                           double* t) {
  using namespace trackdyn::sdk;
  PreloadDependence pd;
  pd.P0 = p.P0;
  pd.x = p.x;
  pd.measure = std::string(p.measure) == "per_unit_length" ? PreloadMeasure::per_unit_length
               : std::string(p.measure) == "per_support"   ? PreloadMeasure::per_support
                                                           : PreloadMeasure::per_reference_length;
  pd.reference_length = p.reference_length;
  pd.form = std::string(p.form) == "total" ? PreloadForm::total : PreloadForm::incremental;
  pd.prepare();
  const BergFriction friction(p.F_fmax, p.x2);
  const int i_f3 = p.k3_0 > 0.0 ? 3 : -1, i_fr = p.F_fmax > 0.0 ? (p.k3_0 > 0.0 ? 4 : 3) : -1;
  const double du = u - c[0];
  const double h =
      p.dx_c == 0.0 ? 1.0 : std::pow(1.0 + std::max(pd.measure_factor(l) * c[2], 0.0) / p.P0, p.dx_c);
  const double a = 0.5 * p.k2_0 * dt / p.c2_0 / h;
  const double inv = 1.0 / (1.0 + a);
  const double f2 = ((1.0 - a) * inv) * c[1] + (p.k2_0 * inv) * du;
  BergFriction::Result fr{0.0, 0.0};
  if (i_fr >= 0) fr = friction.update(c + i_fr, c[0], u, t + i_fr);
  double p_ref = p.k1_0 * u + fr.force + f2, kt = p.k1_0 + fr.slope + p.k2_0 * inv;
  if (i_f3 >= 0) {
    const double a3 = 0.5 * p.k3_0 * dt / p.c3_0 / h;
    const double inv3 = 1.0 / (1.0 + a3);
    t[i_f3] = ((1.0 - a3) * inv3) * c[i_f3] + (p.k3_0 * inv3) * du;
    p_ref += t[i_f3];
    kt += p.k3_0 * inv3;
  }
  const auto mapped = pd.map(p_ref, l, c[2]);
  REQUIRE(mapped.ok);
  t[0] = u;
  t[1] = f2;
  t[2] = mapped.p;
  return {l * mapped.p, l * mapped.dp_dref * kt};
}

}  // namespace

TEST_CASE("laws: zener_extended batch evaluation equals point-by-point evaluation bit for bit") {
  // Expectation: the batch path (four points at a time: h by its series, BergFriction::update4,
  // PreloadDependence::map4) performs evaluate()'s operations lane by lane, so along histories
  // with virgin starts, reversals, holds, tension and loads inside and far beyond the series
  // (h's and the map's) every output and every state entry is identical to the bit, for every
  // combination of the extensions, measure and form (43 points: ten groups of four and a
  // remainder of three, the per-point loop).
  for (const Params& p : extension_grid()) {
    CAPTURE(describe(p));
    long checked = 0;
    CHECK(batch_mismatches(*zener_extended().create(zx_values(p)), 43, 2e-5, 60, 1e-3, &checked) == 0);
    CHECK(checked > 0);
  }
  // The Iwan element and the stiffening spring (alone, together, with the others), both forms.
  for (const Params& base :
       {with_iwan(kSeed), with_stiffening(kSeed), with_stiffening(with_iwan(kSeed)), kFive})
    for (const char* form : {"incremental", "total"}) {
      Params p = base;
      p.form = form;
      p.measure = "per_support";
      CAPTURE(describe(p));
      long checked = 0;
      CHECK(batch_mismatches(*zener_extended().create(zx_values(p)), 43, 2e-5, 60, 1e-3, &checked) == 0);
      CHECK(checked > 0);
    }
}

TEST_CASE("laws: zener_extended 1.0.1 (h by its series) equals the std::pow update to rounding") {
  // Expectation: 1.0.1 computes the relaxation-time factor h = (1 + max(P_n,0)/P0)^dx_c by the
  // binomial series where max(P_n,0)/P0 <= 0.05 (PowerSeries: <= 2 ulp from std::pow, tested in
  // test_laws.cpp) and by std::pow above; everything else is 1.0.0's update. From the same
  // committed states, force and tangent equal 1.0.0's (re-implemented here with std::pow) to
  // 1e-14 relative: an ulp of h moves a = k dt/(2 c h) by an ulp and f_i by less (the reference,
  // compiled here, may also contract a multiply-add differently: another ulp).
  double worst = 0.0;
  long differing = 0, total = 0;
  for (const Params& p : extension_grid()) {
    CAPTURE(describe(p));
    drive_points(*zener_extended().create(zx_values(p)), 43, 2e-5, 60, 1e-3, [&](const PointsStep& s) {
      std::vector<double> t(s.state_size);
      for (std::size_t i = 0; i < s.n; ++i) {
        const auto [F, K] =
            reference_update(p, s.committed + s.state_size * i, s.u[i], s.length[i], s.dt, t.data());
        const double scale = std::abs(F) + std::abs(K) * 1e-3;  // force scale: |F| + |dF/du| 1 mm
        worst = std::max({worst, std::abs(F - s.force[i]) / scale, std::abs(K - s.dfdu[i]) / std::abs(K)});
        differing += (F != s.force[i]) + (K != s.dfdu[i]);
        total += 2;
      }
    });
  }
  MESSAGE("zener_extended 1.0.1 vs the std::pow update: "
          << differing << " of " << total << " outputs not bit-identical, worst relative " << worst);
  CHECK(worst <= 1e-14);
}

namespace {

/// The elements of 1.2.0 on the bench, each alone and both together (the tests below set x).
const BenchCase kElementCases[] = {{with_iwan(kSeed), "iwan"},
                                   {with_stiffening(kSeed), "stiffening"},
                                   {with_stiffening(with_iwan(kSeed)), "iwan + stiffening"}};

}  // namespace

TEST_CASE("laws: zener_extended Iwan element and stiffening spring, displacement control on the bench") {
  // Expectation: u = u_P + a sin(w t) about the displacement a force-controlled preload P left
  // (0.75 m; P = 0, 6 and 37 kN; 1 and 10 Hz; a = 10 um (where most of the Iwan element still
  // sticks), 40 um (its knee, 2 delta_iwan) and 100 um), to a steady state (< 1e-9 between 4-cycle
  // windows). The Iwan element shakes down in one cycle (its sliding elements' mean force goes to
  // 0, the sticking ones' falls by k_j a), the cubic spring's mean force rises by ~ k1_0 kappa_u^2
  // u_P a^2/2; harmonic_stiffness takes the static force as the cycle's mean force (README), so it
  // is given the test's mean force and the trapezoidal rule's frequency (2/dt) tan(w dt/2).
  // Without the preload map (x = 0) the describing functions and the mean-force balance are exact
  // for a sinusoidal u: what is left is the bench's extraction of a loop with kinks (9 harmonics
  // and a drift fitted; the Iwan loop has more): measured <= 1.4e-6, tolerance 5e-6. With
  // x = 0.21 the map's own curvature, which harmonic_stiffness linearises, adds
  // c = |x (2x - 1)| g^2 (A/(P0 + P))^2 / 8 (A = |K| a / l the force amplitude per unit length):
  // measured <= 2.7 c + 1e-5 (the cubic spring's mean deflection, solved from Psi^-1 of the mean
  // force, moves with the same curvature), tolerance 3 c + 2e-5 (c = 2e-4 at 6 and 37 kN and 100 um).
  const double L = 0.75;
  for (const auto& c : kElementCases) {
    double worst_x0 = 0.0, worst_ratio = 0.0;
    for (const double x : {0.0, 0.21}) {
      Params p = c.p;
      p.x = x;
      const auto inst = zener_extended().create(zx_values(p));
      for (const double P : {0.0, 6e3, 37e3}) {
        if (x > 0.0 && P == 0.0) continue;  // the map's kink at P = 0 (README)
        for (const double f : {1.0, 10.0})
          for (const double a : {10e-6, 40e-6, 100e-6}) {
            const std::string what = c.what;
            CAPTURE(what);
            CAPTURE(x);
            CAPTURE(P);
            CAPTURE(f);
            CAPTURE(a);
            const auto [r, K, F_mean, H, err] = bench_vs_law(*inst, lab::Control::displacement, P, a, f);
            const double q = F_mean / L, g = std::pow(1.0 + q / p.P0, x), A = std::abs(H) * a / L;
            const double curvature =
                std::abs(x * (2.0 * x - 1.0)) * g * g * std::pow(A / (p.P0 + q), 2) / 8.0;
            if (x == 0.0) {
              worst_x0 = std::max(worst_x0, err);
              CHECK(err <= 5e-6);
            } else {
              worst_ratio = std::max(worst_ratio, (err - 1e-5) / curvature);
              CHECK(err <= 3.0 * curvature + 2e-5);
            }
            CHECK(K.imag() > 0.0);
            MESSAGE(what << ", x " << x << ", P " << P << " N, " << f << " Hz, a " << a * 1e6 << " um: "
                         << r.harmonic_cycles << " cycles, mean force " << F_mean << " N; |K - H|/|H| " << err
                         << " (map curvature " << curvature << "; k_eq " << K.real() / L << " N/m^2)");
          }
      }
    }
    MESSAGE(std::string(c.what) << ", displacement control: worst " << worst_x0
                                << " (x = 0), (err - 1e-5)/c <= " << worst_ratio << " (x = 0.21)");
  }
}

TEST_CASE("laws: zener_extended Iwan element and stiffening spring, force control on the bench") {
  // Expectation: F_a = P + F_amp sin(w t), F_amp = 1 and 5 kN (|U1| ~ 15-90 um), about P = 0
  // (x = 0), 6 and 37 kN (x = 0.21), 1 and 10 Hz, steady. The mean force is the preload, so
  // harmonic_stiffness(w, P, |U1|) applies at the nominal preload. The displacement is not
  // sinusoidal under a sinusoidal force (the Iwan loop's and the cubic spring's harmonics), while
  // the describing functions assume it is, and the preload map's curvature (above) acts on the
  // larger force loops: measured <= 4.7e-4 (Iwan), 8.0e-4 (stiffening), 7.6e-4 (both), tolerance
  // 1e-3.
  const double L = 0.75;
  for (const auto& c : kElementCases) {
    double worst = 0.0;
    for (const double P : {0.0, 6e3, 37e3}) {
      Params p = c.p;
      if (P == 0.0) p.x = 0.0;
      const auto inst = zener_extended().create(zx_values(p));
      for (const double f : {1.0, 10.0})
        for (const double F_amp : {1e3, 5e3}) {
          const std::string what = c.what;
          CAPTURE(what);
          CAPTURE(P);
          CAPTURE(f);
          CAPTURE(F_amp);
          const auto [r, K, F_mean, H, err] = bench_vs_law(*inst, lab::Control::force, P, F_amp, f);
          const double w = 2.0 * pi * f, a = r.displacement_amplitude;
          worst = std::max(worst, err);
          CHECK(err <= 1e-3);
          CHECK(std::abs(F_mean - P) <= 1e-9 * (P + F_amp));
          MESSAGE(what << ", P " << P << " N, " << f << " Hz, F_amp " << F_amp << " N: |U1| " << a * 1e6
                       << " um, " << r.harmonic_cycles << " cycles; |K - H|/|H| " << err << " (k_eq "
                       << K.real() / L << " N/m^2, c_eq " << K.imag() / (w * L) << " N s/m^2)");
        }
    }
    MESSAGE(std::string(c.what) << ", force control: worst " << worst);
  }
}

TEST_CASE("laws: zener_extended stiffening spring: static deflection and K* in closed form") {
  // Expectation: under a static force P on l = 0.75 m the Maxwell branch relaxes and
  // k1_0 (u0 + kappa_u^2 u0^3/3) = p_ref0, p_ref0 = Psi^-1(P/l) (incremental: (P0/(1-x))
  // ((1 + p/P0)^(1-x) - 1), per unit length) or p/g(p) (total): a cubic, solved here by
  // Cardano's formula. The bench's deflection at the end of the preload hold is that root (to
  // the hold's relaxation, exp(-2 s/73 ms), and the Newton tolerance), and complex_stiffness is
  // l G(P) [k1_0 (1 + (kappa_u u0)^2) + k2_0 i w c2_0/(k2_0 + i w c2_0)] with G = g(p)
  // (incremental) or g/(1 - x p/(P0 + p)) (total).
  const double L = 0.75;
  for (const std::string form : {"incremental", "total"}) {
    Params p = with_stiffening(kSeed);
    p.form = form.c_str();
    const bool total = form == "total";
    const auto inst = zener_extended().create(zx_values(p));
    for (const double P : {6e3, 37e3, 55e3}) {
      CAPTURE(form);
      CAPTURE(P);
      const double q = P / L, g = std::pow(1.0 + q / p.P0, p.x);
      const double p_ref = total ? q / g : p.P0 / (1.0 - p.x) * (std::pow(1.0 + q / p.P0, 1.0 - p.x) - 1.0);
      // u^3 + (3/kappa^2) u - 3 y/kappa^2 = 0, y = p_ref/k1_0: t^3 + a t + b = 0, one real root
      const double kk = p.kappa_u * p.kappa_u, ca = 3.0 / kk, cb = -3.0 * (p_ref / p.k1_0) / kk;
      const double D = std::sqrt(cb * cb / 4.0 + ca * ca * ca / 27.0);
      const double u0 = std::cbrt(-cb / 2.0 + D) + std::cbrt(-cb / 2.0 - D);
      const auto r = bench(*inst, lab::Control::force, P, 1e3, 1.0);
      MESSAGE(form << ", P " << P << " N: static deflection " << r.static_displacement * 1e3
                   << " mm, Cardano " << u0 * 1e3 << " mm (linear spring: " << p_ref / p.k1_0 * 1e3
                   << " mm)");
      CHECK(r.static_displacement == doctest::Approx(u0).epsilon(1e-9));
      for (const double f : {1.0, 10.0}) {
        const double w = 2.0 * pi * f;
        const cplx iwc(0.0, w * p.c2_0);
        const double G = total ? g / (1.0 - p.x * q / (p.P0 + q)) : g;
        const cplx K = L * G * (p.k1_0 * (1.0 + kk * u0 * u0) + p.k2_0 * iwc / (p.k2_0 + iwc));
        CHECK(std::abs(*inst->complex_stiffness(w, P, L) - K) <= 1e-12 * std::abs(K));
        CHECK(std::abs(*inst->harmonic_stiffness(w, P, 1e-9, L) - K) <= 1e-9 * std::abs(K));
      }
    }
  }
  // About u0 >= a the first harmonic adds k1_0 kappa_u^2 a^2/4 at the cycle's mean deflection; about
  // u0 = 0 (P = 0) only the compression half stiffens: k1_0 (1 + kappa_u^2 a^2/8) (first harmonic of
  // (a sin)+^3 = 3/8 a^3).
  Params p = with_stiffening(kSeed);
  p.x = 0.0;
  const auto inst = zener_extended().create(zx_values(p));
  const double a = 2e-4, w = 2.0 * pi;
  const cplx maxwell = p.k2_0 * cplx(0.0, w * p.c2_0) / (p.k2_0 + cplx(0.0, w * p.c2_0));
  // at P = 0 the mean force k1_0 kappa_u^2 a^3 <(sin)+^3>/3 must be balanced: the cycle's mean
  // deflection is then slightly negative; with the static force the cycle's mean force at u0 = 0,
  // u0 = 0 exactly: <(sin)+^3> = 2/(3 pi).
  const double F0 = L * p.k1_0 * p.kappa_u * p.kappa_u * a * a * a * (2.0 / (3.0 * pi)) / 3.0;
  const cplx H = *inst->harmonic_stiffness(w, F0, a, L);
  const cplx expect = L * (p.k1_0 * (1.0 + p.kappa_u * p.kappa_u * a * a / 8.0) + maxwell);
  CHECK(std::abs(H - expect) <= 1e-10 * std::abs(expect));
}

TEST_CASE("laws: zener_extended stiffening spring makes a K(P) that g(P) = (1 + P/P0)^x cannot shape") {
  // Expectation: the spring stiffens with the deflection, k1_0 (1 + (kappa_u u0)^2): quadratic in u0
  // and so flat in the preload at first, then rising faster (convex in P while kappa_u u0 < ~1),
  // while g(P) = (1 + P/P0)^x is concave in P for every x <= 1 and scales the Maxwell branch with
  // the spring. Over the campaign's preloads (6, 20, 40, 55 kN on 0.75 m) at 1 and 20 Hz, the best
  // zener_preload -- its own stiffness scale per frequency (k1_0, k2_0), x and even P0 fitted to
  // log k_eq on a grid -- leaves a residual of several per cent (measured), above a lab's 1-3 %
  // noise.
  const double L = 0.75;
  const auto truth = zener_extended().create(zx_values(with_stiffening(kSeed)));
  const std::vector<double> preloads{6e3, 20e3, 40e3, 55e3}, freqs{1.0, 20.0};
  const auto log_keq = [&](const trackdyn::plugin::LawInstance& law, double P, double f) {
    return std::log(law.complex_stiffness(2 * pi * f, P, L)->real());
  };
  const auto misfit = [&](double x, double P0) {
    Params q = kSeed;
    q.x = x;
    q.P0 = P0;
    const auto model = zener_extended().create(zx_values(q));
    double worst = 0.0;
    for (const double f : freqs) {
      std::vector<double> r;
      for (const double P : preloads) r.push_back(log_keq(*truth, P, f) - log_keq(*model, P, f));
      const double m = mean(r);  // the best stiffness scale at this frequency
      for (const double v : r) worst = std::max(worst, std::abs(v - m));
    }
    return worst;
  };
  double best = HUGE_VAL, best_x = 0.0, best_P0 = 0.0;
  for (int i = 0; i <= 100; ++i)
    for (int j = 0; j <= 24; ++j) {
      const double x = -1.0 + 0.02 * i, P0 = 1e3 * std::pow(10.0, 0.2 * j);
      const double e = misfit(x, P0);
      if (e < best) best = e, best_x = x, best_P0 = P0;
    }
  const double rise = std::exp(log_keq(*truth, 55e3, 1.0) - log_keq(*truth, 6e3, 1.0));
  const auto seed = zener_extended().create(zx_values(kSeed));
  const double rise0 = std::exp(log_keq(*seed, 55e3, 1.0) - log_keq(*seed, 6e3, 1.0));
  MESSAGE("stiffening (kappa_u 1000 1/m): k_eq(55 kN)/k_eq(6 kN) at 1 Hz "
          << rise << " (without it " << rise0 << "); the best g(P) (x " << best_x << ", P0 " << best_P0
          << " N/m) leaves " << best << " in log k_eq");
  CHECK(best >= 0.02);
}
