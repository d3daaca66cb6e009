// cubic: a non-linear elastic support F/l = k1 u + k3 u^3 in parallel with a dashpot c and an
// optional Maxwell branch (spring k2 in series with a dashpot c2), per unit length of support.
//
//   p = k1 u + k3 u^3 + c v + f2                                  (N/m, per unit length)
//   df2/dt = k2 du/dt - (k2/c2) f2   (trapezoidal rule, as zener_preload):
//     f2_{n+1} = [(1 - a) f2_n + k2 (u_{n+1} - u_n)] / (1 + a),   a = k2 dt / (2 c2)
//   F = l p;  dF/du = l (k1 + 3 k3 u^2 + k2/(1 + a)),  dF/dv = l c
//
// The tangent stiffness k1 + 3 k3 u0^2 rises with the static deflection u0: the stiffness of the
// support depends on its preload through its geometry (Fenander's preload-dependent rail-pad
// stiffness), with no rate dependence beyond the dashpot and the optional branch.
//
// Softening (k3 < 0) is allowed only where the tangent stays positive: the polynomial is valid
// for |u| <= u_max, the constructor requires k1 + 3 k3 u_max^2 > 0, and an update beyond u_max
// fails instead of entering the unstable branch. Hardening laws (k3 >= 0) ignore u_max.
//
// K*(w; P) = l [k1 + 3 k3 u0^2 + i w c + k2 i w c2 / (k2 + i w c2)],  e^{+iwt}, with u0 the
// relaxed static deflection under the static force P on the support: k1 u0 + k3 u0^3 = P/l
// (monotone Newton, started on the side from which it converges without overshoot).
// First harmonic under u = u0 + a sin(w t) (displacement about that u0; exact, the elastic part
// has no memory and sin^3 = (3 sin - sin 3)/4):
//   K(w, a; P) = l [k1 + 3 k3 (u0^2 + a^2/4) + i w c + k2 i w c2 / (k2 + i w c2)].
// (The mean force of that test is P + 1.5 l k3 u0 a^2, not P: the curve is not symmetric about u0.)
//
// State per point: none without the Maxwell branch (k2 = 0); { u_n (m), f2_n (N/m) } with it.
#include <trackdyn/sdk/law.hpp>

#include <algorithm>
#include <string>

namespace {

using namespace trackdyn::sdk;

std::string number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", x);
  return text;
}

struct Cubic {
  static constexpr const char* name = "cubic";
  static constexpr const char* summary =
      "non-linear elastic support k1 u + k3 u^3 (stiffness rising with the static deflection) with a "
      "dashpot and an optional Maxwell branch, per unit length";
  static constexpr const char* equations =
      "p = k1 u + k3 u^3 + c v + f2   (N/m, per unit length),  F = l p\n"
      "optional Maxwell branch (k2 > 0): df2/dt = k2 du/dt - (k2/c2) f2,\n"
      "  trapezoidal rule: f2' = [(1-a) f2 + k2 du]/(1+a), a = k2 dt/(2 c2)\n"
      "tangent stiffness k1 + 3 k3 u^2: rises with the static deflection when k3 > 0\n"
      "k3 < 0 (softening): valid for |u| <= u_max, requires k1 + 3 k3 u_max^2 > 0; beyond u_max the\n"
      "  update fails\n"
      "K*(w;P) = l [k1 + 3 k3 u0^2 + i w c + k2 i w c2/(k2 + i w c2)],  k1 u0 + k3 u0^3 = P/l; e^{+iwt}\n"
      "first harmonic of u = u0 + a sin(wt): K = l [k1 + 3 k3 (u0^2 + a^2/4) + i w c + Maxwell] (exact)\n"
      "u: deflection (m, + = compression), v = du/dt (m/s), l: support length (m), P: static force on "
      "the support (N)";
  static constexpr std::array<td_param_spec, 6> schema{
      required_real("k1", "N/m^2", "linear stiffness per unit length (tangent at u = 0)", 0.0, unbounded),
      required_real("k3", "N/m^4",
                    "cubic stiffness per unit length (> 0 hardening; < 0 softening, needs k1 + 3 k3 "
                    "u_max^2 > 0)",
                    -unbounded, unbounded),
      real_param("c", "N s/m^2", "viscous damping per unit length (parallel dashpot)", 0.0, 0.0, unbounded),
      real_param("k2", "N/m^2", "optional Maxwell-branch spring per unit length (0: no branch)", 0.0, 0.0,
                 unbounded),
      real_param("c2", "N s/m^2", "Maxwell-branch dashpot per unit length (> 0 when k2 > 0)", 0.0, 0.0,
                 unbounded),
      real_param("u_max", "m",
                 "softening laws (k3 < 0) only: largest |u| allowed; the tangent must stay positive up "
                 "to it",
                 0.01, 1e-9, unbounded)};
  // What a fit frees besides k1 and k3 (abi.h td_extension): the dashpot, always; the Maxwell
  // branch when the residuals move with frequency.
  static constexpr std::array<td_extension, 2> extensions{
      {{"baseline", "damping", "c", "c=0", "", "the parallel dashpot is fitted with the springs"},
       {"frequency_dependence", "maxwell", "k2,c2", "k2=0", "", "a Maxwell branch: one relaxation time"}}};

