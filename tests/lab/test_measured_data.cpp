// Tables indexes (one file per isotherm) and the measured-data dispatch: the NIST DMA set reads to
// its raw values, a declared specimen turns moduli into the stiffness K = M A / t, and every
// malformed index is refused with file:line:column, the key and the fix.
#include "input/input_error.hpp"
#include "lab/measured_data.hpp"
#include "support/message_checks.hpp"
#include "support/temp_dir.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using namespace trackdyn;
namespace fs = std::filesystem;

namespace {

using testing::error_of;

const std::string kTable = "Frequency (Hz)\tE' (MPa)\tE'' (MPa)\n1\t8\t1\n10\t9\t1.5\n";

}  // namespace

TEST_CASE("tables index: the NIST vinyl foam DMA set reads 209 points at 19 temperatures") {
  const fs::path dir = TRACKDYN_SOURCE_DIR "/scenarios/diagnose/real/vinyl_foam_dma";
  const auto t = lab::read_measured_data(dir / "index.toml");
  REQUIRE(t.points.size() == 209);
  REQUIRE(t.sources.size() == 19);
  CHECK_FALSE(lab::is_histories_index(dir / "index.toml"));  // a tables index: no [[test]]
  CHECK(t.quantity == "modulus");
  CHECK_CONTAINS(t.geometry, "unit specimen");
  std::set<double> temperatures, frequencies;
  for (const auto& p : t.points) temperatures.insert(*p.temperature), frequencies.insert(p.frequency);
  CHECK(temperatures.size() == 19);
  CHECK(*temperatures.begin() == -35.0);
  CHECK(*temperatures.rbegin() == 60.0);
  REQUIRE(frequencies.size() == 11);
  CHECK(*frequencies.begin() == doctest::Approx(0.3 / (2 * M_PI)).epsilon(1e-15));
  CHECK(*frequencies.rbegin() == doctest::Approx(30.0 / (2 * M_PI)).epsilon(1e-15));
  // Every point against its raw line, read here independently: k_eq = E' x 1e6 (MPa, unit
  // specimen), c_eq = E'' x 1e6 / w, and the file is the one of the point's temperature.
  std::size_t checked = 0;
  for (const auto& p : t.points) {
    const fs::path& file = t.sources.at(p.source);
    CHECK(file.filename().string() ==
          "foam_dma_" + std::to_string(static_cast<int>(*p.temperature)) + "C.csv");
    std::ifstream in(file);
    std::string line;
    for (std::size_t r = 0; r < p.row; ++r) std::getline(in, line);
    std::istringstream cells(line);
    double w = 0, e1 = 0, e2 = 0;
    cells >> w >> e1 >> e2;
    CHECK(p.frequency == doctest::Approx(w / (2 * M_PI)).epsilon(1e-15));
    CHECK(p.k_eq == doctest::Approx(e1 * 1e6).epsilon(1e-15));
    CHECK(p.c_eq == doctest::Approx(e2 * 1e6 / w).epsilon(1e-14));
    ++checked;
  }
  CHECK(checked == 209);
  std::string all;
  for (const auto& c : t.conversions) all += c + "\n";
  CHECK_CONTAINS(all, "'Storage Modulus': MPa (declared modulus_unit at ");
  CHECK_CONTAINS(all, "'Angular Frequency': rad/s (the name's unit (the header names none)) -> Hz");
  CHECK(t.warnings.empty());
  // The one-isotherm index gives the 20 deg C points of the full set, exactly.
  const auto one = lab::read_measured_data(dir / "index_20C.toml");
  REQUIRE(one.points.size() == 11);
  std::size_t same = 0;
  for (const auto& q : one.points)
    for (const auto& p : t.points)
      same += p.temperature == 20.0 && q.temperature == 20.0 && p.frequency == q.frequency &&
              p.k_eq == q.k_eq && p.c_eq == q.c_eq;
  CHECK(same == 11);
  // The same files without the declaration: refused, never guessed.
  CHECK_CONTAINS(error_of([&] { (void)lab::read_measured_data(dir / "foam_dma_20C.csv"); }),
                 "moduli are never guessed");
}

