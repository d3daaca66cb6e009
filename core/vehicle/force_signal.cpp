#include "vehicle/force_signal.hpp"

#include <algorithm>
#include <cmath>

namespace trackdyn::vehicle {

double ForceSignal::at(double t) const {
  switch (kind) {
    case Kind::constant:
      return magnitude;
    case Kind::harmonic:
      return magnitude + amplitude * std::sin(2.0 * M_PI * frequency * t + phase);
    case Kind::step:
      return t >= start ? magnitude : 0.0;
    case Kind::half_sine:
      return (t >= start && t <= start + duration) ? magnitude * std::sin(M_PI * (t - start) / duration)
                                                   : 0.0;
    case Kind::samples: {
      if (time.empty() || t < time.front() || t > time.back()) return 0.0;
      const auto hi = std::upper_bound(time.begin(), time.end(), t);
      if (hi == time.end()) return scale * force.back();
      const auto i = static_cast<std::size_t>(hi - time.begin());
      const double w = (t - time[i - 1]) / (time[i] - time[i - 1]);
      return scale * ((1.0 - w) * force[i - 1] + w * force[i]);
    }
  }
  return 0.0;
}

double ramp_factor(double ramp, double t) {
  if (t < 0.0) return 0.0;
  if (!(ramp > 0.0) || t >= ramp) return 1.0;
  return 0.5 * (1.0 - std::cos(M_PI * t / ramp));
}

std::vector<double> sample_force(const ForceSignal& signal, double ramp, double dt, std::size_t steps) {
  std::vector<double> out(steps + 1);
  for (std::size_t n = 0; n <= steps; ++n) {
    const double t = static_cast<double>(n) * dt;
    out[n] = ramp_factor(ramp, t) * signal.at(t);
  }
  return out;
}

}  // namespace trackdyn::vehicle
