// The `cubic` law plugin (plugins/cubic): p = k1 u + k3 u^3 + c v (+ an optional Maxwell branch),
// per unit length. The contract suite for several parameter sets, the static curve and the
// small-amplitude tangent k1 + 3 k3 u0^2 about a preload through the engine's law host and the
// virtual lab bench, against closed forms coded here independently of the plugin, and the refusal
// of bad parameters.
//
// Units: u m (+ = compression), v m/s, F N, K* N/m (e^{+i w t}), k1 N/m^2, k3 N/m^4, c N s/m^2.
#include <doctest/doctest.h>

#include <tuple>

#include <trackdyn/sdk/contract.hpp>

#include "lab/harmonic_test.hpp"
#include "lab/protocol.hpp"
#include "laws/law_drivers.hpp"
#include "scenario/scenario.hpp"
#include "support/temp_dir.hpp"

#include <cmath>
#include <complex>
#include <fstream>
#include <string>
#include <vector>

namespace {

using namespace trackdyn::testing::law_drivers;
using trackdyn::foundation::LawHost;
using trackdyn::plugin::Law;

// Example parameters (scenarios/laws/cubic): the seed ERS k1 with a cubic term that raises the
// tangent by 48 % at 1 mm, and a dashpot close to the seed Zener's c_eq at 10 Hz.
constexpr double kK1 = 62e6;        // N/m^2
constexpr double kK3 = 1e13;        // N/m^4
constexpr double kC = 3e4;          // N s/m^2
constexpr double kK2 = 9.6e6;       // N/m^2 (optional Maxwell branch)
constexpr double kC2 = 0.7e6;       // N s/m^2
constexpr double kTau = kC2 / kK2;  // s, 73 ms
constexpr double kSoftK3 = -1e12;   // N/m^4: softening, tangent 35e6 N/m^2 at 3 mm
constexpr double kSoftUmax = 3e-3;  // m

const Law& cubic() { return registry().find("cubic"); }

struct Params {
  double k1, k3, c, k2, c2, u_max;
};
std::vector<double> cubic_values(const Params& p) {
  return values_for(cubic(),
                    {{"k1", p.k1}, {"k3", p.k3}, {"c", p.c}, {"k2", p.k2}, {"c2", p.c2}, {"u_max", p.u_max}});
}

// ------------------------------------------------------------------ independent closed forms
/// Elastic force per unit length, N/m.
double elastic(const Params& p, double u) { return p.k1 * u + p.k3 * u * u * u; }
/// Static deflection for a force per unit length q > 0 of a hardening law (k1, k3 > 0), by the
/// hyperbolic form of Cardano's solution of u^3 + (k1/k3) u - q/k3 = 0 (one real root):
///   u = 2 sqrt(k1/(3 k3)) sinh( asinh( (3 q/(2 k1)) sqrt(3 k3/k1) ) / 3 ).
double cardano(double k1, double k3, double q) {
  return 2.0 * std::sqrt(k1 / (3.0 * k3)) *
         std::sinh(std::asinh(1.5 * q / k1 * std::sqrt(3.0 * k3 / k1)) / 3.0);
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

void print_report(const trackdyn::sdk::ContractReport& r, const std::string& what) {
  for (const auto& n : r.notes)
    if (n.rfind("(e) f", 0) != 0) MESSAGE(what << ": " << n);  // the per-run harmonic lines are many
  for (const auto& f : r.failures) MESSAGE(what << ": FAILURE " << f);
}

const Params kHard{kK1, kK3, kC, 0.0, 0.0, 0.01};
const Params kHardMaxwell{kK1, kK3, kC, kK2, kC2, 0.01};
const Params kSoft{kK1, kSoftK3, kC, 0.0, 0.0, kSoftUmax};
const Params kPureCubic{0.0, kK3, 1e4, 0.0, 0.0, 0.01};

std::vector<std::pair<Params, std::string>> all_cases() {
  return {{kHard, "hardening"},
          {kHardMaxwell, "hardening + Maxwell"},
          {kSoft, "softening"},
          {kPureCubic, "pure cubic"}};
}

}  // namespace

TEST_CASE("contract: cubic passes check_law (hardening, with a Maxwell branch, softening, pure cubic)") {
  // The contract's history reaches 2.5 mm and -0.6 mm, its harmonic runs sit at u0 = 0, 1, 2.5 mm:
  // there the tangent ranges over 62..250 MN/m^2 (hardening) and 62..43 MN/m^2 (softening, within
  // u_max = 3 mm); the pure cubic (k1 = 0) has a zero tangent at u = 0.
  for (const auto& item :
       all_cases()) {  // no structured binding: clang 14 cannot capture one in doctest's lambdas
    const auto& p = std::get<0>(item);
    const auto& what = std::get<1>(item);
    CAPTURE(what);
    const auto r = trackdyn::sdk::check_law(cubic().raw(), cubic_values(p));
    print_report(r, "cubic " + what);
    CHECK(r.ok());
  }
}

TEST_CASE("laws: cubic static curve through LawHost equals k1 u + k3 u^3, and K*(0) inverts it") {
  // Physical expectation: slow loading then a hold (v = 0; the Maxwell branch relaxes with
  // tau = 73 ms, residual e^{-27} after 2 s) leaves the elastic force l (k1 u + k3 u^3) exactly,
  // in compression and in tension (the polynomial is odd). Tolerance 1e-12 relative. The plugin's
  // K*(0) about that force must be l (k1 + 3 k3 u0^2): its static solve inverts the curve (1e-12).
  const std::vector<double> u0{-2e-3, -1e-4, 1e-6, 1e-5, 1e-4, 5e-4, 1e-3, 2e-3, 2.9e-3};
  for (const auto& item :
       all_cases()) {  // no structured binding: clang 14 cannot capture one in doctest's lambdas
    const auto& p = std::get<0>(item);
    const auto& what = std::get<1>(item);
    CAPTURE(what);
    auto inst = cubic().create(cubic_values(p));
    for (const double l : {0.3, 0.75}) {
      LawHost host(inst, std::vector<double>(u0.size(), l));
      const auto F = load_slowly(host, u0);
      double worst = 0.0, worst_k = 0.0;
      for (std::size_t i = 0; i < u0.size(); ++i) {
        const double expected = l * elastic(p, u0[i]);
        const double err = std::abs(F[i] - expected) / std::abs(expected);
        worst = std::max(worst, err);
        CHECK_MESSAGE(err <= 1e-12, "u " << u0[i] << " l " << l << ": F " << F[i] << " vs " << expected);
        const double kt = l * (p.k1 + 3.0 * p.k3 * u0[i] * u0[i]);  // a relaxed branch adds 0
        const cplx K = *inst->complex_stiffness(0.0, F[i], l);
        const double err_k = std::abs(K.real() - kt) / kt;
        worst_k = std::max(worst_k, err_k);
        CHECK_MESSAGE(err_k <= 1e-12, "u " << u0[i] << " l " << l << ": K*(0) " << K << " vs " << kt);
        CHECK(K.imag() == 0.0);
      }
      MESSAGE("cubic " << what << " static curve l " << l << ": worst relative error " << worst
                       << ", K*(0) vs tangent " << worst_k);
    }
  }
  // The plugin's static solve against Cardano's closed form over eight decades of load.
  auto inst = cubic().create(cubic_values(kHard));
  for (const double q : {1.0, 1e2, 1e4, 6e4, 1e6, 1e8}) {
    const double u = cardano(kK1, kK3, q);
    const double kt = kK1 + 3.0 * kK3 * u * u;
    CHECK(inst->complex_stiffness(0.0, q, 1.0)->real() == doctest::Approx(kt).epsilon(1e-12));
    CHECK(elastic(kHard, u) == doctest::Approx(q).epsilon(1e-13));  // the closed form itself
  }
}

TEST_CASE("laws: cubic small-amplitude stiffness about a preload through LawHost is k1 + 3 k3 u0^2") {
  // Physical expectation: about a static deflection u0, u = u0 + a sin(wt) gives the first
  // harmonic  K* = l [k1 + 3 k3 (u0^2 + a^2/4) + i w c + K*_maxwell]  exactly (u^3 contributes
  // 3 u0^2 a sin + (3/4) a^3 sin; the other harmonics are orthogonal on the sampled grid; the
  // dashpot sees the exact v). The Maxwell branch is the trapezoidal one: its exact discrete
  // transfer function is used for the sharp check (1e-9). With a = 10 um the amplitude term is
  // 1.2e-5 of k1, so the measured K* is the plugin's small-amplitude K*(w; P) within 0.5 % (the
  // brief's tolerance; measured <= 1.6e-5, the Maxwell branch's discretisation included). A larger
  // amplitude (0.5 mm) shows the amplitude dependence 3 k3 a^2/4 (3 % of k1), still exact.
  const std::vector<double> u0{0.0, 0.5e-3, 1e-3, 2e-3};
  const std::vector<double> lengths(u0.size(), 0.6);
  const int N = 200;
  for (const auto& [p, what] : all_cases()) {
    if (p.k1 == 0.0) continue;  // the pure cubic: checked by the contract suite at u0 = 0 only
    auto inst = cubic().create(cubic_values(p));
    LawHost host(inst, lengths);
    for (const double amp : {1e-5, 5e-4}) {
      double worst_exact = 0.0, worst_plugin = 0.0;
      for (const double f : {1.0, 10.0, 100.0}) {
        const double w = 2.0 * pi * f, dt = 1.0 / (f * N);
        const auto F0 = load_slowly(host, u0);
        const auto K = harmonic(host, u0, amp, f, N, p.k2 > 0.0 ? 25.0 * kTau : 0.0);
        for (std::size_t i = 0; i < K.size(); ++i) {
          const double l = lengths[i];
          const double kt = p.k1 + 3.0 * p.k3 * u0[i] * u0[i];
          const cplx exact =
              l * (kt + 0.75 * p.k3 * amp * amp + cplx(0.0, w * p.c) + maxwell_discrete(p.k2, p.c2, w, dt));
          const cplx plugin = *inst->complex_stiffness(w, F0[i], l);
          const cplx closed = l * (kt + cplx(0.0, w * p.c) + maxwell(p.k2, p.c2, w));
          const double err_exact = std::abs(K[i] - exact) / std::abs(exact);
          const double err_plugin = std::abs(K[i] - plugin) / std::abs(plugin);
          worst_exact = std::max(worst_exact, err_exact);
          worst_plugin = std::max(worst_plugin, err_plugin);
          CHECK(err_exact <= 1e-9);
          CHECK(std::abs(plugin - closed) <= 1e-12 * std::abs(closed));
          if (amp < 1e-4) CHECK(err_plugin <= 5e-3);
          CHECK(K[i].imag() > 0.0);
        }
      }
      MESSAGE("cubic " << what << ", amplitude " << amp
                       << " m, u0 0..2 mm, 1-100 Hz: worst |K*_meas - K*_exact|/|K*| " << worst_exact
                       << ", vs the plugin's small-amplitude K*(w;P) " << worst_plugin);
    }
  }
}

TEST_CASE("laws: cubic on the virtual lab bench: k_eq about a preload is the tangent k1 + 3 k3 u0^2") {
  // A 0.75 m sample, force control, 1 kN at 5 Hz about preloads of 6 and 37 kN (8 and 49 kN/m),
  // no mass: the bench's static displacement is Cardano's u0 (residual 1e-10 of the force scale),
  // its first-harmonic k_eq / L is the tangent k1 + 3 k3 u0^2 (129.7 and 62.6 MN/m^2 + 3 k3 u0^2,
  // the non-linearity of a force-controlled cubic errs at O((6 k3 u0 a / k_t)^2) ~ 1e-5) and c_eq/L
  // is c. Tolerance 0.5 %.
  auto inst = cubic().create(cubic_values(kHard));
  trackdyn::lab::HarmonicTest t;
  t.sample_length = 0.75;
  t.amplitude = 1e3;
  t.frequency = 5.0;
  t.cycles = 2;
  t.settle_cycles = 2;
  t.steps_per_cycle = 200;
  for (const double P : {6e3, 37e3}) {
    t.preload = P;
    const auto r = trackdyn::lab::run_harmonic_test(*inst, t);
    const double u0 = cardano(kK1, kK3, P / t.sample_length);
    const double kt = kK1 + 3.0 * kK3 * u0 * u0;
    MESSAGE("cubic lab P " << P << " N: u0 " << r.static_displacement << " m (Cardano " << u0 << "), k_eq/L "
                           << r.k_eq / t.sample_length << " N/m^2 (tangent " << kt << "), c_eq/L "
                           << r.c_eq / t.sample_length << " N s/m^2");
    CHECK(r.static_displacement == doctest::Approx(u0).epsilon(1e-8));
    CHECK(r.k_eq / t.sample_length == doctest::Approx(kt).epsilon(5e-3));
    CHECK(r.c_eq / t.sample_length == doctest::Approx(kC).epsilon(5e-3));
  }
}

TEST_CASE("laws: cubic refuses bad parameters with a clear message") {
  const Law& law = cubic();
  const std::pair<Params, std::string> bad[] = {
      {{0.0, 0.0, kC, 0.0, 0.0, 0.01}, "give no stiffness at all"},
      {{kK1, -1e13, kC, 0.0, 0.0, 0.01}, "<= 0 within |u| <= u_max"},
      {{0.0, -1e13, kC, 0.0, 0.0, 0.01}, "needs k1 > 0"},
      {{kK1, kK3, kC, 1e6, 0.0, 0.01}, "needs a dashpot c2 > 0"},
      {{kK1, kK3, kC, 0.0, 1e5, 0.01}, "without a Maxwell spring"}};
  for (const auto& [p, expected] : bad) {
    const std::string message = create_error(law, cubic_values(p));
    MESSAGE("refused: " << message);
    CHECK(message.find("refused its parameters") != std::string::npos);
    CHECK(message.find(expected) != std::string::npos);
  }
  // The softening bound is sharp: k1 + 3 k3 u_max^2 < 0 by 1e-4 of k1 is refused, > 0 accepted.
  const double k3_limit = -kK1 / (3.0 * kSoftUmax * kSoftUmax);
  CHECK_FALSE(create_error(law, cubic_values({kK1, 1.0001 * k3_limit, 0.0, 0.0, 0.0, kSoftUmax})).empty());
  CHECK(create_error(law, cubic_values({kK1, 0.9999 * k3_limit, 0.0, 0.0, 0.0, kSoftUmax})).empty());
  // Softening beyond u_max: the update fails with the point named; K* about a force beyond the
  // curve's maximum is refused (TD_ERROR_UNSUPPORTED -> PluginError).
  auto inst = law.create(cubic_values(kSoft));
  LawHost host(inst, {0.6, 0.6});
  host.u()[0] = 1e-3;
  host.u()[1] = 3.1e-3;
  host.v()[0] = host.v()[1] = 0.0;
  CHECK(host.evaluate(1e-4) == TD_ERROR_NUMERICAL);
  CHECK(host.failed_index() == 1);
  CHECK(host.message().find("cubic") != std::string::npos);
  const double q_max = elastic(kSoft, kSoftUmax);
  CHECK(inst->complex_stiffness(1.0, 0.6 * 0.99 * q_max, 0.6).has_value());
  CHECK_THROWS_WITH_AS((void)inst->complex_stiffness(1.0, 0.6 * 1.01 * q_max, 0.6),
                       doctest::Contains("beyond the softening law's range"), trackdyn::plugin::PluginError);
  // The scenario layer refuses a value outside the schema (k1 < 0) naming the key and its range.
  trackdyn::testing::TempDir dir("trackdyn_cubic_test");
  const auto file = dir.write("lab.toml",
                              "[law]\nlaw = \"cubic\"\n[law.parameters]\nk1 = -1.0\nk3 = 1e13\n"
                              "[sample]\nlength = 0.75\n[protocol]\ncontrol = \"force\"\npreloads = [6e3]\n"
                              "amplitudes = [1e3]\nfrequencies = [5.0]\n");
  CHECK_THROWS_WITH((void)trackdyn::lab::load_lab_protocol(file, registry()), doctest::Contains("k1"));
}

TEST_CASE("laws: the cubic example scenarios load") {
  // scenarios/laws/cubic: the lab protocol and the passage scenario parse and validate (running
  // them is the CLI's job: see scenarios/laws/cubic/README.md).
  const std::string dir = TRACKDYN_SOURCE_DIR "/scenarios/laws/cubic/";
  const auto lab = trackdyn::lab::load_lab_protocol(dir + "lab.toml", registry());
  CHECK(lab.law.name == "cubic");
  const auto study = trackdyn::scenario::load_study(dir + "passage.toml", registry());
  CHECK(study.runs.size() == 1);
}

TEST_CASE(
    "laws: cubic harmonic_stiffness on the lab bench: k1 + 3 k3 (u0^2 + a^2/4) about the static deflection") {
  // Expectation: displacement control u_P + a sin(w t) about the deflection u_P the preload left
  // (0.75 m sample, 6 and 37 kN, 5 Hz): the first harmonic is exactly
  // l [k1 + 3 k3 (u0^2 + a^2/4) + i w c] (no memory; u^3 projected on sin), u0 = u_P = Cardano's
  // static deflection, so harmonic_stiffness(w, P, a, l) equals the bench's K to the static
  // solve's and the extraction's rounding (tolerance 1e-9, measured below) at a = 0.1 and 0.5 mm,
  // where the amplitude term 0.75 k3 a^2 is 0.12 % and 3 % of k1. With the Maxwell branch the
  // trapezoidal update's (w dt)^2/12 = 2e-5 on the branch remains (tolerance 1e-5 of |K|).
  // complex_stiffness (a -> 0) misses the amplitude term by exactly 0.75 k3 a^2 l.
  // Force control (P +- 10 kN) is another test: the mean force is P, so the mean deflection is not
  // u0 but u_m with k1 u_m + k3 (u_m^3 + 1.5 u_m a^2) = P/l (the mean of u^3), and u is not
  // sinusoidal. harmonic_stiffness (about u0 by definition) is then off by O(6 k3 u0 (u0 - u_m)):
  // measured 2.6e-4 at 6 kN but 3.4e-3 at 37 kN, where u0 is large (tolerance 5e-3); the same
  // formula about u_m instead is within 9e-5 and 1.1e-3 (tolerance 2e-3): what remains is the
  // distortion of u, whose second harmonic is ~ 3 k3 u0 a / k_t = 5 % of the first at 37 kN.
  const double L = 0.75, f = 5.0, w = 2.0 * pi * f;
  for (const Params& p : {kHard, kHardMaxwell}) {
    const auto inst = cubic().create(cubic_values(p));
    const double tolerance = p.k2 > 0.0 ? 1e-5 : 1e-9;
    double worst = 0.0;
    for (const double P : {6e3, 37e3}) {
      for (const double a : {0.1e-3, 0.5e-3}) {
        const auto r =
            trackdyn::lab::run_harmonic_test(*inst, {.preload = P,
                                                     .amplitude = a,
                                                     .control = trackdyn::lab::Control::displacement,
                                                     .frequency = f,
                                                     .settle_cycles = 2,
                                                     .steady_tolerance = 1e-12});
        const cplx K(r.k_storage, r.k_loss);
        const cplx H = *inst->harmonic_stiffness(w, P, a, L);
        const double err = std::abs(K - H) / std::abs(H);
        worst = std::max(worst, err);
        CHECK(err <= tolerance);
        CHECK(r.static_displacement == doctest::Approx(cardano(kK1, kK3, P / L)).epsilon(1e-8));
        const cplx K0 = *inst->complex_stiffness(w, P, L);
        CHECK((H - K0).real() == doctest::Approx(0.75 * kK3 * a * a * L).epsilon(1e-9));
        CHECK((H - K0).imag() == 0.0);
      }
    }
    MESSAGE((p.k2 > 0.0 ? std::string("cubic with") : std::string("cubic without"))
            << " Maxwell, displacement control: worst |K - H|/|H| " << worst << " (tolerance " << tolerance
            << ")");
  }
  const auto inst = cubic().create(cubic_values(kHard));
  for (const double P : {6e3, 37e3}) {
    const auto r = trackdyn::lab::run_harmonic_test(
        *inst,
        {.preload = P, .amplitude = 10e3, .frequency = f, .settle_cycles = 2, .steady_tolerance = 1e-12});
    const cplx K(r.k_storage, r.k_loss);
    const double a = r.displacement_amplitude;
    const cplx H = *inst->harmonic_stiffness(w, P, a, L);
    // The same first harmonic about the mean deflection of a test whose mean force is P (Newton).
    double um = cardano(kK1, kK3, P / L);
    for (int it = 0; it < 50; ++it)
      um -= (kK1 * um + kK3 * (um * um * um + 1.5 * um * a * a) - P / L) /
            (kK1 + kK3 * (3.0 * um * um + 1.5 * a * a));
    const cplx H_mean = L * cplx(kK1 + 3.0 * kK3 * (um * um + 0.25 * a * a), w * kC);
    const double err = std::abs(K - H) / std::abs(H), err_mean = std::abs(K - H_mean) / std::abs(H_mean);
    MESSAGE("cubic, force control P " << P << " N +- 10 kN: |U1| " << a << " m, mean deflection " << um
                                      << " m (u0 " << r.static_displacement
                                      << " m): |K - harmonic_stiffness|/|H| " << err
                                      << "; about the mean deflection " << err_mean);
    CHECK(err <= 5e-3);
    CHECK(err_mean <= 2e-3);
  }
  // Softening: the first harmonic needs |u0| + a <= u_max; beyond, it is refused like the update.
  const auto soft = cubic().create(cubic_values(kSoft));
  const double q = elastic(kSoft, 2e-3);  // u0 = 2 mm
  CHECK(soft->harmonic_stiffness(w, q * 0.6, 0.9e-3, 0.6).has_value());
  CHECK_THROWS_AS((void)soft->harmonic_stiffness(w, q * 0.6, 1.1e-3, 0.6), trackdyn::plugin::PluginError);
}
