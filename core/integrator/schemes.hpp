// The time-integration schemes of trackdyn as plain data and plain coefficients: the generalised-alpha
// family (Newmark and HHT-alpha are members) and Zhai's explicit two-step method. No virtual call:
// an engine computes the coefficients once, before its time loop, and codes against the formulas
// stated here. See core/integrator/README.md for the measured orders, damping and stability.
//
// Equation of motion (all SI: u [m or rad], v = du/dt, a = d2u/dt2, M [kg], C [N s/m], K [N/m],
// f(u, v) a nonlinear internal force [N] such as supports and contact, F(t) the external load [N];
// the sign convention is the model's, e.g. rail w and vehicle z positive downward):
//     M a + C v + K u + f(u, v) = F(t).
//
// ---- Generalised-alpha family (Chung & Hulbert 1993), weighted-equilibrium form ----------------
//   (1 - am) M a_{n+1} + am M a_n + (1 - af) [C v_{n+1} + K u_{n+1} + f_{n+1}]
//                                 + af [C v_n + K u_n + f_n] = (1 - af) F_{n+1} + af F_n      (GA)
//   u_{n+1} = u_n + dt v_n + dt^2 ((1/2 - beta) a_n + beta a_{n+1})                        (N1)
//   v_{n+1} = v_n + dt ((1 - gamma) a_n + gamma a_{n+1})                                   (N2)
// with am = alpha_m, af = alpha_f the weights of the OLD state (Chung & Hulbert's sign: the
// equation holds at t_{n+1-af}). Members (SchemeChoice makers below):
//   newmark(beta, gamma): am = af = 0 (Newmark 1959). Unconditionally stable iff 2 beta >= gamma
//       >= 1/2; second order iff gamma = 1/2; average acceleration (1/4, 1/2) has no numerical
//       damping.
//   hht(alpha), Hilber's alpha in [-1/3, 0] (Hilber, Hughes & Taylor 1977, whose equation reads
//       M a_{n+1} + (1 + alpha) K u_{n+1} - alpha K u_n = F(t_{n+1+alpha})): am = 0, af = -alpha,
//       gamma = 1/2 - alpha, beta = (1 - alpha)^2 / 4. Spectral radius at infinity
//       rho_inf = (1 + alpha) / (1 - alpha) (1/2 at alpha = -1/3; checked in the tests).
//   generalized_alpha(rho_inf), rho_inf in [0, 1] the spectral radius as omega dt -> infinity
//       (Chung & Hulbert 1993, their optimal high-frequency dissipation): am = (2 rho_inf - 1) / (rho_inf +
//       1), af = rho_inf / (rho_inf + 1), gamma = 1/2 - am + af, beta = (1 - am + af)^2 / 4. rho_inf = 1 is
//       average acceleration in weighted form (am = af = 1/2), rho_inf = 0 annihilates the highest modes in
//       one step. Second order and unconditionally stable.
//   Cross-checked against the PETSc TSALPHA2 and OpenSees GeneralizedAlpha documentation
//   (OpenSees writes alpha_F = 1 - af, alpha_M = 1 - am).
//
// ---- Implicit step (ImplicitCoefficients), (GA) divided by (1 - af) ---------------------------
// Substituting a_{n+1}, v_{n+1} from (N1, N2) as functions of u_{n+1} gives, for the unknown u_{n+1},
//     K_eff u_{n+1} + f(u_{n+1}, v_{n+1}) = r,
//     K_eff = K + mass M + damping C,   mass = (1 - am)/(1 - af) a0,  damping = a1,
//     r     = F_{n+1} + M hm + C hc - c_f (K u_n + f_n - F_n),   c_f = af / (1 - af),
//     hm    = m_u u_n + m_v v_n + m_a a_n,    hc = c_u u_n + c_v v_n + c_a a_n,
// with the Newmark constants a0 = 1/(beta dt^2), a1 = gamma/(beta dt), a2 = 1/(beta dt),
// a3 = 1/(2 beta) - 1, a4 = gamma/beta - 1, a5 = dt (gamma/beta - 2)/2 and cm = (1 - am)/(1 - af):
//     m_u = cm a0,  m_v = cm a2,  m_a = cm a3 - am/(1 - af),
//     c_u = a1,     c_v = a4 - c_f,  c_a = a5             (the -c_f C v_n term is folded into c_v).
// The tangent of f (and of the contact) enters with weight 1:
//     d(residual)/du_{n+1} = K_eff + df/du + damping df/dv.
// Trial velocity of a trial u_{n+1} (exact, used by f during the iteration and as v_{n+1} at the end):
//     v_{n+1} = vel_du (u_{n+1} - u_n) + vel_v v_n + vel_a a_n,  vel_du = a1, vel_v = -a4, vel_a = -a5.
// Acceleration after convergence:
//     a_{n+1} = acc_du (u_{n+1} - u_n) + acc_v v_n + acc_a a_n,  acc_du = a0, acc_v = -a2, acc_a = -a3.
// Predictor (first iterate; the zero-acceleration-increment predictor, a_{n+1} = a_n in (N1)):
//     u_pred = u_n + pred_v v_n + pred_a a_n,  pred_v = dt, pred_a = dt^2 / 2.
// Start: a_0 from the equation of motion, M a_0 = F_0 - C v_0 - K u_0 - f(u_0, v_0).
// For am = af = 0 these are Newmark's (beta, gamma) coefficients. Both engines step with these.
//
// ---- Zhai's explicit two-step method (Zhai 1996) -----------------------------------------------
// W.-M. Zhai, "Two simple fast integration methods for large-scale dynamic problems in
// engineering", Int. J. Numer. Methods Eng. 39 (1996) 4199-4214:
//     u_{n+1} = u_n + dt v_n + (1/2 + psi) dt^2 a_n - psi dt^2 a_{n-1},
//     v_{n+1} = v_n + (1 + phi) dt a_n - phi dt a_{n-1},
//     a_{n+1} = M^{-1} (F_{n+1} - C v_{n+1} - K u_{n+1} - f(u_{n+1}, v_{n+1}))   (explicit),
// first step (no a_{-1}) with psi = phi = 0. psi = phi = 1/2 is the usual choice.
// Accuracy (Taylor expansion, measured in the tests): the v update has the local error
// (phi - 1/2) dt^2 da/dt, the u update (psi - 1/6) dt^3 da/dt: second order iff phi = 1/2, first
// order otherwise. Stability (undamped, state (u_n, dt v_n, dt^2 a_{n-1}), Omega = omega dt), the
// characteristic polynomial of the amplification matrix is
//     P(l) = l^3 - 2 l^2 + l + Omega^2 [(1/2 + psi) l^2 + (1/2 + phi - 2 psi) l + (psi - phi)].
// For psi = phi = 1/2: P(l) = l (l^2 - (2 - Omega^2) l + 1), the central-difference polynomial:
// |l| = 1 (no numerical damping) for Omega < 2 and a root below -1 beyond, i.e.
//     dt <= Omega_crit / omega_max  with  Omega_crit = 2   (psi = phi = 1/2, exact),
// numerical frequency omega_bar dt = 2 asin(Omega/2). psi = phi = p in [1/2, 1]: Omega_crit =
// sqrt(2/p) (from P(-1) = 0). Other (psi, phi): zhai_critical_omega() (stability.hpp) applies the
// Schur-Cohn conditions to P, e.g. (1/2, 0.6): 0.953, (1/2, 1): 0.816 -- phi > 1/2 damps but costs
// half the step. phi < 1/2, or phi = 1/2 with psi < 1/2, grows for every dt.
#pragma once

