// SPDX-License-Identifier: MIT
//
// trackdyn — closed-form reference solutions used by the verification tests.
//
// Header-only, no dependency on the trackdyn engine (only the standard library and
// Eigen 3.4).  Every function validates its arguments and throws std::domain_error
// on physically meaningless input or outside its range of validity.
//
// Units: SI throughout (m, s, N, kg).
//
// Common sign convention (all functions):
//   * deflection w is positive DOWNWARD,
//   * applied loads Q are positive DOWNWARD (a positive Q produces a positive w),
//   * the bending moment M is the SAGGING moment, positive when it puts the bottom
//     fibre in tension; with w positive downward this is M = -EI w''.
//   * the x (or s) origin is stated per function.
#pragma once

#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace trackdyn::reference {

namespace detail {

inline void require(bool condition, const char* message) {
  if (!condition) throw std::domain_error(message);
}

inline bool positive_finite(double x) { return std::isfinite(x) && x > 0.0; }
inline bool nonnegative_finite(double x) { return std::isfinite(x) && x >= 0.0; }

}  // namespace detail

// =====================================================================================
// 1. Hetényi — infinite Euler–Bernoulli beam on a Winkler foundation, static point load
// =====================================================================================
//
// Governing equation (x from the load point, w positive downward):
//     EI w''''(x) + k w(x) = Q δ(x)
// Bounded solution (Hetényi 1946; also Timoshenko, Strength of Materials II):
//     β    = (k / (4 EI))^{1/4}                                       [1/m]
//     w(x) = Q β / (2k) · e^{-β|x|} (cos β|x| + sin β|x|)             [m]
//     M(x) = -EI w''(x) = Q / (4β) · e^{-β|x|} (cos β|x| − sin β|x|)   [N·m]
// Characteristic values: w(0) = Qβ/(2k) (maximum), M(0) = Q/(4β) (maximum sagging),
// M = 0 at β|x| = π/4, w = 0 at β|x| = 3π/4, ∫ k w dx = Q (vertical equilibrium).
//
// Source: M. Hetényi, "Beams on Elastic Foundation", University of Michigan Press,
//         1946 (infinite beam under a concentrated force).

/// Winkler characteristic wavenumber β = (k/(4EI))^{1/4} [1/m].
/// EI: bending stiffness [N·m²] (>0); k: foundation modulus [N/m²] (>0).
inline double winkler_beta(double EI, double k) {
  detail::require(detail::positive_finite(EI), "winkler_beta: EI must be positive and finite");
  detail::require(detail::positive_finite(k), "winkler_beta: k must be positive and finite");
  return std::pow(k / (4.0 * EI), 0.25);
}

/// Hetényi static deflection [m], positive downward, of an infinite Euler–Bernoulli beam
/// on a Winkler foundation under a downward point load Q [N] at x = 0.
///   w(x) = Qβ/(2k) · e^{-β|x|}(cos β|x| + sin β|x|),  β = (k/(4EI))^{1/4}.
/// x [m] measured from the load point (either side), EI [N·m²], k [N/m²].
inline double hetenyi_deflection(double x, double Q, double EI, double k) {
  detail::require(std::isfinite(x) && std::isfinite(Q), "hetenyi_deflection: x and Q must be finite");
  const double beta = winkler_beta(EI, k);
  const double bx = beta * std::abs(x);
  return Q * beta / (2.0 * k) * std::exp(-bx) * (std::cos(bx) + std::sin(bx));
}

/// Hetényi sagging bending moment [N·m] (positive = tension at the bottom fibre,
/// M = -EI w'' with w positive downward) under a downward point load Q [N] at x = 0.
///   M(x) = Q/(4β) · e^{-β|x|}(cos β|x| − sin β|x|);  M(0) = Q/(4β) > 0 for Q > 0.
/// x [m] measured from the load point, EI [N·m²], k [N/m²].
inline double hetenyi_moment(double x, double Q, double EI, double k) {
  detail::require(std::isfinite(x) && std::isfinite(Q), "hetenyi_moment: x and Q must be finite");
  const double beta = winkler_beta(EI, k);
  const double bx = beta * std::abs(x);
  return Q / (4.0 * beta) * std::exp(-bx) * (std::cos(bx) - std::sin(bx));
}

