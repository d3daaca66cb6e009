// Foundation laws: the SDK contract suite (trackdyn/sdk/contract.hpp) on the built-in plugins,
// a self-test of the suite on deliberately broken laws, and physics tests of kelvin_voigt and
// zener_preload through the engine's law host (foundation::LawHost), against closed forms coded
// here independently of the plugins.
//
// Units: u m (+ = compression), v m/s, F N, K* N/m (e^{+i w t}, Im K* >= 0 when dissipative).
// No main() here: the shared doctest main of the test suite is used.
#include <doctest/doctest.h>

#include <tuple>

#include "law_drivers.hpp"

#include <trackdyn/sdk/contract.hpp>
#include <trackdyn/sdk/preload.hpp>

#include "foundation/law_host.hpp"
#include "plugin/registry.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <numbers>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace {

using trackdyn::foundation::LawHost;
using trackdyn::plugin::Law;
using trackdyn::plugin::Registry;
using trackdyn::sdk::PreloadDependence;
using trackdyn::sdk::PreloadForm;
using trackdyn::sdk::PreloadMeasure;
using namespace trackdyn::testing::law_drivers;

// Seed parameters (scenarios/seed/*.toml).
constexpr double kKV_k = 80e6, kKV_c = 1e3;             // N/m^2, N s/m^2
constexpr double kK1 = 62e6, kK2 = 9.6e6, kC2 = 0.7e6;  // N/m^2, N/m^2, N s/m^2
constexpr double kP0 = 64e3, kX = 0.21;                 // N/m (or N), -
constexpr double kTau = kC2 / kK2;                      // s: Maxwell relaxation time, 73 ms

std::vector<double> zener_values(const Law& law, const std::string& measure, const std::string& form,
                                 double x = kX, double reference_length = 0.6) {
  return values_for(law, {{"k1_0", kK1},
                          {"k2_0", kK2},
                          {"c2_0", kC2},
                          {"P0", kP0},
                          {"x", x},
                          {"preload_measure", choice_index(law, "preload_measure", measure)},
                          {"reference_length", reference_length},
                          {"form", choice_index(law, "form", form)}});
}

void print_report(const trackdyn::sdk::ContractReport& r, const std::string& what) {
  for (const auto& n : r.notes) MESSAGE(what << ": " << n);
  for (const auto& f : r.failures) MESSAGE(what << ": FAILURE " << f);
}

// ------------------------------------------------------------------ independent closed forms
/// Reference Zener K*_ref(w) per unit length = k1 + k2 i w c2 / (k2 + i w c2), N/m^2.
cplx zener_ref(double w) {
  const cplx iwc(0.0, w * kC2);
  return kK1 + kK2 * iwc / (kK2 + iwc);
}
/// The same for the trapezoidal update at time step dt: w -> W = (2/dt) tan(w dt/2) in the
/// Maxwell branch (the exact discrete transfer function of the plugin's update).
cplx zener_ref_discrete(double w, double dt) { return zener_ref(2.0 / dt * std::tan(0.5 * w * dt)); }
/// g(P) = (1 + max(P,0)/P0)^x.
double g_of(double P, double x = kX) { return std::pow(1.0 + std::max(P, 0.0) / kP0, x); }
/// Small-signal factor G: incremental g(P); total g(P) / (1 - x P/(P0+P)) (docs/design.md §6).
double G_of(double P, bool total, double x = kX) {
  const double Pc = std::max(P, 0.0);
  return total ? g_of(P, x) / (1.0 - x * Pc / (kP0 + Pc)) : g_of(P, x);
}
/// Relaxed incremental-form static curve: p = (P0/m)[(1 + (1-x) m k1 u / P0)^(1/(1-x)) - 1], u > 0;
/// p = k1 u in tension. N/m.
double psi_static(double u, double m, double x = kX) {
  if (u <= 0.0) return kK1 * u;
  return kP0 / m * (std::pow(1.0 + (1.0 - x) * m * kK1 * u / kP0, 1.0 / (1.0 - x)) - 1.0);
}

// ------------------------------------------------------------------ a deliberately broken law
// One configurable law (a linear spring-dashpot with one history double) with a selectable defect,
// to check that check_law notices each kind of broken promise.
// Defect::kink and Defect::hold_mean are no defects: a kink at u = u_k away from a hold (the
// tangent one of the one-sided slopes), which check_law must accept as a note, and a kink at every
// hold with the mean of the one-sided slopes there (the SDK's hold rule), which must pass.
enum class Defect {
  none,
  tangent,
  impure,
  unwritten_trial,
  wrong_K,
  bad_default,
  kink,
  hold_mean,
  hold_one_sided,
  virgin_nan,
  active
};
Defect g_defect = Defect::none;
int g_calls = 0;

constexpr td_param_spec kMockGood[] = {
    {"k", "N/m^2", "stiffness", TD_PARAM_REAL, 0, 1e7, 0.0, HUGE_VAL, nullptr},
    {"c", "N s/m^2", "damping", TD_PARAM_REAL, 0, 1e4, 0.0, HUGE_VAL, nullptr}};
