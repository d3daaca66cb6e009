// sdk/LAB.md documents every key of `trackdyn lab` and `trackdyn frf` protocols: for each table the
// keys its tables list are exactly the keys the reader accepts there (what an unknown key's error
// lists as "allowed here"), so the documentation cannot fall behind the readers.
#include <doctest/doctest.h>

#include "support/temp_dir.hpp"

#include "input/input_error.hpp"
#include "lab/frf.hpp"
#include "lab/protocol.hpp"
#include "plugin/registry.hpp"

#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

namespace {

using Keys = std::map<std::string, std::set<std::string>>;  // table ("" = root) -> keys

/// The keys of one section of LAB.md ("## `trackdyn lab" or "## `trackdyn frf"): rows "| `KEY` |",
/// KEY = "name", "[table] name", "[[table]] name" or "[table.parameters]" (key parameters of table).
Keys documented(const std::string& section) {
  std::ifstream in(TRACKDYN_SOURCE_DIR "/sdk/LAB.md");
  REQUIRE(in);
  Keys keys;
  std::string line;
  bool inside = false;
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) inside = line.rfind(section, 0) == 0;
    if (!inside || line.rfind("| `", 0) != 0) continue;
    const std::string key = line.substr(3, line.find('`', 3) - 3);
    if (key.rfind("[[", 0) == 0) {
      const auto close = key.find("]]");
      keys[key.substr(2, close - 2)].insert(key.substr(close + 3));
    } else if (key.front() == '[' && key.back() == ']') {  // [table.parameters]
      const std::string inner = key.substr(1, key.size() - 2);
      keys[inner.substr(0, inner.find('.'))].insert(inner.substr(inner.find('.') + 1));
    } else if (key.front() == '[') {
      const auto close = key.find(']');
      keys[key.substr(1, close - 1)].insert(key.substr(close + 2));
    } else {
      keys[""].insert(key);
    }
  }
  for (const auto& [table, names] : keys)
    if (!table.empty()) keys[""].insert(table);
  return keys;
}

/// The "allowed here" list of the error an unknown key in `table` of `text` raises.
std::set<std::string> allowed(const std::string& text, const std::string& table, bool frf) {
  std::string input = text;
  const std::string marker =
      table.empty() ? "" : (frf && table == "cases" ? "[[cases]]\n" : "[" + table + "]\n");
  const auto at = marker.empty() ? 0 : input.find(marker) + marker.size();
  input.insert(at, "zzz_unknown = 1\n");
  trackdyn::testing::TempDir dir("trackdyn_lab_keys_test");
  const auto file = dir.write("input.toml", input);
  static const trackdyn::plugin::Registry registry({TRACKDYN_BUILTIN_PLUGIN_DIR});
  std::string message;
  try {
    if (frf)
      (void)trackdyn::lab::load_frf(file, registry);
    else
      (void)trackdyn::lab::load_lab_protocol(file, registry);
  } catch (const trackdyn::input::InputError& e) {
    message = e.what();
  }
  const auto pos = message.find("allowed here: ");
  REQUIRE_MESSAGE(pos != std::string::npos, "no 'allowed here' in: " << message);
  std::set<std::string> out;
  std::stringstream ss(message.substr(pos + 14));
  std::string item;
  while (std::getline(ss, item, ',')) out.insert(item.substr(item.find_first_not_of(' ')));
  return out;
}

}  // namespace

TEST_CASE("sdk: LAB.md lists exactly the keys of a lab protocol") {
  const std::string lab =
      "[law]\nlaw = \"kelvin_voigt\"\n[law.parameters]\nk = 1e7\n[sample]\nlength = 0.75\n[protocol]\n"
      "preloads = [0.0]\namplitudes = [1.0]\nfrequencies = [1.0]\n";
  const Keys doc = documented("## `trackdyn lab");
  REQUIRE(doc.size() == 4);  // root, law, sample, protocol
  for (const auto& [table, keys] : doc) {
    CAPTURE(table);
    CHECK(allowed(lab, table, false) == keys);
  }
}

TEST_CASE("sdk: LAB.md lists exactly the keys of an frf protocol") {
  const std::string frf =
      "[sample]\nmass = 60.21\n[numerics]\ncycles = 8\n[[cases]]\nname = \"a\"\nlaw = \"kelvin_voigt\"\n"
      "preloads = [0.0]\nfrequency_min = 1.0\nfrequency_max = 2.0\nfrequency_step = 1.0\n"
      "[cases.parameters]\nk = 1e7\n";
  const Keys doc = documented("## `trackdyn frf");
  REQUIRE(doc.size() == 4);  // root, sample, numerics, cases
  for (const auto& [table, keys] : doc) {
    CAPTURE(table);
    CHECK(allowed(frf, table, true) == keys);
  }
}
