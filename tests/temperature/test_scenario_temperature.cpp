// [foundation.temperature] in a scenario: the nodal supports run the law at reduced time t / a_T
// with forces scaled by b_T. For Kelvin-Voigt, F = k u + c v, the shifted law is exactly
// F = b_T k u + b_T a_T c v: a passage at a temperature equals the passage at T_ref with
// k' = b_T k and c' = b_T a_T c (closed form; the engine is the same, only the host scales).
#include "engine/general_simulation.hpp"
#include "engine/simulation.hpp"
#include "model/build.hpp"
#include "recorder/recorder.hpp"
#include "scenario/scenario.hpp"
#include "support/setups.hpp"
#include "support/temp_dir.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace trackdyn;

namespace {

struct Midspan final : recorder::Recorder {
  double x;
  std::vector<double> w;
  explicit Midspan(double x_) : x(x_) {}
  void record(const recorder::StepView& v) override { w.push_back(v.rail_field(v.u, x)); }
};

const std::string kNewmark = "integrator = { duration = 0.1, time_step = 1e-4 }\n";
const std::string kHht =
    "integrator = { scheme = \"hht\", alpha = -0.1, duration = 0.1, time_step = 1e-4 }\n";

std::string scenario_text(double k, double c, const std::string& temperature,
                          const std::string& integrator = kNewmark) {
  return R"(track = { length = 20.0 }
vehicle = { mass = 750.0, static_load = 55e3, speed = 50.0, start_position = 5.0 }
)" + integrator +
         R"(
[foundation]
type = "nodal"
law = "kelvin_voigt"
[foundation.parameters]
k = )" + std::to_string(k) +
         "\nc = " + std::to_string(c) + "\n" + temperature;
}

std::vector<double> midspan(const scenario::Scenario& s) {
  const auto setup = model::build_setup(s);
  Midspan rec(10.0);
  recorder::Recorder* recs[] = {&rec};
  if (engine::needs_general_engine(setup).empty()) {
    engine::Simulation sim(setup);
    sim.run(recs);
  } else {
    engine::GeneralSimulation sim(setup);
    sim.run(recs);
  }
  return rec.w;
}

double max_relative_difference(const std::vector<double>& a, const std::vector<double>& b) {
  REQUIRE(a.size() == b.size());
  double m = 0.0, scale = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    m = std::max(m, std::abs(a[i] - b[i]));
    scale = std::max(scale, std::abs(b[i]));
  }
  return m / scale;
}

}  // namespace

TEST_CASE("temperature scenario: a Kelvin-Voigt track at T equals the track at T_ref with b_T k, b_T a_T c") {
  testing::TempDir dir;
  const double k = 80e6, c = 2e4;
  // WLF about 20 C: at -10 C, log10 a_T = 8.86 x 30 / (101.6 - 30) = 3.712; b_T from beta.
  const std::string cold = R"([foundation.temperature]
value = -10.0
reference = 20.0
C1 = 8.86
C2 = 101.6
vertical = "fitted"
beta = -0.004
)";
  const auto& reg = testing::builtin_registry();
  const auto shifted = scenario::load_study(dir.write("cold.toml", scenario_text(k, c, cold)), reg);
  const double aT = std::pow(10.0, 8.86 * 30.0 / (101.6 - 30.0)), bT = std::exp(-0.004 * -30.0);
  const auto setup = model::build_setup(shifted.runs[0]);
  CHECK(setup.track.nodal_shift_a == doctest::Approx(aT).epsilon(1e-12));
  CHECK(setup.track.nodal_shift_b == doctest::Approx(bT).epsilon(1e-12));
  const auto equivalent =
      scenario::load_study(dir.write("equivalent.toml", scenario_text(bT * k, bT * aT * c, "")), reg);
  const auto plain = scenario::load_study(dir.write("plain.toml", scenario_text(k, c, "")), reg);
  const auto w_shifted = midspan(shifted.runs[0]), w_equivalent = midspan(equivalent.runs[0]),
             w_plain = midspan(plain.runs[0]);
  // The same response to rounding (the law's arithmetic is reordered by the scaling) ...
  CHECK(max_relative_difference(w_shifted, w_equivalent) < 1e-9);
  // ... and not the response at T_ref (the test can fail: c a_T = 1e8 N s/m^2 is not 2e4).
  CHECK(max_relative_difference(w_shifted, w_plain) > 0.05);
  // The general engine (another integration scheme) applies the same shift.
  const auto shifted_hht =
      scenario::load_study(dir.write("cold_hht.toml", scenario_text(k, c, cold, kHht)), reg);
  const auto equivalent_hht = scenario::load_study(
      dir.write("equivalent_hht.toml", scenario_text(bT * k, bT * aT * c, "", kHht)), reg);
  REQUIRE_FALSE(engine::needs_general_engine(model::build_setup(shifted_hht.runs[0])).empty());
  CHECK(max_relative_difference(midspan(shifted_hht.runs[0]), midspan(equivalent_hht.runs[0])) < 1e-9);
}

TEST_CASE("temperature scenario: a WLF shift that diverges at the temperature is refused at the key") {
  testing::TempDir dir;
  const std::string bad = R"([foundation.temperature]
value = -90.0
reference = 20.0
C1 = 8.86
C2 = 101.6
)";
  try {
    (void)scenario::load_study(dir.write("bad.toml", scenario_text(80e6, 2e4, bad)),
                               testing::builtin_registry());
    FAIL("accepted");
  } catch (const scenario::InputError& e) {
    const std::string m = e.what();
    CHECK(m.find("bad.toml:12:") != std::string::npos);
    CHECK(m.find("foundation.temperature.value") != std::string::npos);
    CHECK(m.find("diverges") != std::string::npos);
  }
}