// =====================================================================================
// 2. Constant point load moving on an infinite beam on a Kelvin–Voigt foundation
// =====================================================================================
//
// Beam:        EI w_xxxx + m w_tt + c w_t + k w = Q δ(x − v t)
// Moving frame s = x − v t (load at s = 0, s > 0 is AHEAD of a load moving in +x),
// steady state w(x,t) = w(s):  w_t = −v w',  w_tt = v² w''  ⇒
//     EI w'''' + m v² w'' − c v w' + k w = Q δ(s).
// Characteristic polynomial of e^{r s}:  P(r) = EI r⁴ + m v² r² − c v r + k.
// With r = β ρ (β = Winkler wavenumber), α = v / v_cr, δ = c v β / k:
//     p(ρ) = ρ⁴ + 4α² ρ² − 4δ ρ + 4,    P(βρ) = (k/4) p(ρ).
// For c > 0 no root lies on the imaginary axis (P(iκ) has imaginary part −i c v κ), and
// since p has two roots in each half-plane at v = 0 the split stays 2 + 2 for all v.
// For c = 0 the roots are ρ = ±√(1−α²) ± i√(1+α²), which reach the imaginary axis
// at α = 1:  v_cr = √(2√(k EI)/m) = (4 k EI)^{1/4}/√m (minimum phase velocity of free
// bending waves on the foundation).
//
// Bounded solution (decaying for |s| → ∞):
//     s ≥ 0 :  w(s) =  Q Σ_{Re r_j < 0} e^{r_j s} / P'(r_j)
//     s < 0 :  w(s) = −Q Σ_{Re r_j > 0} e^{r_j s} / P'(r_j)
// This is the solution of the 4×4 matching system (w, w', w'' continuous at s = 0 and
// EI (w'''(0+) − w'''(0−)) = Q): the jumps are Q Σ_all r_jⁿ/P'(r_j), which is 0 for
// n = 0,1,2 and 1/EI for n = 3 (partial fractions of rⁿ/P(r)).  A downward Q gives a
// downward w (the v → 0 limit is Hetényi's solution above).
// Implementation: roots from Eigen's eigenvalues of the companion matrix of p(ρ), then
// Newton-polished as the two half-plane quadratic factors of p (Bairstow-type, robust
// for double roots); each pair sum is evaluated as a divided difference of
// ρⁿ e^{ρ t} g(ρ) over the two same-half-plane roots, written in a form free of
// cancellation (sinh(z)/z for the exponentials, exact algebra for the rational part),
// so it stays accurate for (nearly) coincident roots, e.g. strong damping.
//
// Sources: J.T. Kenney, "Steady-state vibrations of beam on elastic foundation for
//          moving load", J. Appl. Mech. 21 (1954) 359–364;
//          L. Frýba, "Vibration of Solids and Structures under Moving Loads", 3rd ed.,
//          Thomas Telford, 1999 (infinite beam on elastic foundation).
// Closed-form check (c = 0, follows from the roots above): w(0) = Qβ/(2k) / √(1 − α²).

/// Critical speed [m/s] of a constant load on an undamped infinite Euler–Bernoulli beam
/// on a Winkler foundation: v_cr = √(2√(k EI)/m) = (4 k EI)^{1/4}/√m.
/// EI [N·m²] > 0, m [kg/m] >= 0 (m = 0 returns +infinity), k [N/m²] > 0.
inline double moving_load_critical_speed(double EI, double m, double k) {
  detail::require(detail::positive_finite(EI), "moving_load_critical_speed: EI must be positive");
  detail::require(detail::nonnegative_finite(m), "moving_load_critical_speed: m must be >= 0");
  detail::require(detail::positive_finite(k), "moving_load_critical_speed: k must be positive");
  if (m == 0.0) return std::numeric_limits<double>::infinity();
  return std::sqrt(2.0 * std::sqrt(k * EI) / m);
}

