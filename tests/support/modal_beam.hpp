// Reference solutions of a simply supported Euler–Bernoulli beam in its sine modes, written from
// the published formulas (independent of the engine: no finite elements, no Newmark).
//
// Beam: span L (m), bending stiffness EI (N m^2), mass m (kg/m), no damping, pinned ends:
//   EI w_xxxx + m w_tt = loads,   w = sum_j q_j(t) sin(j pi x / L),
//   q_j'' + omega_j^2 q_j = (2 / (m L)) * (load projected on sin(j pi x / L)),
//   omega_j = (j pi / L)^2 sqrt(EI / m).
// Deflections positive downward, loads positive downward, x from the left support.
//
//   1. A train of constant moving forces (each entering the span at its own time), with the free
//      vibration after each force has left: the closed form of L. Frýba, "Vibration of Solids and
//      Structures under Moving Loads" (3rd ed., Thomas Telford 1999), ch. 1, superposed over the
//      axles as in Y.B. Yang, J.D. Yau & L.C. Hsu, "Vibration of simple beams due to trains moving
//      at high speeds", Engineering Structures 19 (1997) 936-944.
//   2. The free vibration from a static deflection released at t = 0 (a point load at a), each
//      mode with the Fourier coefficient of the static line 2 P L^3 sin(j pi a/L) / (EI pi^4 j^4).
//   3. Biggs' sprung mass (J.M. Biggs, "Introduction to Structural Dynamics", McGraw-Hill 1964,
//      §8.5; the vehicle-bridge case of Y.B. Yang & J.D. Yau, "Vehicle-bridge interaction element
//      for dynamic analysis", J. Struct. Eng. 123 (1997) 1512-1518): a mass M on a spring k
//      (damper c) riding on a wheel of mass m_w with a contact spring k_c, the beam in N modes,
//      integrated by classical RK4.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace trackdyn::reference {

struct SimpleBeam {
  double L = 0.0;   ///< span, m
  double EI = 0.0;  ///< N m^2
  double m = 0.0;   ///< kg/m
  [[nodiscard]] double omega(int j) const {
    const double k = j * std::numbers::pi / L;
    return k * k * std::sqrt(EI / m);
  }
  /// First natural frequency, Hz.
  [[nodiscard]] double f1() const { return omega(1) / (2.0 * std::numbers::pi); }
};

namespace detail {
inline double sinc(double z) { return std::abs(z) < 1e-8 ? 1.0 - z * z / 6.0 : std::sin(z) / z; }
}  // namespace detail

/// Deflection w(x, t) (m) under forces P_k (N) entering at x = 0 at times t_k (s) and moving at
/// v > 0 (m/s): force k is at v (t - t_k) while 0 <= t - t_k <= L / v, and gone afterwards. Per
/// mode and force, from rest at t_k:
///   q = (2 P / (m L)) G(tau),  G = [sin W tau - (W / w) sin w tau] / (w^2 - W^2)   (W = j pi v / L)
/// written cancellation-free (valid at resonance W = w):
///   G  = [sin(w tau)/w - tau cos((w + W) tau/2) sinc((w - W) tau/2)] / (w + W)
///   G' = W tau sin((w + W) tau/2) sinc((w - W) tau/2) / (w + W),
/// then q = q(T) cos w (tau - T) + q'(T) sin w (tau - T) / w after the exit at tau = T = L / v.
inline double moving_force_train_deflection(const SimpleBeam& b, double x, double t,
                                            const std::vector<double>& P, const std::vector<double>& t_enter,
                                            double v, int modes) {
  if (P.size() != t_enter.size() || !(v > 0.0) || modes < 1)
    throw std::domain_error("moving_force_train_deflection: one entry time per force, v > 0, modes >= 1");
  const double T = b.L / v;
  double w = 0.0;
  for (int jj = modes; jj >= 1; --jj) {
    const double j = jj;
    const double om = b.omega(jj), Om = j * std::numbers::pi * v / b.L;
    double q = 0.0;
    for (std::size_t k = 0; k < P.size(); ++k) {
      const double tau = t - t_enter[k];
      if (tau <= 0.0) continue;
      const double s = std::min(tau, T);
      const double G =
          (std::sin(om * s) / om - s * std::cos(0.5 * (om + Om) * s) * detail::sinc(0.5 * (om - Om) * s)) /
          (om + Om);
      const double c = 2.0 * P[k] / (b.m * b.L);
      if (tau <= T) {
        q += c * G;
      } else {
        const double Gd =
            Om * s * std::sin(0.5 * (om + Om) * s) * detail::sinc(0.5 * (om - Om) * s) / (om + Om);
        q += c * (G * std::cos(om * (tau - T)) + Gd * std::sin(om * (tau - T)) / om);
      }
    }
    w += q * std::sin(j * std::numbers::pi * x / b.L);
  }
  return w;
}

/// Free vibration from the static deflection under a point load P (N) at a (m), released at t = 0.
inline double released_point_load_deflection(const SimpleBeam& b, double x, double t, double P, double a,
                                             int modes) {
  double w = 0.0;
  for (int jj = modes; jj >= 1; --jj) {
    const double j = jj, s = j * std::numbers::pi / b.L;
    const double coefficient =
        2.0 * P * b.L * b.L * b.L / (b.EI * std::pow(std::numbers::pi * j, 4)) * std::sin(s * a);
    w += coefficient * std::sin(s * x) * std::cos(b.omega(jj) * t);
  }
  return w;
}

