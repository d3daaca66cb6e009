// Scenario files: every kind of input error is reported as "file:line:column: ..." with the key,
// what was found and what is allowed; variants override only what they name; the resolved JSON
// holds every value used, defaults included.
//
// Inputs are the seed scenarios (scenarios/seed/*.toml), edited as text and written to a fresh
// temporary folder, so the expected line and column of each error follow from the text itself.
#include <doctest/doctest.h>

#include "support/temp_dir.hpp"

#include "input/input_error.hpp"
#include "io/text.hpp"
#include "plugin/registry.hpp"
#include "scenario/scenario.hpp"

#include <unistd.h>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using trackdyn::input::InputError;
using trackdyn::plugin::Registry;
using trackdyn::scenario::FoundationType;
using trackdyn::scenario::load_study;
using trackdyn::scenario::Study;

#include "support/message_checks.hpp"

namespace {

/// Built-in laws plus the `throwing` test plugin (law test_throwing).
const Registry& registry_with_throwing() {
  static const Registry reg(
      {fs::path(TRACKDYN_BUILTIN_PLUGIN_DIR), fs::path(TRACKDYN_TEST_PLUGIN_DIR) / "throwing"});
  return reg;
}

std::string seed(const std::string& name) {
  const fs::path file = fs::path(TRACKDYN_SOURCE_DIR) / "scenarios" / "seed" / name;
  std::ifstream in(file);
  REQUIRE_MESSAGE(in.good(), "cannot read " << file.string());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// `text` with the one occurrence of `from` replaced by `to`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE_MESSAGE(at != std::string::npos, "'" << from << "' not in the base scenario");
  REQUIRE_MESSAGE(text.find(from, at + 1) == std::string::npos, "'" << from << "' is not unique");
  text.replace(at, from.size(), to);
  return text;
}

/// `text` without the whole line that contains `needle`.
std::string without_line(const std::string& text, const std::string& needle) {
  const auto at = text.find(needle);
  REQUIRE_MESSAGE(at != std::string::npos, "'" << needle << "' not in the base scenario");
  const auto begin = text.rfind('\n', at);
  const auto end = text.find('\n', at);
  const std::size_t b = begin == std::string::npos ? 0 : begin + 1;
  return text.substr(0, b) + (end == std::string::npos ? "" : text.substr(end + 1));
}

/// "file:line:column: " of the first (or last) occurrence of `needle` in `text` (1-based, as toml++
/// counts).
std::string at(const fs::path& file, const std::string& text, const std::string& needle, bool last = false) {
  const auto pos = last ? text.rfind(needle) : text.find(needle);
  REQUIRE_MESSAGE(pos != std::string::npos, "'" << needle << "' not in the scenario");
  long line = 1, column = 1;
  for (std::size_t i = 0; i < pos; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return file.string() + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ";
}

/// "file:line:" of `needle` (when the column is toml++'s choice within the line).
std::string at_line(const fs::path& file, const std::string& text, const std::string& needle) {
  const std::string where = at(file, text, needle);
  return where.substr(0, where.find(':', file.string().size() + 1) + 1);
}

std::string g4(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

/// A fresh folder for one test's scenario files.
class Workspace : public trackdyn::testing::TempDir {
 public:
  Workspace() : TempDir("trackdyn_scenario_test") {}
};

/// The InputError message of load_study(file); fails the test if it loads or throws another type.
std::string study_load_error(const fs::path& file) {
  try {
    (void)load_study(file, registry_with_throwing());
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    FAIL("load_study threw a non-InputError: " << e.what());
  }
  FAIL("load_study accepted " << file.string());
  return {};
}

/// A small, valid scenario with only the required keys.
const char* const minimal = R"(
[track]
length = 20.0

[foundation]
type = "continuous"
stiffness = 80e6

[vehicle]
mass = 750.0
static_load = 55e3
speed = 50.0
)";

}  // namespace

// ---------------------------------------------------------------------------------------------
// Valid inputs

TEST_CASE("scenario: the seed scenarios load") {
  const Study linear =
      load_study(fs::path(TRACKDYN_SOURCE_DIR) / "scenarios/seed/linear.toml", registry_with_throwing());
  REQUIRE(linear.runs.size() == 1);
  CHECK_FALSE(linear.has_variants);
  CHECK(linear.runs[0].foundation == FoundationType::continuous);
  CHECK(linear.runs[0].winkler_stiffness == 80e6);
  CHECK(linear.runs[0].length == 160.0);
  REQUIRE(linear.runs[0].probes.size() == 1);
  CHECK(linear.runs[0].probes[0].name == "midspan");

  const Study nonlinear =
      load_study(fs::path(TRACKDYN_SOURCE_DIR) / "scenarios/seed/nonlinear.toml", registry_with_throwing());
  REQUIRE(nonlinear.runs.size() == 1);
  CHECK(nonlinear.runs[0].foundation == FoundationType::nodal);
  CHECK(nonlinear.runs[0].law == "zener_preload");
  REQUIRE(nonlinear.runs[0].law_instance != nullptr);
  CHECK(nonlinear.runs[0].law_values.size() == 8);

  const Study study =
      load_study(fs::path(TRACKDYN_SOURCE_DIR) / "scenarios/seed/study.toml", registry_with_throwing());
  CHECK(study.has_variants);
  REQUIRE(study.runs.size() == 2);
  CHECK(study.runs[0].name == "linear");
  CHECK(study.runs[1].name == "nonlinear");
}

// ---------------------------------------------------------------------------------------------
// Syntax, keys, types, ranges

TEST_CASE("scenario: a TOML syntax error gives file:line:column and 'TOML syntax error'") {
  Workspace ws;
  const std::string text = replaced(seed("linear.toml"), "mass = 750.0", "mass = = 750.0");
  const fs::path file = ws.write("syntax.toml", text);
  const std::string msg = study_load_error(file);
  // toml++ reports the offending '=' (the second one) on the mass line.
  CHECK_STARTS_WITH(msg, at(file, text, "= 750.0") + "TOML syntax error");
}

TEST_CASE("scenario: an unterminated table header is a TOML syntax error on its line") {
  Workspace ws;
  const std::string text = replaced(seed("linear.toml"), "[contact]", "[contact");
  const fs::path file = ws.write("syntax2.toml", text);
  const std::string msg = study_load_error(file);
  CHECK_STARTS_WITH(msg, at_line(file, text, "[contact"));
  CHECK_CONTAINS(msg, ": TOML syntax error: ");
}

TEST_CASE("scenario: a missing scenario file names the file") {
  Workspace ws;
  const fs::path file = fs::temp_directory_path() / "trackdyn_scenario_test_no_such_file.toml";
  const std::string msg = study_load_error(file);
  CHECK_STARTS_WITH(msg, file.string() + ": ");
  CHECK_CONTAINS(msg, "could not be opened");
  // A file that does not exist has no syntax to be wrong about.
  CHECK_MESSAGE(msg.find("syntax error") == std::string::npos, "message: " << msg);
}

TEST_CASE("scenario: an unknown key gives file:line:column and 'did you mean'") {
  Workspace ws;
  const std::string text =
      replaced(seed("linear.toml"), "length = 160.0                 # m", "length = 160.0\nlenght = 160.0");
  const fs::path file = ws.write("unknown_key.toml", text);
  const std::string msg = study_load_error(file);
  // The position is that of the offending key on the `lenght` line.
  CHECK_STARTS_WITH(msg, at(file, text, "lenght = 160.0") + "unknown key 'track.lenght'");
  CHECK_CONTAINS(msg, "did you mean 'length'");
  CHECK_CONTAINS(msg, "allowed here:");
}

TEST_CASE("scenario: a misspelt required key is reported as the misspelling with 'did you mean'") {
  // The typo a user actually makes: `lenght` INSTEAD OF `length`. The message must point at the
  // misspelt key (file:line:column of `lenght`) and suggest the right name, not only say that
  // `length` is missing.
  Workspace ws;
  const std::string text = replaced(seed("linear.toml"), "length = 160.0", "lenght = 160.0");
  const fs::path file = ws.write("misspelt.toml", text);
  const std::string msg = study_load_error(file);
  CHECK_STARTS_WITH(msg, at_line(file, text, "lenght = "));
  CHECK_CONTAINS(msg, "'track.lenght'");
  CHECK_CONTAINS(msg, "did you mean 'length'");
}

TEST_CASE("scenario: an unknown law parameter or table name gives 'did you mean'") {
  Workspace ws;
  {
    const std::string text = replaced(seed("nonlinear.toml"), "preload_measure = ", "preload_mesure = ");
    const fs::path file = ws.write("param.toml", text);
    const std::string msg = study_load_error(file);
    CHECK_STARTS_WITH(msg, at(file, text, "preload_mesure = "));
    CHECK_CONTAINS(msg, "unknown key 'foundation.parameters.preload_mesure'");
    CHECK_CONTAINS(msg, "did you mean 'preload_measure'");
  }
  {
    const std::string text = replaced(seed("linear.toml"), "[output]", "[outptu]");
    const fs::path file = ws.write("table.toml", text);
    const std::string msg = study_load_error(file);
    CHECK_STARTS_WITH(msg, file.string() + ":");
    CHECK_CONTAINS(msg, "unknown key 'outptu'");
    CHECK_CONTAINS(msg, "did you mean 'output'");
  }
}

TEST_CASE("scenario: a string where a number is expected gives file:line:column and 'expected a number'") {
  Workspace ws;
  const std::string text = replaced(seed("linear.toml"), "length = 160.0", "length = \"160\"");
  const fs::path file = ws.write("type.toml", text);
  const std::string msg = study_load_error(file);
  CHECK_STARTS_WITH(msg, at(file, text, "\"160\"") + "key 'track.length': expected a number in m");
  CHECK_CONTAINS(msg, "found a string \"160\"");
}

TEST_CASE("scenario: an integer is a number but a fraction is not an integer") {
  Workspace ws;
  const Study study = load_study(ws.write("int.toml", replaced(minimal, "length = 20.0", "length = 20")),
                                 registry_with_throwing());
  CHECK(study.runs[0].length == 20.0);
  const std::string text = std::string(minimal) + "\n[integrator]\nmax_iterations = 30.5\n";
  const fs::path file = ws.write("frac.toml", text);
  const std::string msg = study_load_error(file);
  CHECK_STARTS_WITH(msg, at(file, text, "30.5") + "key 'integrator.max_iterations': expected an integer");
  CHECK_CONTAINS(msg, "found a number 30.5");
}

TEST_CASE("scenario: a number where a word is expected names the allowed words") {
  Workspace ws;
  const std::string text = replaced(seed("linear.toml"), "boundary = \"pinned\"", "boundary = 3");
  const fs::path file = ws.write("word.toml", text);
  const std::string msg = study_load_error(file);
  CHECK_STARTS_WITH(msg, at(file, text, "3\n\n[vehicle]") + "key 'track.boundary': expected a string");
  CHECK_CONTAINS(msg, "\"pinned\", \"clamped\", \"free\"");
}

TEST_CASE("scenario: a negative speed is outside the allowed range with unit and bounds") {
  Workspace ws;
  const std::string text = replaced(seed("linear.toml"), "speed = 55.55555555555556", "speed = -5.0");
  const fs::path file = ws.write("speed.toml", text);
  const std::string msg = study_load_error(file);
  CHECK_STARTS_WITH(
      msg, at(file, text, "-5.0") + "key 'vehicle.speed': value -5 m/s is outside the allowed range");
  CHECK_CONTAINS(msg, "[0, 300] m/s");
}

TEST_CASE("scenario: x = 3 for zener_preload is outside the allowed range of its schema") {
  Workspace ws;
  const std::string text = replaced(seed("nonlinear.toml"), "x = 0.21", "x = 3.0");
  const fs::path file = ws.write("x.toml", text);
  const std::string msg = study_load_error(file);
  CHECK_STARTS_WITH(msg, at(file, text, "3.0\npreload_measure") +
                             "key 'foundation.parameters.x': value 3 - is outside the allowed range");
  CHECK_CONTAINS(msg, "[-1, 1] -");
}

TEST_CASE("scenario: a missing required key is named with the table's position and its unit and range") {
  Workspace ws;
  const std::string text = without_line(seed("linear.toml"), "mass = 750.0");
  const fs::path file = ws.write("missing.toml", text);
  const std::string msg = study_load_error(file);
  CHECK_STARTS_WITH(msg, at_line(file, text, "[vehicle]"));
  CHECK_CONTAINS(msg, "missing required key 'vehicle.mass'");
  CHECK_CONTAINS(msg, "kg");
}

TEST_CASE("scenario: a missing required table or law parameter is named") {
  Workspace ws;
  {
    std::string text = seed("linear.toml");
    text = text.substr(0, text.find("[foundation]"));
    const fs::path file = ws.write("no_foundation.toml", text);
    const std::string msg = study_load_error(file);
    CHECK_STARTS_WITH(msg, file.string() + ":");
    CHECK_CONTAINS(msg, "missing required table [foundation]");
  }
  {
    const std::string text = without_line(seed("nonlinear.toml"), "k1_0 = 62e6");
    const fs::path file = ws.write("no_k1.toml", text);
    const std::string msg = study_load_error(file);
    CHECK_STARTS_WITH(msg, at_line(file, text, "[foundation.parameters]"));
    CHECK_CONTAINS(msg, "missing required law parameter 'foundation.parameters.k1_0' of law 'zener_preload'");
    CHECK_CONTAINS(msg, "N/m^2");
  }
}

TEST_CASE("scenario: an unknown law gives file:line:column and 'unknown foundation law'") {
  Workspace ws;
  const std::string text =
      replaced(seed("nonlinear.toml"), "law = \"zener_preload\"", "law = \"zener_preloa\"");
  const fs::path file = ws.write("law.toml", text);
  const std::string msg = study_load_error(file);
  CHECK_STARTS_WITH(msg, at(file, text, "\"zener_preloa\"") + "key 'foundation.law': ");
  CHECK_CONTAINS(msg, "unknown foundation law 'zener_preloa'");
  CHECK_CONTAINS(msg, "available: " TRACKDYN_BUILTIN_LAWS " test_throwing");
  CHECK_CONTAINS(msg, "searched: " + std::string(TRACKDYN_BUILTIN_PLUGIN_DIR));
}

TEST_CASE("scenario: a law that refuses its parameters is an input error naming law and plugin") {
  Workspace ws;
  std::string text = seed("linear.toml");
  text = text.substr(0, text.find("[foundation]")) +
         "[foundation]\ntype = \"nodal\"\nlaw = \"test_throwing\"\n[foundation.parameters]\nrefuse = 1.0\n";
  const fs::path file = ws.write("refuse.toml", text);
  const std::string msg = study_load_error(file);
  CHECK_STARTS_WITH(msg, at_line(file, text, "[foundation.parameters]"));
  CHECK_CONTAINS(msg,
                 "key 'foundation.parameters': law 'test_throwing' (plugin trackdyn.test.throwing 1.2.0)");
  CHECK_CONTAINS(msg, "refuse = 1: test_throwing refuses to be created");
}

// ---------------------------------------------------------------------------------------------
// Geometry and accuracy checks

TEST_CASE("scenario: a probe outside the rail is refused with the rail's extent") {
  Workspace ws;
  for (const std::string value : {"200.0", "-1.0"}) {
    const std::string text = replaced(seed("linear.toml"), "position = 80.0", "position = " + value);
    const fs::path file = ws.write("probe.toml", text);
    const std::string msg = study_load_error(file);
    CHECK_STARTS_WITH(msg, at(file, text, value + " }") + "key 'output.probes[0].position': ");
    CHECK_CONTAINS(msg, "is outside the rail [0, 160] m");
  }
}

TEST_CASE("scenario: duplicate probe names are refused") {
  Workspace ws;
  const std::string text =
      replaced(seed("linear.toml"), "probes = [{ name = \"midspan\", position = 80.0 }]",
               "probes = [{ name = \"midspan\", position = 80.0 }, { name = \"midspan\", position = 40.0 }]");
  const fs::path file = ws.write("probes.toml", text);
  const std::string msg = study_load_error(file);
  CHECK_CONTAINS(msg, "key 'output.probes[1].name': probe name \"midspan\" is used twice");
}

TEST_CASE("scenario: a start position beyond the track is refused") {
  Workspace ws;
  const std::string text = replaced(seed("linear.toml"), "start_position = 0.0", "start_position = 170.0");
  const fs::path file = ws.write("start.toml", text);
  const std::string msg = study_load_error(file);
  CHECK_STARTS_WITH(msg, at(file, text, "170.0") + "key 'vehicle.start_position': ");
  CHECK_CONTAINS(msg, "170 m is not on the rail [0, 160] m");
}

TEST_CASE("scenario: a duration past the rail end is refused with the arrival time") {
  Workspace ws;
  const std::string text =
      replaced(seed("linear.toml"), "time_step = 2e-5 ", "duration = 5.0\ntime_step = 2e-5 ");
  const fs::path file = ws.write("duration.toml", text);
  const std::string msg = study_load_error(file);
  CHECK_STARTS_WITH(msg, at(file, text, "5.0\ntime_step") + "key 'integrator.duration': ");
  CHECK_CONTAINS(msg, "past the rail end (it arrives at " + g4(160.0 / 55.55555555555556) + " s)");
}

TEST_CASE("scenario: a time step above the accuracy limit names the limit") {
  Workspace ws;
  SUBCASE("limited by the wheel-on-contact-spring period") {
    const std::string text = replaced(seed("linear.toml"), "time_step = 2e-5", "time_step = 1e-3");
    const fs::path file = ws.write("dt_contact.toml", text);
    const std::string msg = study_load_error(file);
    const double limit = 2.0 * M_PI * std::sqrt(750.0 / 1e9) / 20.0;
    CHECK_STARTS_WITH(msg, at(file, text, "1e-3") +
                               "key 'integrator.time_step': 0.001 s is larger than the accuracy limit " +
                               g4(limit) + " s");
    CHECK_CONTAINS(msg, "20 steps per wheel-on-contact-spring period");
    CHECK_CONTAINS(msg, "use time_step <= " + g4(limit));
  }
  SUBCASE("limited by the mesh (a quarter element per step)") {
    std::string text = replaced(seed("linear.toml"), "time_step = 2e-5", "time_step = 1e-3");
    text = replaced(text, "stiffness = 1e9", "stiffness = 1e7");
    // A soft foundation (cut-on 91.7 Hz), so the cut-on period (20 steps: 5.45e-4 s) is not the limit.
    text = replaced(text, "stiffness = 80e6", "stiffness = 20e6");
    const fs::path file = ws.write("dt_mesh.toml", text);
    const std::string msg = study_load_error(file);
    const double limit = 0.1 / (4.0 * 55.55555555555556);
    CHECK_STARTS_WITH(msg, at(file, text, "1e-3") +
                               "key 'integrator.time_step': 0.001 s is larger than the accuracy limit " +
                               g4(limit) + " s");
    CHECK_CONTAINS(msg, "the wheel must cross at most h/4 = 0.025 m per step");
  }
}

// Consistency criteria: the cut-on frequency, the mesh-passing band and the time-step limits are
// checked on both sides of each bound (just inside is refused, just outside loads).

namespace {
/// A 20 m continuous seed-like track (80 MN/m^2, UIC60) at `speed` with `extra` lines appended
/// to [track] and [integrator]; element_size 0.125 m = 20/160, so h is exact.
std::string track_at(double speed, const std::string& track_extra = "", const std::string& integrator = "") {
  return "[track]\nlength = 20.0\nelement_size = 0.125\n" + track_extra +
         "\n[foundation]\ntype = \"continuous\"\nstiffness = 80e6\n\n[vehicle]\nmass = 750.0\n"
         "static_load = 55e3\nspeed = " +
         trackdyn::io::round_trip_text(speed) + "\n\n[integrator]\nduration = 0.01\n" + integrator;
}
bool loads(const fs::path& file) {
  try {
    (void)load_study(file, registry_with_throwing());
    return true;
  } catch (const InputError&) {
    return false;
  }
}
const double seed_cut_on = std::sqrt(80e6 / 60.21) / (2.0 * M_PI);  // Hz, rail mass on 80 MN/m^2
}  // namespace

TEST_CASE("scenario: the cut-on frequency is sqrt(k/m)/2pi, a nodal law's K* taken at f0 itself") {
  Workspace ws;
  const Study c = load_study(ws.write("c.toml", track_at(50.0)), registry_with_throwing());
  CHECK(trackdyn::scenario::cut_on_frequency(c.runs[0]) == doctest::Approx(seed_cut_on).epsilon(1e-12));
  // The seed's own scenario, as the code reads it (its rail mass and foundation stiffness, not this
  // test's), has the cut-on frequency docs/design.md §6 and the bad-inputs criteria state: 183.5 Hz.
  const Study s = load_study(ws.write("seed_linear.toml", seed("linear.toml")), registry_with_throwing());
  CHECK(trackdyn::scenario::cut_on_frequency(s.runs[0]) == doctest::Approx(183.47).epsilon(1e-4));
  // Kelvin-Voigt at every node: Re K* = k for every frequency, so the same f0.
  std::string kv =
      replaced(track_at(50.0), "type = \"continuous\"\nstiffness = 80e6",
               "type = \"nodal\"\nlaw = \"kelvin_voigt\"\n[foundation.parameters]\nk = 80e6\nc = 1e3");
  const Study n = load_study(ws.write("kv.toml", kv), registry_with_throwing());
  CHECK(trackdyn::scenario::cut_on_frequency(n.runs[0]) == doctest::Approx(seed_cut_on).epsilon(1e-12));
  // Zener (seed ERS law): f0 is the fixed point f = sqrt(Re K*(2 pi f)/m)/2pi, above the static
  // value sqrt(k1/m)/2pi since the Maxwell branch stiffens with frequency.
  std::string zp = replaced(track_at(50.0), "type = \"continuous\"\nstiffness = 80e6",
                            "type = \"nodal\"\nlaw = \"zener_preload\"\n[foundation.parameters]\n"
                            "k1_0 = 62e6\nk2_0 = 9.6e6\nc2_0 = 0.7e6\nx = 0.21");
  const Study z = load_study(ws.write("zp.toml", zp), registry_with_throwing());
  const double f0 = trackdyn::scenario::cut_on_frequency(z.runs[0]);
  const auto K = z.runs[0].law_instance->complex_stiffness(2.0 * M_PI * f0, 0.0, 1.0);
  REQUIRE(K.has_value());
  CHECK(f0 == doctest::Approx(std::sqrt(K->real() / 60.21) / (2.0 * M_PI)).epsilon(1e-8));
  CHECK(f0 > std::sqrt(62e6 / 60.21) / (2.0 * M_PI));
}

TEST_CASE("scenario: the mesh-passing frequency v/h may not be amplified more than twice by the cut-on") {
  // Amplification 1/|1 - r^2|, r = (v/h) / f0, is 2 at r = sqrt(3/2) and r = 1/sqrt(2).
  Workspace ws;
  const double h = 0.125, upper = std::sqrt(1.5), lower = std::sqrt(0.5);
  // Upper edge: 1 % faster loads, 1 % slower is refused.
  CHECK(loads(ws.write("above.toml", track_at(1.01 * upper * seed_cut_on * h))));
  const std::string text = track_at(0.99 * upper * seed_cut_on * h);
  const fs::path below = ws.write("below.toml", text);
  const std::string msg = study_load_error(below);
  CHECK_STARTS_WITH(msg, at(below, text, "0.125") +
                             "key 'track.element_size': the mesh-passing frequency v/h = " +
                             g4(0.99 * upper * seed_cut_on) + " Hz");
  CHECK_CONTAINS(msg, "too close to the track's cut-on frequency f0 = " + g4(seed_cut_on) + " Hz");
  const double r = 0.99 * upper;
  CHECK_CONTAINS(msg, "1/|1 - (v/(h f0))^2| = " + g4(1.0 / (r * r - 1.0)) + " times (allowed: <= 2");
  CHECK_CONTAINS(msg, "use element_size <= v/(1.225 f0) = " + g4(0.99 * h) + " m");
  // Lower edge (the ripple is quasi-static below it): 1 % slower loads, 1 % faster is refused.
  CHECK(loads(ws.write("slow.toml", track_at(0.99 * lower * seed_cut_on * h))));
  CHECK_FALSE(loads(ws.write("slow_edge.toml", track_at(1.01 * lower * seed_cut_on * h))));
}

TEST_CASE("scenario: the time step resolves the Hertz contact and the cut-on period (both sides)") {
  Workspace ws;
  SUBCASE("Hertz contact linearised at the static load: k = 1.5 C^(2/3) P^(1/3)") {
    const double k = 1.5 * std::cbrt(9.4e10 * 9.4e10 * 55e3);
    const double limit = 2.0 * M_PI * std::sqrt(750.0 / k) / 20.0;
    auto hertz = [&](double dt) {
      return track_at(50.0, "",
                      "time_step = " + trackdyn::io::round_trip_text(dt) +
                          "\n[contact]\nlaw = \"hertz\"\ncoefficient = 9.4e10\n");
    };
    CHECK(loads(ws.write("ok.toml", hertz(0.99 * limit))));
    const std::string msg = study_load_error(ws.write("long.toml", hertz(1.01 * limit)));
    CHECK_CONTAINS(msg, "is larger than the accuracy limit " + g4(limit) +
                            " s (20 steps per wheel-on-contact-spring "
                            "period, Hertz stiffness at the static load " +
                            g4(k) + " N/m)");
  }
  SUBCASE("20 steps per cut-on period of a stiff foundation") {
    const double f0 = std::sqrt(8e9 / 60.21) / (2.0 * M_PI);
    auto stiff = [&](double dt) {
      return replaced(track_at(50.0, "", "time_step = " + trackdyn::io::round_trip_text(dt) + "\n"),
                      "stiffness = 80e6", "stiffness = 8e9");
    };
    CHECK(loads(ws.write("ok.toml", stiff(0.99 / (20.0 * f0)))));
    const std::string msg = study_load_error(ws.write("long.toml", stiff(1.01 / (20.0 * f0))));
    CHECK_CONTAINS(msg, "(20 steps per period of the track's cut-on frequency " + g4(f0) + " Hz)");
  }
}

// ---------------------------------------------------------------------------------------------
// Variants and the resolved scenario

TEST_CASE("scenario: a variant overrides only the keys it names") {
  Workspace ws;
  std::string text = seed("nonlinear.toml");
  text += R"(
[[variants]]
name = "base"

[[variants]]
name = "slow_stiff"
vehicle = { speed = 30.0 }
[variants.foundation.parameters]
x = 0.5
)";
  const fs::path file = ws.write("variants.toml", text);
  const Study study = load_study(file, registry_with_throwing());
  CHECK(study.has_variants);
  REQUIRE(study.runs.size() == 2);
  const auto& base = study.runs[0];
  const auto& var = study.runs[1];
  CHECK(base.name == "base");
  CHECK(var.name == "slow_stiff");

