// Wheel-rail contact laws with loss of contact (no tension).
//
// delta = z_wheel - w_rail (m): contact compression, both displacements positive downward.
//   linear: F = k delta           for delta > 0, else 0     (k N/m; the seed paper)
//   hertz : F = C delta^{3/2}     for delta > 0, else 0     (C N/m^{3/2})
// F (N) presses the rail down and the wheel up. evaluate() returns F and dF/d delta.
#pragma once

#include <cmath>
#include <string>

namespace trackdyn::contact {

enum class ContactKind { linear, hertz };

struct ContactLaw {
  ContactKind kind = ContactKind::linear;
  double coefficient = 1e9;  ///< k (N/m) for linear, C (N/m^1.5) for hertz

  struct Result {
    double force;
    double tangent;
  };
  [[nodiscard]] Result evaluate(double delta) const {
    if (delta <= 0.0) return {0.0, 0.0};
    if (kind == ContactKind::linear) return {coefficient * delta, coefficient};
    const double r = std::sqrt(delta);
    return {coefficient * delta * r, 1.5 * coefficient * r};
  }
  /// Static compression under force F (N).
  [[nodiscard]] double static_compression(double force) const {
    if (force <= 0.0) return 0.0;
    return kind == ContactKind::linear ? force / coefficient : std::cbrt(std::pow(force / coefficient, 2.0));
  }
  [[nodiscard]] std::string name() const { return kind == ContactKind::linear ? "linear" : "hertz"; }
};

}  // namespace trackdyn::contact
