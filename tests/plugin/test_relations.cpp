// Relations between parameters (ABI 1.2 td_relation, trackdyn/sdk/schema_checks.hpp): parsed into
// sum_i a_i v_i + b <= 0, refused with their text when violated (by Law::create, so by every
// scenario and lab protocol), checked at load, and kept by the fit's start points (move_inside).
#include <doctest/doctest.h>

#include "support/message_checks.hpp"
#include "support/temp_dir.hpp"

#include "input/input_error.hpp"
#include "lab/protocol.hpp"
#include "plugin/registry.hpp"

#include <trackdyn/sdk/schema_checks.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using trackdyn::plugin::Law;
using trackdyn::plugin::PluginError;
using trackdyn::plugin::Registry;

namespace {

const Registry& builtin() {
  static const Registry r({TRACKDYN_BUILTIN_PLUGIN_DIR});
  return r;
}

constexpr td_param_spec kSchema[] = {
    {"k", "N/m^2", "stiffness", TD_PARAM_REAL, 0, 1.0, 0.0, HUGE_VAL, nullptr},
    {"k_series", "N/m^2", "series stiffness", TD_PARAM_REAL, 0, 2.0, 0.0, HUGE_VAL, nullptr},
    {"form", "-", "a choice", TD_PARAM_CHOICE, 0, 0.0, 0.0, 0.0, "a|b"}};

std::string parse_error(const char* expression) {
  std::string error;
  const auto r = trackdyn::sdk::parse_relation(kSchema, td_relation{expression, "doc"}, error);
  return r ? std::string() : error;
}

/// Index of a schema entry by name.
std::size_t index_of(const Law& law, const std::string& name) {
  const auto s = law.schema();
  const auto it = std::find_if(s.begin(), s.end(), [&](const td_param_spec& p) { return name == p.name; });
  REQUIRE(it != s.end());
  return static_cast<std::size_t>(it - s.begin());
}

}  // namespace

TEST_CASE("relations: linear inequalities parse into coefficients, constant and strictness") {
  // "2.5 * k - k_series + 3 >= 1" is k_series - 2.5 k - 2 <= 0.
  std::string error;
  const auto r =
      trackdyn::sdk::parse_relation(kSchema, td_relation{"2.5 * k - k_series + 3 >= 1", "why"}, error);
  REQUIRE_MESSAGE(r.has_value(), error);
  CHECK(r->coefficients == std::vector<double>{-2.5, 1.0, 0.0});
  CHECK(r->constant == doctest::Approx(-2.0));
  CHECK_FALSE(r->strict);
  CHECK(r->holds(std::vector<double>{1.0, 4.5, 0.0}));  // 4.5 - 2.5 - 2 = 0
  CHECK_FALSE(r->holds(std::vector<double>{1.0, 4.6, 0.0}));
  const auto strict = trackdyn::sdk::parse_relation(kSchema, td_relation{"k_series > k", "why"}, error);
  REQUIRE(strict.has_value());
  CHECK(strict->strict);
  CHECK_FALSE(strict->holds(std::vector<double>{2.0, 2.0, 0.0}));  // equality violates a strict one
  CHECK(strict->holds(std::vector<double>{2.0, 2.0000001, 0.0}));
}

TEST_CASE("relations: a malformed relation is refused naming what is wrong") {
  CHECK_CONTAINS(parse_error("k <= k_max"), "parameter 'k_max' is not in the schema");
  CHECK_CONTAINS(parse_error("form <= k"), "parameter 'form' is a choice");
  CHECK_CONTAINS(parse_error("k = k_series"), "expected <=, <, >= or >");
  CHECK_CONTAINS(parse_error("k <= k_series k"), "unexpected text");
  CHECK_CONTAINS(parse_error("k - k <= 1"), "names no parameter");
  CHECK_CONTAINS(parse_error("2 * <= k"), "expected a parameter name after '*'");
  CHECK(parse_error("-k_series < 0.5 * k + 1e6").empty());
}