constexpr td_param_spec kMockBad[] = {
    {"k", "N/m^2", "stiffness", TD_PARAM_REAL, 0, -1.0, 0.0, HUGE_VAL, nullptr},
    {"c", "N s/m^2", "damping", TD_PARAM_REAL, 0, 1e4, 0.0, HUGE_VAL, nullptr}};
struct MockLaw {
  double k, c;
};
int32_t mock_create(const double* v, void** inst, td_message*) {
  *inst = new MockLaw{v[0], v[1]};
  return TD_OK;
}
void mock_destroy(void* inst) { delete static_cast<MockLaw*>(inst); }
int32_t mock_state_size(const void*) { return 1; }
int32_t mock_init(const void*, int64_t count, const double*, double* state, td_message*) {
  for (int64_t i = 0; i < count; ++i) state[i] = 0.0;
  return TD_OK;
}
int32_t mock_evaluate(const void* inst, td_batch* b, td_message*) {
  const auto& m = *static_cast<const MockLaw*>(inst);
  for (int64_t i = 0; i < b->count; ++i) {
    const double l = b->length[i], u = b->u[i];
    // F = l (k u + k u^3 / (1 mm)^2 + c v): a mildly nonlinear spring.
    const double q = 1e6;
    double F = l * (m.k * (u + q * u * u * u) + m.c * b->v[i]);
    double dFdu = l * m.k * (1.0 + 3.0 * q * u * u), dFdv = l * m.c;
    if (g_defect == Defect::tangent) dFdu = l * m.k * (1.0 + 2.9 * q * u * u);
    if (g_defect == Defect::impure) F *= 1.0 + 1e-12 * (++g_calls % 3);
    const double du = u - b->committed[i];
    if (g_defect == Defect::hold_mean || g_defect == Defect::hold_one_sided) {  // + 0.1 l k |u - u_n|
      F += 0.1 * l * m.k * std::abs(du);
      const double one_sided = du >= 0.0 ? 1.0 : -1.0, mean = du > 0.0 ? 1.0 : du < 0.0 ? -1.0 : 0.0;
      dFdu += 0.1 * l * m.k * (g_defect == Defect::hold_mean ? mean : one_sided);
    }
    if (g_defect == Defect::kink) {  // + 0.1 l k max(u - u_k, 0), u_k on the history's first ramp
      const double uk = 1e-3 * 10 / 30;
      F += 0.1 * l * m.k * std::max(u - uk, 0.0);
      dFdu += 0.1 * l * m.k * (u > uk || (u == uk && du > 0.0) ? 1.0 : 0.0);
    }
    if (g_defect == Defect::virgin_nan && u == 0.0 && b->committed[i] == 0.0)  // z = 0: |z|^(n-1) = inf
      dFdu += std::numeric_limits<double>::quiet_NaN();
    if (g_defect == Defect::active) {  // a negative dashpot: returns energy on every cycle
      F -= 2.0 * l * m.c * b->v[i];
      dFdv = -l * m.c;
    }
    if (g_defect != Defect::unwritten_trial) b->trial[i] = u;
    b->force[i] = F;
    b->dfdu[i] = dFdu;
    b->dfdv[i] = dFdv;
  }
  b->failed_index = -1;
  return TD_OK;
}
int32_t mock_K(const void* inst, double w, double, double l, double* re, double* im, td_message*) {
  const auto& m = *static_cast<const MockLaw*>(inst);
  *re = l * m.k;  // exact at u0 = 0 (the cubic term only matters with a preload)
  *im = (g_defect == Defect::wrong_K || g_defect == Defect::active ? -1.0 : 1.0) * l * w * m.c;
  return TD_OK;
}
td_law mock_law() {
  td_law law{};
  law.struct_size = sizeof(td_law);
  law.name = "mock";
  law.summary = "mock";
  law.equations = "F = l (k (u + q u^3) + c v)";
  law.param_count = 2;
  law.params = g_defect == Defect::bad_default ? kMockBad : kMockGood;
  law.create = mock_create;
  law.destroy = mock_destroy;
  law.state_size = mock_state_size;
  law.init_state = mock_init;
  law.evaluate = mock_evaluate;
  law.complex_stiffness = mock_K;
  return law;
}

/// The s at which map() switches from the series to log1p/expm1 (the header's series_limit when it
/// has one, else the original fixed 2e-3).
template <class PD>
double series_switch(const PD& pd) {
  if constexpr (requires { pd.series_limit; }) {
    return pd.series_limit;
  } else {
    return 2e-3;
  }
}

bool has_failure(const trackdyn::sdk::ContractReport& r, const std::string& prefix) {
  return std::any_of(r.failures.begin(), r.failures.end(),
                     [&](const std::string& f) { return f.rfind(prefix, 0) == 0; });
}

}  // namespace

