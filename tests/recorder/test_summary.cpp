// The summary metrics of a run (recorder/standard.hpp): the contact-force extremes count only the
// samples with the wheel on the rail, and a run of point forces reports force 0 as its "wheel".
#include "recorder/standard.hpp"

#include <doctest/doctest.h>

#include <vector>

using namespace trackdyn;

namespace {
/// A rail of 10 m (11 nodes, at rest) and one wheel at x with contact force f.
struct View {
  track::Mesh mesh = track::Mesh::uniform(10.0, 1.0);
  std::vector<double> u = std::vector<double>(22, 0.0), z{0.0}, f{0.0}, x{0.0}, w{0.0};
  std::vector<std::size_t> dof{0};
  recorder::StepView view(std::size_t step, double position, double force) {
    x[0] = position;
    f[0] = force;
    recorder::StepView v;
    v.step = step;
    v.time = 0.01 * static_cast<double>(step);
    v.mesh = &mesh;
    v.u = v.v = v.a = u;
    v.z = v.zd = v.zdd = z;
    v.contact_force = f;
    v.contact_position = x;
    v.contact_rail_deflection = w;
    v.contact_dof = dof;
    return v;
  }
};
}  // namespace

TEST_CASE("summary: min_contact_force_N ignores the samples after the wheel has left the rail") {
  // The wheel carries 50 ... 60 kN while on the rail; the last sample has it just past the end
  // (x > L), where it carries nothing: the minimum is 50 kN, not 0.
  View s;
  recorder::SummaryRecorder summary(10.0, 0.05, 0.01);
  summary.record(s.view(0, 0.0, 0.0));
  summary.record(s.view(1, 2.0, 60e3));
  summary.record(s.view(2, 5.0, 50e3));
  summary.record(s.view(3, 10.0, 55e3));
  summary.record(s.view(4, 10.0 + 1e-12, 0.0));
  const auto m = summary.metrics();
  CHECK(m["min_contact_force_N"] == 50e3);
  CHECK(m["max_contact_force_N"] == 60e3);
}

TEST_CASE("summary: point forces report force 0 as the wheel") {
  // No wheel: the contact-force extremes are the applied force's, the wheel displacement is the
  // rail deflection under it (here 1 mm, uniform).
  View s;
  std::fill(s.u.begin(), s.u.end(), 0.0);
  for (std::size_t i = 0; i < 11; ++i) s.u[2 * i] = 1e-3;
  std::vector<double> lx{5.0}, lf{70e3};
  recorder::SummaryRecorder summary(10.0, 0.05, 0.01);
  for (std::size_t step = 0; step < 3; ++step) {
    auto v = s.view(step, 0.0, 0.0);
    v.contact_force = v.contact_position = v.contact_rail_deflection = {};
    v.contact_dof = {};
    v.load_position = lx;
    v.load_force = lf;
    summary.record(v);
  }
  const auto m = summary.metrics();
  CHECK(m["max_contact_force_N"] == 70e3);
  CHECK(m["max_wheelset_displacement_m"] == doctest::Approx(1e-3).epsilon(1e-12));
  CHECK(m["mean_contact_deflection_m"] == doctest::Approx(1e-3).epsilon(1e-12));
}

TEST_CASE("summary: the contact window is an option, the seed's 14 m by default") {
  // The rail deflection under the wheel is 1 mm at x = 1 m (4 m from mid-span) and 3 mm at 4 m
  // (1 m from it): the default 14 m window averages both (2 mm), a 2 m window only the second.
  View s;
  const auto run = [&](const recorder::SummaryWindows& w) {
    recorder::SummaryRecorder summary(10.0, 0.05, 0.01, w);
    s.w[0] = 1e-3;
    summary.record(s.view(0, 1.0, 50e3));
    s.w[0] = 3e-3;
    summary.record(s.view(1, 4.0, 50e3));
    return summary.metrics()["mean_contact_deflection_m"].get<double>();
  };
  CHECK(run({}) == doctest::Approx(2e-3).epsilon(1e-12));
  recorder::SummaryWindows narrow;
  narrow.contact_half_width = 2.0;
  CHECK(run(narrow) == doctest::Approx(3e-3).epsilon(1e-12));
}