namespace detail {

struct MovingLoadModel {
  double beta = 0.0;                          // Winkler wavenumber [1/m]
  double scale = 0.0;                         // 4 Q β / k  [m]  (w = scale · dimensionless)
  std::array<std::complex<double>, 2> lhp{};  // dimensionless roots, Re < 0 (used for s >= 0)
  std::array<std::complex<double>, 2> rhp{};  // dimensionless roots, Re > 0 (used for s < 0)
};

/// sinh(z)/z, accurate for small |z| (std::sinh of a complex argument is evaluated
/// component-wise from real sinh/cosh/sin/cos, hence without cancellation).
inline std::complex<double> sinhc(std::complex<double> z) {
  if (std::abs(z) < 1e-8) return 1.0 + z * z / 6.0;
  return std::sinh(z) / z;
}

/// Divided difference (F(a) − F(b)) / (a − b) of F(ρ) = ρⁿ e^{ρ t} / ((ρ − c)(ρ − d)),
/// evaluated without cancellation; the limit a → b (= F'(a)) is handled exactly.
inline std::complex<double> pair_divided_difference(int n, std::complex<double> a, std::complex<double> b,
                                                    std::complex<double> c, std::complex<double> d,
                                                    double t) {
  const std::complex<double> ga = 1.0 / ((a - c) * (a - d));
  const std::complex<double> gb = 1.0 / ((b - c) * (b - d));
  const std::complex<double> g_dd = -(a + b - c - d) * ga * gb;  // (ga − gb)/(a − b), exact
  std::complex<double> an = 1.0, bn = 1.0, pow_dd = 0.0;         // (aⁿ − bⁿ)/(a − b)
  for (int i = 0; i < n; ++i) {
    pow_dd = pow_dd * b + an;  // Σ_{j=0}^{i} a^j b^{i−j}
    an *= a;
    bn *= b;
  }
  const std::complex<double> ha = an * ga, hb = bn * gb;
  const std::complex<double> h_dd = an * g_dd + gb * pow_dd;  // (ha − hb)/(a − b)
  const std::complex<double> ea = std::exp(a * t), eb = std::exp(b * t);
  const std::complex<double> half = 0.5 * (a - b) * t;
  const std::complex<double> e_dd =
      (std::abs(half) <= 0.5) ? t * std::exp(0.5 * (a + b) * t) * sinhc(half) : (ea - eb) / (a - b);
  return e_dd * (0.5 * (ha + hb)) + (0.5 * (ea + eb)) * h_dd;
}

inline MovingLoadModel moving_load_model(double Q, double EI, double m, double k, double c, double v) {
  require(std::isfinite(Q), "moving_load: Q must be finite");
  require(positive_finite(EI), "moving_load: EI must be positive and finite");
  require(nonnegative_finite(m), "moving_load: m must be >= 0 and finite");
  require(positive_finite(k), "moving_load: k must be positive and finite");
  require(nonnegative_finite(c), "moving_load: c must be >= 0 and finite");
  require(std::isfinite(v), "moving_load: v must be finite");
  const double vcr = moving_load_critical_speed(EI, m, k);
  if (c == 0.0 && std::abs(v) >= vcr)
    throw std::domain_error(
        "moving_load: undamped (c = 0) beam at or above the critical speed has no bounded "
        "steady-state solution");

  MovingLoadModel model;
  model.beta = winkler_beta(EI, k);
  model.scale = 4.0 * Q * model.beta / k;
  // p(ρ) = ρ⁴ + a2 ρ² + a1 ρ + a0
  const double a2 = m * v * v / (EI * model.beta * model.beta);  // = 4 α²
  const double a1 = -4.0 * c * v * model.beta / k;               // = −4 δ
  const double a0 = 4.0;

  Eigen::Matrix4d companion = Eigen::Matrix4d::Zero();
  companion(1, 0) = 1.0;
  companion(2, 1) = 1.0;
  companion(3, 2) = 1.0;
  companion(0, 3) = -a0;
  companion(1, 3) = -a1;
  companion(2, 3) = -a2;
  companion(3, 3) = 0.0;  // no cubic term
  Eigen::EigenSolver<Eigen::Matrix4d> solver(companion, /*computeEigenvectors=*/false);
  require(solver.info() == Eigen::Success, "moving_load: companion eigenvalue solver failed");

  // Split the raw eigenvalues by half-plane.
  std::array<std::complex<double>, 2> lhp{}, rhp{};
  int n_lhp = 0, n_rhp = 0;
  for (int i = 0; i < 4; ++i) {
    const std::complex<double> z = solver.eigenvalues()(i);
    if (z.real() < 0.0 && n_lhp < 2)
      lhp[n_lhp++] = z;
    else if (z.real() > 0.0 && n_rhp < 2)
      rhp[n_rhp++] = z;
    else
      throw std::domain_error(
          "moving_load: characteristic roots not split 2+2 by the imaginary axis (too close to "
          "the critical speed of an undamped beam)");
  }

  // Newton polish of the factorisation p(ρ) = (ρ² − Sρ + P)(ρ² + Sρ + P'), S = sum of the
  // left-half-plane pair, P / P' = products of the left / right pairs (Bairstow-type).
  // Coefficient matching: P + P' − S² = a2,  S (P − P') = a1,  P P' = a0.
  // Polishing the quadratic factors instead of the individual roots keeps full accuracy
  // when the two roots of a pair (nearly) coincide: a double root is ill-conditioned
  // (error ~ √eps), its quadratic factor is not, as long as the half-planes stay apart.
  double S = (lhp[0] + lhp[1]).real();
  double P = (lhp[0] * lhp[1]).real();
  double Pp = (rhp[0] * rhp[1]).real();
  const auto residual = [&](double S_, double P_, double Pp_) {
    return Eigen::Vector3d(P_ + Pp_ - S_ * S_ - a2, S_ * (P_ - Pp_) - a1, P_ * Pp_ - a0);
  };
  Eigen::Vector3d F = residual(S, P, Pp);
  for (int it = 0; it < 30 && F.norm() > 0.0; ++it) {
    Eigen::Matrix3d J;
    J << -2.0 * S, 1.0, 1.0,  //
        P - Pp, S, -S,        //
        0.0, Pp, P;
    const Eigen::Vector3d step = J.fullPivLu().solve(-F);
    const Eigen::Vector3d Fn = residual(S + step(0), P + step(1), Pp + step(2));
    if (!(Fn.norm() < F.norm())) break;  // converged to rounding level
    S += step(0);
    P += step(1);
    Pp += step(2);
    F = Fn;
  }
  const std::complex<double> dl = std::sqrt(std::complex<double>(0.25 * S * S - P, 0.0));
  const std::complex<double> dr = std::sqrt(std::complex<double>(0.25 * S * S - Pp, 0.0));
  model.lhp = {0.5 * S + dl, 0.5 * S - dl};
  model.rhp = {-0.5 * S + dr, -0.5 * S - dr};
  for (int i = 0; i < 2; ++i) {
    require(model.lhp[i].real() < 0.0 && model.rhp[i].real() > 0.0,
            "moving_load: characteristic roots not split 2+2 by the imaginary axis (too close "
            "to the critical speed of an undamped beam)");
  }
  return model;
}

inline double moving_load_eval(const MovingLoadModel& model, int order, double s) {
  const double t = model.beta * s;
  std::complex<double> sum;
  if (s >= 0.0)
    sum = pair_divided_difference(order, model.lhp[0], model.lhp[1], model.rhp[0], model.rhp[1], t);
  else
    sum = -pair_divided_difference(order, model.rhp[0], model.rhp[1], model.lhp[0], model.lhp[1], t);
  return model.scale * std::pow(model.beta, order) * sum.real();
}

}  // namespace detail