// =================================================================== contract suite
TEST_CASE("contract: check_law flags each kind of broken promise") {
  // A correct law passes; each defect is caught by the check meant for it, and the failure names
  // what is involved: a one-sided tangent at a hold is (h), a NaN tangent at the virgin state at
  // rest (hidden from the history, which starts with a move) is (v), a support that returns
  // energy is (p), an unwritten state double is named.
  trackdyn::sdk::ContractOptions opt;
  opt.static_deflections = {0.0};  // the mock's K* is exact about u0 = 0 only
  opt.harmonic_lengths = {0.6};
  const std::vector<double> values{1e7, 1e4};
  const std::pair<Defect, std::string> cases[] = {{Defect::none, ""},
                                                  {Defect::tangent, "(c)"},
                                                  {Defect::impure, "(b)"},
                                                  {Defect::unwritten_trial, "(d)"},
                                                  {Defect::wrong_K, "(e)"},
                                                  {Defect::bad_default, "(f)"},
                                                  {Defect::hold_one_sided, "(h)"},
                                                  {Defect::virgin_nan, "(v)"},
                                                  {Defect::active, "(p)"},
                                                  {Defect::hold_mean, ""}};
  for (const auto& item : cases) {  // no structured binding: clang 14 cannot capture one in doctest's lambdas
    const auto& defect = std::get<0>(item);
    const auto& prefix = std::get<1>(item);
    CAPTURE(prefix);
    g_defect = defect;
    const td_law law = mock_law();
    const auto r = trackdyn::sdk::check_law(law, values, opt);
    if (prefix.empty()) {
      print_report(r, "mock");
      CHECK(r.ok());
    } else {
      CHECK_FALSE(r.ok());
      CHECK(has_failure(r, prefix));
    }
    if (defect == Defect::unwritten_trial)
      CHECK(std::any_of(r.failures.begin(), r.failures.end(), [](const std::string& f) {
        return f.find("state double 0 of point 0 is NaN (unwritten?)") != std::string::npos;
      }));
    if (defect == Defect::virgin_nan)
      CHECK(std::any_of(r.failures.begin(), r.failures.end(), [](const std::string& f) {
        return f.find("dF/du of point 0 is nan") != std::string::npos &&
               f.find("virgin state") != std::string::npos;
      }));
  }
  // A kink away from holds and reversals (here at u = u_k on the first ramp) is accepted when the
  // tangent is one of the one-sided derivatives, and reported as a note.
  g_defect = Defect::kink;
  opt.harmonic = false;
  const td_law law = mock_law();
  const auto r = trackdyn::sdk::check_law(law, values, opt);
  print_report(r, "mock with a kink");
  CHECK(r.ok());
  CHECK(std::any_of(r.notes.begin(), r.notes.end(),
                    [](const std::string& n) { return n.rfind("(c) kink", 0) == 0; }));
  g_defect = Defect::none;
}

TEST_CASE("contract: kelvin_voigt passes check_law") {
  // The seed linear support (k = 80e6 N/m^2, c = 1e3 N s/m^2) and a strongly damped one.
  const Law& law = registry().find("kelvin_voigt");
  for (const auto& [k, c] : {std::pair{kKV_k, kKV_c}, std::pair{kK1, kC2}}) {
    const auto r = trackdyn::sdk::check_law(law.raw(), values_for(law, {{"k", k}, {"c", c}}));
    print_report(r, "kelvin_voigt");
    CHECK(r.ok());
  }
}

TEST_CASE("contract: zener_preload passes check_law in every preload_measure and form") {
  // Seed parameters (k1_0 62e6, k2_0 9.6e6, c2_0 0.7e6, P0 64e3, x 0.21).
  const Law& law = registry().find("zener_preload");
  for (const std::string measure : {"per_unit_length", "per_support", "per_reference_length"}) {
    for (const std::string form : {"incremental", "total"}) {
      const std::string what = "zener_preload " + measure + " " + form;
      CAPTURE(what);
      const auto r = trackdyn::sdk::check_law(law.raw(), zener_values(law, measure, form));
      print_report(r, what);
      CHECK(r.ok());
    }
  }
}

// =================================================================== physics through LawHost
TEST_CASE("laws: kelvin_voigt steady harmonic K* through LawHost equals l (k + i w c)") {
  // No memory: F = l (k u + c v) with the exact v, so the first harmonic is l (k + i w c) to
  // rounding at any frequency and preload; required within 0.5 % (checked to 1e-9).
  const Law& law = registry().find("kelvin_voigt");
  auto inst = law.create(values_for(law, {{"k", kKV_k}, {"c", 0.7e6}}));
  const std::vector<double> lengths{0.6, 1.5, 0.6};
  const std::vector<double> u0{0.0, 1e-3, 3e-3};
  LawHost host(inst, lengths);
  const std::vector<double> F0 = load_slowly(host, u0);
  for (const double f : {1.0, 5.0, 20.0, 100.0}) {
    const double w = 2.0 * pi * f;
    const auto K = harmonic(host, u0, 1e-6, f, 200, 0.0);
    for (std::size_t i = 0; i < K.size(); ++i) {
      const cplx closed = lengths[i] * cplx(kKV_k, w * 0.7e6);
      const cplx plugin = *inst->complex_stiffness(w, F0[i], lengths[i]);
      const double err = std::abs(K[i] - closed) / std::abs(closed);
      MESSAGE("kelvin_voigt f " << f << " Hz, l " << lengths[i] << " m, u0 " << u0[i]
                                << " m: |dK|/|K| = " << err);
      CHECK(err <= 5e-3);
      CHECK(err <= 1e-9);
      CHECK(std::abs(plugin - closed) <= 1e-14 * std::abs(closed));
    }
  }
}

