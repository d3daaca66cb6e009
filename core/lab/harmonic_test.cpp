#include "lab/harmonic_test.hpp"

#include "foundation/law_host.hpp"
#include "io/interrupt.hpp"
#include "lab/periodic_fit.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>

namespace trackdyn::lab {

namespace {
constexpr double kBeta = 0.25, kGamma = 0.5;  // Newmark average acceleration
}

HarmonicResult run_harmonic_test(const plugin::LawInstance& law, const HarmonicTest& test) {
  io::throw_if_interrupted();  // one lab case is short: SIGINT/SIGTERM stop between cases
  if (!(test.sample_length > 0.0) || !(test.frequency > 0.0) || test.cycles < 1 ||
      test.steps_per_cycle < 16 || test.settle_cycles < 0 || test.steady_tolerance < 0.0 ||
      test.max_cycles < test.settle_cycles + test.cycles)
    throw std::invalid_argument(
        "harmonic test: sample length, frequency, cycles, steps per cycle, steady tolerance or max cycles "
        "out of range");
  const std::shared_ptr<const plugin::LawInstance> shared(&law, [](const plugin::LawInstance*) {});
  foundation::LawHost host(shared, {test.sample_length});
  if (test.shift.active())
    host.set_temperature_shift(test.shift.a(test.temperature), test.shift.b(test.temperature));
  const double w = 2.0 * M_PI * test.frequency;
  const double dt = 1.0 / (test.frequency * test.steps_per_cycle);
  const double a0 = 1.0 / (kBeta * dt * dt), a1 = kGamma / (kBeta * dt), a2 = 1.0 / (kBeta * dt);
  const double a3 = 1.0 / (2.0 * kBeta) - 1.0, a4 = kGamma / kBeta - 1.0,
               a5 = 0.5 * dt * (kGamma / kBeta - 2.0);
  const double M = test.mass;
  const bool displacement_control = test.control == Control::displacement;

  double u = 0.0, v = 0.0, acc = 0.0, t = 0.0;
  const auto ramp_steps = static_cast<long>(std::ceil(test.preload_ramp / dt));
  const auto hold_steps = static_cast<long>(std::ceil(test.preload_hold / dt));
  const long preload_steps = ramp_steps + hold_steps;
  const double t_h0 = static_cast<double>(preload_steps) * dt;
  const double force_scale = std::max({std::abs(test.preload), std::abs(test.amplitude), 1.0});

  HarmonicResult r;
  double u_preload = 0.0;
  double fa = 0.0;  // actuator force of the current step (force control)
  auto fail = [&](const std::string& why) {
    throw std::runtime_error("lab test of law '" + law.law().name() + "' (" + std::to_string(test.frequency) +
                             " Hz, preload " + std::to_string(test.preload) +
                             " N) failed at t = " + std::to_string(t) + " s: " + why);
  };
  auto advance = [&](long step) {
    t = static_cast<double>(step) * dt;
    const bool harmonic = step > preload_steps;
    const double tau = t - t_h0;
    double u_new;
    if (harmonic && displacement_control) {
      u_new = u_preload + test.amplitude * std::sin(w * tau);
      host.u()[0] = u_new;
      host.v()[0] = test.amplitude * w * std::cos(w * tau);
      if (host.evaluate(dt) != TD_OK) fail(host.message());
    } else {
      fa = step <= ramp_steps ? test.preload * static_cast<double>(step) / static_cast<double>(ramp_steps)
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
    const double v_new =
        harmonic && displacement_control ? host.v()[0] : a1 * (u_new - u) - a4 * v - a5 * acc;
    u = u_new;
    v = v_new;
    acc = a_new;
    host.commit();
  };

  for (long step = 1; step <= preload_steps; ++step) advance(step);
  u_preload = u;
  r.static_displacement = u;

  // Harmonic part: settle, then windows of `cycles` cycles until steady (or one window).
  long step = preload_steps;
  auto run_cycles = [&](int n, bool record) {
    const long steps = static_cast<long>(n) * test.steps_per_cycle;
    if (record) {
      r.t.clear(), r.u.clear(), r.f.clear();
      r.t.reserve(static_cast<std::size_t>(steps));
      r.u.reserve(static_cast<std::size_t>(steps));
      r.f.reserve(static_cast<std::size_t>(steps));
    }
    for (long k = 0; k < steps; ++k) {
      advance(++step);
      if (record) {
        r.t.push_back(t);
        r.u.push_back(u);
        r.f.push_back(host.force()[0]);
      }
    }
    r.harmonic_cycles += n;
  };
  run_cycles(test.settle_cycles, false);
  HarmonicQuantities q;
  for (int window = 0;; ++window) {
    run_cycles(test.cycles, true);
    // The steady-state check needs K* and U1 only; the full set is extracted from the last window.
    const HarmonicQuantities next = fit_periodic(r.t, r.u, r.f, test.frequency, {.peak_to_peak = false});
    if (window > 0) {
      r.steady_change =
          std::max(std::abs(next.K - q.K) / std::abs(next.K), std::abs(next.U1 - q.U1) / std::abs(next.U1));
    }
    q = next;
    if (test.steady_tolerance == 0.0 || (window > 0 && r.steady_change <= test.steady_tolerance)) break;
    if (r.harmonic_cycles + test.cycles > test.max_cycles)
      fail("no steady state within max_cycles = " + std::to_string(test.max_cycles) +
           " cycles: K* and U1 still change by " + std::to_string(r.steady_change) +
           " between windows (steady_tolerance = " + std::to_string(test.steady_tolerance) +
           "); raise max_cycles or steady_tolerance");
  }
  q = fit_periodic(r.t, r.u, r.f, test.frequency);
  r.k_storage = q.K.real();
  r.k_loss = q.K.imag();
  r.k_abs = std::abs(q.K);
  r.loss_factor = q.loss_factor;
  r.k_eq = q.k_eq;
  r.c_eq = q.c_eq;
  r.displacement_amplitude = std::abs(q.U1);
  r.force_amplitude = std::abs(q.F1);
  r.loop_energy = q.loop_energy;
  r.c_energy = q.c_energy;
  r.k_secant = q.k_secant;
  if (!displacement_control) {
    // The actuator's first harmonic is known exactly: A sin(w (t - t_h0)) = Re(-i A e^{-i w t_h0} e^{i w t}).
    const std::complex<double> Fa1 =
        std::complex<double>(0.0, -test.amplitude) * std::exp(std::complex<double>(0.0, -w * t_h0));
    r.receptance = q.U1 / Fa1;
  }
  return r;
}

}  // namespace trackdyn::lab
