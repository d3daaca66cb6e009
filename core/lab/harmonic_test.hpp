// The virtual lab bench: a harmonic test of one resilient sample through the engine's law host
// (the same code path as a track support), and the quantities a lab extracts from it.
//
// The sample (length L, m) carries an optional rigid mass M (kg). Force control: the actuator
// force is F_a(t) = ramp(t) P + F_amp sin(w t) after the preload is held; displacement control:
// u(t) = u_P + U sin(w t), with u_P the displacement the preload produced. The sample force is
// the law's force F (N, + = compression), u its compression (m). Time integration: Newmark
// average acceleration with a local Newton iteration on the single DOF (|residual| <= 1e-10 of
// the force scale).
//
// Extraction over the last `cycles` whole periods by lab/periodic_fit.hpp (per sample; divide
// by L for per unit length): first-harmonic K* = F1/U1 (k', k'', |K*|, loss factor), the seed
// paper's k_eq = k' and c_eq = k''/w, loop damping c_W = W/(pi w |U1|^2) and peak-to-peak
// stiffness k_pp. For a linear viscoelastic law c_W = c_eq and k_pp = |K*|; for a non-linear one
// they differ. Under force control the receptance U1/Fa1 (m/N, Fa = actuator force) is also
// returned: with a mass M on a linear sample it equals 1/(K* - M w^2).
//
// Steady state: with steady_tolerance = 0 the window follows settle_cycles; with a tolerance,
// windows of `cycles` cycles are measured one after another (after settle_cycles) until K* and
// U1 change by less than the tolerance (relative) between consecutive windows, or max_cycles is
// reached (then the test fails with the last change).
#pragma once

#include "plugin/registry.hpp"
#include "temperature/shift.hpp"

#include <complex>
#include <memory>
#include <string>
#include <vector>

namespace trackdyn::lab {

enum class Control { force, displacement };

struct HarmonicTest {
  double sample_length = 0.75;  ///< m
  double preload = 0.0;         ///< N (static force on the sample)
  double amplitude = 0.0;       ///< N (force control) or m (displacement control)
  Control control = Control::force;
  double frequency = 1.0;  ///< Hz
  int cycles = 4;          ///< measured cycles
  int settle_cycles = 6;   ///< cycles before measuring
  double mass = 0.0;       ///< kg, rigid mass on the sample
  int steps_per_cycle = 400;
  double preload_ramp = 1.0;      ///< s, linear ramp of the preload
  double preload_hold = 2.0;      ///< s, hold before the harmonic starts (relaxation)
  double steady_tolerance = 0.0;  ///< relative change between windows; 0: fixed settle_cycles
  int max_cycles = 4000;          ///< harmonic cycles allowed to reach steady state
  /// Temperature of the sample (deg C) and the host's time–temperature shift (temperature/shift.hpp):
  /// the law runs at reduced time t / a_T with its force scaled by b_T. Inactive by default.
  double temperature = 20.0;
  temperature::Shift shift{};
};

struct HarmonicResult {
  double k_storage = 0.0, k_loss = 0.0;  ///< N/m, Re and Im of K*
  double k_abs = 0.0, loss_factor = 0.0;
  double k_eq = 0.0, c_eq = 0.0;                               ///< N/m, N s/m
  double c_energy = 0.0;                                       ///< N s/m, loop damping W/(pi w U^2)
  double k_secant = 0.0;                                       ///< N/m, peak-to-peak
  double loop_energy = 0.0;                                    ///< J per cycle
  double static_displacement = 0.0;                            ///< m, u at the end of the preload hold
  double displacement_amplitude = 0.0, force_amplitude = 0.0;  ///< |U1| m, |F1| N
  std::complex<double> receptance{0.0, 0.0};                   ///< U1/Fa1, m/N (force control)
  int harmonic_cycles = 0;                                     ///< cycles run after the preload
  double steady_change = 0.0;                                  ///< last window-to-window change
  std::vector<double> t, u, f;                                 ///< the measured window (s, m, N)
};

/// Run one test; throws std::runtime_error naming the law, time and cause on a failure.
[[nodiscard]] HarmonicResult run_harmonic_test(const plugin::LawInstance& law, const HarmonicTest& test);

}  // namespace trackdyn::lab
