// Lab protocols: the paper's matrix runs and writes table.csv with run.json; bad input is
// refused with file:line:column and no result folder.
#include "lab/measured_table.hpp"
#include "lab/protocol.hpp"
#include "support/read_text.hpp"
#include "support/setups.hpp"
#include "support/temp_dir.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

using namespace trackdyn;

namespace {
using testing::read_text;
}  // namespace

TEST_CASE("lab: the seed protocol runs every case and agrees with the law's K* about each preload") {
  testing::TempDir dir("trackdyn_lab_test");
  const auto p =
      lab::load_lab_protocol(TRACKDYN_SOURCE_DIR "/scenarios/seed/ers_lab.toml", testing::builtin_registry());
  CHECK(p.preloads.size() == 4);
  CHECK(p.frequencies.size() == 5);
  const auto out = dir.path() / "lab";
  CHECK(lab::run_lab(p, out, "test", true) == 20);
  const std::string csv = read_text(out / "table.csv");
  CHECK(csv.find("# sample_length_m = 0.75") != std::string::npos);
  CHECK(csv.find("\npreload_N,frequency_Hz,amplitude_N,k_eq_N_per_m2,c_eq_Ns_per_m2,") != std::string::npos);
  CHECK(std::filesystem::exists(out / "run.json"));
  // The table reads back as a measured table (the fitter's input), per unit length.
  const auto table = lab::read_measured_table(out / "table.csv");
  REQUIRE(table.sample_length.has_value());
  CHECK(*table.sample_length == doctest::Approx(0.75));
  REQUIRE(table.points.size() == 20);
  // Each row: the measured first-harmonic k_eq, c_eq vs the law's linearisation about the
  // preload. With a 5 kN amplitude the preload varies over the cycle, so they differ by the
  // law's non-linearity (measured: < 0.04 %).
  std::ifstream in(out / "table.csv");
  std::string line;
  int rows = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 'p') continue;
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) v.push_back(std::strtod(cell.c_str(), nullptr));
    REQUIRE(v.size() == 20);
    CHECK(v[15] == doctest::Approx(0.75 * v[3]).epsilon(1e-9));  // per sample = per metre x L (10 digits)
    CHECK(v[3] == doctest::Approx(v[13]).epsilon(0.005));
    CHECK(v[4] == doctest::Approx(v[14]).epsilon(0.005));
    CHECK(table.points[static_cast<std::size_t>(rows)].k_eq == doctest::Approx(v[3]).epsilon(1e-9));
    ++rows;
  }
  CHECK(rows == 20);
}

TEST_CASE("lab: a bad protocol names file:line:column and writes nothing") {
  testing::TempDir dir("trackdyn_lab_test");
  std::string text = read_text(TRACKDYN_SOURCE_DIR "/scenarios/seed/ers_lab.toml");
  text.replace(text.find("frequencies = ["), 15, "frequencies = [-1.0, ");
  const auto file = dir.write("bad.toml", text);
  try {
    (void)lab::load_lab_protocol(file, testing::builtin_registry());
    FAIL("a negative frequency must be refused");
  } catch (const input::InputError& e) {
    const std::string what = e.what();
    CHECK(what.rfind(file.string() + ":", 0) == 0);
    CHECK(what.find("key 'protocol.frequencies'") != std::string::npos);
    CHECK(what.find("outside the allowed range") != std::string::npos);
  }
}