  double k1, k3, c, k2, c2, u_max;

  explicit Cubic(const Parameters<Cubic>& p)
      : k1(p.get<"k1">()),
        k3(p.get<"k3">()),
        c(p.get<"c">()),
        k2(p.get<"k2">()),
        c2(p.get<"c2">()),
        u_max(p.get<"u_max">()) {
    if (k3 < 0.0 && !(k1 > 0.0))
      throw InvalidParameter("cubic: a softening law (k3 = " + number(k3) + " N/m^4 < 0) needs k1 > 0");
    if (!(k1 > 0.0) && !(k3 > 0.0))
      throw InvalidParameter("cubic: k1 = " + number(k1) + " N/m^2 and k3 = " + number(k3) +
                             " N/m^4 give no stiffness at all; give k1 > 0 or k3 > 0");
    if (k3 < 0.0) {
      const double kt = k1 + 3.0 * k3 * u_max * u_max;
      if (!(kt > 0.0))
        throw InvalidParameter(
            "cubic: softening k3 = " + number(k3) + " N/m^4 makes the tangent k1 + 3 k3 u^2 = " + number(kt) +
            " N/m^2 <= 0 within |u| <= u_max = " + number(u_max) +
            " m (unstable support); need k3 > -k1/(3 u_max^2) = " + number(-k1 / (3.0 * u_max * u_max)) +
            " N/m^4, or a smaller u_max (< " + number(std::sqrt(k1 / (3.0 * -k3))) + " m)");
    }
    if (k2 > 0.0 && !(c2 > 0.0))
      throw InvalidParameter("cubic: the Maxwell branch k2 = " + number(k2) +
                             " N/m^2 needs a dashpot c2 > 0 N s/m^2 (or set k2 = 0 for no branch)");
    if (k2 == 0.0 && c2 != 0.0)
      throw InvalidParameter("cubic: c2 = " + number(c2) +
                             " N s/m^2 is given without a Maxwell spring (k2 = 0): set k2 > 0, or c2 = 0; "
                             "for a parallel dashpot use c");
  }