TEST_CASE("laws: zener_preload steady harmonic K* through LawHost, without and with preload") {
  // Physical expectation: about a relaxed static preload P, a small harmonic deflection sees
  // K* = l G(P) [k1 + k2 i w c2/(k2 + i w c2)] (reference parameters), G = g(P) = (1 + P/P0)^x for
  // the incremental form and g(P)/(1 - x P/(P0+P)) for the total form (docs/design.md §6), P = F0/l
  // (per_unit_length). Without preload (u0 = 0) G = 1. Required within 0.5 % of the closed form
  // (and of the plugin's own complex_stiffness). Sharper: the trapezoidal update has the exact
  // discrete K* with w -> (2/dt) tan(w dt/2) in the Maxwell branch; the measurement matches it to
  // 1e-5 (amplitude effects O((K a/P0)^2)) with preload, 1e-3 at u0 = 0 (the stiffening onset
  // is a kink in dg/dP, so the first harmonic is off by O(x K a / P0) ~ 1e-4).
  const Law& law = registry().find("zener_preload");
  const std::vector<double> u0{0.0, 1e-3, 3e-3};
  const std::vector<double> lengths(u0.size(), 0.6);
  const double amp = 1e-6;
  for (const std::string form : {"incremental", "total"}) {
    const bool total = form == "total";
    auto inst = law.create(zener_values(law, "per_unit_length", form));
    LawHost host(inst, lengths);
    for (const double f : {1.0, 5.0, 20.0, 100.0}) {
      const int N = 200;
      const double w = 2.0 * pi * f, dt = 1.0 / (f * N);
      const std::vector<double> F0 = load_slowly(host, u0);  // fresh relaxed state per frequency
      const auto K = harmonic(host, u0, amp, f, N, 25.0 * kTau);
      for (std::size_t i = 0; i < K.size(); ++i) {
        const double l = lengths[i], P = F0[i] / l;
        const cplx closed = l * G_of(P, total) * zener_ref(w);
        const cplx discrete = l * G_of(P, total) * zener_ref_discrete(w, dt);
        const cplx plugin = *inst->complex_stiffness(w, F0[i], l);
        const double err = std::abs(K[i] - closed) / std::abs(closed);
        const double err_d = std::abs(K[i] - discrete) / std::abs(discrete);
        const double err_p = std::abs(K[i] - plugin) / std::abs(plugin);
        MESSAGE("zener " << form << " f " << f << " Hz, u0 " << u0[i] << " m (P " << P << " N/m, G "
                         << G_of(P, total) << "): K* " << K[i] << ", err vs closed " << err
                         << ", vs discrete " << err_d << ", vs plugin " << err_p);
        CHECK(err <= 5e-3);
        CHECK(err_p <= 5e-3);
        CHECK(err_d <= (u0[i] > 0.0 ? 1e-5 : 1e-3));
        CHECK(std::abs(plugin - closed) <= 1e-12 * std::abs(closed));
        CHECK(K[i].imag() > 0.0);  // dissipative
      }
    }
  }
}

TEST_CASE("laws: zener_preload static curve of the incremental form (relaxed slow loading)") {
  // Physical expectation: relaxed (f2 = 0), p_ref = k1_0 u and the incremental form integrates
  // dp = g(m p) dp_ref exactly: p = (P0/m)[(1 + (1-x) m k1_0 u/P0)^(1/(1-x)) - 1] for u > 0 and
  // p = k1_0 u in tension; F = l p. Relative tolerance 1e-9 (residual transient e^{-27}, pow
  // rounding). The series branch of map() (small s) is exercised by the 1 um and 10 um points.
  // Total form: p = g(m p) k1_0 u, checked as a residual to 1e-12.
  const Law& law = registry().find("zener_preload");
  const std::vector<double> u0{-1e-3, -1e-5, 1e-6, 1e-5, 1e-4, 5e-4, 1e-3, 2e-3, 3e-3, 5e-3};
  for (const double l : {0.3, 0.6, 1.5}) {
    for (const std::string measure : {"per_unit_length", "per_support", "per_reference_length"}) {
      const double m = measure == "per_unit_length" ? 1.0
                       : measure == "per_support"   ? l
                                                    : 0.6;  // reference_length
      {
        auto inst = law.create(zener_values(law, measure, "incremental"));
        LawHost host(inst, std::vector<double>(u0.size(), l));
        const auto F = load_slowly(host, u0);
        double worst = 0.0;
        for (std::size_t i = 0; i < u0.size(); ++i) {
          const double expected = l * psi_static(u0[i], m);
          const double err = std::abs(F[i] - expected) / std::abs(expected);
          worst = std::max(worst, err);
          CHECK_MESSAGE(err <= 1e-9,
                        measure << " l " << l << " u " << u0[i] << ": F " << F[i] << " vs " << expected);
        }
        MESSAGE("static curve incremental " << measure << " l " << l << ": worst relative error " << worst);
      }
      {
        auto inst = law.create(zener_values(law, measure, "total"));
        LawHost host(inst, std::vector<double>(u0.size(), l));
        const auto F = load_slowly(host, u0);
        for (std::size_t i = 0; i < u0.size(); ++i) {
          const double p = F[i] / l;
          const double residual = p - g_of(m * p) * kK1 * u0[i];
          CHECK_MESSAGE(std::abs(residual) <= 1e-12 * std::abs(p),
                        measure << " total l " << l << " u " << u0[i]);
        }
      }
    }
  }
}

