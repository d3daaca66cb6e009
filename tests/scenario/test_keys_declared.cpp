// Keys declared once (input/keys.hpp, scenario/scenario_keys.cpp): a key read without a
// declaration fails at its first read; every declared scenario key is read by the example
// scenarios of the repository or by the tables below; docs/keys.md is what the declarations
// generate.
#include "input/keys.hpp"
#include "input/reader.hpp"
#include "scenario/scenario.hpp"
#include "scenario/scenario_keys.hpp"
#include "support/setups.hpp"
#include "support/temp_dir.hpp"
#include "sweep/definition.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

using namespace trackdyn;

namespace {

namespace fs = std::filesystem;

const input::Schema& tiny_schema() {
  using namespace input::declare;
  static const input::Schema schema("tiny", "tiny",
                                    {{"root", "top", "", {real("length", "m", "a length", 1.0, 0.0, 10.0)}}});
  return schema;
}

/// Load `file` as a scenario (and as a sweep when it has one); input errors only end the reading.
void read_all(const fs::path& file) {
  const auto& registry = testing::builtin_registry();
  try {
    (void)scenario::load_study(file, registry);
  } catch (const std::logic_error&) {
    throw;  // an undeclared read: the test fails
  } catch (const std::exception&) {
  }
  try {
    (void)sweep::load_definition(file, registry);
  } catch (const std::logic_error&) {
    throw;
  } catch (const std::exception&) {
  }
}

bool is_scenario(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("[track]", 0) == 0 || line.rfind("[sweep]", 0) == 0) return true;
  return false;
}

// Tables for the declared keys no example file reads (each a valid scenario or sweep).
const char* const kCovering[] = {
    // root description and track keys, absorbing ends, Timoshenko rail
    R"(description = "x"
[track]
length = 30.0
element_size = 0.1
bending_stiffness = 6.4e6
mass_per_length = 60.0
rayleigh_alpha = 0.0
rayleigh_beta = 0.0
boundary = "pinned"
boundary_left = "clamped"
boundary_right = "free"
beam = "timoshenko"
shear_stiffness = 2.5e8
rotary_inertia = 0.24
[track.absorbing]
length = 5.0
damping = 1e5
power = 2.0
ends = "both"
[foundation]
type = "continuous"
stiffness = 80e6
damping = 1e4
[[foundation.zones]]
from = 10.0
to = 20.0
taper = 1.0
stiffness = 90e6
damping = 1e4
[vehicle]
type = "sprung_mass"
speed = 20.0
start_position = 1.0
mass = 1000.0
stiffness = 1e6
damping = 1e3
wheel_mass = 50.0
ramp = 0.01
[contact]
law = "hertz"
coefficient = 9e10
[integrator]
scheme = "zhai"
zhai_psi = 0.5
zhai_phi = 0.5
time_step = 2e-5
duration = 0.01
tolerance = 1e-9
max_iterations = 30
newton = "modified"
linear_solver = "sparse"
max_deflection = 1.0
[initial]
state = "static"
[output]
record_every = 1
foundation_forces = true
foundation_every = 10
[[output.probes]]
name = "mid"
position = 15.0
[output.summary]
contact_window = 1.0
passage_window = 1.0
entry_fraction = 0.3
exit_fraction = 0.7
)",
    // a three-layer discrete track with a zone of other masses; temperatures with the other shifts
    R"([track]
length = 30.0
[foundation]
type = "discrete"
sleeper_spacing = 0.6
first_sleeper = 0.3
ballast_mass = 531.0
[foundation.pad]
law = "kelvin_voigt"
parameters = { k = 6.5e7, c = 7.5e4 }
[foundation.pad.temperature]
value = 10.0
shift = "arrhenius"
reference = 20.0
activation_energy = 1.2e5
vertical = "fitted"
beta = 0.001
[foundation.ballast]
law = "kelvin_voigt"
parameters = { k = 1.8e8, c = 5.88e4 }
[foundation.subgrade]
law = "kelvin_voigt"
parameters = { k = 6.5e7, c = 3.1e4 }
[[foundation.zones]]
from = 15.0
to = 30.0
sleeper_mass = 130.0
ballast_mass = 540.0
[vehicle]
type = "wheelset"
mass = 750.0
static_load = 55e3
speed = 55.0
)",
    // wheelsets with one load per wheel, a spectrum with its band and harmonics
    R"([track]