  // Overridden values.
  CHECK(base.speed == doctest::Approx(55.55555555555556));
  CHECK(var.speed == 30.0);
  CHECK(base.resolved["foundation"]["parameters"]["x"].get<double>() == 0.21);
  CHECK(var.resolved["foundation"]["parameters"]["x"].get<double>() == 0.5);
  // Everything else comes from the base scenario, in the same table as an override...
  CHECK(var.vehicle_mass == 750.0);
  CHECK(var.static_load == 55e3);
  CHECK(var.resolved["vehicle"]["mass"].get<double>() == 750.0);
  CHECK(var.resolved["foundation"]["parameters"]["k1_0"].get<double>() == 62e6);
  CHECK(var.resolved["foundation"]["parameters"]["form"].get<std::string>() == "incremental");
  CHECK(var.law == "zener_preload");
  // ...or in tables the variant does not mention.
  CHECK(var.length == 160.0);
  CHECK(var.rayleigh_beta == 2e-5);
  REQUIRE(var.probes.size() == 1);
  CHECK(var.probes[0].position == 80.0);
  // Defaults that depend on overridden values are resolved per variant.
  CHECK(base.duration == doctest::Approx(160.0 / 55.55555555555556));
  CHECK(var.duration == doctest::Approx(160.0 / 30.0));
  CHECK(var.resolved["integrator"]["duration"].get<double>() == doctest::Approx(160.0 / 30.0));
  CHECK(var.resolved["variant"].get<std::string>() == "slow_stiff");
  CHECK(base.hash() != var.hash());
  // The variants' law instances are built from their own values.
  REQUIRE(var.law_values.size() == 8);
  CHECK(var.law_values[4] == 0.5);
  CHECK(base.law_values[4] == 0.21);
}

