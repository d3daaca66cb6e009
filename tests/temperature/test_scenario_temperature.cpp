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
  } catch (const input::InputError& e) {
    const std::string m = e.what();
    CHECK(m.find("bad.toml:12:") != std::string::npos);
    CHECK(m.find("foundation.temperature.value") != std::string::npos);
    CHECK(m.find("diverges") != std::string::npos);
  }
}

namespace {

// A Kelvin-Voigt nodal track with a zone [8, 12] m of other parameters; `base_t` and `zone_t` are
// the foundation's and the zone's temperature tables (empty: none).
std::string zoned_text(double k, double c, double k_zone, double c_zone, const std::string& base_t,
                       const std::string& zone_t) {
  return scenario_text(k, c, base_t) +
         "[[foundation.zones]]\nfrom = 8.0\nto = 12.0\nparameters = { k = " + std::to_string(k_zone) +
         ", c = " + std::to_string(c_zone) + " }\n" + zone_t;
}

std::string wlf(double value, const std::string& table) {
  return "[" + table + "]\nvalue = " + std::to_string(value) + "\nreference = 20.0\nC1 = 8.86\nC2 = 101.6\n";
}

double wlf_a(double value) { return std::pow(10.0, -8.86 * (value - 20.0) / (101.6 + value - 20.0)); }

}  // namespace

TEST_CASE("temperature scenario: a zone keeps the foundation's temperature, or runs at its own") {
  // Closed form as above (Kelvin-Voigt at T = k, a_T c at T_ref, b_T = 1): a zone of the same law
  // without a temperature of its own is the same material at the same temperature; a zone with
  // its own temperature runs at that one.
  testing::TempDir dir;
  const auto& reg = testing::builtin_registry();
  const double k = 80e6, c = 2e4, kz = 160e6, cz = 3e4;
  const double cold = wlf_a(-10.0), warm = wlf_a(40.0);
  const auto inherit = scenario::load_study(
      dir.write("inherit.toml", zoned_text(k, c, kz, cz, wlf(-10.0, "foundation.temperature"), "")), reg);
  const auto inherit_closed = scenario::load_study(
      dir.write("inherit_closed.toml", zoned_text(k, cold * c, kz, cold * cz, "", "")), reg);
  CHECK(max_relative_difference(midspan(inherit.runs[0]), midspan(inherit_closed.runs[0])) < 1e-9);
  const auto own = scenario::load_study(
      dir.write("own.toml", zoned_text(k, c, kz, cz, wlf(-10.0, "foundation.temperature"),
                                       wlf(40.0, "foundation.zones.temperature"))),
      reg);
  const auto own_closed =
      scenario::load_study(dir.write("own_closed.toml", zoned_text(k, cold * c, kz, warm * cz, "", "")), reg);
  const auto w_own = midspan(own.runs[0]);
  CHECK(max_relative_difference(w_own, midspan(own_closed.runs[0])) < 1e-9);
  // The zone's own temperature matters (the test can fail: a_T is 5e3 at -10 C, 0.02 at 40 C).
  CHECK(max_relative_difference(w_own, midspan(inherit_closed.runs[0])) > 1e-3);
}

TEST_CASE("temperature scenario: a zone of another law under a foundation at a temperature needs its own") {
  testing::TempDir dir;
  const std::string text = scenario_text(80e6, 2e4, wlf(-10.0, "foundation.temperature")) +
                           "[[foundation.zones]]\nfrom = 8.0\nto = 12.0\nlaw = \"cubic\"\n"
                           "parameters = { k1 = 8e7, k3 = 1e15, c = 2e4 }\n";
  try {
    (void)scenario::load_study(dir.write("other_law.toml", text), testing::builtin_registry());
    FAIL("accepted");
  } catch (const input::InputError& e) {
    const std::string m = e.what();
    CHECK(m.find("other_law.toml:19:") != std::string::npos);
    CHECK(m.find("law 'cubic' in a zone of a foundation at a temperature") != std::string::npos);
    CHECK(m.find("foundation.zones[0].temperature") != std::string::npos);
  }
}

TEST_CASE(
    "temperature scenario: a discrete track's zone layer of the same law keeps the layer's temperature") {
  testing::TempDir dir;
  const std::string text = R"(track = { length = 12.0, element_size = 0.1 }
vehicle = { mass = 750.0, static_load = 55e3, speed = 50.0, start_position = 1.0 }
integrator = { duration = 0.01, time_step = 1e-4 }
[foundation]
type = "discrete"
sleeper_spacing = 0.6
first_sleeper = 0.3
sleeper_mass = 125.5
[foundation.pad]
law = "kelvin_voigt"
parameters = { k = 6.5e7, c = 7.5e4 }
)" + wlf(-10.0, "foundation.pad.temperature") +
                           R"([foundation.ballast]
law = "kelvin_voigt"
parameters = { k = 1.8e8, c = 5.88e4 }
[[foundation.zones]]
from = 5.0
to = 7.0
[foundation.zones.pad]
law = "kelvin_voigt"
parameters = { k = 3e7, c = 7.5e4 }
)";
  const auto study = scenario::load_study(dir.write("discrete.toml", text), testing::builtin_registry());
  const auto& d = *study.runs[0].discrete;
  REQUIRE(d.zones.size() == 1);
  REQUIRE(d.zones[0].pad.has_value());
  REQUIRE(d.zones[0].pad->temperature.has_value());
  CHECK(d.zones[0].pad->temperature->a() == doctest::Approx(wlf_a(-10.0)).epsilon(1e-12));
  CHECK_FALSE(d.pad.temperature->a() == 1.0);
}
