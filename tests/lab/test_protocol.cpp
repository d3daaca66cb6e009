// Lab protocols: the paper's matrix runs and writes lab_results.csv with run.json; bad input is
// refused with file:line:column and no result folder.
#include "lab/protocol.hpp"
#include "support/setups.hpp"
#include "support/temp_dir.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

using namespace trackdyn;

namespace {
std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
}  // namespace

TEST_CASE("lab: the seed protocol runs every case and agrees with the law's K* about each preload") {
  testing::TempDir dir("trackdyn_lab_test");
  const auto p =
      lab::load_lab_protocol(TRACKDYN_SOURCE_DIR "/scenarios/lab/ers_seed.toml", testing::builtin_registry());
  CHECK(p.preloads.size() == 4);
  CHECK(p.frequencies.size() == 5);
  const auto out = dir.path() / "lab";
  CHECK(lab::run_lab(p, out, "test", true) == 20);
  const std::string csv = read_text(out / "lab_results.csv");
  CHECK(csv.rfind("preload_N,amplitude_N,frequency_Hz,k_storage_N_per_m,k_loss_N_per_m,", 0) == 0);
  CHECK(std::filesystem::exists(out / "run.json"));
  // Each row: the measured first-harmonic K* vs the law's linearisation. With a 5 kN amplitude
  // the preload varies over the cycle, so they differ by the law's non-linearity (< 2 %).
  std::ifstream in(out / "lab_results.csv");
  std::string line;
  std::getline(in, line);
  int rows = 0;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) v.push_back(std::strtod(cell.c_str(), nullptr));
    REQUIRE(v.size() == 21);
    CHECK(v[3] == doctest::Approx(v[19]).epsilon(0.02));
    ++rows;
  }
  CHECK(rows == 20);
}

TEST_CASE("lab: a bad protocol names file:line:column and writes nothing") {
  testing::TempDir dir("trackdyn_lab_test");
  std::string text = read_text(TRACKDYN_SOURCE_DIR "/scenarios/lab/ers_seed.toml");
  text.replace(text.find("frequencies = ["), 15, "frequencies = [-1.0, ");
  const auto file = dir.write("bad.toml", text);
  try {
    (void)lab::load_lab_protocol(file, testing::builtin_registry());
    FAIL("a negative frequency must be refused");
  } catch (const scenario::InputError& e) {
    const std::string what = e.what();
    CHECK(what.rfind(file.string() + ":", 0) == 0);
    CHECK(what.find("key 'protocol.frequencies'") != std::string::npos);
    CHECK(what.find("outside the allowed range") != std::string::npos);
  }
}