TEST_CASE("laws: zener_preload small-signal stiffness about a preload, every measure and both forms") {
  // Physical expectation (docs/design.md §6): about a relaxed preload P = m F0/l, the small-signal
  // stiffness is l g(P) K*_ref (incremental) and l g(P) K*_ref / (1 - x P/(P0+P)) (total).
  // Measured by a 1 um harmonic run at 5 Hz; within 0.5 % of the continuous closed form and 1e-5
  // of the discrete one (see the test above). The two forms differ by up to 1/(1 - x) = 27 %.
  const Law& law = registry().find("zener_preload");
  const std::vector<double> lengths{0.3, 1.2, 0.3, 1.2};
  const std::vector<double> u0{0.5e-3, 0.5e-3, 2e-3, 2e-3};
  const double f = 5.0, w = 2.0 * pi * f;
  const int N = 200;
  for (const std::string measure : {"per_unit_length", "per_support", "per_reference_length"}) {
    for (const std::string form : {"incremental", "total"}) {
      const bool total = form == "total";
      auto inst = law.create(zener_values(law, measure, form));
      LawHost host(inst, lengths);
      const auto F0 = load_slowly(host, u0);
      const auto K = harmonic(host, u0, 1e-6, f, N, 25.0 * kTau);
      for (std::size_t i = 0; i < K.size(); ++i) {
        const double l = lengths[i];
        const double m = measure == "per_unit_length" ? 1.0 : measure == "per_support" ? l : 0.6;
        const double P = m * F0[i] / l;
        const cplx closed = l * G_of(P, total) * zener_ref(w);
        const cplx discrete = l * G_of(P, total) * zener_ref_discrete(w, 1.0 / (f * N));
        const double err = std::abs(K[i] - closed) / std::abs(closed);
        const double err_d = std::abs(K[i] - discrete) / std::abs(discrete);
        MESSAGE("small-signal " << measure << " " << form << " l " << l << " u0 " << u0[i] << " (P " << P
                                << ", G " << G_of(P, total) << "): err vs closed " << err << ", vs discrete "
                                << err_d);
        CHECK(err <= 5e-3);
        CHECK(err_d <= 1e-5);
      }
    }
  }
}

TEST_CASE("laws: zener_preload tension does not stiffen (g = 1)") {
  // Physical expectation: only compression stiffens, so for p_ref < 0 the law is the linear
  // reference Zener: map() is the identity with dp/dp_ref = 1 exactly; a relaxed support in
  // tension has F = l k1_0 u; K* about a tensile static force is l K*_ref (both forms).
  for (const PreloadForm form : {PreloadForm::incremental, PreloadForm::total}) {
    PreloadDependence pd;
    pd.x = kX;
    pd.form = form;
    pd.prepare();
    for (const double p_ref : {-1.0, -64e3, -1e7}) {
      const auto r = pd.map(p_ref, 0.6, 0.0);
      CHECK(r.ok);
      CHECK(r.p == p_ref);
      CHECK(r.dp_dref == 1.0);
      CHECK(pd.g(p_ref) == 1.0);
      CHECK(pd.dg(p_ref) == 0.0);
      CHECK(pd.small_signal_factor(p_ref, 0.6) == 1.0);
    }
  }
  const Law& law = registry().find("zener_preload");
  for (const std::string form : {"incremental", "total"}) {
    auto inst = law.create(zener_values(law, "per_support", form));
    const std::vector<double> u0{-1e-3, -3e-3};
    const std::vector<double> lengths{0.6, 0.6};
    LawHost host(inst, lengths);
    const auto F0 = load_slowly(host, u0);
    const double f = 20.0, w = 2.0 * pi * f;
    const auto K = harmonic(host, u0, 1e-6, f, 200, 25.0 * kTau);
    for (std::size_t i = 0; i < u0.size(); ++i) {
      CHECK(F0[i] == doctest::Approx(0.6 * kK1 * u0[i]).epsilon(1e-12));
      const cplx closed = 0.6 * zener_ref_discrete(w, 1.0 / (f * 200));
      CHECK(std::abs(K[i] - closed) <= 1e-9 * std::abs(closed));
      CHECK(std::abs(*inst->complex_stiffness(w, F0[i], 0.6) - 0.6 * zener_ref(w)) <=
            1e-14 * std::abs(zener_ref(w)));
    }
  }
}

