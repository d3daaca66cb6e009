// Measured lab tables: the documented format is read and converted to per unit length; every
// malformed file is refused with file:row, the column and the fix.
#include "input/input_error.hpp"
#include "lab/measured_table.hpp"
#include "support/message_checks.hpp"
#include "support/temp_dir.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <string>

using namespace trackdyn;

namespace {
std::string error_of(const testing::TempDir& dir, const std::string& text) {
  const auto file = dir.write("t.csv", text);
  try {
    (void)lab::read_measured_table(file);
  } catch (const input::InputError& e) {
    return e.what();
  }
  return "(no error)";
}
const std::string kHead =
    "# sample_length_m = 0.75\nfrequency_Hz,preload_N,amplitude_N,k_eq_N_per_m,c_eq_Ns_per_m\n";
}  // namespace

TEST_CASE("lab: measured tables are read per sample or per unit length, k_loss converted to c_eq") {
  testing::TempDir dir("trackdyn_table_test");
  {
    const auto t = lab::read_measured_table(
        dir.write("a.csv", kHead + "1,6000,5000,4.5e7,4.5e5\n10,6000,5000,5.4e7,2.4e4\n"));
    REQUIRE(t.points.size() == 2);
    CHECK(t.points[0].k_eq == doctest::Approx(6e7));  // 4.5e7 N/m / 0.75 m
    CHECK(t.points[0].c_eq == doctest::Approx(6e5));
    CHECK(*t.points[1].preload == 6000.0);
    CHECK(t.points[1].force_amplitude);
    CHECK(t.points[1].row == 4);
  }
  {
    const auto t = lab::read_measured_table(
        dir.write("b.csv", "frequency_Hz,amplitude_m,k_storage_N_per_m2,k_loss_N_per_m2\n5,1e-4,7e7,2e6\n"));
    REQUIRE(t.points.size() == 1);
    CHECK(t.points[0].k_eq == 7e7);
    CHECK(t.points[0].c_eq == doctest::Approx(2e6 / (2 * M_PI * 5)));
    CHECK_FALSE(t.points[0].force_amplitude);
  }
  // Replicates (same condition, other values) are kept.
  CHECK(lab::read_measured_table(
            dir.write("c.csv", kHead + "1,6000,5000,4.5e7,4.5e5\n1,6000,5000,4.6e7,4.4e5\n"))
            .points.size() == 2);
}

TEST_CASE("lab: malformed measured tables name file:row, the column and the fix") {
  testing::TempDir dir("trackdyn_table_test");
  const std::string f = (dir.path() / "t.csv").string();
  CHECK(error_of(dir, "").find("empty measured table") != std::string::npos);
  CHECK(error_of(dir, kHead).find("no data rows") != std::string::npos);
  const auto unknown = error_of(dir, "frequency_Hz,k_eq_N_per_m,c_eg_Ns_per_m\n");
  CHECK(unknown.rfind(f + ":1: unknown column 'c_eg_Ns_per_m'", 0) == 0);
  CHECK(unknown.find("did you mean 'c_eq_Ns_per_m'") != std::string::npos);
  CHECK(error_of(dir, "frequency_Hz,k_eq_N_per_m,c_eq_Ns_per_m\n1,6e7,5e5\n").find("sample_length_m") !=
        std::string::npos);
  CHECK(error_of(dir, "preload_N,k_eq_N_per_m2,c_eq_Ns_per_m2\n").find("missing column 'frequency_Hz'") !=
        std::string::npos);
  CHECK(error_of(dir, kHead + "1,6000,5000,abc,4.5e5\n")
            .rfind(f + ":3: column 'k_eq_N_per_m': 'abc' is not a number", 0) == 0);
  CHECK(error_of(dir, kHead + "1,6000,5000,nan,4.5e5\n").find("not finite") != std::string::npos);
  CHECK(error_of(dir, kHead + "1,6000,5000\n").rfind(f + ":3: expected 5 values, found 3", 0) == 0);
  CHECK(error_of(dir, kHead + "0,6000,5000,4.5e7,4.5e5\n").find("must be > 0 Hz") != std::string::npos);
  // kN/mm written where N/m is declared: 45 "N/m" on a 0.75 m sample.
  CHECK(error_of(dir, kHead + "1,6000,5000,45,0.45\n").find("implausible") != std::string::npos);
  CHECK(error_of(dir, kHead + "1,6000,5000,4.5e7,4.5e5\n1,6000,5000,4.5e7,4.5e5\n")
            .rfind(f + ":4: duplicate row", 0) == 0);
  CHECK(error_of(dir, kHead + "1,6000,5000,4.5e7,-1\n").find("negative") != std::string::npos);
}