TEST_CASE("tables index: a declared specimen turns moduli into K = M A / t per unit length") {
  testing::TempDir dir("trackdyn_tables_test");
  dir.write("a.tsv", kTable);
  dir.write("b.tsv", "Frequency (Hz)\tG' (MPa)\tG'' (MPa)\tOscillation strain (%)\n1\t4\t0.5\t0.5\n");
  // Compression, A = 2500 mm^2, l = 10 mm, S = 1.25, k = 0.6: K = E A / l (1 + 2 k S^2) =
  // E x 0.25 m x 2.875; per unit length / 0.75 m.
  const auto t = lab::read_measured_data(
      dir.write("c.toml",
                "[measured]\nsample_length = \"750 mm\"\n[measured.specimen]\nmode = \"compression\"\n"
                "area = \"2500 mm^2\"\nlength = \"10 mm\"\nshape_factor = 1.25\nshape_factor_k = 0.6\n"
                "[[table]]\nfile = \"a.tsv\"\ntemperature = 20\n"));
  REQUIRE(t.points.size() == 2);
  const double K_per_E = 2.5e-3 / 1e-2 * (1 + 2 * 0.6 * 1.25 * 1.25);
  CHECK(t.points[0].k_eq == doctest::Approx(8e6 * K_per_E / 0.75).epsilon(1e-14));
  CHECK(t.points[1].c_eq == doctest::Approx(1.5e6 * K_per_E / (0.75 * 2 * M_PI * 10)).epsilon(1e-14));
  CHECK(*t.sample_length == doctest::Approx(0.75).epsilon(1e-15));
  CHECK(*t.points[0].temperature == 20.0);
  CHECK_CONTAINS(t.geometry,
                 "compression, A = 0.0025 m^2, length l = 0.01 m: K = E A / l x (1 + 2 k S^2) = x 2.875");
  // Shear, A = 4 in^2, h = 0.5 in: K = G A / h = G x 8 in; a strain of 0.5 % is 0.0025 in.
  const auto s = lab::read_measured_data(
      dir.write("s.toml",
                "[measured.specimen]\nmode = \"shear\"\narea = \"4 in^2\"\nthickness = \"0.5 in\"\n"
                "[[table]]\nfile = \"b.tsv\"\n"));
  CHECK(s.points[0].k_eq == doctest::Approx(4e6 * 8 * 0.0254).epsilon(1e-14));
  CHECK(*s.points[0].amplitude == doctest::Approx(0.005 * 0.5 * 0.0254).epsilon(1e-14));
  CHECK_FALSE(s.points[0].force_amplitude);
}

TEST_CASE("tables index: declared units override the header and the bounds, with a warning") {
  testing::TempDir dir("trackdyn_tables_test");
  // A file labelled Pa whose values are MPa (the NIST case in another export): declared per column.
  dir.write("pa.tsv", "Frequency (Hz)\tStorage Modulus (Pa)\tLoss Modulus (Pa)\n1\t8\t1\n");
  const auto t = lab::read_measured_data(dir.write(
      "i.toml",
      "[measured]\nunits = { \"Storage Modulus (Pa)\" = \"MPa\", \"Loss Modulus (Pa)\" = \"MPa\" }\n"
      "[[table]]\nfile = \"pa.tsv\"\n"));
  CHECK(t.points[0].k_eq == 8e6);
  std::string all;
  for (const auto& c : t.conversions) all += c + "\n";
  CHECK_CONTAINS(all, "in place of the header's 'Pa'");
  // Declared Pa: implausibly soft, but kept with a warning (the declaration overrides the bound).
  const auto w = lab::read_measured_data(
      dir.write("j.toml",
                "[measured]\nunits = { \"Storage Modulus (Pa)\" = \"Pa\", \"Loss Modulus (Pa)\" = "
                "\"Pa\" }\n[[table]]\nfile = \"pa.tsv\"\n"));
  CHECK(w.points[0].k_eq == 8.0);
  REQUIRE(w.warnings.size() == 1);
  CHECK_CONTAINS(w.warnings[0], "column 'Storage Modulus (Pa)': 1 value(s) outside the plausible range kept");
  // The header's Pa and a contradicting modulus_unit: refused.
  CHECK_CONTAINS(error_of([&] {
                   (void)lab::read_measured_data(dir.write(
                       "k.toml", "[measured]\nmodulus_unit = \"MPa\"\n[[table]]\nfile = \"pa.tsv\"\n"));
                 }),
                 "states 'Pa' but");
}