TEST_CASE("laws: PreloadDependence::map series and log1p/expm1 branches agree near the switch") {
  // Physical expectation: none -- a numerical one. y - 1 = (1 + e s)^(1/e) - 1, e = 1 - x, is
  // computed by a truncated series for s up to the switch (s = 2e-3 with 8 terms in the first
  // version of preload.hpp; PreloadDependence::series_limit when the header has it) and by
  // expm1(log1p(e s)/e) above (expm1(s) when |e| < 1e-12). Both must equal a long-double
  // reference to 1e-14 relative on both sides of the switch, so they agree with each other to
  // rounding; adjacent p_ref across the switch give values that differ only by the input step.
  // Also dp/dp_ref = g = y/(1 + e s) vs y^x.
  static_assert(std::numeric_limits<long double>::digits >= 64, "the reference needs extended precision");
  for (const double x : {0.21, 0.5, 0.9, 0.999999, 1.0 - 1e-13, 1.0, 1e-9, -0.3, -1.0}) {
    CAPTURE(x);
    PreloadDependence pd;
    pd.x = x;
    pd.prepare();
    const double e = 1.0 - x;
    const double switch_p_ref = series_switch(pd) * kP0;  // s = p_ref / P0 at the switch
    CAPTURE(series_switch(pd));
    double worst = 0.0;
    std::vector<double> p_refs;
    for (const double d : {-0.5, -0.1, -1e-3, -1e-6, -1e-10, 0.0, 1e-10, 1e-6, 1e-3, 0.1, 0.5})
      p_refs.push_back(switch_p_ref * (1.0 + d));
    double below = switch_p_ref, above = switch_p_ref;
    for (int k = 0; k < 4; ++k) {  // ulps around the switch
      below = std::nextafter(below, 0.0);
      above = std::nextafter(above, 1e300);
      p_refs.push_back(below);
      p_refs.push_back(above);
    }
    for (const double p_ref : p_refs) {
      const double s = 1.0 * p_ref * pd.inv_P0;  // as map() forms it
      const long double es = static_cast<long double>(e) * s;
      const long double ym1 = std::abs(e) < 1e-12 ? std::expm1(static_cast<long double>(s))
                                                  : std::expm1(std::log1p(es) / static_cast<long double>(e));
      const long double p_exact = ym1 * static_cast<long double>(kP0);
      const long double g_exact = std::pow(1.0L + ym1, static_cast<long double>(x));
      const auto r = pd.map(p_ref, 1.0, 0.0);
      REQUIRE(r.ok);
      const double ep = static_cast<double>(std::abs((r.p - p_exact) / p_exact));
      const double eg = static_cast<double>(std::abs((r.dp_dref - g_exact) / g_exact));
      worst = std::max({worst, ep, eg});
      CHECK_MESSAGE(ep <= 1e-14, "p_ref " << p_ref << " s " << s);
      CHECK_MESSAGE(eg <= 1e-14, "p_ref " << p_ref << " s " << s);
    }
    // Across the switch: adjacent inputs, adjacent outputs.
    const auto lo = pd.map(switch_p_ref, 1.0, 0.0),
               hi = pd.map(std::nextafter(switch_p_ref, 1e300), 1.0, 0.0);
    CHECK(std::abs(hi.p - lo.p) <= 1e-14 * lo.p);
    CHECK(std::abs(hi.dp_dref - lo.dp_dref) <= 1e-14 * lo.dp_dref);
    char text[160];
    std::snprintf(text, sizeof text, "map branches, x %.17g: worst relative error vs long double %.3g", x,
                  worst);
    MESSAGE(text);
  }
  // x = 0: no preload dependence, the identity.
  PreloadDependence pd0;
  pd0.x = 0.0;
  pd0.prepare();
  CHECK(pd0.map(1234.5, 1.0, 0.0).p == 1234.5);
  CHECK(pd0.map(1234.5, 1.0, 0.0).dp_dref == 1.0);
}

TEST_CASE("laws: zener_preload a failing update is reported through the SDK") {
  // Within the schema (x in [-1, 1]) the incremental form never fails: e = 1 - x >= 0, so the
  // base 1 + e s >= 1 (x > 1 would be needed for 1 + (1-x)s <= 0; checked directly on the struct,
  // outside the schema, as a guard). The total form at the bound x = 1 is reachable:
  // p = (1 + m p/P0) p_ref has the solution p = p_ref/(1 - s) for s = m p_ref/P0 < 1 and none
  // for s >= 1 -- map() must say ok = false, and the plugin must turn it into TD_ERROR_NUMERICAL
  // with the failing point's index and a message naming the law.
  {
    PreloadDependence pd;
    pd.x = 1.5;  // outside the schema
    pd.prepare();
    CHECK_FALSE(pd.map(3.0 * kP0, 1.0, 0.0).ok);  // 1 + (1 - 1.5) 3 = -0.5
    CHECK(pd.map(1.0 * kP0, 1.0, 0.0).ok);        // base 0.5: y = 4
    CHECK(pd.map(1.0 * kP0, 1.0, 0.0).p == doctest::Approx(3.0 * kP0).epsilon(1e-14));
  }
  {
    PreloadDependence pd;  // x = 1, incremental: y = e^s, always fine
    pd.x = 1.0;
    pd.prepare();
    const auto r = pd.map(5.0 * kP0, 1.0, 0.0);
    CHECK(r.ok);
    CHECK(r.p == doctest::Approx(std::expm1(5.0) * kP0).epsilon(1e-14));
  }
  {
    PreloadDependence pd;
    pd.x = 1.0;
    pd.form = PreloadForm::total;
    pd.prepare();
    const auto r = pd.map(0.5 * kP0, 1.0, 0.0);
    CHECK(r.ok);
    CHECK(r.p == doctest::Approx(kP0).epsilon(1e-12));  // p_ref/(1 - s) = 2 p_ref
    CHECK_FALSE(pd.map(1.0 * kP0, 1.0, 0.0).ok);
    CHECK_FALSE(pd.map(2.0 * kP0, 1.0, 10.0 * kP0).ok);
  }
  const Law& law = registry().find("zener_preload");
  auto inst = law.create(zener_values(law, "per_unit_length", "total", 1.0));
  LawHost host(inst, {0.6, 0.6, 0.6});
  // From the virgin state p_ref = (k1_0 + k2_0/(1+a)) u: 1e-4 m gives s = 0.11, 2e-3 m gives 2.2.
  const double u[] = {1e-4, 2e-3, 1e-4};
  for (std::size_t i = 0; i < 3; ++i) {
    host.u()[i] = u[i];
    host.v()[i] = 0.0;
  }
  CHECK(host.evaluate(1e-4) == TD_ERROR_NUMERICAL);
  CHECK(host.failed_index() == 1);
  CHECK(host.message().find("zener_preload") != std::string::npos);
  CHECK(host.message().find("point 1") != std::string::npos);
  MESSAGE("reported: " << host.message());
}