length = 30.0
[foundation]
type = "continuous"
stiffness = 80e6
[vehicle]
type = "wheelsets"
speed = 40.0
start_position = 5.0
spacings = [2.5]
masses = [750.0, 750.0]
static_loads = [5e4, 5e4]
[irregularity]
spectrum = "fra_class_4"
seed = 3
wavelength_min = 2.0
wavelength_max = 50.0
harmonics = 64
scale = 1.0
)",
    // a measured force signal with its scale (force.csv is written by the test)
    R"([track]
length = 30.0
[foundation]
type = "continuous"
stiffness = 80e6
[vehicle]
type = "moving_force"
speed = 20.0
[[vehicle.forces]]
signal = "file"
file = "force.csv"
scale = 2.0
)",
    // a random sweep
    R"([track]
length = 30.0
[foundation]
type = "continuous"
stiffness = 80e6
[vehicle]
mass = 750.0
static_load = 55e3
speed = 20.0
[sweep]
mode = "random"
draws = 2
seed = 4
[[sweep.axes]]
key = "vehicle.speed"
lower = 20.0
upper = 30.0
scale = "log"
)",
};

}  // namespace

TEST_CASE("keys: a declared reader refuses a key read without declaration at its first read") {
  // A programming error, not a user's: std::logic_error, whatever the file holds.
  toml::table t;
  input::Reader r({&t}, "", "f.toml", tiny_schema(), tiny_schema().root());
  CHECK(r.real("length") == 1.0);
  CHECK_THROWS_AS((void)r.real("width"), std::logic_error);
  CHECK_THROWS_AS((void)r.word("length"), std::logic_error);  // declared as a number
  CHECK_THROWS_AS((void)r.real("width", "m", "w", 1.0, 0.0, 1.0), std::logic_error);
}

TEST_CASE("keys: every declared scenario key is read by the examples or the covering tables") {
  // The examples: every scenario or sweep in scenarios/ and tests/ (bad inputs read up to their
  // mistake), then the covering tables above; a declaration no reader consumes is listed.
  for (const char* root : {"/scenarios", "/tests"})
    for (const auto& e : fs::recursive_directory_iterator(fs::path(TRACKDYN_SOURCE_DIR) / (root + 1)))
      if (e.is_regular_file() && e.path().extension() == ".toml" && is_scenario(e.path())) read_all(e.path());
  testing::TempDir dir("trackdyn_keys_declared_test");
  (void)dir.write("force.csv", "time_s,force_N\n0.0,1000.0\n1.0,1000.0\n");
  std::size_t i = 0;
  for (const char* text : kCovering) read_all(dir.write("cover_" + std::to_string(i++) + ".toml", text));
  const auto consumed = input::KeyLedger::consumed();
  std::ostringstream unread;
  const auto& schema = scenario::scenario_keys();
  for (const auto& table : schema.tables())
    for (const auto& key : table.keys) {
      const std::string id = schema.kind() + ":" + table.id + ":" + key.ledger_id();
      if (!consumed.count(id)) unread << " " << id;
    }
  CHECK_MESSAGE(unread.str().empty(), "declared but never read:" << unread.str());
}

TEST_CASE("keys: docs/keys.md is what the declarations generate") {
  // Regenerate with `trackdyn scenario-keys --markdown > docs/keys.md`.
  std::ifstream in(TRACKDYN_SOURCE_DIR "/docs/keys.md");
  REQUIRE_MESSAGE(in, "docs/keys.md is missing");
  std::stringstream page;
  page << in.rdbuf();
  CHECK_MESSAGE(page.str() == scenario::keys_page(),
                "docs/keys.md is stale: run `build/app/trackdyn scenario-keys --markdown > docs/keys.md`");
}
