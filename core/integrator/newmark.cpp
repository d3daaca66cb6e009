#include "integrator/newmark.hpp"

#include <stdexcept>

namespace trackdyn::integrator {

Newmark::Newmark(double dt, double beta, double gamma) : dt_(dt), beta_(beta), gamma_(gamma) {
  if (!(dt > 0.0)) throw std::invalid_argument("newmark: time step must be > 0");
  if (!(beta > 0.0)) throw std::invalid_argument("newmark: beta must be > 0");
  a0_ = 1.0 / (beta * dt * dt);
  a1_ = gamma / (beta * dt);
  a2_ = 1.0 / (beta * dt);
  a3_ = 1.0 / (2.0 * beta) - 1.0;
  a4_ = gamma / beta - 1.0;
  a5_ = 0.5 * dt * (gamma / beta - 2.0);
}

void Newmark::history(std::span<const double> u, std::span<const double> v, std::span<const double> a,
                      std::span<double> hm, std::span<double> hc) const {
  for (std::size_t i = 0; i < u.size(); ++i) {
    hm[i] = a0_ * u[i] + a2_ * v[i] + a3_ * a[i];
    hc[i] = a1_ * u[i] + a4_ * v[i] + a5_ * a[i];
  }
}

void Newmark::finish(std::span<const double> u_new, std::span<const double> u, std::span<double> v,
                     std::span<double> a) const {
  for (std::size_t i = 0; i < u.size(); ++i) {
    const double a_new = a0_ * (u_new[i] - u[i]) - a2_ * v[i] - a3_ * a[i];
    v[i] += dt_ * ((1.0 - gamma_) * a[i] + gamma_ * a_new);
    a[i] = a_new;
  }
}

}  // namespace trackdyn::integrator
