// fractional_zener: the contract suite on both variants, both methods and with preload; the
// sum-of-exponentials (soe) kernel's error bound; steady harmonic runs against the closed forms
// K* = k + c (iw)^alpha (Kelvin) and k_s K_K / (k_s + K_K) (Zener); the Mittag-Leffler relaxation
// of the fractional Zener; the Grunwald-Letnikov (GL) reference against the soe method and a
// quadrature of the Caputo derivative in a transient. Closed forms are coded here, independently
// of the plugin (plugins/fractional_zener/README.md states the bounds checked).
//
// Units: u m (+ = compression), F N, K* N/m (e^{+i w t}), k N/m^2, c N s^alpha/m^2, t s.
#include <doctest/doctest.h>

#include <tuple>

#include "law_drivers.hpp"

#include <trackdyn/sdk/contract.hpp>

#include "foundation/law_host.hpp"
#include "plugin/registry.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstring>
#include <functional>
#include <numbers>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace {

using trackdyn::foundation::LawHost;
using trackdyn::plugin::Law;
using trackdyn::plugin::Registry;
using cplx = std::complex<double>;
constexpr double pi = std::numbers::pi;

const Registry& registry() {
  static const Registry r({TRACKDYN_BUILTIN_PLUGIN_DIR});
  return r;
}
const Law& law() { return registry().find("fractional_zener"); }

/// Index of `word` in the '|'-separated choices of parameter `param`.
double choice(const char* param, const std::string& word) {
  return trackdyn::testing::law_drivers::choice_index(law(), param, word);
}

/// Values in schema order: the given ones by name, defaults for the rest.
std::vector<double> values(std::vector<std::pair<std::string, double>> given) {
  std::vector<double> v;
  for (const td_param_spec& p : law().schema()) {
    const auto it =
        std::find_if(given.begin(), given.end(), [&](const auto& g) { return g.first == p.name; });
    if (it != given.end()) {
      v.push_back(it->second);
    } else {
      REQUIRE_MESSAGE(!p.required, "required parameter " << p.name << " not given");
      v.push_back(p.default_value);
    }
  }
  return v;
}

/// A law configuration of the tests: Kelvin or Zener, soe or grunwald, optional preload.
struct Config {
  double k = 40e6, c_at_100 = 20e6, alpha = 0.5, ks = 100e6;  // c (iw)^alpha has |.| = c_at_100 at w = 100
  bool zener = false, grunwald = false;
  double x = 0.0;
  std::string measure = "per_unit_length", form = "incremental";
  int memory = 4096;
  std::string modes = "16";
  double band_low = 0.1, band_high = 2000.0;  // Hz
  [[nodiscard]] double c() const { return c_at_100 * std::pow(0.01, alpha); }
  [[nodiscard]] std::vector<double> v() const {
    return values({{"k_0", k},
                   {"c_0", c()},
                   {"alpha", alpha},
                   {"variant", choice("variant", zener ? "zener" : "kelvin")},
                   {"k_series_0", ks},
                   {"method", choice("method", grunwald ? "grunwald" : "soe")},
                   {"modes", choice("modes", modes)},
                   {"band_low", band_low},
                   {"band_high", band_high},
                   {"memory_steps", static_cast<double>(memory)},
                   {"P0", 64e3},
                   {"x", x},
                   {"preload_measure", choice("preload_measure", measure)},
                   {"form", choice("form", form)}});
  }
  /// Closed form K*_ref per unit length: k + c (iw)^alpha, in series with k_s for the Zener.
  [[nodiscard]] cplx K_ref(double w) const {
    const cplx kk = k + c() * std::polar(std::pow(w, alpha), 0.5 * pi * alpha);
    return zener ? ks * kk / (ks + kk) : kk;
  }
};

void print_report(const trackdyn::sdk::ContractReport& r, const std::string& what) {
  for (const auto& n : r.notes)
    if (n.rfind("(e) f", 0) != 0) MESSAGE(what << ": " << n);  // the per-run (e) lines are many
  for (const auto& f : r.failures) MESSAGE(what << ": FAILURE " << f);
}