TEST_CASE("laws: zener_preload total form solves p = g(m p) p_ref from a cold start") {
  // Physical expectation: for x < 1 the total form p = g(m p) p_ref has exactly one root p* >= p_ref
  // for every p_ref > 0 (h(p) = p - g(m p) p_ref is convex for 0 < x < 1, h(p_ref) <= 0, h -> +inf),
  // so map() should find it from any guess. PreloadDependence::map (sdk/preload.hpp) runs a plain
  // Newton iteration that gives up (ok = false) as soon as h'(p) <= 0, i.e. at an iterate left of
  // the minimum of h: x = 0.5 with s = m p_ref/P0 = 6 from p_guess = 0 (p* = 36.97 P0), x = 0.9 with
  // s = 3 from any guess below ~2.1e4 P0 (p* = 5.9e4 P0). The seed x = 0.21 is not affected for
  // s < ~1e4. map() therefore falls back to Newton on q = log1p(P/P0), phi(q) = log(expm1(q)) -
  // x q - log(s), phi' >= 1 - x > 0, phi concave, which converges from any start. The root here is
  // found independently by bisection on h.
  for (const auto& item :
       {std::pair{0.5, 6.0}, std::pair{0.9, 3.0},
        std::pair{0.21, 50.0}}) {  // no structured binding: clang 14 cannot capture one in doctest's lambdas
    const auto& x = std::get<0>(item);
    const auto& s = std::get<1>(item);
    CAPTURE(x);
    CAPTURE(s);
    PreloadDependence pd;
    pd.x = x;
    pd.form = PreloadForm::total;
    pd.prepare();
    const double p_ref = s * kP0;
    const auto h = [&](double p) { return p - std::pow(1.0 + p / kP0, x) * p_ref; };
    double lo = p_ref, hi = 2.0 * p_ref;
    while (h(hi) <= 0.0) hi *= 2.0;
    for (int it = 0; it < 200; ++it) (h(0.5 * (lo + hi)) > 0.0 ? hi : lo) = 0.5 * (lo + hi);
    const auto r = pd.map(p_ref, 1.0, 0.0);
    CHECK(r.ok);
    CHECK(r.p == doctest::Approx(lo).epsilon(1e-12));
  }
}

TEST_CASE("laws: PreloadDependence::map is accurate for 0 < 1 - x < 1e-12") {
  // Numerical expectation: y - 1 = (1 + e s)^(1/e) - 1 to rounding for every x in the schema.
  // map() replaces it by expm1(s) when |e| = |1 - x| < 1e-12, which drops log y = s - e s^2/2 + ...
  // and errs by ~ e s / 2 relative: 2.3e-14 just above the series switch and 4.5e-11 at s = 10 for
  // e = 9e-13, while expm1(log1p(e s)/e) itself is accurate to ~3e-16 there (e = 2e-12 is).
  // Physically negligible, but map() now takes the expm1 shortcut only for e == 0.
  PreloadDependence pd;
  pd.x = 1.0 - 9e-13;
  pd.prepare();
  const double e = 1.0 - pd.x;
  for (const double s : {1.001 * series_switch(pd), 1.0, 10.0}) {
    CAPTURE(s);
    const double p_ref = s * kP0;
    const double s_law = p_ref * pd.inv_P0;
    const long double ym1 =
        std::expm1(std::log1p(static_cast<long double>(e) * s_law) / static_cast<long double>(e));
    const long double p_exact = ym1 * static_cast<long double>(kP0);
    CHECK(static_cast<double>(std::abs((pd.map(p_ref, 1.0, 0.0).p - p_exact) / p_exact)) <= 1e-14);
  }
}