/// Static deflection of the simply supported beam under a point load P at a (m), closed form.
inline double point_load_static_deflection(const SimpleBeam& b, double x, double P, double a) {
  const double L = b.L, bb = L - a;
  if (x <= a) return P * bb * x * (L * L - bb * bb - x * x) / (6.0 * b.EI * L);
  const double xr = L - x;
  return P * a * xr * (L * L - a * a - xr * xr) / (6.0 * b.EI * L);
}

/// Biggs' sprung mass: M on k (and c) over a wheel m_w on a contact spring k_c (no tension), loads
/// from gravity g, entering at x = 0 at t = 0 and moving at v, the beam at rest. It starts with
/// the spring compressed by M g / k and, with `static_start`, the contact by (M + m_w) g / k_c
/// (the static equilibrium at the support); otherwise the contact is uncompressed (the wheel at 0).
struct SprungMassCase {
  SimpleBeam beam;
  double M = 0.0, k = 0.0, c = 0.0, wheel_mass = 0.0, contact = 0.0, v = 0.0;
  double g = 9.81;
  bool static_start = true;
};
struct SprungMassTrace {
  std::vector<double> t, w_mid, z_body, z_wheel, force;  ///< at every output step
};

/// RK4 with `sub` steps per output step dt, `modes` sine modes, `steps` output steps (t = n dt).
inline SprungMassTrace sprung_mass_modal(const SprungMassCase& p, int modes, double dt, int sub,
                                         std::size_t steps) {
  const auto n = static_cast<std::size_t>(modes);
  if (modes < 1 || modes > 512) throw std::domain_error("sprung_mass_modal: 1 ... 512 modes");
  std::vector<double> omega2(n);
  for (std::size_t j = 0; j < n; ++j) omega2[j] = std::pow(p.beam.omega(static_cast<int>(j + 1)), 2);
  const double modal_mass = 0.5 * p.beam.m * p.beam.L;
  const std::size_t size = 2 * n + 4;  // q, q', z_w, z_w', z_b, z_b'
  std::vector<double> sk(n);
  auto rhs = [&](double t, const std::vector<double>& y, std::vector<double>& dy) {
    const double x = p.v * t;
    const bool on = x >= 0.0 && x <= p.beam.L;
    const double theta = std::numbers::pi * x / p.beam.L;
    double s_prev = 0.0, s = std::sin(theta), w = 0.0;
    const double c2 = 2.0 * std::cos(theta);
    for (std::size_t j = 0; j < n; ++j) {  // sin((j+1) theta) by the Chebyshev recurrence
      sk[j] = on ? s : 0.0;
      w += y[j] * sk[j];
      const double next = c2 * s - s_prev;
      s_prev = s;
      s = next;
    }
    const double zw = y[2 * n], zwd = y[2 * n + 1], zb = y[2 * n + 2], zbd = y[2 * n + 3];
    const double force = on ? std::max(0.0, p.contact * (zw - w)) : 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      dy[j] = y[n + j];
      dy[n + j] = -omega2[j] * y[j] + force * sk[j] / modal_mass;
    }
    const double spring = p.k * (zb - zw) + p.c * (zbd - zwd);
    dy[2 * n] = zwd;
    dy[2 * n + 1] = p.g + (spring - force) / p.wheel_mass;
    dy[2 * n + 2] = zbd;
    dy[2 * n + 3] = p.g - spring / p.M;
    return force;
  };
  std::vector<double> y(size, 0.0), k1(size), k2(size), k3(size), k4(size), tmp(size);
  y[2 * n] = p.static_start ? (p.M + p.wheel_mass) * p.g / p.contact : 0.0;
  y[2 * n + 2] = y[2 * n] + p.M * p.g / p.k;
  SprungMassTrace out;
  auto sample = [&](double t) {
    double w = 0.0;
    for (std::size_t j = 0; j < n; ++j)
      w += y[j] * std::sin(static_cast<double>(j + 1) * std::numbers::pi / 2.0);
    out.t.push_back(t);
    out.w_mid.push_back(w);
    out.z_wheel.push_back(y[2 * n]);
    out.z_body.push_back(y[2 * n + 2]);
    out.force.push_back(rhs(t, y, tmp));
  };
  sample(0.0);
  const double h = dt / sub;
  for (std::size_t step = 1; step <= steps; ++step) {
    for (int i = 0; i < sub; ++i) {
      const double t = (static_cast<double>(step - 1) * sub + i) * h;
      rhs(t, y, k1);
      for (std::size_t q = 0; q < size; ++q) tmp[q] = y[q] + 0.5 * h * k1[q];
      rhs(t + 0.5 * h, tmp, k2);
      for (std::size_t q = 0; q < size; ++q) tmp[q] = y[q] + 0.5 * h * k2[q];
      rhs(t + 0.5 * h, tmp, k3);
      for (std::size_t q = 0; q < size; ++q) tmp[q] = y[q] + h * k3[q];
      rhs(t + h, tmp, k4);
      for (std::size_t q = 0; q < size; ++q) y[q] += h / 6.0 * (k1[q] + 2.0 * k2[q] + 2.0 * k3[q] + k4[q]);
    }
    sample(static_cast<double>(step) * dt);
  }
  return out;
}

}  // namespace trackdyn::reference
