// Time–temperature superposition as a host mechanism (temperature/shift.hpp, LawHost): the shift
// factors' closed forms, and a law run at temperature T on the lab bench against the closed form
// K*(w; T) = b_T K*_ref(a_T w) of a Zener law.
#include <doctest/doctest.h>

#include "fit/law_fit.hpp"
#include "lab/harmonic_test.hpp"
#include "plugin/registry.hpp"
#include "support/setups.hpp"
#include "temperature/shift.hpp"

#include <cmath>
#include <complex>
#include <stdexcept>
#include <vector>

using namespace trackdyn;

namespace {

std::shared_ptr<plugin::LawInstance> zener() {
  const auto& law = testing::builtin_registry().find("zener_preload");
  std::vector<double> v;
  for (const auto& p : law.schema()) v.push_back(p.default_value);
  v[0] = 62e6;   // k1_0
  v[1] = 9.6e6;  // k2_0
  v[2] = 0.7e6;  // c2_0 (tau = 73 ms: a corner near 2 Hz)
  return law.create(v);
}

}  // namespace

TEST_CASE("temperature: WLF and Arrhenius shift factors follow their closed forms") {
  temperature::Shift s;
  s.horizontal = temperature::Horizontal::wlf;
  s.reference = 20.0;
  s.c1 = 8.86;
  s.c2 = 101.6;
  CHECK(s.log10_a(20.0) == 0.0);
  // log10 a_T = -C1 (T - T_ref)/(C2 + T - T_ref): at 0 C, 8.86 * 20 / 81.6.
  CHECK(s.log10_a(0.0) == doctest::Approx(8.86 * 20.0 / 81.6).epsilon(1e-14));
  CHECK(s.a(40.0) < 1.0);  // warmer: faster
  CHECK_THROWS_AS((void)s.log10_a(20.0 - 101.6), std::domain_error);
  s.horizontal = temperature::Horizontal::arrhenius;
  s.activation_energy = 120e3;
  const double expect = 120e3 / (8.314462618 * std::log(10.0)) * (1.0 / 273.15 - 1.0 / 293.15);
  CHECK(s.log10_a(0.0) == doctest::Approx(expect).epsilon(1e-14));
  s.vertical = temperature::Vertical::density;
  CHECK(s.b(0.0) == doctest::Approx(273.15 / 293.15).epsilon(1e-15));
  s.vertical = temperature::Vertical::fitted;
  s.beta = -0.01;
  CHECK(s.b(30.0) == doctest::Approx(std::exp(-0.1)).epsilon(1e-15));
}

TEST_CASE("temperature: a law on the bench at T is the law at the reduced frequency, scaled by b_T") {
  // Expectation: with the host's shift the Zener at 1 Hz and -10 C behaves as the Zener at a_T Hz,
  // K(1 Hz; T) = b_T K*_ref(2 pi a_T), to the bench's accuracy (0.5 %), and the analytic model of
  // the fits (fit::analytic_point with the shift) gives the same.
  const auto law = zener();
  temperature::Shift s;
  s.horizontal = temperature::Horizontal::wlf;
  s.vertical = temperature::Vertical::fitted;
  s.reference = 20.0;
  s.c1 = 6.0;
  s.c2 = 120.0;
  s.beta = -0.004;
  for (double T : {-10.0, 20.0, 45.0}) {
    lab::HarmonicTest t;
    t.sample_length = 0.75;
    t.frequency = 1.0;
    t.amplitude = 2e-5;
    t.control = lab::Control::displacement;
    t.temperature = T;
    t.shift = s;
    t.steady_tolerance = 1e-7;
    const auto r = lab::run_harmonic_test(*law, t);
    const double aT = s.a(T), bT = s.b(T);
    const std::complex<double> expect = bT * *law->complex_stiffness(2 * M_PI * aT, 0.0, 0.75);
    const std::complex<double> got{r.k_storage, r.k_loss};
    MESSAGE("T = " << T << " C: a_T = " << aT << ", |K| rel. error "
                   << std::abs(got - expect) / std::abs(expect));
    CHECK(std::abs(got - expect) / std::abs(expect) < 5e-3);
    lab::MeasuredPoint p;
    p.frequency = 1.0;
    p.temperature = T;
    const auto m = fit::analytic_point(*law, p, 0.75, s);
    CHECK(m.k_eq * 0.75 == doctest::Approx(expect.real()).epsilon(1e-12));
    CHECK(m.c_eq * 0.75 * 2 * M_PI == doctest::Approx(expect.imag()).epsilon(1e-12));
  }
}