TEST_CASE("scenario: the seed study's variants resolve to the seed single scenarios") {
  const auto dir = fs::path(TRACKDYN_SOURCE_DIR) / "scenarios/seed";
  const Study study = load_study(dir / "study.toml", registry_with_throwing());
  const Study linear = load_study(dir / "linear.toml", registry_with_throwing());
  const Study nonlinear = load_study(dir / "nonlinear.toml", registry_with_throwing());
  REQUIRE(study.runs.size() == 2);
  auto strip = [](nlohmann::json j) {
    j.erase("variant");
    return j;
  };
  CHECK(strip(study.runs[0].resolved) == linear.runs[0].resolved);
  CHECK(strip(study.runs[1].resolved) == nonlinear.runs[0].resolved);
}

TEST_CASE("scenario: duplicate or missing variant names are refused") {
  Workspace ws;
  {
    const std::string text =
        seed("linear.toml") + "\n[[variants]]\nname = \"a\"\n\n[[variants]]\nname = \"a\"\n";
    const fs::path file = ws.write("dup.toml", text);
    const std::string msg = study_load_error(file);
    CHECK_STARTS_WITH(
        msg, at(file, text, "\"a\"", true) + "key 'variants[1].name': \"a\" is used by an earlier variant");
  }
  {
    const std::string text = seed("linear.toml") + "\n[[variants]]\ndescription = \"no name\"\n";
    const fs::path file = ws.write("noname.toml", text);
    const std::string msg = study_load_error(file);
    CHECK_STARTS_WITH(msg, file.string() + ":");
    CHECK_CONTAINS(msg, "key 'variants[0].name': missing; every variant needs a name");
  }
}

