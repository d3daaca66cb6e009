// The time function of a point force (a moving_force vehicle's forces; standing, step, harmonic
// and impulsive loads), N, positive downward:
//   constant:  F(t) = P
//   harmonic:  F(t) = P + dP sin(2 pi f t + phase)                    (P may be 0)
//   step:      F(t) = P for t >= t0, 0 before
//   half_sine: F(t) = P sin(pi (t - t0) / tau) for t0 <= t <= t0 + tau, 0 otherwise (a hammer
//              blow of duration tau; impulse 2 P tau / pi)
//   samples:   F(t) = scale x the measured (t_i, F_i) interpolated linearly, 0 outside [t_0, t_last]
// A load ramp multiplies any of them by ramp_factor(T, t) = (1 - cos(pi t / T)) / 2 for t < T,
// 1 after (T = 0: no ramp), so a run can start unloaded and take its load smoothly.
#pragma once

#include <cstddef>
#include <vector>

namespace trackdyn::vehicle {

struct ForceSignal {
  enum class Kind { constant, harmonic, step, half_sine, samples };
  Kind kind = Kind::constant;
  double magnitude = 0.0;           ///< P, N
  double amplitude = 0.0;           ///< dP, N (harmonic)
  double frequency = 0.0;           ///< f, Hz (harmonic)
  double phase = 0.0;               ///< rad (harmonic)
  double start = 0.0;               ///< t0, s (step, half_sine)
  double duration = 0.0;            ///< tau, s (half_sine)
  double scale = 1.0;               ///< samples
  std::vector<double> time, force;  ///< samples: s (strictly increasing), N
  [[nodiscard]] double at(double t) const;
};

/// (1 - cos(pi t / T)) / 2 for 0 <= t < T, 1 for t >= T (T <= 0: 1), 0 for t < 0.
[[nodiscard]] double ramp_factor(double ramp, double t);

/// ramp_factor(ramp, n dt) * signal(n dt) for n = 0 .. steps, N.
[[nodiscard]] std::vector<double> sample_force(const ForceSignal& signal, double ramp, double dt,
                                               std::size_t steps);

}  // namespace trackdyn::vehicle