#include "integrator/scheme.hpp"

#include <string>

namespace trackdyn::integrator {

/// Newmark (alpha_m = alpha_f = 0). Throws std::invalid_argument unless 0 < beta <= 1,
/// 1/2 <= gamma <= 3/2 and 2 beta >= gamma (unconditional stability).
[[nodiscard]] SchemeChoice newmark(double beta = 0.25, double gamma = 0.5);
/// HHT-alpha with Hilber's alpha in [-1/3, 0] (alpha = 0 is average acceleration). Throws
/// std::invalid_argument outside that range.
[[nodiscard]] SchemeChoice hht(double alpha);
/// Generalised-alpha with the spectral radius at infinity rho_inf in [0, 1]. Throws
/// std::invalid_argument outside that range.
[[nodiscard]] SchemeChoice generalized_alpha(double rho_inf);
/// Zhai's explicit method; psi in [0, 1], phi in [1/2, 1] (phi < 1/2 is unstable for every dt).
/// Throws std::invalid_argument outside, or if the pair is unstable for every time step.
[[nodiscard]] SchemeChoice zhai(double psi = 0.5, double phi = 0.5);

/// "newmark", "hht", "generalized_alpha", "zhai".
[[nodiscard]] std::string scheme_name(SchemeKind kind);
/// True for the implicit members of the generalised-alpha family.
[[nodiscard]] inline bool is_implicit(const SchemeChoice& s) { return s.kind != SchemeKind::zhai; }

/// Coefficients of the implicit step (formulas in the header comment), computed once per dt.
struct ImplicitCoefficients {
  double dt = 0.0, beta = 0.0, gamma = 0.0, alpha_m = 0.0, alpha_f = 0.0;
  double mass = 0.0;     ///< 1/s^2: K_eff = K + mass M + damping C
  double damping = 0.0;  ///< 1/s: also dv_{n+1}/du_{n+1}, the weight of df/dv in the tangent
  double m_u = 0.0, m_v = 0.0, m_a = 0.0;  ///< hm = m_u u_n + m_v v_n + m_a a_n  (1/s^2, 1/s, -)
  double c_u = 0.0, c_v = 0.0, c_a = 0.0;  ///< hc = c_u u_n + c_v v_n + c_a a_n  (1/s, -, s)
  double c_f = 0.0;                        ///< r -= c_f (K u_n + f_n - F_n); af / (1 - af)
  double vel_du = 0.0, vel_v = 0.0,
         vel_a = 0.0;  ///< v_{n+1} = vel_du (u_{n+1} - u_n) + vel_v v_n + vel_a a_n
  double acc_du = 0.0, acc_v = 0.0,
         acc_a = 0.0;                 ///< a_{n+1} = acc_du (u_{n+1} - u_n) + acc_v v_n + acc_a a_n
  double pred_v = 0.0, pred_a = 0.0;  ///< u_pred = u_n + pred_v v_n + pred_a a_n