TEST_CASE("scenario: an error inside a variant points into the variant") {
  Workspace ws;
  const std::string text =
      seed("linear.toml") + "\n[[variants]]\nname = \"fast\"\nvehicle = { speed = 400.0 }\n";
  const fs::path file = ws.write("variant_range.toml", text);
  const std::string msg = study_load_error(file);
  CHECK_STARTS_WITH(
      msg, at(file, text, "400.0") + "key 'vehicle.speed': value 400 m/s is outside the allowed range");
}

TEST_CASE("scenario: the resolved JSON includes every default") {
  Workspace ws;
  const fs::path file = ws.write("minimal.toml", minimal);
  const Study study = load_study(file, registry_with_throwing());
  REQUIRE(study.runs.size() == 1);
  const auto& s = study.runs[0];
  const nlohmann::json& r = s.resolved;
  CHECK(r["description"].get<std::string>().empty());
  CHECK(r["track"]["length"].get<double>() == 20.0);
  CHECK(r["track"]["element_size"].get<double>() == 0.1);
  CHECK(r["track"]["bending_stiffness"].get<double>() == doctest::Approx(210e9 * 30.55e-6));
  CHECK(r["track"]["mass_per_length"].get<double>() == 60.21);
  CHECK(r["track"]["rayleigh_alpha"].get<double>() == 0.0);
  CHECK(r["track"]["boundary"].get<std::string>() == "pinned");
  CHECK(r["track"]["boundary_left"].get<std::string>() == "pinned");
  CHECK(r["track"]["boundary_right"].get<std::string>() == "pinned");
  CHECK(r["foundation"]["damping"].get<double>() == 0.0);
  CHECK(r["vehicle"]["type"].get<std::string>() == "wheelset");
  CHECK(r["vehicle"]["start_position"].get<double>() == 0.0);
  CHECK(r["contact"]["law"].get<std::string>() == "linear");
  CHECK(r["contact"]["stiffness"].get<double>() == 1e9);
  CHECK(r["integrator"]["scheme"].get<std::string>() == "newmark");
  CHECK(r["integrator"]["time_step"].get<double>() == 2e-5);
  CHECK(r["integrator"]["duration"].get<double>() == doctest::Approx(20.0 / 50.0));
  CHECK(r["integrator"]["beta"].get<double>() == 0.25);
  CHECK(r["integrator"]["gamma"].get<double>() == 0.5);
  CHECK(r["integrator"]["tolerance"].get<double>() == 1e-9);
  CHECK(r["integrator"]["max_iterations"].get<long long>() == 30);
  CHECK(r["integrator"]["newton"].get<std::string>() == "modified");
  CHECK(r["integrator"]["linear_solver"].get<std::string>() == "banded");
  CHECK(r["integrator"]["max_deflection"].get<double>() == 1.0);
  CHECK(r["output"]["probes"].is_array());
  CHECK(r["output"]["probes"].empty());
  CHECK(r["output"]["record_every"].get<long long>() == 1);
  CHECK(r["output"]["foundation_forces"].get<bool>() == false);
  CHECK(r["output"]["foundation_every"].get<long long>() == 100);
  CHECK(s.steps == 20000);

  // A nodal law's defaults and provenance are resolved too.
  const Study nl =
      load_study(fs::path(TRACKDYN_SOURCE_DIR) / "scenarios/seed/nonlinear.toml", registry_with_throwing());
  const nlohmann::json& f = nl.runs[0].resolved["foundation"];
  CHECK(f["law"].get<std::string>() == "zener_preload");
  CHECK(f["parameters"]["reference_length"].get<double>() == 1.0);
  CHECK(f["parameters"]["P0"].get<double>() == 64e3);
  CHECK(f["parameters"]["preload_measure"].get<std::string>() == "per_unit_length");
  CHECK(f["plugin"]["id"].get<std::string>() == "trackdyn.zener_preload");
  CHECK(f["plugin"]["version"].get<std::string>() == "1.1.0");
  CHECK(f["plugin"]["file_hash"].get<std::string>().size() == 16);
}