TEST_CASE("lab: the example table in scenarios/lab reads") {
  const auto t = lab::read_measured_table(TRACKDYN_SOURCE_DIR "/scenarios/lab/example_table.csv");
  CHECK(t.points.size() == 20);
  CHECK(*t.sample_length == 0.75);
}

TEST_CASE("lab: implausible condition magnitudes are refused, the documented bounds themselves are not") {
  // Each column on both sides of its bound (per unit length columns, so no sample length enters).
  testing::TempDir dir("trackdyn_table_test");
  struct Case {
    const char* column;
    const char* ok;
    const char* bad;
    const char* hint;
  };
  for (const Case& c : {Case{"preload_N", "10", "9.9", "kN or MN instead of N"},
                        Case{"preload_N", "1e7", "1.01e7", "kN or MN instead of N"},
                        Case{"amplitude_N", "1", "0.99", "kN instead of N"},
                        Case{"amplitude_m", "0.05", "0.051", "mm instead of m"},
                        Case{"temperature_C", "200", "201", "K or deg F"},
                        Case{"temperature_C", "-100", "-101", "K or deg F"}}) {
    CAPTURE(c.column);
    CAPTURE(c.bad);
    const std::string head = std::string("frequency_Hz,") + c.column + ",k_eq_N_per_m2,c_eq_Ns_per_m2\n";
    CHECK(error_of(dir, head + "1," + c.ok + ",6e7,5e5\n") == "(no error)");
    const std::string e = error_of(dir, head + "1," + c.bad + ",6e7,5e5\n");
    CHECK_CONTAINS(e, "t.csv:2: column '" + std::string(c.column) + "': " + c.bad + " is implausible");
    CHECK_CONTAINS(e, c.hint);
  }
  const std::string head = "frequency_Hz,k_eq_N_per_m2,c_eq_Ns_per_m2\n";
  CHECK(error_of(dir, head + "1,6e7,9.9e9\n") == "(no error)");
  CHECK_CONTAINS(error_of(dir, head + "1,6e7,1.01e10\n"), "implausible for a resilient component (< 1e10)");
}

TEST_CASE(
    "lab: a DMA export (tab-separated moduli in MPa, angular frequency, temperature) reads per unit length") {
  // Unit specimen: k_eq (N/m^2) = E' (Pa), c_eq = E'' / w; f = w / (2 pi).
  testing::TempDir dir("trackdyn_table_test");
  const auto t = lab::read_measured_table(
      dir.write("dma.txt",
                "Angular Frequency (rad/s)\tStorage Modulus (MPa)\tLoss Modulus (MPa)\tTemperature (\xC2\xB0"
                "C)\n"
                "0.3\t55.6224\t7.008\t-10\n30.0\t72.2914\t4.10464\t-10\n"));
  REQUIRE(t.points.size() == 2);
  CHECK(t.quantity == "modulus");
  CHECK_CONTAINS(t.geometry, "unit specimen");
  CHECK(t.points[0].frequency == doctest::Approx(0.3 / (2 * M_PI)).epsilon(1e-15));
  CHECK(t.points[0].k_eq == doctest::Approx(55.6224e6).epsilon(1e-15));
  CHECK(t.points[0].c_eq == doctest::Approx(7.008e6 / 0.3).epsilon(1e-14));
  CHECK(t.points[1].c_eq == doctest::Approx(4.10464e6 / 30.0).epsilon(1e-14));
  CHECK(*t.points[1].temperature == -10.0);
  CHECK_FALSE(t.sample_length.has_value());
  REQUIRE(t.sources.size() == 1);
  CHECK(t.points[1].source == 0);
  std::string all;
  for (const auto& c : t.conversions) all += c + "\n";
  CHECK_CONTAINS(all, "'Angular Frequency (rad/s)': rad/s (in the header) -> Hz (/ (2 pi))");
  CHECK_CONTAINS(all, "'Storage Modulus (MPa)': MPa (in the header) -> Pa (x 1000000)");
  CHECK_CONTAINS(all, "moduli -> stiffness: unit specimen");
}