void step(LawHost& h, double dt) {
  const int32_t st = h.evaluate(dt);
  REQUIRE_MESSAGE(st == TD_OK, "law update failed: " << h.message());
  h.commit();
}

/// Ramp every point to u0[i] in 1 s, then hold through 60 sweeps of time steps doubling from
/// 1e-6 s to 4.2 s (8.4 s per sweep): the trapezoidal factor of every mode is < 1 in magnitude at
/// some step of a sweep, and the slowest soe mode (r = 2 pi band_low / 10 = 0.063 1/s) has decayed
/// by e^{-32} after the 500 s. Returns the static force per point.
std::vector<double> load_and_relax(LawHost& h, std::span<const double> u0) {
  h.reset();
  for (int n = 1; n <= 1000; ++n) {
    for (std::size_t i = 0; i < h.size(); ++i) {
      h.u()[i] = u0[i] * n / 1000.0;
      h.v()[i] = u0[i];
    }
    step(h, 1e-3);
  }
  for (int sweep = 0; sweep < 60; ++sweep)
    for (double dt = 1e-6; dt < 5.0; dt *= 2.0) {
      for (std::size_t i = 0; i < h.size(); ++i) {
        h.u()[i] = u0[i];
        h.v()[i] = 0.0;
      }
      step(h, dt);
    }
  return {h.force().begin(), h.force().end()};
}

/// u = u0 + a sin(w t), N steps per period, `cycles` periods; K* from the last period.
std::vector<cplx> harmonic(LawHost& h, std::span<const double> u0, double amp, double f, int N, int cycles) {
  return trackdyn::testing::law_drivers::harmonic_cycles(h, u0, amp, f, N, cycles);
}

/// One point driven by u(t_n), n = 1..steps, from the virgin state: F(t_n).
std::vector<double> drive(const Config& cfg, double dt, long steps, const std::function<double(double)>& u) {
  auto inst = law().create(cfg.v());
  LawHost h(inst, {1.0});
  std::vector<double> F;
  F.reserve(static_cast<std::size_t>(steps));
  for (long n = 1; n <= steps; ++n) {
    h.u()[0] = u(static_cast<double>(n) * dt);
    h.v()[0] = 0.0;
    step(h, dt);
    F.push_back(h.force()[0]);
  }
  return F;
}

// ------------------------------------------------------------------ independent closed forms
/// Gauss-Legendre, 16 points per piece, on [a, b] in `pieces` equal pieces.
double gauss16(const std::function<double(double)>& f, double a, double b, int pieces) {
  static constexpr double x[8] = {0.0950125098376374, 0.2816035507792589, 0.4580167776572274,
                                  0.6178762444026438, 0.7554044083550030, 0.8656312023878318,
                                  0.9445750230732326, 0.9894009349916499};
  static constexpr double w[8] = {0.1894506104550685, 0.1826034150449236, 0.1691565193950025,
                                  0.1495959888165767, 0.1246289712555339, 0.0951585116824928,
                                  0.0622535239386479, 0.0271524594117541};
  const double h = (b - a) / pieces;
  double s = 0.0;
  for (int p = 0; p < pieces; ++p) {
    const double m = a + (p + 0.5) * h;
    for (int i = 0; i < 8; ++i) s += 0.5 * h * w[i] * (f(m - 0.5 * h * x[i]) + f(m + 0.5 * h * x[i]));
  }
  return s;
}