TEST_CASE("scenario: the scenario hash follows the resolved values") {
  Workspace ws;
  const fs::path a = ws.write("a.toml", minimal);
  const fs::path b =
      ws.write("b.toml", replaced(minimal, "speed = 50.0", "speed = 50.0\nstart_position = 0.0"));
  const fs::path c = ws.write("c.toml", replaced(minimal, "speed = 50.0", "speed = 40.0"));
  const auto ha = load_study(a, registry_with_throwing()).runs[0].hash();
  CHECK(ha.size() == 16);
  CHECK(load_study(b, registry_with_throwing()).runs[0].hash() == ha);  // an explicit default changes nothing
  CHECK(load_study(c, registry_with_throwing()).runs[0].hash() != ha);
}

TEST_CASE(
    "scenario: [output] sample_rate decimates by 1/(time_step rate), format selects npy, both absent by "
    "default") {
  // 5 kHz at time_step 2e-5 s (50 kHz) is decimation 10; without the keys the resolved [output]
  // has neither (so the scenario's hash is what it was before the keys existed) and the
  // recorders write CSV every record_every-th step, unfiltered.
  Workspace ws;
  const Study plain = load_study(ws.write("plain.toml", minimal), registry_with_throwing());
  const auto& p = plain.runs[0];
  CHECK_FALSE(p.resolved["output"].contains("sample_rate"));
  CHECK_FALSE(p.resolved["output"].contains("format"));
  CHECK(p.table_output().format == trackdyn::recorder::FileFormat::csv);
  CHECK(p.table_output().decimation == 1);
  const std::string text = std::string(minimal) + "\n[output]\nsample_rate = 5000.0\nformat = \"npy\"\n";
  const Study rated = load_study(ws.write("rated.toml", text), registry_with_throwing());
  const auto& s = rated.runs[0];
  CHECK(s.sample_decimation == 10);
  CHECK(s.table_output().decimation == 10);
  CHECK(s.table_output().every == 1);
  CHECK(s.table_output().format == trackdyn::recorder::FileFormat::npy);
  CHECK(s.resolved["output"]["sample_rate"].get<double>() == 5000.0);
  CHECK(s.hash() != p.hash());
}