TEST_CASE("tables index: malformed indexes name file:line:column, the key and the fix") {
  testing::TempDir dir("trackdyn_tables_test");
  dir.write("a.tsv", kTable);
  dir.write("b.tsv", "Frequency (Hz)\tE' (MPa)\tE'' (MPa)\n2\t8\t1\n");
  dir.write("g.tsv", "Frequency (Hz)\tG' (MPa)\tG'' (MPa)\n2\t8\t1\n");
  dir.write("t.tsv", "Frequency (Hz)\tE' (MPa)\tE'' (MPa)\tTemperature (C)\n2\t8\t1\t20\n");
  dir.write("k.csv", "frequency_Hz,k_eq_N_per_m2,c_eq_Ns_per_m2\n2,6e7,5e5\n");
  const std::string f = (dir.path() / "i.toml").string();
  auto index_error = [&](const std::string& text) {
    const auto file = dir.write("i.toml", text);
    return error_of([&] { (void)lab::read_measured_data(file); });
  };
  const std::string a = "[[table]]\nfile = \"a.tsv\"\n";
  CHECK_STARTS_WITH(index_error("[measured]\nmodulus_unti = \"MPa\"\n" + a),
                    f + ":2:1: unknown key 'measured.modulus_unti' (did you mean 'modulus_unit'?)");
  CHECK_STARTS_WITH(
      index_error("[measured]\nmodulus_unit = \"MegaPa\"\n" + a),
      f + ":2:16: key 'measured.modulus_unit': unit 'MegaPa' is not a unit of a modulus or stress");
  CHECK_STARTS_WITH(index_error("[[table]]\nfile = \"a.tsv\"\ntemprature = 20\n"),
                    f + ":3:1: unknown key 'table[0].temprature' (did you mean 'temperature'?)");
  CHECK_STARTS_WITH(
      index_error("[[table]]\nfile = \"a.tsv\"\ntemperature = \"20 furlong\"\n"),
      f + ":3:15: key 'table[0].temperature': \"20 furlong\" has a unit that is not a temperature");
  CHECK_STARTS_WITH(
      index_error("[[table]]\nfile = \"a.tsv\"\ntemperature = \"600 K\"\n"),
      f + ":3:15: key 'table[0].temperature': \"600 K\" is 326.85 deg C, outside the allowed range");
  CHECK_STARTS_WITH(index_error(a + "temperature = 20\n[[table]]\nfile = \"b.tsv\"\n"),
                    f + ":4:1: [[table]] 2 lacks the temperature 'temperature' but [[table]] 1 gives it");
  CHECK_STARTS_WITH(
      index_error("[[table]]\nfile = \"t.tsv\"\ntemperature = 20\n"),
      f + ":3:15: a temperature is declared for 't.tsv' but its column 'Temperature (C)' gives one");
  CHECK_STARTS_WITH(index_error("[[table]]\nfile = \"none.tsv\"\n"),
                    f + ":2:8: key 'table[0].file': cannot read 'none.tsv'");
  CHECK_STARTS_WITH(index_error(a + a), f + ":4:8: key 'table[1].file': 'a.tsv' is already [[table]] 1");
  CHECK_STARTS_WITH(index_error(a + "[[table]]\nfile = \"k.csv\"\n"),
                    f + ":4:8: [[table]] 2 'k.csv' holds stiffness columns, the first table modulus");
  CHECK_STARTS_WITH(index_error("[measured.specimen]\nmode = \"shear\"\narea = 1e-3\nlength = 0.01\n" + a),
                    f + ":4:10: key 'measured.specimen.length': a shear specimen has a thickness");
  CHECK_STARTS_WITH(
      index_error("[measured.specimen]\nmode = \"shear\"\narea = \"10 mm\"\nthickness = 0.01\n" + a),
      f + ":3:8: key 'measured.specimen.area': \"10 mm\" is not an area");
  CHECK_CONTAINS(index_error("[measured.specimen]\nmode = \"compression\"\narea = 1e-3\nlength = 0.01\n"
                             "[[table]]\nfile = \"g.tsv\"\n"),
                 "g.tsv:1: 'G' (MPa)' is a shear modulus but");
  CHECK_CONTAINS(index_error("[measured]\nsample_length = 0.75\n" + a),
                 "a sample_length with moduli needs the specimen");
  CHECK_STARTS_WITH(index_error("[measured.specimen]\nmode = \"shear\"\narea = 1e-3\nthickness = 0.01\n"
                                "shape_factor = 2\nshape_factor_k = 0.5\n" +
                                a),
                    f + ":5:16: key 'measured.specimen.shape_factor': the shape-factor correction");
  // A row of one file copied into another.
  dir.write("c.tsv", "Frequency (Hz)\tE' (MPa)\tE'' (MPa)\n10\t9\t1.5\n");
  CHECK_STARTS_WITH(index_error(a + "[[table]]\nfile = \"c.tsv\"\n"),
                    (dir.path() / "c.tsv").string() + ":2: duplicate row: identical to row 3 of 'a.tsv'");
  CHECK_STARTS_WITH(error_of([&] { (void)lab::read_tables_index(dir.write("i.toml", "[measured]\n")); }),
                    f + ":1:1: no [[table]] entries");
  CHECK_CONTAINS(index_error("description = \"x\"\n"), "an index needs [[test]] entries (time histories");
  CHECK_CONTAINS(index_error(a + "[[test]]\nfile = \"h.csv\"\nfrequency = 1.0\n"), "not both");
  CHECK_CONTAINS(error_of([&] { (void)lab::read_measured_data(dir.write("d.xlsx", "x")); }),
                 "a measured table (.csv, .tsv, .txt) or an index (.toml");
}