/// Mittag-Leffler E_alpha(-x), x >= 0, 0 < alpha < 1. x <= 1: the power series
/// sum (-x)^k / Gamma(alpha k + 1) in long double. x > 1: the spectral representation
/// E_alpha(-t^alpha) = int_0^inf e^{-r t} K(r) dr, K(r) = sin(alpha pi)/pi r^(alpha-1) /
/// (r^(2 alpha) + 2 r^alpha cos(alpha pi) + 1) (Gorenflo & Mainardi 1997), by the trapezoidal rule
/// in y = log(r t) on [-40/alpha, 4] (step 0.01, exponentially convergent for this smooth
/// integrand) plus the small-r tail in closed form. Checked below against e^{x^2} erfc(x)
/// (alpha = 1/2) and the asymptotic series.
double mittag_leffler(double alpha, double x) {
  if (x <= 1.0) {
    long double s = 0.0L;
    for (int k = 0; k < 400; ++k) {
      const long double term = std::pow(static_cast<long double>(x), static_cast<long double>(k)) /
                               std::tgamma(static_cast<long double>(alpha * k + 1.0));
      s += k % 2 ? -term : term;
      if (k > 5 && term < 1e-22L) break;
    }
    return static_cast<double>(s);
  }
  const double T = std::pow(x, 1.0 / alpha), sa = std::sin(alpha * pi), ca = std::cos(alpha * pi);
  const double Y = 40.0 / alpha, h = 0.01;
  double s = 0.0;
  for (double y = -Y; y <= 4.0; y += h) {
    const double r = std::exp(y) / T, ra = std::pow(r, alpha);
    s += std::exp(-std::exp(y)) * sa / pi * ra / (ra * ra + 2.0 * ra * ca + 1.0) * h;
  }
  const double rY = std::exp(-Y) / T;
  return s + sa / pi * (std::pow(rY, alpha) / alpha - ca * std::pow(rY, 2.0 * alpha) / alpha);
}

/// The test input: a C^1 ramp 0 -> u0 over [0, t_r], then hold. u' = u0/t_r (1 - cos(2 pi t/t_r)).
struct SmoothRamp {
  double u0, tr;
  [[nodiscard]] double u(double t) const {
    return t >= tr ? u0 : u0 * (t / tr - std::sin(2.0 * pi * t / tr) / (2.0 * pi));
  }
  [[nodiscard]] double rate(double s) const {
    return s <= 0.0 || s >= tr ? 0.0 : u0 / tr * (1.0 - std::cos(2.0 * pi * s / tr));
  }
};

}  // namespace

// =================================================================== contract suite
TEST_CASE("fractional_zener: contract suite, Kelvin and Zener, soe and grunwald, with and without preload") {
  // soe: the full suite including (e) steady harmonic runs vs the law's own K*. grunwald: (a)-(d)
  // (its K* is the exact (iw)^alpha, which the first-order GL update meets only to ~alpha w dt/2,
  // and the relaxation sweeps of (e) change the time step, which GL refuses); memory_steps = 512
  // covers the whole contract history (~300 steps), i.e. full memory.
  struct Case {
    std::string what;
    Config cfg;
    bool harmonic;
  };
  std::vector<Case> cases;
  {
    Config c;  // Kelvin, alpha 0.5, no preload
    cases.push_back({"kelvin soe", c, true});
  }
  {
    Config c;  // Zener with the seed preload dependence (per unit length, incremental)
    c.zener = true;
    c.alpha = 0.3;
    c.x = 0.21;
    cases.push_back({"zener soe preload incremental", c, true});
  }
  {
    Config c;  // Kelvin, alpha 0.8, total form, P per support
    c.alpha = 0.8;
    c.x = 0.21;
    c.measure = "per_support";
    c.form = "total";
    c.modes = "12";
    cases.push_back({"kelvin soe preload total per_support", c, true});
  }
  for (const bool zener : {false, true}) {
    Config c;
    c.zener = zener;
    c.grunwald = true;
    c.x = 0.21;
    c.memory = 512;
    cases.push_back({zener ? "zener grunwald preload" : "kelvin grunwald preload", c, false});
  }
  for (const auto& item : cases) {  // no structured binding: clang 14 cannot capture one in doctest's lambdas
    const auto& what = item.what;
    const auto& cfg = item.cfg;
    const auto& harmonic = item.harmonic;
    CAPTURE(what);
    trackdyn::sdk::ContractOptions opt;
    opt.harmonic = harmonic;
    opt.harmonic_lengths = {0.6};
    const auto r = trackdyn::sdk::check_law(law().raw(), cfg.v(), opt);
    print_report(r, "fractional_zener " + what);
    CHECK(r.ok());
  }
}

