// Small builders shared by the engine tests: seed-like models of any length, mesh and time step.
#pragma once

#include "engine/simulation.hpp"
#include "plugin/registry.hpp"
#include "recorder/recorder.hpp"

#include <memory>
#include <vector>

namespace trackdyn::testing {

inline constexpr double kEI = 210e9 * 30.55e-6;  // UIC60, N m^2
inline constexpr double kRailMass = 60.21;       // kg/m
inline constexpr double kSpeed = 200.0 / 3.6;    // m/s

inline const plugin::Registry& builtin_registry() {
  static const plugin::Registry registry({TRACKDYN_BUILTIN_PLUGIN_DIR});
  return registry;
}

/// The seed paper's Zener ERS (docs/design.md §6 conventions).
inline std::shared_ptr<const plugin::LawInstance> seed_zener() {
  // k1_0, k2_0, c2_0, P0, x, preload_measure (per_unit_length), reference_length, form (incremental)
  const std::vector<double> values{62e6, 9.6e6, 0.7e6, 64e3, 0.21, 0.0, 1.0, 0.0};
  return builtin_registry().find("zener_preload").create(values);
}

/// A seed-like passage: UIC60 rail of length L on the linear (80 MN/m^2, 1e3 N s/m^2) or the
/// non-linear ERS foundation, half wheelset 750 kg / 55 kN at 200 km/h, contact 1e9 N/m.
inline engine::SimulationSetup seed_setup(double length, double h, double dt, bool nonlinear,
                                          double duration = -1.0) {
  engine::SimulationSetup s;
  s.track.mesh = track::Mesh::uniform(length, h);
  s.track.rail = {kEI, kRailMass};
  s.track.rayleigh_beta = 2e-5;
  if (nonlinear) {
    s.track.nodal_law = seed_zener();
  } else {
    s.track.winkler_stiffness = 80e6;
    s.track.winkler_damping = 1e3;
  }
  s.vehicle = std::make_shared<vehicle::Wheelset>(750.0, 55e3, kSpeed, 0.0);
  s.contact = {contact::ContactKind::linear, 1e9};
  s.dt = dt;
  const double T = duration > 0.0 ? duration : length / kSpeed;
  s.steps = static_cast<std::size_t>(std::llround(T / dt));
  return s;
}

/// Keeps what a test needs of every step: time, wheel position, contact force, rail deflection
/// under the wheel and at a probe.
class TraceRecorder final : public recorder::Recorder {
 public:
  explicit TraceRecorder(double probe) : probe_(probe) {}
  void record(const recorder::StepView& v) override {
    t.push_back(v.time);
    x_wheel.push_back(v.contact_position[0]);
    contact_force.push_back(v.contact_force[0]);
    w_under_wheel.push_back(v.contact_rail_deflection[0]);
    w_probe.push_back(v.rail_field(v.u, probe_));
    z_wheel.push_back(v.z[0]);
  }
  std::vector<double> t, x_wheel, contact_force, w_under_wheel, w_probe, z_wheel;

 private:
  double probe_;
};

/// Run a setup and return the trace at `probe`.
inline TraceRecorder run_trace(const engine::SimulationSetup& setup, double probe) {
  engine::Simulation sim(setup);
  TraceRecorder trace(probe);
  recorder::Recorder* recs[] = {&trace};
  sim.run(recs);
  return trace;
}

}  // namespace trackdyn::testing