  [[nodiscard]] double trial_velocity(double u_new, double u, double v, double a) const {
    return vel_du * (u_new - u) + vel_v * v + vel_a * a;
  }
  [[nodiscard]] double acceleration(double u_new, double u, double v, double a) const {
    return acc_du * (u_new - u) + acc_v * v + acc_a * a;
  }
  [[nodiscard]] double predict(double u, double v, double a) const { return u + pred_v * v + pred_a * a; }
};

/// The implicit step's coefficients for a scheme of the generalised-alpha family and a time step
/// dt > 0 [s]. Throws std::invalid_argument for zhai, dt <= 0, beta <= 0 or alpha_f >= 1.
[[nodiscard]] ImplicitCoefficients implicit_coefficients(const SchemeChoice& scheme, double dt);

/// Coefficients of Zhai's explicit step for one step: first = true (no a_{n-1}) uses psi = phi = 0.
///   u_{n+1} = u_n + u_v v_n + u_a a_n + u_aold a_{n-1},  v_{n+1} = v_n + v_a a_n + v_aold a_{n-1}.
struct ZhaiCoefficients {
  double u_v = 0.0, u_a = 0.0, u_aold = 0.0;  ///< s, s^2, s^2
  double v_a = 0.0, v_aold = 0.0;             ///< s, s
};
[[nodiscard]] ZhaiCoefficients zhai_coefficients(const SchemeChoice& scheme, double dt, bool first);

}  // namespace trackdyn::integrator