/// Steady-state moving-load solution with the characteristic roots computed once
/// (use it for many evaluations; the free functions below build one per call).
/// Arguments, units, conventions and exceptions as moving_load_deflection.
class MovingLoadSteadyState {
 public:
  MovingLoadSteadyState(double Q, double EI, double m, double k, double c, double v)
      : EI_(EI), model_(detail::moving_load_model(Q, EI, m, k, c, v)) {}

  /// d^order w / ds^order [m^{1−order}], order >= 0.  At s = 0 the s > 0 branch is used,
  /// i.e. order 3 returns w'''(0+) (w, w', w'' are continuous; w''' jumps by Q/EI).
  double derivative(int order, double s) const {
    detail::require(order >= 0, "moving_load: derivative order must be >= 0");
    detail::require(std::isfinite(s), "moving_load: s must be finite");
    return detail::moving_load_eval(model_, order, s);
  }
  /// Deflection w(s) [m], positive downward.
  double deflection(double s) const { return derivative(0, s); }
  /// Sagging bending moment M(s) = −EI w''(s) [N·m].
  double moment(double s) const { return -EI_ * derivative(2, s); }
  /// Characteristic roots r [1/m] of EI r⁴ + m v² r² − c v r + k = 0:
  /// {two with Re < 0 (govern s > 0), two with Re > 0 (govern s < 0)}.
  std::array<std::complex<double>, 4> roots() const {
    const double b = model_.beta;
    return {b * model_.lhp[0], b * model_.lhp[1], b * model_.rhp[0], b * model_.rhp[1]};
  }