TEST_CASE("relations: a plugin whose relation names an undeclared parameter is refused at load") {
  Registry reg({fs::path(TRACKDYN_TEST_PLUGIN_DIR) / "bad_relation"});
  CHECK(reg.laws().empty());
  REQUIRE(reg.rejected().size() == 1);
  CHECK_CONTAINS(reg.rejected()[0].reason, "law 'relation_law' has an invalid schema");
  CHECK_CONTAINS(reg.rejected()[0].reason, "relation 'k <= k_max': parameter 'k_max' is not in the schema");
}

TEST_CASE("relations: bouc_wen refuses gamma > beta with the relation's text, before the plugin is asked") {
  const Law& law = builtin().find("bouc_wen");
  REQUIRE(law.relations().size() == 2);
  std::vector<double> v = trackdyn::sdk::placeholder_values(law.schema());
  v[index_of(law, "beta")] = 6e3;
  v[index_of(law, "gamma")] = 8e3;
  const auto violated = law.violated_relation(v);
  REQUIRE(violated.has_value());
  CHECK_CONTAINS(*violated, "relation 'gamma <= beta' does not hold: beta = 6000 1/m^n, gamma = 8000 1/m^n");
  CHECK_THROWS_WITH_AS((void)law.create(v),
                       doctest::Contains("refused its parameters: relation 'gamma <= beta' does not hold"),
                       PluginError);
  v[index_of(law, "gamma")] = -6e3;  // beta + gamma = 0: the strict relation
  CHECK_CONTAINS(law.violated_relation(v).value_or(""), "relation '-gamma < beta' does not hold");
  v[index_of(law, "gamma")] = 6e3;  // gamma = beta is allowed
  CHECK_FALSE(law.violated_relation(v).has_value());
  CHECK_NOTHROW((void)law.create(v));
}

TEST_CASE("relations: a lab protocol with violating values is refused at its parameters, with the text") {
  trackdyn::testing::TempDir dir("trackdyn_relations_test");
  const auto file =
      dir.write("lab.toml",
                "[law]\nlaw = \"bouc_wen\"\n[law.parameters]\nbeta = 3e3\ngamma = 5e3\n"
                "[sample]\nlength = 0.75\n[protocol]\ncontrol = \"displacement\"\npreloads = [0.0]\n"
                "amplitudes = [1e-4]\nfrequencies = [1.0]\n");
  try {
    (void)trackdyn::lab::load_lab_protocol(file, builtin());
    FAIL("a violated relation was accepted");
  } catch (const trackdyn::input::InputError& e) {
    const std::string m = e.what();
    CHECK_CONTAINS(m, "lab.toml:3:1: key 'law.parameters'");
    CHECK_CONTAINS(m, "relation 'gamma <= beta' does not hold: beta = 3000 1/m^n, gamma = 5000 1/m^n");
  }
}

TEST_CASE("relations: move_inside moves only the adjustable values, just inside, within the bounds") {
  // Expectation: gamma = 8000 > beta = 6000 with only gamma adjustable becomes gamma = beta (to
  // 1e-12 relative, inside); with both adjustable both move (the projection in relative variables
  // moves each in proportion to its magnitude); values already inside are left bit for bit.
  const Law& law = builtin().find("bouc_wen");
  const std::size_t b = index_of(law, "beta"), g = index_of(law, "gamma");
  std::vector<double> v = trackdyn::sdk::placeholder_values(law.schema());
  v[b] = 6e3;
  v[g] = 8e3;
  std::vector<bool> only_gamma(v.size(), false);
  only_gamma[g] = true;
  std::vector<double> w = v;
  REQUIRE(law.move_inside(w, only_gamma));
  CHECK(w[b] == 6e3);
  CHECK(w[g] <= 6e3);
  CHECK(w[g] == doctest::Approx(6e3).epsilon(1e-11));
  CHECK_FALSE(law.violated_relation(w).has_value());
  std::vector<bool> both(v.size(), false);
  both[b] = both[g] = true;
  w = v;
  REQUIRE(law.move_inside(w, both));
  CHECK(w[b] > 6e3);
  CHECK(w[g] < 8e3);
  CHECK_FALSE(law.violated_relation(w).has_value());
  const std::vector<double> inside = w;
  REQUIRE(law.move_inside(w, both));
  CHECK(w == inside);
  // Nothing adjustable in the violated relation: it cannot.
  std::vector<bool> none(v.size(), false);
  w = v;
  CHECK_FALSE(law.move_inside(w, none));
}
