// Newmark on an undamped SDOF oscillator m x'' + k x = 0 through the coefficients the engines
// run (integrator::ImplicitCoefficients): average acceleration keeps the amplitude exactly and stretches the
// period by the theoretical factor (Omega/2)/atan(Omega/2); the error converges with order 2 in dt.
#include "integrator/schemes.hpp"
#include "support/closed_forms.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

using namespace trackdyn;

namespace {
struct Sdof {
  std::vector<double> t, x;
};
// x(0) = 1, v(0) = 0, a(0) = -omega^2; n steps of size h.
Sdof integrate(double omega, double h, std::size_t n, double beta = 0.25, double gamma = 0.5) {
  integrator::SchemeChoice scheme;  // Newmark (beta, gamma)
  scheme.beta = beta;
  scheme.gamma = gamma;
  const auto c = integrator::implicit_coefficients(scheme, h);
  const double m = 1.0, k = omega * omega;
  double u = 1.0, v = 0.0, a = -k;
  Sdof out;
  out.t.push_back(0.0);
  out.x.push_back(1.0);
  for (std::size_t i = 1; i <= n; ++i) {
    const double hm = c.m_u * u + c.m_v * v + c.m_a * a;
    const double un = (m * hm) / (k + c.mass * m);  // K_hat u = r_hat
    const double an = c.acceleration(un, u, v, a);
    v = c.trial_velocity(un, u, v, a);
    a = an;
    u = un;
    out.t.push_back(static_cast<double>(i) * h);
    out.x.push_back(u);
  }
  return out;
}
}  // namespace

TEST_CASE("integrator: Newmark average acceleration period elongation and amplitude (SDOF)") {
  const double omega = 2.0 * M_PI;  // T = 1 s
  for (double h : {0.01, 0.05, 0.1}) {
    const std::size_t n = static_cast<std::size_t>(std::llround(100.0 / h));
    const Sdof s = integrate(omega, h, n);
    // Period from the first and last downward zero crossings (linear interpolation).
    std::vector<double> crossings;
    double amax = 0.0;
    for (std::size_t i = 1; i < s.x.size(); ++i) {
      amax = std::max(amax, std::abs(s.x[i]));
      if (s.x[i - 1] > 0.0 && s.x[i] <= 0.0)
        crossings.push_back(s.t[i - 1] + h * s.x[i - 1] / (s.x[i - 1] - s.x[i]));
    }
    REQUIRE(crossings.size() > 10);
    const double period = (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
    const double theory = reference::newmark_period_ratio(omega, h, 0.25, 0.5);
    const double Omega = omega * h;
    CHECK(theory == doctest::Approx((Omega / 2) / std::atan(Omega / 2)).epsilon(1e-12));
    CHECK(period == doctest::Approx(theory).epsilon(1e-4));
    // No numerical damping: the amplitude never exceeds 1 and does not decay.
    CHECK(amax <= 1.0 + 1e-12);
    double last_peak = 0.0;
    for (std::size_t i = s.x.size() - static_cast<std::size_t>(2.0 / h); i < s.x.size(); ++i)
      last_peak = std::max(last_peak, std::abs(s.x[i]));
    CHECK(last_peak > 1.0 - 0.5 * Omega * Omega);  // sampling of the crest only
  }
  // gamma > 1/2 damps: the amplitude decays as the spectral radius predicts.
  const double h = 0.05;
  const Sdof d = integrate(omega, h, 400, 0.3025, 0.6);
  const double rho = reference::newmark_spectral_radius(omega, h, 0.3025, 0.6);
  CHECK(rho < 1.0);
  double peak = 0.0;
  for (std::size_t i = d.x.size() - 40; i < d.x.size(); ++i) peak = std::max(peak, std::abs(d.x[i]));
  CHECK(peak == doctest::Approx(std::pow(rho, 400.0)).epsilon(0.05));
}

TEST_CASE("integrator: Newmark average acceleration converges with order 2 in dt") {
  const double omega = 2.0 * M_PI;
  std::vector<double> errors;
  // Error at t = 1.1 s (not at a whole or half period, where the O(h^2) phase error would only
  // show as an O(h^4) amplitude difference).
  for (double h : {0.02, 0.01, 0.005, 0.0025}) {
    const std::size_t n = static_cast<std::size_t>(std::llround(1.1 / h));
    const Sdof s = integrate(omega, h, n);
    errors.push_back(std::abs(s.x.back() - std::cos(omega * 1.1)));
  }
  for (std::size_t i = 1; i < errors.size(); ++i) {
    const double order = std::log2(errors[i - 1] / errors[i]);
    MESSAGE("SDOF Newmark observed order " << order);
    CHECK(order == doctest::Approx(2.0).epsilon(0.03));
  }
}