 private:
  double EI_;
  detail::MovingLoadModel model_;
};

/// The four characteristic roots r [1/m] of EI r⁴ + m v² r² − c v r + k = 0, ordered as
/// {two with Re < 0 (govern s > 0), two with Re > 0 (govern s < 0)}.  Same validity
/// and exceptions as moving_load_deflection.
inline std::array<std::complex<double>, 4> moving_load_characteristic_roots(double EI, double m, double k,
                                                                            double c, double v) {
  return MovingLoadSteadyState(1.0, EI, m, k, c, v).roots();
}

/// d^order w / ds^order [m^{1−order}] of the steady-state moving-load solution (see the
/// section comment), order >= 0.  At s = 0 the s > 0 branch is used, i.e. order 3
/// returns w'''(0+) (w, w', w'' are continuous; w''' jumps by Q/EI).
inline double moving_load_derivative(int order, double s, double Q, double EI, double m, double k, double c,
                                     double v) {
  return MovingLoadSteadyState(Q, EI, m, k, c, v).derivative(order, s);
}

/// Steady-state deflection w(s) [m], positive downward, of an infinite Euler–Bernoulli beam
/// (EI [N·m²], mass m [kg/m]) on a Kelvin–Voigt foundation (stiffness k [N/m²], viscosity
/// c [N·s/m²]) under a constant downward force Q [N] moving at speed v [m/s] along +x.
/// s = x − v t [m] is measured from the load: s > 0 ahead of the load, s < 0 behind it.
/// Solves EI w'''' + m v² w'' − c v w' + k w = Q δ(s) in closed form (see section comment).
/// Valid for any v if c > 0; throws std::domain_error for c = 0 and |v| >= v_cr.
/// Properties: v → 0 gives hetenyi_deflection; c = 0 gives a shape symmetric in s;
/// c > 0, v > 0 moves the maximum behind the load (s < 0).
inline double moving_load_deflection(double s, double Q, double EI, double m, double k, double c, double v) {
  return MovingLoadSteadyState(Q, EI, m, k, c, v).deflection(s);
}

/// Sagging bending moment M(s) = −EI w''(s) [N·m] of the steady-state moving-load solution
/// (same arguments and conventions as moving_load_deflection).
inline double moving_load_moment(double s, double Q, double EI, double m, double k, double c, double v) {
  return MovingLoadSteadyState(Q, EI, m, k, c, v).moment(s);
}

// =====================================================================================
// 3. Newmark (β, γ) on the undamped SDOF oscillator ẍ + ω² x = 0
// =====================================================================================
//
// Newmark:  x₁ = x₀ + h ẋ₀ + h² [(½ − β) a₀ + β a₁],   ẋ₁ = ẋ₀ + h [(1 − γ) a₀ + γ a₁],
//           a = −ω² x.  With Ω = ω h and the state (x, h ẋ) one step is y₁ = A y₀,
//     D   = 1 + βΩ²,
//     A₁₁ = [1 − (½ − β)Ω²] / D,                 A₁₂ = 1 / D,
//     A₂₁ = −(1 − γ)Ω² − γΩ² A₁₁,                A₂₂ = 1 − γΩ² / D.
// Trace / determinant (exact algebra):
//     tr A / 2 = [2 − (γ + ½ − 2β) Ω²] / (2D)
//     det A    = [1 + (½ + β − γ) Ω²] / D
//     det A − (tr A / 2)² = Ω²/D² · [1 + Ω² (β − (γ + ½)²/4)]  =: q
// If q > 0 the eigenvalues are the complex pair λ = ρ e^{±iφ} with ρ = √det A and
// φ = atan2(√q, tr A/2) ∈ (0, π): the numerical solution is x_n ∝ ρⁿ cos(nφ + ψ), i.e.
// numerical angular frequency ω̄ = φ/h and T̄/T = ω/ω̄ = Ω/φ.  If q <= 0 the eigenvalues
// are real (no oscillation: beyond the oscillation limit of the scheme).
// Average acceleration (β = ¼, γ = ½): ρ = 1 exactly (no amplitude decay) and
// tan(φ/2) = Ω/2, i.e. ω̄h = 2 atan(Ω/2), T̄/T = 1 + Ω²/12 − Ω⁴/180 + O(Ω⁶).
// γ > ½ introduces numerical damping: ρ ≈ 1 − (γ − ½)Ω²/2 for small Ω.
// Central difference (β = 0, γ = ½): φ = 2 asin(Ω/2), stable for Ω <= 2.
//
// Sources: N.M. Newmark, "A method of computation for structural dynamics",
//          J. Eng. Mech. Div. ASCE 85 (EM3) (1959) 67–94;
//          K.J. Bathe, E.L. Wilson, "Stability and accuracy analysis of direct
//          integration methods", Earthquake Eng. Struct. Dyn. 1 (1973) 283–291;
//          T.J.R. Hughes, "The Finite Element Method", 1987, ch. 9.

