// Scenario keys of loads, initial states and foundations that vary along the track: moving_force
// vehicles and their signals, the load ramp, standing loads (speed = 0), [initial], and
// [[foundation.zones]] of continuous and nodal foundations; what they build, and their refusals.
#include "engine/rail_system.hpp"
#include "model/build.hpp"
#include "scenario/scenario.hpp"
#include "support/message_checks.hpp"
#include "support/setups.hpp"
#include "support/temp_dir.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <string>

using namespace trackdyn;

namespace {

const std::string kTrack = R"(
[track]
length = 30.0
[foundation]
type = "continuous"
stiffness = 80e6
)";

scenario::Scenario load(testing::TempDir& dir, const std::string& text) {
  const auto file = dir.write("s.toml", text);
  return scenario::load_study(file, testing::builtin_registry()).runs.at(0);
}

std::string error_of(testing::TempDir& dir, const std::string& text) {
  try {
    (void)load(dir, text);
  } catch (const input::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("load keys: a moving_force vehicle builds its forces with their signals") {
  // Two forces: a constant 100 kN at the reference position and a harmonic one 3 m behind it;
  // the samples are F(n dt) (the ramp 0 here), the forces' positions start - offset, they move at
  // the vehicle speed (5 m/s: v/h = 50 Hz, far from the cut-on frequency); the default initial state of a
  // loaded start is the static equilibrium.
  testing::TempDir dir("trackdyn_load_keys");
  const auto s = load(dir, kTrack + R"(
[vehicle]
type = "moving_force"
speed = 5.0
start_position = 10.0
[[vehicle.forces]]
magnitude = 100e3
[[vehicle.forces]]
offset = 3.0
signal = "harmonic"
magnitude = 10e3
amplitude = 5e3
frequency = 50.0
[integrator]
duration = 0.01
)");
  const auto setup = model::build_setup(s);
  REQUIRE(setup.forces.size() == 2);
  CHECK(setup.vehicle->dofs() == 0);
  CHECK(setup.forces[0].start_position == 10.0);
  CHECK(setup.forces[1].start_position == 7.0);
  CHECK(setup.forces[1].speed == 5.0);
  CHECK(setup.forces[0].force.size() == s.steps + 1);
  CHECK(setup.forces[0].force[7] == 100e3);
  const double t = 7 * s.dt;
  CHECK(setup.forces[1].force[7] ==
        doctest::Approx(10e3 + 5e3 * std::sin(2 * M_PI * 50.0 * t)).epsilon(1e-14));
  CHECK(setup.initial.kind == engine::InitialKind::static_equilibrium);
  CHECK(s.resolved["initial"]["state"] == "static");
}

TEST_CASE("load keys: a ramped or impulsive load starts at rest, a standing load needs a duration") {
  // A ramp makes the loads 0 at t = 0 (so the default start is rest); a half-sine blow is 0 at
  // its start. speed = 0 is a standing load: its duration has no default.
  testing::TempDir dir("trackdyn_load_keys");
  const auto ramped = load(dir, kTrack + R"(
[vehicle]
type = "moving_force"
speed = 0.0
start_position = 15.0
ramp = 0.01
[[vehicle.forces]]
magnitude = 100e3
[integrator]
duration = 0.02
)");
  CHECK(ramped.initial.state == scenario::InitialChoice::State::rest);
  const auto setup = model::build_setup(ramped);
  CHECK(setup.forces[0].force[0] == 0.0);
  CHECK(setup.forces[0].force.back() == 100e3);
  const auto hammer = load(dir, kTrack + R"(
[vehicle]
type = "moving_force"
speed = 0.0
start_position = 15.0
[[vehicle.forces]]
signal = "half_sine"
magnitude = 50e3
start = 1e-3
duration = 1e-3
[integrator]
duration = 0.01
)");
  const auto hs = model::build_setup(hammer);
  CHECK(hs.forces[0].force[75] == doctest::Approx(50e3 * std::sin(M_PI * 0.5)).epsilon(1e-9));  // t = 1.5 ms
  CHECK(hs.forces[0].force[25] == 0.0);
  const std::string e = error_of(dir, kTrack + R"(
[vehicle]
type = "moving_force"
speed = 0.0
[[vehicle.forces]]
magnitude = 1e3
)");
  CHECK(e.find("integrator.duration") != std::string::npos);
}

TEST_CASE("load keys: a measured force signal is read from its file") {
  // time_s,force_N interpolated linearly, 0 outside, times the scale.
  testing::TempDir dir("trackdyn_load_keys");
  dir.write("blow.csv", "# a hammer record\ntime_s,force_N\n0.0,0\n0.001,1000\n0.002,0\n");
  const auto s = load(dir, kTrack + R"(
[vehicle]
type = "moving_force"
speed = 0.0
start_position = 15.0
[[vehicle.forces]]
signal = "file"
file = "blow.csv"
scale = 2.0
[integrator]
duration = 0.004
)");
  const auto setup = model::build_setup(s);
  CHECK(setup.forces[0].force[25] == doctest::Approx(1000.0).epsilon(1e-12));  // t = 0.5 ms: 2 x 500 N
  CHECK(setup.forces[0].force[150] == 0.0);
  CHECK(s.resolved["vehicle"]["forces"][0].contains("file_hash"));
}

TEST_CASE("load keys: refusals name the key and the fix") {
  testing::TempDir dir("trackdyn_load_keys");
  // a key of another signal
  CHECK(error_of(dir, kTrack + R"(
[vehicle]
type = "moving_force"
speed = 10.0
[[vehicle.forces]]
magnitude = 1e3
frequency = 5.0
)")
            .find("belongs to signal = \"harmonic\"") != std::string::npos);
  // no force at all
  CHECK(error_of(dir, kTrack + R"(
[vehicle]
type = "moving_force"
speed = 10.0
)")
            .find("at least one [[vehicle.forces]]") != std::string::npos);
  // an irregularity without wheels
  CHECK(error_of(dir, kTrack + R"(
[vehicle]
type = "moving_force"
speed = 10.0
[[vehicle.forces]]
magnitude = 1e3
[irregularity]
spectrum = "german_low"
)")
            .find("has no wheels") != std::string::npos);
  // given fields need a shape or a file
  CHECK(error_of(dir, kTrack + R"(
[initial]
state = "given"
[integrator]
duration = 0.01
)")
            .find("exactly one of shape") != std::string::npos);
  // no vehicle and no initial state
  CHECK(error_of(dir, kTrack + R"(
[integrator]
duration = 0.01
)")
            .find("free vibration") != std::string::npos);
}

TEST_CASE("load keys: a free vibration from a given sine shape has no vehicle") {
  testing::TempDir dir("trackdyn_load_keys");
  const auto s = load(dir, kTrack + R"(
[initial]
state = "given"
shape = "sine"
amplitude = 1e-3
half_waves = 2
[integrator]
duration = 0.01
)");
  const auto setup = model::build_setup(s);
  CHECK(setup.vehicle->dofs() == 0);
  CHECK(setup.initial.kind == engine::InitialKind::given);
  const auto& mesh = setup.track.mesh;
  const std::size_t i = 75;  // x = 7.5 m: sin(2 pi 7.5 / 30) = 1
  CHECK(setup.initial.u[2 * i] == doctest::Approx(1e-3).epsilon(1e-12));
  CHECK(mesh.node_position(i) == doctest::Approx(7.5));
}

TEST_CASE("load keys: the seed's wheelset keeps its keys, speed = 0 and ramp are accepted") {
  testing::TempDir dir("trackdyn_load_keys");
  const auto s = load(dir, kTrack + R"(
[vehicle]
mass = 750.0
static_load = 55e3
speed = 0.0
start_position = 15.0
ramp = 0.05
[initial]
state = "static"
[integrator]
duration = 0.01
)");
  CHECK(s.speed == 0.0);
  CHECK(s.ramp == 0.05);
  CHECK(s.resolved["vehicle"].size() == 6);
  const auto setup = model::build_setup(s);
  CHECK(setup.load_factor.size() == s.steps + 1);
  CHECK(setup.initial.kind == engine::InitialKind::static_equilibrium);
}

TEST_CASE("foundation zones: continuous zones and nodal zones with an inherited law and a taper") {
  // A continuous zone keeps the base damping it does not name. A nodal zone naming only k1_0
  // inherits the rest of the base law's parameters; its taper blends k1_0 linearly node by node
  // (x = 11 m is 1/3 into a 3 m taper from 10 m: k1_0 = 62 + (124 - 62) / 3 MN/m^2).
  testing::TempDir dir("trackdyn_load_keys");
  const auto c = load(dir, R"(
[track]
length = 30.0
[foundation]
type = "continuous"
stiffness = 40e6
damping = 1e3
[[foundation.zones]]
from = 10.0
to = 20.0
stiffness = 160e6
taper = 2.0
[vehicle]
mass = 750.0
static_load = 55e3
speed = 5.0
)");
  REQUIRE(c.winkler_zones.size() == 1);
  CHECK(c.winkler_zones[0].damping == 1e3);
  CHECK(c.winkler_zones[0].taper == 2.0);
  const auto n = load(dir, R"(
[track]
length = 30.0
[foundation]
type = "nodal"
law = "zener_preload"
parameters = { k1_0 = 62e6, k2_0 = 9.6e6, c2_0 = 0.7e6, x = 0.21 }
[[foundation.zones]]
from = 10.0
to = 30.0
taper = 3.0
parameters = { k1_0 = 124e6 }
[vehicle]
mass = 750.0
static_load = 55e3
speed = 5.0
)");
  const auto setup = model::build_setup(n);
  const auto parts = engine::nodal_partition(setup.track);
  std::shared_ptr<const plugin::LawInstance> at11;
  for (const auto& p : parts)
    if (110 >= p.first && 110 < p.first + p.count) at11 = p.law;
  REQUIRE(at11);
  CHECK(at11->values()[0] == doctest::Approx(62e6 + 62e6 / 3.0).epsilon(1e-12));
  CHECK(at11->values()[4] == 0.21);  // inherited
  CHECK(parts.back().law->values()[0] == 124e6);
  // a taper between two laws is refused
  const std::string e = error_of(dir, R"(
[track]
length = 30.0
[foundation]
type = "nodal"
law = "kelvin_voigt"
parameters = { k = 80e6 }
[[foundation.zones]]
from = 10.0
to = 30.0
taper = 3.0
law = "cubic"
parameters = { k1 = 80e6, k3 = 1e15 }
[vehicle]
mass = 750.0
static_load = 55e3
speed = 5.0
)");
  CHECK(e.find("same law on both sides or taper = 0") != std::string::npos);
}