  [[nodiscard]] bool maxwell() const { return k2 > 0.0; }
  [[nodiscard]] const char* state_name(int i) const {
    return !maxwell() ? nullptr : i == 0 ? "u_n" : i == 1 ? "f2" : nullptr;
  }
  [[nodiscard]] int state_size() const { return maxwell() ? 2 : 0; }
  void init_state(double /*length*/, double* state) const {
    if (maxwell()) {
      state[0] = 0.0;
      state[1] = 0.0;
    }
  }
  [[nodiscard]] bool evaluate(Point& p) const {
    const double u = p.u;
    const double u2 = u * u;
    double q = k1 * u + k3 * u2 * u + c * p.v;
    double kt = k1 + 3.0 * k3 * u2;
    if (maxwell()) {
      const double u_n = p.committed[0];
      const double f2_n = p.committed[1];
      const double a = 0.5 * k2 * p.dt / c2;
      const double inv = 1.0 / (1.0 + a);
      const double f2 = ((1.0 - a) * inv) * f2_n + (k2 * inv) * (u - u_n);
      p.trial[0] = u;
      p.trial[1] = f2;
      q += f2;
      kt += k2 * inv;
    }
    p.force = p.length * q;
    p.dfdu = p.length * kt;
    p.dfdv = p.length * c;
    return k3 >= 0.0 || std::abs(u) <= u_max;  // softening: never past the validity range
  }

  /// Relaxed static deflection u0 (m) under a force per unit length q (N/m): k1 u0 + k3 u0^3 = q.
  [[nodiscard]] double static_deflection(double q) const {
    if (q == 0.0) return 0.0;
    const double s = q < 0.0 ? -1.0 : 1.0;  // the elastic curve is odd: solve for |q|, u >= 0
    const double r = std::abs(q);
    if (k3 == 0.0) return s * r / k1;
    if (k3 < 0.0 && r > k1 * u_max + k3 * u_max * u_max * u_max)
      throw Unsupported("cubic: the static force per unit length " + number(q) +
                        " N/m is beyond the softening law's range (|u| <= u_max = " + number(u_max) + " m)");
    // h(u) = k1 u + k3 u^3 - r is increasing on [0, u_max]. Hardening: convex, so Newton from a
    // point right of the root (both r/k1 and cbrt(r/k3) are) decreases monotonically onto it.
    // Softening: concave, so Newton from r/k1 (left of the root) increases monotonically.
    double u = k3 > 0.0 ? std::cbrt(r / k3) : r / k1;
    if (k3 > 0.0 && k1 > 0.0) u = std::min(u, r / k1);
    for (int it = 0; it < 100; ++it) {
      const double h = k1 * u + k3 * u * u * u - r;
      const double dh = k1 + 3.0 * k3 * u * u;
      if (!(dh > 0.0)) break;
      const double step = h / dh;
      u -= step;
      if (!(std::abs(step) > 1e-15 * u)) return s * u;
    }
    throw NotConverged("cubic: no convergence of the static deflection for " + number(q) + " N/m");
  }

  [[nodiscard]] std::complex<double> complex_stiffness(double omega, double static_force,
                                                       double length) const {
    return harmonic_stiffness(omega, static_force, 0.0, length);
  }

  /// First harmonic under u = u0 + a sin(w t) about the static deflection u0 of static_force (N):
  /// exact, u^3 = u0^3 + 3 u0^2 a sin + 3 u0 a^2 sin^2 + a^3 sin^3 and sin^3 = (3 sin - sin 3)/4.
  [[nodiscard]] std::complex<double> harmonic_stiffness(double omega, double static_force, double amplitude,
                                                        double length) const {
    if (!std::isfinite(amplitude)) throw InvalidParameter("cubic: amplitude must be finite");
    const double u0 = static_deflection(static_force / length);
    if (k3 < 0.0 && std::abs(u0) + std::abs(amplitude) > u_max)
      throw Unsupported("cubic: u0 + a = " + number(std::abs(u0) + std::abs(amplitude)) +
                        " m is beyond the softening law's range (|u| <= u_max = " + number(u_max) + " m)");
    std::complex<double> k(k1 + 3.0 * k3 * (u0 * u0 + 0.25 * amplitude * amplitude), omega * c);
    if (maxwell()) {
      const std::complex<double> iwc(0.0, omega * c2);
      k += k2 * iwc / (k2 + iwc);
    }
    return length * k;
  }
};

}  // namespace

TRACKDYN_PLUGIN("trackdyn.cubic", "1.2.0",
                "Cubic elastic support k1 u + k3 u^3 with a dashpot and an optional Maxwell branch", Cubic)