namespace detail {

struct NewmarkSpectrum {
  double half_trace = 0.0;  // tr A / 2
  double det = 0.0;         // det A
  double q = 0.0;           // det A − (tr A/2)²  (> 0 ⇔ complex pair)
  double sqrt_q = 0.0;      // √q if q > 0, √(−q) otherwise (computed without cancellation)
};

inline NewmarkSpectrum newmark_spectrum(double omega, double h, double beta, double gamma) {
  require(positive_finite(omega), "newmark: omega must be positive and finite");
  require(positive_finite(h), "newmark: h must be positive and finite");
  require(nonnegative_finite(beta), "newmark: beta must be >= 0 and finite");
  require(nonnegative_finite(gamma), "newmark: gamma must be >= 0 and finite");
  const double W = omega * h;
  const double W2 = W * W;
  const double D = 1.0 + beta * W2;
  NewmarkSpectrum sp;
  sp.half_trace = (2.0 - (gamma + 0.5 - 2.0 * beta) * W2) / (2.0 * D);
  sp.det = (1.0 + (0.5 + beta - gamma) * W2) / D;
  const double g = gamma + 0.5;
  const double bracket = 1.0 + W2 * (beta - 0.25 * g * g);
  sp.q = W2 / (D * D) * bracket;
  sp.sqrt_q = W / D * std::sqrt(std::abs(bracket));
  return sp;
}

}  // namespace detail

/// Period ratio T̄/T (numerical over exact) of Newmark(β, γ) applied to ẍ + ω²x = 0
/// with time step h [s] (ω [rad/s] > 0).  T̄/T = Ω/φ with Ω = ωh and φ = arg λ ∈ (0, π)
/// the argument of the complex eigenvalue of the 2×2 amplification matrix (see above).
/// For β = ¼, γ = ½: φ = 2 atan(Ω/2), T̄/T ≈ 1 + Ω²/12.
/// Throws std::domain_error if the eigenvalues are real (non-oscillatory numerical
/// response, i.e. 1 + Ω²(β − (γ+½)²/4) <= 0).
inline double newmark_period_ratio(double omega, double h, double beta, double gamma) {
  const auto sp = detail::newmark_spectrum(omega, h, beta, gamma);
  if (!(sp.q > 0.0))
    throw std::domain_error("newmark_period_ratio: real amplification eigenvalues (no oscillation)");
  const double phi = std::atan2(sp.sqrt_q, sp.half_trace);
  return omega * h / phi;
}

/// Spectral radius max|λ| of the Newmark(β, γ) amplification matrix for ẍ + ω²x = 0,
/// time step h [s].  Complex pair: √det A = √([1 + (½ + β − γ)Ω²]/(1 + βΩ²)); real pair:
/// |tr A/2| + √(−q).  Exactly 1 for γ = ½ while oscillatory (in particular average
/// acceleration β = ¼, γ = ½ for every Ω: no amplitude decay); < 1 for γ > ½ with
/// β >= (γ+½)²/4; > 1 means instability.
inline double newmark_spectral_radius(double omega, double h, double beta, double gamma) {
  const auto sp = detail::newmark_spectrum(omega, h, beta, gamma);
  if (sp.q > 0.0) return std::sqrt(sp.det);
  return std::abs(sp.half_trace) + sp.sqrt_q;
}