TEST_CASE("lab: E' with tan delta, and the further modulus columns of a DMA export checked, not used") {
  testing::TempDir dir("trackdyn_table_test");
  // E' = 8 MPa and tan delta = 0.75 (a rail-pad master curve's columns): E'' = 6 MPa.
  const auto a = lab::read_measured_table(
      dir.write("a.csv", "Frequency (Hz),Storage Modulus (MPa),tan delta\n2,8,0.75\n"));
  REQUIRE(a.points.size() == 1);
  CHECK(a.points[0].k_eq == doctest::Approx(8e6).epsilon(1e-15));
  CHECK(a.points[0].c_eq == doctest::Approx(6e6 / (4 * M_PI)).epsilon(1e-15));
  // E', E'', tan delta and |E*| together, as DMA software exports them: E' + E'' are used, the
  // others agree to the printed digits and are reported as checked.
  const auto b = lab::read_measured_table(dir.write(
      "b.csv", "Frequency (Hz),E' (MPa),E'' (MPa),tan delta,|E*| (MPa)\n2,8,6,0.75,10\n5,8,6,0.7501,10.0\n"));
  REQUIRE(b.points.size() == 2);
  CHECK(b.points[0].k_eq == doctest::Approx(8e6).epsilon(1e-15));
  CHECK(b.points[0].c_eq == doctest::Approx(6e6 / (4 * M_PI)).epsilon(1e-15));
  std::string all;
  for (const auto& c : b.conversions) all += c + "\n";
  CHECK_CONTAINS(all, "'tan delta' checked against 'E' (MPa)' + 'E'' (MPa)' on every row and not used");
  CHECK_CONTAINS(all, "'|E*| (MPa)' checked against");
  // A tan delta that is not E''/E' (0.9 against 0.75: 1.2 MPa of E'' on |E*| 10 MPa, 12 %) is refused.
  try {
    (void)lab::read_measured_table(
        dir.write("c.csv", "Frequency (Hz),E' (MPa),E'' (MPa),tan delta\n2,8,6,0.75\n5,8,6,0.9\n"));
    FAIL("accepted");
  } catch (const input::InputError& e) {
    const std::string m = e.what();
    CHECK_CONTAINS(m, "c.csv:3: column 'tan delta': 0.9 disagrees with 0.75 from 'E' (MPa)' + 'E'' (MPa)'");
    CHECK_CONTAINS(m, "the columns do not describe the same test");
  }
}

