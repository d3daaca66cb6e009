#include "lab/harmonic_test.hpp"

#include "foundation/law_host.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>

namespace trackdyn::lab {

namespace {
constexpr double kBeta = 0.25, kGamma = 0.5;  // Newmark average acceleration
}

HarmonicResult run_harmonic_test(const plugin::LawInstance& law, const HarmonicTest& test) {
  if (!(test.sample_length > 0.0) || !(test.frequency > 0.0) || test.cycles < 1 || test.steps_per_cycle < 16)
    throw std::invalid_argument(
        "harmonic test: sample length, frequency, cycles or steps per cycle out of range");
  const std::shared_ptr<const plugin::LawInstance> shared(&law, [](const plugin::LawInstance*) {});
  foundation::LawHost host(shared, {test.sample_length});
  const double w = 2.0 * M_PI * test.frequency;
  const double dt = 1.0 / (test.frequency * test.steps_per_cycle);
  const double a0 = 1.0 / (kBeta * dt * dt), a1 = kGamma / (kBeta * dt), a2 = 1.0 / (kBeta * dt);
  const double a3 = 1.0 / (2.0 * kBeta) - 1.0, a4 = kGamma / kBeta - 1.0,
               a5 = 0.5 * dt * (kGamma / kBeta - 2.0);
  const double M = test.mass;

  double u = 0.0, v = 0.0, acc = 0.0, t = 0.0;
  const auto ramp_steps = static_cast<long>(std::ceil(test.preload_ramp / dt));
  const auto hold_steps = static_cast<long>(std::ceil(test.preload_hold / dt));
  const long harmonic_steps = static_cast<long>(test.settle_cycles + test.cycles) * test.steps_per_cycle;
  const long window_start =
      ramp_steps + hold_steps + static_cast<long>(test.settle_cycles) * test.steps_per_cycle;
  const long total = ramp_steps + hold_steps + harmonic_steps;
  const double t_h0 = static_cast<double>(ramp_steps + hold_steps) * dt;
  const double force_scale = std::max({std::abs(test.preload), std::abs(test.amplitude), 1.0});

  HarmonicResult r;
  double u_preload = 0.0;
  auto fail = [&](const std::string& why) {
    throw std::runtime_error("lab test of law '" + law.law().name() + "' (" + std::to_string(test.frequency) +
                             " Hz, preload " + std::to_string(test.preload) +
                             " N) failed at t = " + std::to_string(t) + " s: " + why);
  };
  for (long step = 1; step <= total; ++step) {
    t = static_cast<double>(step) * dt;
    const bool harmonic = step > ramp_steps + hold_steps;
    const double tau = t - t_h0;
    double u_new;
    if (harmonic && test.control == Control::displacement) {
      u_new = u_preload + test.amplitude * std::sin(w * tau);
      host.u()[0] = u_new;
      host.v()[0] = test.amplitude * w * std::cos(w * tau);
      if (host.evaluate(dt) != TD_OK) fail(host.message());
    } else {
      double fa = step <= ramp_steps
                      ? test.preload * static_cast<double>(step) / static_cast<double>(ramp_steps)
                      : test.preload;
      if (harmonic) fa += test.amplitude * std::sin(w * tau);
      // Newton on R(u) = M a(u) + F(u, v(u)) - F_a.
      u_new = u + dt * v + 0.5 * dt * dt * acc;
      bool converged = false;
      for (int it = 0; it < 60; ++it) {
        const double a_new = a0 * (u_new - u) - a2 * v - a3 * acc;
        const double v_new = a1 * (u_new - u) - a4 * v - a5 * acc;
        host.u()[0] = u_new;
        host.v()[0] = v_new;
        if (host.evaluate(dt) != TD_OK) fail(host.message());
        const double res = M * a_new + host.force()[0] - fa;
        const double tangent = M * a0 + host.dfdu()[0] + a1 * host.dfdv()[0];
        if (std::abs(res) <= 1e-10 * force_scale) {
          converged = true;
          break;
        }
        if (!(tangent > 0.0)) fail("non-positive tangent " + std::to_string(tangent) + " N/m");
        u_new -= res / tangent;
      }
      if (!converged) fail("the sample's equilibrium iteration did not converge in 60 iterations");
    }
    const double a_new = a0 * (u_new - u) - a2 * v - a3 * acc;
    const double v_new = harmonic && test.control == Control::displacement
                             ? host.v()[0]
                             : a1 * (u_new - u) - a4 * v - a5 * acc;
    u = u_new;
    v = v_new;
    acc = a_new;
    host.commit();
    if (step == ramp_steps + hold_steps) {
      u_preload = u;
      r.static_displacement = u;
    }
    if (step > window_start) {
      r.t.push_back(t);
      r.u.push_back(u);
      r.f.push_back(host.force()[0]);
    }
  }

  // First harmonic over whole periods.
  const auto n = static_cast<double>(r.t.size());
  std::complex<double> U1{0.0, 0.0}, F1{0.0, 0.0};
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    const std::complex<double> e = std::exp(std::complex<double>(0.0, -w * (r.t[k] - t_h0)));
    U1 += r.u[k] * e;
    F1 += r.f[k] * e;
  }
  U1 *= 2.0 / n;
  F1 *= 2.0 / n;
  const std::complex<double> K = F1 / U1;
  r.k_storage = K.real();
  r.k_loss = K.imag();
  r.k_abs = std::abs(K);
  r.loss_factor = K.imag() / K.real();
  r.k_eq = K.real();
  r.c_eq = K.imag() / w;
  r.displacement_amplitude = std::abs(U1);
  r.force_amplitude = std::abs(F1);
  // Loop energy: closed trapezoidal integral of F du over the window, per cycle.
  double W = 0.0;
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    const std::size_t k1 = (k + 1) % r.t.size();
    W += 0.5 * (r.f[k] + r.f[k1]) * (r.u[k1] - r.u[k]);
  }
  r.loop_energy = W / static_cast<double>(test.cycles);
  r.c_energy = r.loop_energy / (M_PI * w * r.displacement_amplitude * r.displacement_amplitude);
  const auto [umin, umax] = std::minmax_element(r.u.begin(), r.u.end());
  const auto [fmin, fmax] = std::minmax_element(r.f.begin(), r.f.end());
  r.k_secant = (*fmax - *fmin) / (*umax - *umin);
  return r;
}

}  // namespace trackdyn::lab