// =====================================================================================
// 4. Simply supported beam under a moving constant force (Frýba, modal series)
// =====================================================================================
//
// EI w_xxxx + m w_tt = Q δ(x − v t),  w = w_xx = 0 at x = 0 and x = L, beam at rest at
// t = 0 when the load enters at x = 0; valid while the load is on the span (0 <= vt <= L).
// Derivation: w = Σ_j q_j(t) sin(jπx/L); multiplying by sin(jπx/L) and integrating over
// the span (∫ sin² = L/2) gives
//     q̈_j + ω_j² q_j = (2Q/(mL)) sin(Ω_j t),   ω_j = (jπ/L)² √(EI/m),  Ω_j = jπv/L,
// whose solution from rest (q = q̇ = 0 at t = 0) is
//     q_j = (2Q/(mL)) · [sin Ω_j t − (Ω_j/ω_j) sin ω_j t] / (ω_j² − Ω_j²).
// At resonance (Ω_j = ω_j, v = (jπ/L)√(EI/m)) the limit is (2Q/(mL)) [sin ω t/ω − t cos ω t]/(2ω);
// the implementation uses the equivalent cancellation-free form
//     [sin ωt/ω − t cos((ω+Ω)t/2) · sinc((ω−Ω)t/2)] / (ω + Ω)   near resonance.
// Static limit (v → 0, load at a): Σ_j (2QL³/(EIπ⁴ j⁴)) sin(jπa/L) sin(jπx/L), which is the
// Fourier series of the static deflection; at mid-span Σ_odd 2QL³/(EIπ⁴j⁴) = QL³/(48EI).
//
// Source: L. Frýba, "Vibration of Solids and Structures under Moving Loads", 3rd ed.,
//         Thomas Telford, 1999, ch. 1 (simply supported beam, moving constant force);
//         S. Timoshenko, "On the forced vibrations of bridges", Phil. Mag. 43 (1922).

/// Deflection w(x, t) [m], positive downward, of a simply supported Euler–Bernoulli beam
/// (span L [m], EI [N·m²], mass m [kg/m], no damping, no foundation) under a constant
/// downward force Q [N] entering at x = 0 at t = 0 and moving at v [m/s] >= 0, beam
/// initially at rest.  x [m] from the left support (0 <= x <= L), t [s] >= 0, v t <= L.
/// Modal series truncated after `modes` >= 1 terms (convergence ~ modes^{-3}).
inline double fryba_simply_supported_deflection(double x, double t, double Q, double EI, double m, double L,
                                                double v, int modes) {
  using detail::require;
  require(std::isfinite(Q), "fryba: Q must be finite");
  require(detail::positive_finite(EI), "fryba: EI must be positive and finite");
  require(detail::positive_finite(m), "fryba: m must be positive and finite");
  require(detail::positive_finite(L), "fryba: L must be positive and finite");
  require(detail::nonnegative_finite(v), "fryba: v must be >= 0 and finite");
  require(modes >= 1, "fryba: modes must be >= 1");
  require(std::isfinite(x) && x >= 0.0 && x <= L, "fryba: x must lie in [0, L]");
  require(std::isfinite(t) && t >= 0.0, "fryba: t must be >= 0");
  const double xi = v * t / L;  // load position / L
  require(xi <= 1.0 + 1e-12, "fryba: the load has left the span (v t > L)");

  constexpr double pi = std::numbers::pi;
  const double sqrt_EI_m = std::sqrt(EI / m);
  const double force = 2.0 * Q / (m * L);
  double w = 0.0;
  for (int jj = modes; jj >= 1; --jj) {  // small terms first
    const double j = static_cast<double>(jj);
    const double kj = j * pi / L;
    const double om = kj * kj * sqrt_EI_m;  // ω_j
    const double Om = kj * v;               // Ω_j
    const double Om_t = j * pi * xi;        // Ω_j t
    const double om_t = om * t;
    const double diff = om - Om, sum = om + Om;
    double G;  // [sin Ωt − (Ω/ω) sin ωt] / (ω² − Ω²)
    if (std::abs(diff) > 0.5 * om) {
      G = (std::sin(Om_t) - (Om / om) * std::sin(om_t)) / (diff * sum);
    } else {
      const double z = 0.5 * diff * t;
      const double sinc = (std::abs(z) < 1e-8) ? 1.0 - z * z / 6.0 : std::sin(z) / z;
      G = (std::sin(om_t) / om - t * std::cos(0.5 * (om_t + Om_t)) * sinc) / sum;
    }
    w += force * G * std::sin(j * pi * x / L);
  }
  return w;
}

}  // namespace trackdyn::reference
