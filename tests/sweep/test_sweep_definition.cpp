// Sweep definitions ([sweep] in a scenario file): the cases a grid, zip or random sweep makes,
// their content-hash ids (independent of axis names and order, equal to the plain scenario with
// the value written in), errors at the sweep file's line:column with the key's own message, and
// the balanced partition used for MPI ranks and job-array shards.
#include <doctest/doctest.h>

#include "support/setups.hpp"
#include "support/temp_dir.hpp"

#include "input/input_error.hpp"
#include "plugin/registry.hpp"
#include "scenario/scenario.hpp"
#include "sweep/definition.hpp"
#include "sweep/schedule.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using trackdyn::input::InputError;
using trackdyn::plugin::Registry;
using namespace trackdyn::sweep;

#include "support/message_checks.hpp"

namespace {

/// The tests' base scenario (a 20 m track, a linear and a non-linear variant) + `sweep` as written.
std::string base(const std::string& sweep) {
  std::ifstream in(fs::path(TRACKDYN_SOURCE_DIR) / "tests/sweep/small_study.toml");
  std::stringstream text;
  text << in.rdbuf();
  REQUIRE(text.str().find("[[variants]]") != std::string::npos);
  return text.str() + sweep;
}

std::set<std::string> ids(const Definition& d) {
  std::set<std::string> out;
  for (const auto& c : d.cases) out.insert(c.id);
  return out;
}

/// The error message of loading `text` as a sweep file.
std::string definition_load_error(const trackdyn::testing::TempDir& dir, const std::string& text) {
  const fs::path f = dir.write("sweep.toml", text);
  try {
    (void)load_definition(f, trackdyn::testing::builtin_registry());
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("a grid crosses every variant with the axes that apply to it") {
  trackdyn::testing::TempDir dir("td_sweep");
  const auto f = dir.write("s.toml", base(R"([sweep]
[[sweep.axes]]
key = "vehicle.speed"
values = [20.0, 30.0, 40.0]
[[sweep.axes]]
key = "foundation.parameters.x"
from = 0.0
to = 0.4
steps = 3
variants = ["nonlinear"]
)"));
  const Definition d = load_definition(f, trackdyn::testing::builtin_registry());
  // linear: 3 speeds; nonlinear: 3 speeds x 3 exponents.
  REQUIRE(d.cases.size() == 12);
  CHECK(ids(d).size() == 12);
  CHECK(d.cases.front().variant == "linear");
  CHECK(!d.cases.front().axes.contains("foundation.parameters.x"));
  // The last axis varies fastest; a range includes both ends exactly.
  CHECK(d.cases[3].axes["vehicle.speed"] == 20.0);
  CHECK(d.cases[3].axes["foundation.parameters.x"] == 0.0);
  CHECK(d.cases[5].axes["foundation.parameters.x"] == 0.4);
  CHECK(d.cases[5].scenario->speed == 20.0);
  CHECK(d.cases[5].scenario->law_values[4] == doctest::Approx(0.4));
  CHECK(d.axes[0].column == "vehicle.speed_m_per_s");
  for (const auto& c : d.cases) {
    CHECK(c.error.empty());
    CHECK(c.number >= 1);
  }
}

TEST_CASE("the case id is the resolved scenario: axis order, names and variant labels do not enter it") {
  trackdyn::testing::TempDir dir("td_sweep");
  const std::string a = R"([sweep]
[[sweep.axes]]
key = "vehicle.speed"
values = [20.0, 30.0]
[[sweep.axes]]
key = "vehicle.static_load"
values = [50e3, 55e3]
)";
  const std::string b = R"([sweep]
history_cases = [2]
[[sweep.axes]]
key = "vehicle.static_load"
values = [55e3, 50000]
[[sweep.axes]]
key = "vehicle.speed"
from = 20
to = 30
steps = 2
)";
  const Definition da = load_definition(dir.write("a.toml", base(a)), trackdyn::testing::builtin_registry());
  std::string renamed = base(b);
  const std::string description = "description = \"sweep test\"";
  REQUIRE(renamed.find(description) != std::string::npos);
  renamed.replace(renamed.find(description), description.size(), "description = \"another\"");
  const Definition db = load_definition(dir.write("b.toml", renamed), trackdyn::testing::builtin_registry());
  REQUIRE(da.cases.size() == 8);
  CHECK(ids(da) == ids(db));

  // The same case written out as a plain scenario (variant "nonlinear", speed 30, load 50 kN) has
  // the same id: the id is a function of the content alone.
  std::string plain = base("");
  plain.replace(plain.find("speed = 40.0"), 12, "speed = 30.0");
  plain.replace(plain.find("static_load = 55e3"), 18, "static_load = 50e3");
  const auto study =
      trackdyn::scenario::load_study(dir.write("plain.toml", plain), trackdyn::testing::builtin_registry());
  const std::string id = case_id(study.runs[1]);
  CHECK(ids(da).count(id) == 1);
  CHECK(study.runs[1].resolved.contains("variant"));  // a study still records its variant name
}

TEST_CASE("zip pairs values, random draws are reproducible, within bounds and per axis") {
  trackdyn::testing::TempDir dir("td_sweep");
  const Definition z = load_definition(dir.write("z.toml", base(R"([sweep]
mode = "zip"
[[sweep.axes]]
key = "vehicle.speed"
values = [20.0, 30.0, 40.0]
[[sweep.axes]]
key = "vehicle.static_load"
values = [40e3, 50e3, 60e3]
)")),
                                       trackdyn::testing::builtin_registry());
  REQUIRE(z.cases.size() == 6);
  CHECK(z.cases[1].scenario->speed == 30.0);
  CHECK(z.cases[1].scenario->static_load == 50e3);

  auto random = [&](int seed, bool swapped) {
    const std::string speed = "[[sweep.axes]]\nkey = \"vehicle.speed\"\nlower = 10.0\nupper = 50.0\n";
    const std::string load =
        "[[sweep.axes]]\nkey = \"vehicle.static_load\"\nlower = 1e4\nupper = 1e5\nscale = \"log\"\n";
    return load_definition(
        dir.write("r.toml", base("[sweep]\nmode = \"random\"\ndraws = 5\nseed = " + std::to_string(seed) +
                                 "\n" + (swapped ? load + speed : speed + load))),
        trackdyn::testing::builtin_registry());
  };
  const Definition r1 = random(7, false), r2 = random(7, true), r3 = random(8, false);
  REQUIRE(r1.cases.size() == 10);
  CHECK(ids(r1) == ids(r2));  // each axis draws from its own stream: order does not matter
  CHECK(ids(r1) != ids(r3));
  for (const auto& c : r1.cases) {
    CHECK(c.scenario->speed >= 10.0);
    CHECK(c.scenario->speed <= 50.0);
    CHECK(c.scenario->static_load >= 1e4);
    CHECK(c.scenario->static_load <= 1e5);
  }
  // The variants share the draws (a paired comparison).
  CHECK(r1.cases[0].axes == r1.cases[5].axes);
}

TEST_CASE("cases that resolve equal run once") {
  trackdyn::testing::TempDir dir("td_sweep");
  // 40.0 is the base speed: "speed = 40" and the base case are the same scenario.
  const Definition d = load_definition(dir.write("d.toml", base(R"([sweep]
[[sweep.axes]]
key = "vehicle.speed"
values = [40.0, 40]
)")),
                                       trackdyn::testing::builtin_registry());
  CHECK(d.cases.size() == 2);  // one per variant
  CHECK(d.duplicates == 2);
}

TEST_CASE("an axis value outside its key's range is reported at the sweep file's line:column") {
  trackdyn::testing::TempDir dir("td_sweep");
  const std::string text = base(R"([sweep]
[[sweep.axes]]
key = "vehicle.speed"
values = [20.0, 400.0]
)");
  // Line and column of "400.0" in the text.
  const std::size_t at = text.find("400.0");
  const long line = std::count(text.begin(), text.begin() + static_cast<long>(at), '\n') + 1;
  const long column = static_cast<long>(at - text.rfind('\n', at));
  const fs::path f = dir.write("sweep.toml", text);
  const Definition d =
      load_definition(f, trackdyn::testing::builtin_registry());  // the other cases load: not fatal
  REQUIRE(d.cases.size() == 4);
  const auto& bad = d.cases[1];
  CHECK(!bad.scenario);
  CHECK_STARTS_WITH(bad.error, f.string() + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ");
  CHECK_CONTAINS(bad.error, "key 'vehicle.speed': value 400 m/s is outside the allowed range [0, 300] m/s");
  CHECK(bad.id.rfind("input-", 0) == 0);
  CHECK(d.cases[0].error.empty());
}

TEST_CASE("an unknown axis key path is an error with 'did you mean' at the axis' key") {
  trackdyn::testing::TempDir dir("td_sweep");
  const std::string text = base("[sweep]\n[[sweep.axes]]\nkey = \"vehicle.sped\"\nvalues = [20.0]\n");
  const std::size_t at = text.find("\"vehicle.sped\"");
  const long line = std::count(text.begin(), text.begin() + static_cast<long>(at), '\n') + 1;
  const std::string e = definition_load_error(dir, text);
  CHECK_CONTAINS(e, ":" + std::to_string(line) + ":7: unknown key 'vehicle.sped' (did you mean 'speed'?)");

  CHECK_CONTAINS(definition_load_error(
                     dir, base("[sweep]\n[[sweep.axes]]\nkey = \"foundation.parameters.xx\"\nvalues = [0.1]\n"
                               "variants = [\"nonlinear\"]\n")),
                 "unknown key 'foundation.parameters.xx' (did you mean 'x'?)");
  CHECK_CONTAINS(
      definition_load_error(dir, base("[sweep]\n[[sweep.axes]]\nkey = \"vehicle.speed\"\nvalues = [20.0]\n"
                                      "variants = [\"nonlinar\"]\n")),
      "\"nonlinar\" is not a variant of this file (did you mean \"nonlinear\"?)");
}

TEST_CASE("a malformed [sweep] table names the key and the fix") {
  trackdyn::testing::TempDir dir("td_sweep");
  CHECK_CONTAINS(
      definition_load_error(
          dir, base("[sweep]\nmode = \"grdi\"\n[[sweep.axes]]\nkey = \"vehicle.speed\"\nvalues = [1.0]\n")),
      "key 'sweep.mode': \"grdi\" is not allowed; use one of \"grid\", \"zip\", \"random\" (did you mean "
      "\"grid\"?)");
  CHECK_CONTAINS(definition_load_error(dir, base("[sweep]\nmode = \"grid\"\n")), "missing [[sweep.axes]]");
  CHECK_CONTAINS(definition_load_error(dir, base("[sweep]\n[[sweep.axes]]\nkey = \"vehicle.speed\"\n")),
                 "give its values: values = [...] or from, to, steps");
  CHECK_CONTAINS(definition_load_error(
                     dir, base("[sweep]\n[[sweep.axes]]\nkey = \"vehicle.speed\"\nfrom = 1.0\nto = 2.0\n")),
                 "missing required key 'sweep.axes[0].steps'");
  CHECK_CONTAINS(
      definition_load_error(
          dir, base("[sweep]\nmode = \"zip\"\n[[sweep.axes]]\nkey = \"vehicle.speed\"\nvalues = [1.0, 2.0]\n"
                    "[[sweep.axes]]\nkey = \"vehicle.mass\"\nvalues = [1.0]\n")),
      "all axes need the same number of values: 'vehicle.speed' has 2, 'vehicle.mass' has 1");
  CHECK_CONTAINS(
      definition_load_error(
          dir, base("[sweep]\nmode = \"random\"\n[[sweep.axes]]\nkey = \"vehicle.speed\"\nlower = 1.0\n"
                    "upper = 2.0\n")),
      "missing required key 'sweep.draws'");
  CHECK_CONTAINS(definition_load_error(
                     dir, base("[sweep]\n[[sweep.axes]]\nkey = \"vehicle\"\nvalues = [1.0]\n[[sweep.axes]]\n"
                               "key = \"vehicle.speed\"\nvalues = [1.0]\n")),
                 "\"vehicle.speed\" overlaps the axis \"vehicle\"");
  CHECK_CONTAINS(definition_load_error(
                     dir, base("[sweep]\n[[sweep.axes]]\nkey = \"output.probes[0]\"\nvalues = [1.0]\n")),
                 "is not a valid name");
  CHECK_CONTAINS(definition_load_error(
                     dir, base("[sweep]\nhistory_cases = [99]\n[[sweep.axes]]\nkey = \"vehicle.speed\"\n"
                               "values = [20.0]\n")),
                 "key 'sweep.history_cases': expected a case number in [1, 2]");
}

TEST_CASE("`trackdyn run` refuses a sweep file and a plain scenario is not a sweep") {
  trackdyn::testing::TempDir dir("td_sweep");
  const auto f =
      dir.write("s.toml", base("[sweep]\n[[sweep.axes]]\nkey = \"vehicle.speed\"\nvalues = [20.0]\n"));
  try {
    (void)trackdyn::scenario::load_study(f, trackdyn::testing::builtin_registry());
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK_CONTAINS(e.what(), "this file defines a [sweep] (a parameter study): run it with `trackdyn sweep");
  }
  CHECK_CONTAINS(definition_load_error(dir, base("")), "no [sweep] table");
}

TEST_CASE("the partition balances cost and does not depend on the items' order") {
  const std::vector<double> cost{5, 1, 4, 2, 3, 3, 1, 5};
  const std::vector<std::string> key{"h", "a", "g", "b", "e", "f", "c", "d"};
  const auto p = partition(cost, key, 2);
  REQUIRE(p.size() == 2);
  double load[2] = {0, 0};
  std::set<std::size_t> all;
  for (std::size_t k = 0; k < 2; ++k)
    for (const std::size_t i : p[k]) {
      load[k] += cost[i];
      all.insert(i);
    }
  CHECK(all.size() == cost.size());
  CHECK(load[0] == 12.0);  // 24 in all: a perfect split exists and LPT finds it here
  CHECK(load[1] == 12.0);
  // Reversed input order: the same items (by key) in the same parts.
  std::vector<double> rc(cost.rbegin(), cost.rend());
  std::vector<std::string> rk(key.rbegin(), key.rend());
  const auto q = partition(rc, rk, 2);
  for (std::size_t k = 0; k < 2; ++k) {
    std::set<std::string> a, b;
    for (const std::size_t i : p[k]) a.insert(key[i]);
    for (const std::size_t i : q[k]) b.insert(rk[i]);
    CHECK(a == b);
  }
}

TEST_CASE("shards: I/N is checked, Slurm array variables give the slice") {
  CHECK(parse_shard("2/3").index == 2);
  CHECK(parse_shard("2/3").count == 3);
  for (const char* bad : {"0/3", "4/3", "3", "a/b", "1/0"}) {
    try {
      (void)parse_shard(bad);
      FAIL("no error for " << bad);
    } catch (const InputError& e) {
      CHECK_CONTAINS(e.what(), "expected I/N with 1 <= I <= N");
    }
  }
  ::setenv("SLURM_ARRAY_TASK_ID", "5", 1);
  ::setenv("SLURM_ARRAY_TASK_COUNT", "3", 1);
  ::setenv("SLURM_ARRAY_TASK_MIN", "1", 1);
  ::setenv("SLURM_ARRAY_TASK_STEP", "2", 1);
  const auto s = shard_from_environment();  // --array=1-5:2 -> tasks 1, 3, 5
  REQUIRE(s.has_value());
  CHECK(s->index == 3);
  CHECK(s->count == 3);
  ::setenv("SLURM_ARRAY_TASK_ID", "4", 1);
  CHECK_THROWS_AS((void)shard_from_environment(), InputError);
  for (const char* v :
       {"SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_COUNT", "SLURM_ARRAY_TASK_MIN", "SLURM_ARRAY_TASK_STEP"})
    ::unsetenv(v);
  CHECK(!shard_from_environment().has_value());
}

TEST_CASE("unit suffixes of CSV column names") {
  CHECK(unit_suffix("m/s") == "m_per_s");
  CHECK(unit_suffix("N/m^2") == "N_per_m2");
  CHECK(unit_suffix("N s/m^2") == "N_s_per_m2");
  CHECK(unit_suffix("-") == "");
  CHECK(unit_suffix("") == "");
}