// =================================================================== the soe kernel
TEST_CASE("fractional_zener: soe kernel error bound over the band, passivity outside it") {
  // README, "Error bound": the fitted kernel a_0 + sum_j a_j iw/(iw + r_j) matches (iw)^alpha on
  // [band_low, band_high] within a relative error that depends on modes and the band's decades.
  // Checked here on 200 log-uniform frequencies per decade (the law fits on 30 and checks itself
  // on 100 per decade) for alpha = 0.01, 0.03, ..., 0.99, through complex_stiffness with k = 0,
  // c = 1, l = 1, no preload. Outside the band the kernel is not (iw)^alpha, but every residue is
  // >= 0, so every mode is a Maxwell branch with positive parameters: Re K* >= 0 and Im K* >= 0
  // (passive) at every frequency, checked on 1e-6..1e9 rad/s.
  struct Bound {
    double f_lo, f_hi;
    std::string modes;
    double bound;
  };
  const Bound bounds[] = {{0.1, 2000.0, "12", 3e-3}, {0.1, 2000.0, "16", 2e-4}, {0.1, 2000.0, "20", 2e-5},
                          {0.1, 2000.0, "24", 2e-6}, {0.1, 2000.0, "32", 2e-6}, {1.0, 1000.0, "16", 2e-5},
                          {0.01, 1e4, "24", 3e-5}};
  for (const auto& b : bounds) {
    double worst = 0.0, worst_alpha = 0.0;
    for (int ia = 1; ia <= 99; ia += 2) {
      const double alpha = ia / 100.0;
      auto inst = law().create(values({{"k_0", 0.0},
                                       {"c_0", 1.0},
                                       {"alpha", alpha},
                                       {"modes", choice("modes", b.modes)},
                                       {"band_low", b.f_lo},
                                       {"band_high", b.f_hi}}));
      const double decades = std::log10(b.f_hi / b.f_lo);
      const int n = static_cast<int>(std::ceil(200.0 * decades));
      for (int i = 0; i <= n; ++i) {
        const double w = 2.0 * pi * b.f_lo * std::pow(b.f_hi / b.f_lo, static_cast<double>(i) / n);
        const cplx K = *inst->complex_stiffness(w, 0.0, 1.0);
        const cplx exact = std::polar(std::pow(w, alpha), 0.5 * pi * alpha);
        const double e = std::abs(K - exact) / std::abs(exact);
        if (e > worst) {
          worst = e;
          worst_alpha = alpha;
        }
      }
      bool passive = true;
      for (int i = 0; i <= 1500; ++i) {
        const double w = std::pow(10.0, -6.0 + 15.0 * i / 1500.0);
        const cplx K = *inst->complex_stiffness(w, 0.0, 1.0);
        passive = passive && K.real() >= 0.0 && K.imag() >= 0.0;
      }
      CHECK_MESSAGE(passive, "alpha " << alpha << ", modes " << b.modes);
    }
    MESSAGE("soe kernel, " << b.modes << " modes on " << b.f_lo << ".." << b.f_hi
                           << " Hz: worst relative error " << worst << " (alpha " << worst_alpha
                           << "), stated bound " << b.bound);
    CHECK(worst <= b.bound);
  }
  // A band the modes cannot cover to 2 % is refused, with the way out in the message.
  try {
    (void)law().create(values({{"k_0", 0.0},
                               {"c_0", 1.0},
                               {"alpha", 0.5},
                               {"modes", choice("modes", "8")},
                               {"band_low", 0.01},
                               {"band_high", 1e4}}));
    FAIL("8 modes over 6 decades should be refused");
  } catch (const trackdyn::plugin::PluginError& e) {
    MESSAGE("refused: " << std::string(e.what()));
    CHECK(std::string(e.what()).find("more modes or a narrower band") != std::string::npos);
  }
}

