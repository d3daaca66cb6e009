// Benchmarks: the free vibration of a simply supported beam from given initial fields (its first
// mode; a released static deflection from a file). References: the closed-form modal solutions
// (tests/support/modal_beam.hpp).
#include "benchmark.hpp"
#include "support/modal_beam.hpp"

using namespace trackdyn;
using namespace trackdyn::benchmarks;

namespace {
const reference::SimpleBeam kBridge{25.0, 8.323e9, 2303.0};

void first_mode_row(Mode mode) {
  // Expectation: from w = 10 mm sin(pi x / L) at rest, mid-span and quarter-span move as
  // 10 mm sin(pi x / L) cos(omega_1 t) over ten periods, within 1 % (peak) and 2 % (NRMS): the
  // finite-element frequency (h = 0.25 m, 100 elements) and Newmark's period error at 209 steps
  // per period are far below that.
  const std::string file = "scenarios/benchmarks/free_vibration.toml";
  const Trace tr = run_scenario(file, "mode_1");
  auto compare = [](const Trace& t) {
    Comparison c;
    for (std::size_t i = 0; i < t.t.size(); ++i) {
      c.x.push_back(t.probe[0][i]);
      c.ref.push_back(0.01 * std::cos(kBridge.omega(1) * t.t[i]));
    }
    return c;
  };
  const Comparison c = compare(tr);
  Row row("free_vibration_mode_1", "Free vibration of a simply supported beam in its first mode", mode);
  row.set("group", "Free vibration")
      .set("scenario", file)
      .set("variant", "mode_1")
      .set("compared", "mid-span deflection over ten periods from the first mode's shape at rest")
      .set("reference", "w = A sin(pi x / L) cos(omega_1 t), omega_1 = (pi / L)^2 sqrt(EI / m)")
      .set("source", "S.P. Timoshenko, D.H. Young, Vibration Problems in Engineering (simply supported beam)")
      .set("frequency_reference_Hz", kBridge.f1())
      .set("initial_acceleration_midspan_m_per_s2", tr.rail_a0[0])
      .set("initial_acceleration_reference_m_per_s2", 0.01 * std::pow(kBridge.omega(1), 2));
  row.metric(
      "initial mid-span acceleration (consistent start)",
      std::abs(tr.rail_a0[0] - 0.01 * std::pow(kBridge.omega(1), 2)) / (0.01 * std::pow(kBridge.omega(1), 2)),
      0.01, "relative error", tr.rail_a0[0], 0.01 * std::pow(kBridge.omega(1), 2), "m/s^2");
  compare_and_converge(row, file, "mode_1", tr, compare, 0.01, 0.02, "mid-span deflection");
  row.figure("time_s", "mid-span deflection (m)",
             {{"time_s", tr.t}, {"engine_m", c.x}, {"reference_m", c.ref}}, 2);
  row.write();
}

void release_row(Mode mode) {
  // Expectation: the static deflection under 1 MN at mid-span (given in released_beam.csv),
  // released at t = 0, vibrates as the sum of its modes (200 modes) at mid-span within 1 % (peak)
  // and 2 % (NRMS) over ten periods of the first mode.
  const std::string file = "scenarios/benchmarks/free_vibration.toml";
  const Trace tr = run_scenario(file, "release");
  auto compare = [](const Trace& t) {
    Comparison c;
    for (std::size_t i = 0; i < t.t.size(); ++i) {
      c.x.push_back(t.probe[0][i]);
      c.ref.push_back(reference::released_point_load_deflection(kBridge, 12.5, t.t[i], 1e6, 12.5, 200));
    }
    return c;
  };
  const Comparison c = compare(tr);
  Row row("free_vibration_release",
          "Free vibration of a released static deflection (given fields from a file)", mode);
  row.set("group", "Free vibration")
      .set("scenario", file)
      .set("variant", "release")
      .set("compared", "mid-span deflection over ten periods of the first mode after the release")
      .set("reference",
           "the static line's modal expansion, 2 P L^3 sin(j pi a / L) / (EI pi^4 j^4) per mode, each "
           "at its own frequency (200 modes)")
      .set("source",
           "S.P. Timoshenko, D.H. Young, Vibration Problems in Engineering (simply supported beam)");
  compare_and_converge(row, file, "release", tr, compare, 0.01, 0.02, "mid-span deflection");
  row.figure("time_s", "mid-span deflection (m)",
             {{"time_s", tr.t}, {"engine_m", c.x}, {"reference_m", c.ref}}, 20);
  row.write();
}

}  // namespace

TEST_CASE("validation_ci: benchmark: free vibration of a simply supported beam in its first mode") {
  first_mode_row(Mode::check);
}
TEST_CASE("validation_ci: benchmark: free vibration of a released static deflection") {
  release_row(Mode::check);
}
TEST_CASE("validation: benchmark: free vibration of a simply supported beam in its first mode, convergence") {
  first_mode_row(Mode::convergence);
}
TEST_CASE("validation: benchmark: free vibration of a released static deflection, convergence") {
  release_row(Mode::convergence);
}