TEST_CASE("laws: zener_preload batch evaluation equals point-by-point evaluation bit for bit") {
  // The SIMD batch path (4 points at a time) must reproduce the per-point update exactly, for
  // tension, small loads (series), large loads (general map) and every preload measure.
  const auto& law = registry().find("zener_preload");
  for (double measure : {0.0, 1.0, 2.0}) {
    for (double form : {0.0, 1.0}) {
      const std::vector<double> values{62e6, 9.6e6, 0.7e6, 64e3, 0.21, measure, 0.75, form};
      const auto inst = law.create(values);
      const std::size_t n = 103;
      std::vector<double> lengths(n), committed(3 * n), u(n), v(n, 0.0);
      for (std::size_t i = 0; i < n; ++i) {
        const double t = static_cast<double>(i);
        lengths[i] = 0.05 + 0.01 * static_cast<double>(i % 7);
        u[i] = 2e-3 * std::sin(0.37 * t) * std::exp(-0.02 * t);  // tension, small and large loads
        committed[3 * i] = 0.9 * u[i];
        committed[3 * i + 1] = 1e4 * std::cos(0.11 * t);
        committed[3 * i + 2] = 62e6 * committed[3 * i];
      }
      std::vector<double> trial(3 * n), force(n), dfdu(n), dfdv(n);
      td_batch b{static_cast<int64_t>(n),
                 3,
                 0,
                 committed.data(),
                 trial.data(),
                 u.data(),
                 v.data(),
                 lengths.data(),
                 2e-5,
                 force.data(),
                 dfdu.data(),
                 dfdv.data(),
                 -1};
      td_message m{};
      REQUIRE(inst->evaluate(b, m) == TD_OK);
      for (std::size_t i = 0; i < n; ++i) {
        std::vector<double> t1(3), f1(1), k1(1), d1(1);
        td_batch one{1,
                     3,
                     0,
                     committed.data() + 3 * i,
                     t1.data(),
                     u.data() + i,
                     v.data() + i,
                     lengths.data() + i,
                     2e-5,
                     f1.data(),
                     k1.data(),
                     d1.data(),
                     -1};
        REQUIRE(inst->evaluate(one, m) == TD_OK);
        CHECK(f1[0] == force[i]);
        CHECK(k1[0] == dfdu[i]);
        CHECK(d1[0] == dfdv[i]);
        for (int k = 0; k < 3; ++k)
          CHECK(t1[static_cast<std::size_t>(k)] == trial[3 * i + static_cast<std::size_t>(k)]);
      }
    }
  }
}

TEST_CASE("laws: PowerSeries (1 + z)^d equals std::pow to rounding below its switch") {
  // Numerical expectation: the 14-term binomial series of (1 + z)^d - 1 leaves a remainder below
  // z^15/(1 - z) < 3.3e-20 for z <= 0.05 and |d| <= 1, so 1 + series equals the exact power to
  // rounding: within 2 ulp of std::pow (itself within 1 ulp) and of a long double reference;
  // above the switch it is std::pow itself.
  for (const double d : {-1.0, -0.4, -1e-3, 0.21, 0.3, 0.5, 0.999, 1.0}) {
    CAPTURE(d);
    const trackdyn::sdk::PowerSeries h(d);
    double worst_ulp = 0.0;
    for (int k = 0; k <= 5000; ++k) {
      const double z = trackdyn::sdk::PowerSeries::limit * k / 5000.0;
      const double exact =
          static_cast<double>(std::pow(1.0L + static_cast<long double>(z), static_cast<long double>(d)));
      const double ulp = std::nextafter(exact, 2.0 * exact) - exact;
      worst_ulp =
          std::max({worst_ulp, std::abs(h(z) - exact) / ulp, std::abs(h(z) - std::pow(1.0 + z, d)) / ulp});
    }
    MESSAGE("PowerSeries d = " << d << ": worst " << worst_ulp << " ulp from pow on [0, 0.05]");
    CHECK(worst_ulp <= 2.0);
    CHECK(h(0.0) == 1.0);
    for (const double z : {0.0501, 0.3, 2.0, 100.0}) CHECK(h(z) == std::pow(1.0 + z, d));
  }
}

TEST_CASE("laws: PreloadDependence::map4 equals map() lane by lane") {
  // The SIMD map of the batch paths: every lane not flagged slow is map()'s value bit for bit,
  // and exactly the lanes that need map_general (large loads, the total form) are flagged.
  using trackdyn::sdk::simd::v4;
  for (const double x : {0.0, 0.21, -0.3}) {
    for (const PreloadMeasure measure : {PreloadMeasure::per_unit_length, PreloadMeasure::per_support,
                                         PreloadMeasure::per_reference_length}) {
      for (const PreloadForm form : {PreloadForm::incremental, PreloadForm::total}) {
        PreloadDependence pd;
        pd.x = x;
        pd.measure = measure;
        pd.form = form;
        pd.reference_length = 0.75;
        pd.prepare();
        for (int k = 0; k < 200; ++k) {
          const v4 p_ref{-1e3 + 40.0 * k, 1e-3 * k * k, 0.0, 6.4e4 * 0.001 * k};
          const v4 l{0.6, 0.3, 1.2, 0.05 + 0.01 * k};
          const auto r = pd.map4(p_ref, l);
          for (int q = 0; q < 4; ++q) {
            const auto m = pd.map(p_ref[q], l[q], 0.0);
            const bool general = x != 0.0 && p_ref[q] > 0.0 &&
                                 (form == PreloadForm::total ||
                                  !(pd.measure_factor(l[q]) * p_ref[q] * pd.inv_P0 <= pd.series_limit));
            CHECK((r.slow[q] != 0) == general);
            if (r.slow[q] != 0) continue;
            CHECK(r.p[q] == m.p);
            CHECK(r.dp_dref[q] == m.dp_dref);
          }
        }
      }
    }
  }
}