TEST_CASE("fractional_zener: state doubles per support, and parameters it refuses") {
  // Memory per support: soe keeps modes + 2 doubles whatever the run length; grunwald keeps
  // memory_steps + 2 (full memory needs memory_steps >= the number of steps of the run).
  for (const auto& [modes, n] : {std::pair{"8", 8}, std::pair{"16", 16}, std::pair{"32", 32}}) {
    Config c;
    c.modes = modes;
    if (n == 8) c.band_low = 1.0, c.band_high = 100.0;  // 8 modes cover 2 decades (README)
    CHECK(law().create(c.v())->state_size() == n + 2);
  }
  Config g;
  g.grunwald = true;
  g.memory = 1000;
  CHECK(law().create(g.v())->state_size() == 1002);
  const auto refused = [](std::vector<std::pair<std::string, double>> given, const std::string& fragment) {
    try {
      (void)law().create(values(std::move(given)));
      FAIL("accepted: expected '" << fragment << "'");
    } catch (const trackdyn::plugin::PluginError& e) {
      CHECK_MESSAGE(std::string(e.what()).find(fragment) != std::string::npos, std::string(e.what()));
    }
  };
  refused({{"k_0", 1e6}, {"c_0", 1e6}, {"alpha", 0.5}, {"variant", choice("variant", "zener")}},
          "k_series_0 > 0");
  refused({{"k_0", 1e6}, {"c_0", 1e6}, {"alpha", 0.5}, {"memory_steps", 100.5}}, "integer");
  refused({{"k_0", 1e6}, {"c_0", 1e6}, {"alpha", 0.5}, {"band_low", 10.0}, {"band_high", 50.0}},
          "10 band_low");
}

// =================================================================== steady harmonic
TEST_CASE("fractional_zener: steady harmonic K* vs k + c (iw)^alpha and the fractional Zener, <= 0.5 %") {
  // Physical expectation: about a relaxed static state, a small harmonic deflection sees
  // K* = l G(P) K*_ref(w), K*_ref = k + c (iw)^alpha (Kelvin) or k_s K_K/(k_s + K_K) (Zener), G = 1
  // without preload and g(P) = (1 + P/P0)^x with it (incremental form, P = F0/l). Required within
  // 0.5 % of the closed form at 1, 10, 100 and 1000 Hz (inside the default band 0.1..2000 Hz),
  // 200 steps per period. The error budget: the soe kernel (<= 2e-4 of the fractional part, test
  // above) and the trapezoidal rule, whose discrete response is exactly the soe model's K* at the
  // warped frequency W = (2/h) tan(w h/2) (W/w - 1 = 8e-5). That sharper statement is checked too,
  // against the law's own complex_stiffness at W: 2e-6 for the linear law (what is left of the
  // start-up transient after 60 periods: a fractional law forgets algebraically, not
  // exponentially, hence a fresh relaxed state per frequency), 1e-4 with preload (amplitude
  // effects of the 1 um amplitude; 1e-3 at u0 = 0, where dg/dP has its kink).
  const std::vector<double> u0{0.0, 1e-3};
  const std::vector<double> lengths{0.6, 0.6};
  const double amp = 1e-6;
  const int N = 200;
  double worst = 0.0;
  for (const bool zener : {false, true}) {
    for (const double alpha : {0.2, 0.5, 0.9}) {
      for (const double x : {0.0, 0.21}) {
        Config cfg;
        cfg.zener = zener;
        cfg.alpha = alpha;
        cfg.x = x;
        auto inst = law().create(cfg.v());
        LawHost host(inst, lengths);
        for (const double f : {1.0, 10.0, 100.0, 1000.0}) {
          const std::vector<double> F0 = load_and_relax(host, u0);  // fresh per frequency
          const double w = 2.0 * pi * f, dt = 1.0 / (f * N);
          const double W = 2.0 / dt * std::tan(0.5 * w * dt);
          const std::vector<cplx> K = harmonic(host, u0, amp, f, N, 60);
          for (std::size_t i = 0; i < K.size(); ++i) {
            const double l = lengths[i], P = F0[i] / l;
            const double G = std::pow(1.0 + std::max(P, 0.0) / 64e3, x);
            const cplx closed = l * G * cfg.K_ref(w);
            const cplx discrete = *inst->complex_stiffness(W, F0[i], l);
            const double err = std::abs(K[i] - closed) / std::abs(closed);
            const double err_d = std::abs(K[i] - discrete) / std::abs(discrete);
            worst = std::max(worst, err);
            MESSAGE(std::string(zener ? "zener" : "kelvin")
                    << " alpha " << alpha << " x " << x << " f " << f << " Hz u0 " << u0[i] << ": K* " << K[i]
                    << ", vs closed form " << err << ", vs discrete " << err_d);
            CHECK(err <= 5e-3);
            CHECK(err_d <= (x == 0.0 ? 2e-6 : u0[i] > 0.0 ? 1e-4 : 1e-3));
            CHECK(K[i].imag() > 0.0);
          }
        }
      }
    }
  }
  MESSAGE("steady harmonic: worst |K*_meas - K*_closed| / |K*_closed| = " << worst);
}