TEST_CASE("lab: |E*| and tan delta, a units row, strain and stress amplitudes, units people write") {
  testing::TempDir dir("trackdyn_table_test");
  // |E*| = 10 MPa, tan delta = 0.75: E' = 10 / 1.25 = 8 MPa, E'' = 6 MPa (a 3-4-5 triangle).
  // Units row; strain 0.2 % of the unit specimen's 1 m thickness: 2 mm displacement amplitude.
  const auto a = lab::read_measured_table(
      dir.write("a.csv", "Frequency,|E*|,tan(delta),Oscillation strain\nHz,MPa,-,%\n2,10,0.75,0.2\n"));
  REQUIRE(a.points.size() == 1);
  CHECK(a.points[0].k_eq == doctest::Approx(8e6).epsilon(1e-15));
  CHECK(a.points[0].c_eq == doctest::Approx(6e6 / (4 * M_PI)).epsilon(1e-15));
  CHECK(*a.points[0].amplitude == doctest::Approx(2e-3).epsilon(1e-15));
  CHECK_FALSE(a.points[0].force_amplitude);
  // A stress amplitude of 50 kPa on the unit specimen's 1 m^2: a force amplitude of 50 kN.
  const auto b = lab::read_measured_table(
      dir.write("b.csv", "Frequency (Hz),G' (kPa),G'' (kPa),Oscillation stress (kPa)\n1,500,80,50\n"));
  CHECK(*b.points[0].amplitude == 5e4);
  CHECK(b.points[0].force_amplitude);
  // kN, mm, kN/mm, kN s/mm per sample (0.5 m): SI per unit length.
  const auto c = lab::read_measured_table(dir.write(
      "c.csv",
      "# sample_length_m = 0.5\nfrequency_Hz,preload_kN,amplitude_mm,k_eq_kN_per_mm,c_eq_kN_s_per_mm\n"
      "5,6,0.1,30,0.2\n"));
  CHECK(*c.points[0].preload == 6000.0);
  CHECK(*c.points[0].amplitude == doctest::Approx(1e-4).epsilon(1e-15));
  CHECK_FALSE(c.points[0].force_amplitude);
  CHECK(c.points[0].k_eq == 6e7);  // 30e6 N/m / 0.5 m
  CHECK(c.points[0].c_eq == 4e5);
  std::string all;
  for (const auto& x : c.conversions) all += x + "\n";
  CHECK_CONTAINS(all, "'preload_kN': kN (in the header) -> N (x 1000)");
  CHECK_CONTAINS(all, "per sample -> per unit length: / sample_length 0.5 m");
  // psi and lbf: 1000 psi on the unit specimen = 6.894757 MPa; preload 1 kip = 4448.2 N.
  const auto d = lab::read_measured_table(
      dir.write("d.csv", "frequency_Hz,preload (kip),E' (psi),E'' (psi)\n1,1,1000,100\n"));
  CHECK(d.points[0].k_eq == doctest::Approx(6894757.293168361).epsilon(1e-14));
  CHECK(*d.points[0].preload == doctest::Approx(4448.2216152605).epsilon(1e-14));
}

TEST_CASE("lab: measured and nominal conditions: the measured columns drive, the labels are kept") {
  testing::TempDir dir("trackdyn_table_test");
  const auto t = lab::read_measured_table(
      dir.write("m.csv",
                "frequency_Hz,preload_N,mean_force_N,amplitude_N,measured_amplitude_N,k_eq_N_per_m2,"
                "c_eq_Ns_per_m2\n1,6000,5870,5000,4150,6e7,5e5\n2,0,3.2,5000,4990,6e7,5e5\n"));
  REQUIRE(t.points.size() == 2);
  CHECK(*t.points[0].preload == 5870.0);
  CHECK(*t.points[0].nominal_preload == 6000.0);
  CHECK(*t.points[0].amplitude == 4150.0);
  CHECK(*t.points[0].nominal_amplitude == 5000.0);
  CHECK(*t.points[1].preload == 3.2);  // a measured mean force below the 10 N of a label
  // A measured preload_N beside a nominal column.
  const auto u = lab::read_measured_table(dir.write(
      "n.csv",
      "frequency_Hz,preload_N,nominal_preload_N,k_eq_N_per_m2,c_eq_Ns_per_m2\n1,5900,6000,6e7,5e5\n"));
  CHECK(*u.points[0].preload == 5900.0);
  CHECK(*u.points[0].nominal_preload == 6000.0);
  // Without a measured column the label is the value and there is no separate label.
  const auto v = lab::read_measured_table(
      dir.write("o.csv", "frequency_Hz,preload_N,k_eq_N_per_m2,c_eq_Ns_per_m2\n1,6000,6e7,5e5\n"));
  CHECK(*v.points[0].preload == 6000.0);
  CHECK_FALSE(v.points[0].nominal_preload.has_value());
}

