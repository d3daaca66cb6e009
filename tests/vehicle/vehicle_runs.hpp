// Helpers of the vehicle tests: a recorder that keeps the vehicle DOFs, every contact force and
// the rail deflection at a probe, step by step.
#pragma once

#include "engine/simulation.hpp"
#include "recorder/recorder.hpp"
#include "support/compare.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace trackdyn::testing {

class VehicleTrace final : public recorder::Recorder {
 public:
  explicit VehicleTrace(double probe) : probe_(probe) {}
  void record(const recorder::StepView& v) override {
    t.push_back(v.time);
    w_probe.push_back(v.rail_field(v.u, probe_));
    z.emplace_back(v.z.begin(), v.z.end());
    force.emplace_back(v.contact_force.begin(), v.contact_force.end());
  }
  std::vector<double> t, w_probe;
  std::vector<std::vector<double>> z, force;  ///< [step][dof], [step][contact]

 private:
  double probe_;
};

inline VehicleTrace run_vehicle(const engine::SimulationSetup& setup, double probe) {
  engine::Simulation sim(setup);
  VehicleTrace trace(probe);
  recorder::Recorder* recs[] = {&trace};
  sim.run(recs);
  return trace;
}

}  // namespace trackdyn::testing
