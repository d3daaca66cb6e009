// Transient response of an infinite Euler–Bernoulli beam on a Kelvin–Voigt (Winkler) foundation
// under a standing point force P f(t) at x = 0, the beam at rest at t = 0 — the reference of the
// step, harmonic and hammer (impulse) benchmarks. Written from the Fourier-integral solution
// (L. Frýba, "Vibration of Solids and Structures under Moving Loads", 3rd ed., Thomas Telford
// 1999, ch. on the infinite beam on an elastic foundation; the same transform as Hetényi's static
// solution, M. Hetényi, "Beams on Elastic Foundation", 1946):
//   EI w_xxxx + m w_tt + c w_t + k w = P f(t) delta(x),
//   w(x, t) = (1 / pi) int_0^inf cos(xi x) q(xi, t) d xi,
//   m q'' + c q' + (EI xi^4 + k) q = P f(t),   q(xi, 0) = q'(xi, 0) = 0.
// Each wavenumber is a damped oscillator, integrated exactly for a force that is linear between
// the samples of f (the state-transition solution: homogeneous part by the oscillator's
// transition matrix, particular part a + b s); the integral over xi by the composite Simpson rule
// on [0, xi_max]. Units SI; w positive downward with P.
#pragma once

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace trackdyn::reference {

struct WinklerBeam {
  double EI = 0.0;  ///< N m^2
  double m = 0.0;   ///< kg/m
  double k = 0.0;   ///< N/m^2
  double c = 0.0;   ///< N s/m^2
  [[nodiscard]] double beta() const { return std::pow(k / (4.0 * EI), 0.25); }
};

/// w(x, t_n) at t_n = n dt for the force samples P f(t_n) = force[n] (N; force[0] may be non-zero:
/// a step at t = 0+). `intervals` (even) Simpson intervals on [0, xi_max] (1/m).
inline std::vector<double> winkler_standing_force(const WinklerBeam& b, double x,
                                                  const std::vector<double>& force, double dt, double xi_max,
                                                  std::size_t intervals) {
  if (intervals % 2 != 0 || intervals < 2 || force.size() < 2 || !(dt > 0.0))
    throw std::domain_error("winkler_standing_force: an even number of intervals, two samples, dt > 0");
  const std::size_t steps = force.size();
  std::vector<double> w(steps, 0.0);
  const double dxi = xi_max / static_cast<double>(intervals);
  for (std::size_t i = 0; i <= intervals; ++i) {
    const double xi = static_cast<double>(i) * dxi;
    const double weight = (i == 0 || i == intervals) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
    const double K = b.EI * xi * xi * xi * xi + b.k;
    const double omega = std::sqrt(K / b.m), zeta = b.c / (2.0 * std::sqrt(K * b.m));
    if (!(zeta < 1.0)) throw std::domain_error("winkler_standing_force: an overdamped wavenumber");
    const double wd = omega * std::sqrt(1.0 - zeta * zeta), e = std::exp(-zeta * omega * dt);
    const double cs = std::cos(wd * dt), sn = std::sin(wd * dt);
    // Transition of the free oscillator over dt: (q, q') -> Phi (q, q').
    const double p11 = e * (cs + zeta * omega / wd * sn), p12 = e * sn / wd;
    const double p21 = -e * omega * omega / wd * sn, p22 = e * (cs - zeta * omega / wd * sn);
    const double scale = weight * dxi / (3.0 * std::numbers::pi) * std::cos(xi * x);
    // The step at t = 0+ (force[0]) acts from the start: q = q' = 0 at 0 with the force already on.
    double q = 0.0, qd = 0.0;
    for (std::size_t n = 0; n + 1 < steps; ++n) {
      // F(s) = F_n + (F_n+1 - F_n) s / dt: particular q_p = a + b s, K b = dF/ds, K a + c b = F_n.
      const double slope = (force[n + 1] - force[n]) / dt;
      const double bb = slope / K, a = (force[n] - b.c * bb) / K;
      const double h0 = q - a, h1 = qd - bb;
      q = p11 * h0 + p12 * h1 + a + bb * dt;
      qd = p21 * h0 + p22 * h1 + bb;
      w[n + 1] += scale * q;
    }
  }
  return w;
}

}  // namespace trackdyn::reference