TEST_CASE("lab: moduli are never guessed, and DMA-style mistakes are refused with file:line and the fix") {
  testing::TempDir dir("trackdyn_table_test");
  const std::string f = (dir.path() / "t.csv").string();
  // The NIST files' header: no unit for the moduli.
  const auto nist = error_of(dir, "Angular Frequency\tStorage Modulus\tLoss Modulus\n0.3\t55.6\t7.0\n");
  CHECK_STARTS_WITH(nist,
                    f + ":1: column 'Storage Modulus' (storage modulus) states no unit and none is declared");
  CHECK_CONTAINS(nist, "moduli are never guessed");
  CHECK_CONTAINS(nist, "modulus_unit = \"MPa\"");
  // MPa values labelled Pa: implausible, the likely mistake named.
  const auto pa = error_of(dir, "Angular Frequency (rad/s)\tE' (Pa)\tE'' (Pa)\n0.3\t55.6\t7.0\n");
  CHECK_STARTS_WITH(
      pa, f + ":2: column 'E' (Pa)': 55.6 is implausible (a modulus of a resilient material lies in 1 kPa");
  CHECK_CONTAINS(pa, "is the column in MPa while Pa is stated");
  CHECK_CONTAINS(error_of(dir, "frequency_Hz,temperature (K),k_eq_N_per_m2,c_eq_Ns_per_m2\n1,20,6e7,5e5\n"),
                 "t.csv:2: column 'temperature (K)': 20 is implausible");
  CHECK_CONTAINS(error_of(dir, "frequency_Hz,Temperature,k_eq_N_per_m2,c_eq_Ns_per_m2\n1,20,6e7,5e5\n"),
                 "t.csv:1: column 'Temperature' (temperature) states no unit: write it in the header, e.g. "
                 "'Temperature (deg C)'");
  CHECK_CONTAINS(error_of(dir, "frequency_Hz,preload_Nm,k_eq_N_per_m2,c_eq_Ns_per_m2\n"),
                 "t.csv:1: column 'preload_Nm': unit 'Nm' is not a unit of a force (known: N, kN");
  CHECK_CONTAINS(error_of(dir, "frequency_Hz,E' (MPa),G'' (MPa)\n1,8,1\n"),
                 "mix a normal (E) and a shear (G) modulus");
  CHECK_CONTAINS(error_of(dir, "frequency_Hz,k_eq_N_per_m,c_eq_Ns_per_m2\n"),
                 "mix per-sample and per-unit-length units");
  CHECK_CONTAINS(error_of(dir, "frequency_Hz,k_eq_N_per_m2,c_eq_Ns_per_m2,E' (MPa),E'' (MPa)\n"),
                 "two response pairs");
  CHECK_CONTAINS(error_of(dir, "frequency_Hz,k_eq_N_per_m2,c_eq_Ns_per_m2,k_loss_N_per_m2\n"),
                 "column 'k_loss_N_per_m2' is a second response besides");
  CHECK_CONTAINS(error_of(dir, "frequency_Hz,preload_N,preload_kN,k_eq_N_per_m2,c_eq_Ns_per_m2\n"),
                 "columns 'preload_N' and 'preload_kN' both give the preload");
  CHECK_CONTAINS(error_of(dir, "frequency_Hz,amplitude_N,Strain (%),E' (MPa),E'' (MPa)\n"),
                 "both give the amplitude");
  CHECK_CONTAINS(error_of(dir, "frequency_Hz,Strain (%),k_eq_N_per_m2,c_eq_Ns_per_m2\n1,1,6e7,5e5\n"),
                 "a strain amplitude needs the specimen's thickness");
  CHECK_CONTAINS(error_of(dir, "frequency_Hz;k_eq_N_per_m2;c_eq_Ns_per_m2\n"),
                 "the separator is ',' or a tab");
  CHECK_CONTAINS(error_of(dir, "Frequency (Hz)\tE' (MPa)\tE'' (MPa)\n1\t8,5\t1\n"),
                 "t.csv:2: column 'E' (MPa)': '8,5' is not a number (a decimal comma? use '.')");
  CHECK_CONTAINS(error_of(dir, "Frequency (Hz)\tE' (MPa)\tE'' (MPa)\n1\t8\t-1\n"),
                 "is negative (a passive material dissipates: the loss modulus is >= 0)");
  CHECK_CONTAINS(error_of(dir, "Frequency (Hz)\t|E*| (MPa)\ttan delta\n1\t8\t45\n"),
                 "column 'tan delta': 45 is implausible (tan delta of a passive material lies in 0 .. 10");
  CHECK_CONTAINS(error_of(dir, "Frequency\tE'\tE''\nHz\tMPa\tMegaPa\n1\t8\t1\n"),
                 "t.csv:2: column 'E''' (units row): unit 'MegaPa' is not a unit of a modulus or stress");
}