// =================================================================== Mittag-Leffler
TEST_CASE("fractional_zener: the Mittag-Leffler evaluation of the test") {
  // E_{1/2}(-x) = e^{x^2} erfc(x) (closed form); for other alpha, the asymptotic series
  // E_alpha(-x) ~ sum_{k=1}^{3} (-1)^{k+1} x^{-k} / Gamma(1 - alpha k) (error ~ x^-4) at large x,
  // and series vs integral where both are used (x = 1 +- 0).
  for (const double x : {0.1, 0.5, 0.999, 1.001, 1.5, 3.0, 10.0})
    CHECK(mittag_leffler(0.5, x) == doctest::Approx(std::exp(x * x) * std::erfc(x)).epsilon(1e-12));
  for (const double alpha : {0.3, 0.8}) {
    for (const double x : {100.0, 300.0}) {
      double asym = 0.0;
      for (int k = 1; k <= 3; ++k)
        asym += (k % 2 ? 1.0 : -1.0) * std::pow(x, -k) / std::tgamma(1.0 - alpha * k);
      CHECK(mittag_leffler(alpha, x) == doctest::Approx(asym).epsilon(1e-6));
    }
    CHECK(mittag_leffler(alpha, 1.0) ==
          doctest::Approx(mittag_leffler(alpha, std::nextafter(1.0, 2.0))).epsilon(1e-12));
  }
}

TEST_CASE("fractional_zener: fractional Zener relaxation follows the Mittag-Leffler function, <= 0.5 %") {
  // Physical expectation: under a step strain u0 the fractional Zener (k_s in series with
  // k + c D^alpha) relaxes as R(t) = F/u0 = E_0 + (k_s - E_0) E_alpha(-(t/tau)^alpha),
  // E_0 = k k_s/(k + k_s), tau^alpha = c/(k + k_s). The test strain is a C^1 ramp over t_r = 0.4 ms
  // (20 steps of 20 us), so the exact force is F(t) = int_0^t_r R(t - s) u'(s) ds (Gauss-Legendre,
  // R from mittag_leffler above). tau = 10 ms; compared at 61 log-spaced times 2 ms..1 s
  // (t/tau = 0.2..100, inside the default band's 1/(2 pi 2000 Hz)..1/(2 pi 0.1 Hz)). Required
  // <= 0.5 %; the soe kernel error (2e-4) bounds it well below: checked to 3e-4.
  const double k = 20e6, ks = 80e6, tau = 0.01, dt = 2e-5, tr = 4e-4, T = 1.0;
  const SmoothRamp ramp{1e-3, tr};
  for (const double alpha : {0.3, 0.5, 0.8}) {
    Config cfg;
    cfg.zener = true;
    cfg.k = k;
    cfg.ks = ks;
    cfg.alpha = alpha;
    cfg.c_at_100 = (k + ks) * std::pow(tau, alpha) / std::pow(0.01, alpha);  // c = (k + k_s) tau^alpha
    REQUIRE(cfg.c() == doctest::Approx((k + ks) * std::pow(tau, alpha)).epsilon(1e-12));
    const double E0 = k * ks / (k + ks);
    const auto R = [&](double t) { return E0 + (ks - E0) * mittag_leffler(alpha, std::pow(t / tau, alpha)); };
    const auto exact = [&](double t) {
      return gauss16([&](double s) { return R(t - s) * ramp.rate(s); }, 0.0, tr, 2);
    };
    const long steps = std::lround(T / dt);
    const std::vector<double> F = drive(cfg, dt, steps, [&](double t) { return ramp.u(t); });
    double worst = 0.0, t_worst = 0.0;
    for (int i = 0; i <= 60; ++i) {
      const long n = std::lround(2e-3 * std::pow(T / 2e-3, i / 60.0) / dt);  // t = n dt
      const double t = static_cast<double>(n) * dt;
      const double ex = exact(t);
      const double e = std::abs(F[static_cast<std::size_t>(n - 1)] - ex) / ex;
      if (e > worst) {
        worst = e;
        t_worst = t;
      }
    }
    MESSAGE("Mittag-Leffler relaxation, alpha "
            << alpha << ": worst relative error " << worst << " at t = " << t_worst << " s (R from "
            << exact(2e-3) / 1e-3 << " to " << exact(T) / 1e-3 << " N/m^2)");
    CHECK(worst <= 5e-3);
    CHECK(worst <= 3e-4);
  }
}

