#include "integrator/schemes.hpp"
#include "io/text.hpp"

#include "integrator/stability.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace trackdyn::integrator {

namespace {

void require_in(const char* what, double x, double lower, double upper, const char* range) {
  if (!(std::isfinite(x) && x >= lower && x <= upper))
    throw std::invalid_argument(std::string(what) + " = " + io::number_text(x, 6) + " is outside its range " +
                                range);
}

// A member of the generalised-alpha family from its four weights.
SchemeChoice member(SchemeKind kind, double alpha_m, double alpha_f, double gamma, double beta) {
  SchemeChoice s;
  s.kind = kind;
  s.alpha_m = alpha_m;
  s.alpha_f = alpha_f;
  s.gamma = gamma;
  s.beta = beta;
  return s;
}

}  // namespace

SchemeChoice newmark(double beta, double gamma) {
  if (!(std::isfinite(beta) && beta > 0.0 && beta <= 1.0))
    throw std::invalid_argument("newmark: beta = " + io::number_text(beta, 6) +
                                " is outside its range (0, 1]");
  require_in("newmark: gamma", gamma, 0.5, 1.5, "[0.5, 1.5]");
  if (!(2.0 * beta >= gamma))
    throw std::invalid_argument(
        "newmark: beta = " + io::number_text(beta, 6) + ", gamma = " + io::number_text(gamma, 6) +
        " is only conditionally stable; unconditional stability needs 2 beta >= gamma >= 1/2");
  return member(SchemeKind::newmark, 0.0, 0.0, gamma, beta);
}

SchemeChoice hht(double alpha) {
  require_in("hht: alpha", alpha, -1.0 / 3.0, 0.0, "[-1/3, 0]");
  return member(SchemeKind::hht, 0.0, -alpha, 0.5 - alpha, 0.25 * (1.0 - alpha) * (1.0 - alpha));
}

SchemeChoice generalized_alpha(double rho_inf) {
  require_in("generalized_alpha: rho_inf", rho_inf, 0.0, 1.0, "[0, 1]");
  const double am = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0), af = rho_inf / (rho_inf + 1.0);
  const double w = 1.0 - am + af;
  return member(SchemeKind::generalized_alpha, am, af, 0.5 - am + af, 0.25 * w * w);
}

SchemeChoice zhai(double psi, double phi) {
  require_in("zhai: psi", psi, 0.0, 1.0, "[0, 1]");
  require_in("zhai: phi", phi, 0.5, 1.0, "[0.5, 1] (phi < 1/2 grows for every time step)");
  if (!(zhai_critical_omega(psi, phi) > 0.0))
    throw std::invalid_argument("zhai: psi = " + io::number_text(psi, 6) +
                                ", phi = " + io::number_text(phi, 6) +
                                " is unstable for every time step (psi = phi = 0.5 is the usual choice)");
  SchemeChoice s;
  s.kind = SchemeKind::zhai;
  s.zhai_psi = psi;
  s.zhai_phi = phi;
  return s;
}

std::string scheme_name(SchemeKind kind) {
  switch (kind) {
    case SchemeKind::newmark:
      return "newmark";
    case SchemeKind::hht:
      return "hht";
    case SchemeKind::generalized_alpha:
      return "generalized_alpha";
    case SchemeKind::zhai:
      return "zhai";
  }
  return "unknown";
}

ImplicitCoefficients implicit_coefficients(const SchemeChoice& scheme, double dt) {
  if (scheme.kind == SchemeKind::zhai)
    throw std::invalid_argument("implicit_coefficients: zhai is an explicit scheme (use zhai_coefficients)");
  if (!(std::isfinite(dt) && dt > 0.0))
    throw std::invalid_argument("implicit_coefficients: time step " + io::number_text(dt, 6) +
                                " must be > 0");
  if (!(scheme.beta > 0.0)) throw std::invalid_argument("implicit_coefficients: beta must be > 0");
  if (!(scheme.alpha_f < 1.0)) throw std::invalid_argument("implicit_coefficients: alpha_f must be < 1");
  const double b = scheme.beta, g = scheme.gamma, am = scheme.alpha_m, af = scheme.alpha_f;
  const double a0 = 1.0 / (b * dt * dt), a1 = g / (b * dt), a2 = 1.0 / (b * dt), a3 = 1.0 / (2.0 * b) - 1.0,
               a4 = g / b - 1.0, a5 = 0.5 * dt * (g / b - 2.0);
  const double cm = (1.0 - am) / (1.0 - af);
  ImplicitCoefficients c;
  c.dt = dt;
  c.beta = b;
  c.gamma = g;
  c.alpha_m = am;
  c.alpha_f = af;
  c.mass = cm * a0;
  c.damping = a1;
  c.c_f = af / (1.0 - af);
  c.m_u = cm * a0;
  c.m_v = cm * a2;
  c.m_a = cm * a3 - am / (1.0 - af);
  c.c_u = a1;
  c.c_v = a4 - c.c_f;
  c.c_a = a5;
  c.vel_du = a1;
  c.vel_v = -a4;
  c.vel_a = -a5;
  c.acc_du = a0;
  c.acc_v = -a2;
  c.acc_a = -a3;
  c.pred_v = dt;
  c.pred_a = 0.5 * dt * dt;
  return c;
}

ZhaiCoefficients zhai_coefficients(const SchemeChoice& scheme, double dt, bool first) {
  if (scheme.kind != SchemeKind::zhai)
    throw std::invalid_argument("zhai_coefficients: the scheme is not zhai (" + scheme_name(scheme.kind) +
                                ")");
  if (!(std::isfinite(dt) && dt > 0.0))
    throw std::invalid_argument("zhai_coefficients: time step " + io::number_text(dt, 6) + " must be > 0");
  const double psi = first ? 0.0 : scheme.zhai_psi, phi = first ? 0.0 : scheme.zhai_phi;
  ZhaiCoefficients z;
  z.u_v = dt;
  z.u_a = (0.5 + psi) * dt * dt;
  z.u_aold = -psi * dt * dt;
  z.v_a = (1.0 + phi) * dt;
  z.v_aold = -phi * dt;
  return z;
}

}  // namespace trackdyn::integrator