// =================================================================== GL reference vs soe
TEST_CASE("fractional_zener: Grunwald-Letnikov reference vs soe in a transient") {
  // Physical expectation: both methods approximate the same Caputo derivative. Input: the C^1
  // ramp to 1 mm over t_r = 50 ms, then hold, 1 s at dt = 0.4 ms (2500 steps; memory_steps =
  // the run length, i.e. full memory). Kelvin: the exact force is k u + c D^alpha u with
  // D^alpha u(t) = 1/Gamma(1-alpha) int_0^t (t-s)^-alpha u'(s) ds, computed by Gauss-Legendre after
  // sigma = (t-s)^(1-alpha) (removes the singularity). Expected: GL is first order (error ~ alpha
  // dt/2 |d/dt D^alpha u|, halving with dt), its Richardson extrapolation 2 GL(dt/2) - GL(dt) is
  // second order; soe is within its kernel error. Zener: no closed form for this input, so soe vs
  // the extrapolated GL. Errors relative to the peak force; bounds ~3x the measured values.
  const double dt = 4e-4, T = 1.0, tr = 0.05;
  const long steps = std::lround(T / dt);
  const SmoothRamp ramp{1e-3, tr};
  const auto u = [&](double t) { return ramp.u(t); };
  for (const bool zener : {false, true}) {
    for (const double alpha : {0.3, 0.5, 0.8}) {
      if (zener && alpha == 0.5) continue;
      Config cfg;
      cfg.zener = zener;
      cfg.alpha = alpha;
      const std::vector<double> soe = drive(cfg, dt, steps, u);
      cfg.grunwald = true;
      cfg.memory = static_cast<int>(steps);
      const std::vector<double> gl = drive(cfg, dt, steps, u);
      cfg.memory = static_cast<int>(2 * steps);
      const std::vector<double> gl2 = drive(cfg, 0.5 * dt, 2 * steps, u);
      double Fmax = 0.0;
      for (const double F : soe) Fmax = std::max(Fmax, std::abs(F));
      double e_soe = 0.0, e_gl = 0.0, e_gl2 = 0.0, e_rich = 0.0, soe_gl = 0.0, soe_rich = 0.0;
      for (long n = 1; n <= steps; ++n) {
        const auto i = static_cast<std::size_t>(n - 1);
        const double rich = 2.0 * gl2[2 * i + 1] - gl[i];
        soe_gl = std::max(soe_gl, std::abs(soe[i] - gl[i]) / Fmax);
        soe_rich = std::max(soe_rich, std::abs(soe[i] - rich) / Fmax);
        if (zener || n % 5 != 0) continue;  // the quadrature reference every 5th step (2 ms)
        const double t = static_cast<double>(n) * dt;
        const auto integrand = [&](double sigma) {
          return ramp.rate(t - std::pow(sigma, 1.0 / (1.0 - alpha)));
        };
        const double top = std::pow(t, 1.0 - alpha), cut = t > tr ? std::pow(t - tr, 1.0 - alpha) : 0.0;
        const double Dau = gauss16(integrand, cut, top, 40) / ((1.0 - alpha) * std::tgamma(1.0 - alpha));
        const double exact = cfg.k * ramp.u(t) + cfg.c() * Dau;
        e_soe = std::max(e_soe, std::abs(soe[i] - exact) / Fmax);
        e_gl = std::max(e_gl, std::abs(gl[i] - exact) / Fmax);
        e_gl2 = std::max(e_gl2, std::abs(gl2[2 * i + 1] - exact) / Fmax);
        e_rich = std::max(e_rich, std::abs(rich - exact) / Fmax);
      }
      if (zener)
        MESSAGE("zener alpha " << alpha << ": |soe - GL(dt)| / F_max " << soe_gl
                               << ", |soe - Richardson GL| / F_max " << soe_rich);
      else
        MESSAGE("kelvin alpha " << alpha << ": max |error| / F_max vs the quadrature: soe " << e_soe
                                << ", GL(dt) " << e_gl << ", GL(dt/2) " << e_gl2 << ", Richardson " << e_rich
                                << "; |soe - GL(dt)| " << soe_gl << ", |soe - Richardson| " << soe_rich);
      if (!zener) {
        CHECK(e_soe <= 5e-5);
        CHECK(e_gl <= 5e-3);
        CHECK(e_gl2 / e_gl == doctest::Approx(0.5).epsilon(0.1));  // first order
        CHECK(e_rich <= 2e-5);
      }
      CHECK(soe_gl <= 5e-3);
      CHECK(soe_rich <= 5e-5);
    }
  }
}

TEST_CASE("fractional_zener: grunwald refuses a change of time step") {
  // The GL sum assumes a uniform grid; a changed dt is reported (TD_ERROR_UNSUPPORTED, message).
  Config cfg;
  cfg.grunwald = true;
  cfg.memory = 64;
  auto inst = law().create(cfg.v());
  LawHost h(inst, {1.0});
  h.u()[0] = 1e-4;
  step(h, 1e-3);
  h.u()[0] = 2e-4;
  CHECK(h.evaluate(2e-3) != TD_OK);
  CHECK(h.message().find("time step changed") != std::string::npos);
  MESSAGE("reported: " << h.message());
}

// =================================================================== batch path
TEST_CASE("fractional_zener: batch evaluation equals point-by-point evaluation bit for bit") {
  // The batch path (modes as 4-wide vectors, the preload map's series four points at a time) must
  // equal single-point batches exactly: tension, small and large loads, every measure and form,
  // both variants, several mode counts.
  for (const bool zener : {false, true}) {
    for (const std::string modes : {"8", "12", "16", "32"}) {
      for (const std::string measure : {"per_unit_length", "per_support", "per_reference_length"}) {
        for (const std::string form : {"incremental", "total"}) {
          Config cfg;
          cfg.zener = zener;
          cfg.modes = modes;
          if (modes == "8") cfg.band_low = 1.0, cfg.band_high = 100.0;
          cfg.x = 0.21;
          cfg.measure = measure;
          cfg.form = form;
          const auto inst = law().create(cfg.v());
          const auto s = static_cast<std::size_t>(inst->state_size());
          const std::size_t n = 103;
          std::vector<double> lengths(n), committed(s * n), u(n), v(n, 0.0);
          for (std::size_t i = 0; i < n; ++i) {
            const double t = static_cast<double>(i);
            lengths[i] = 0.05 + 0.01 * static_cast<double>(i % 7);
            u[i] = 3e-3 * std::sin(0.37 * t) * std::exp(-0.02 * t);  // tension, small and large loads
            committed[s * i] = 0.9 * u[i];
            committed[s * i + 1] = 40e6 * committed[s * i];
            for (std::size_t j = 2; j < s; ++j)
              committed[s * i + j] = 1e-4 * std::cos(0.11 * t + 0.7 * static_cast<double>(j));
          }
          std::vector<double> trial(s * n), force(n), dfdu(n), dfdv(n);
          td_batch b{static_cast<int64_t>(n),
                     static_cast<int32_t>(s),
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
          bool same = true;
          for (std::size_t i = 0; i < n; ++i) {
            std::vector<double> t1(s), f1(1), k1(1), d1(1);
            td_batch one{1,
                         static_cast<int32_t>(s),
                         0,
                         committed.data() + s * i,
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
            same = same && f1[0] == force[i] && k1[0] == dfdu[i] && d1[0] == dfdv[i] &&
                   std::equal(t1.begin(), t1.end(), trial.begin() + static_cast<std::ptrdiff_t>(s * i));
          }
          CHECK_MESSAGE(same, std::string(zener ? "zener" : "kelvin")
                                  << " modes " << modes << " " << measure << " " << form);
        }
      }
    }
  }
}
