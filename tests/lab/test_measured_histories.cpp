// Measured time histories: an index TOML + one CSV per test, reduced by the bench's periodic
// fit. Exact signals give exactly the known k_eq/c_eq, noisy ones stay within the least-squares
// bound, the extract output reads back as a measured table, a bench record reduces to the
// bench's own numbers, and every malformed file is refused with file:line and the fix.
#include "foundation/law_host.hpp"
#include "input/input_error.hpp"
#include "io/fnv1a.hpp"
#include "lab/harmonic_test.hpp"
#include "lab/measured_histories.hpp"
#include "random/rng.hpp"
#include "support/message_checks.hpp"
#include "support/read_text.hpp"
#include "support/setups.hpp"
#include "support/temp_dir.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

using namespace trackdyn;
using cd = std::complex<double>;
namespace fs = std::filesystem;

namespace {

// A synthetic force-controlled test of a Kelvin-Voigt-like sample: K* = L (k + i w c) per sample,
// F1 = -i A (A sin wt), U1 = F1 / K*, plus a 3rd harmonic in both, a linear drift of both means,
// optionally a transient before `clean_from` (s, not of the model's form: the window must drop
// it) and Gaussian noise.
struct Synthetic {
  double L = 0.75, k = 6e7, c = 5e5;  // m, N/m^2, N s/m^2
  double freq = 2.0, P = 6000.0, A = 5000.0;
  double rate = 200.0;  // samples per s
  double t0 = 0.3, duration = 4.0;
  double drift_u = 3e-6, drift_f = 40.0;  // m/s, N/s
  double clean_from = -1e9;
  double sigma_f = 0.0, sigma_u = 0.0;
  unsigned seed = 1;
  [[nodiscard]] double w() const { return 2.0 * M_PI * freq; }
  [[nodiscard]] cd K() const { return L * cd(k, w() * c); }
  [[nodiscard]] cd F1() const { return cd(0.0, -A); }
  [[nodiscard]] cd U1() const { return F1() / K(); }
  [[nodiscard]] std::size_t samples() const {
    return static_cast<std::size_t>(std::llround(duration * rate));
  }

  void generate(std::vector<double>& t, std::vector<double>& f, std::vector<double>& u) const {
    random::Rng gen(seed);
    const cd F3(60.0, -40.0), U3(3e-7, 1e-7);
    for (std::size_t i = 0; i < samples(); ++i) {
      const double ti = t0 + static_cast<double>(i) / rate;
      const cd e = std::exp(cd(0.0, w() * ti));
      double fi = P + drift_f * ti + (F1() * e).real() + (F3 * e * e * e).real();
      double ui = P / (L * k) + drift_u * ti + (U1() * e).real() + (U3 * e * e * e).real();
      if (ti < clean_from) {
        ui += 2.0 * std::abs(U1()) * std::exp(-(ti - t0)) * std::cos(3.7 * w() * ti);
        fi -= 0.5 * A * std::exp(-(ti - t0));
      }
      t.push_back(ti);
      f.push_back(fi + sigma_f * gen.normal());
      u.push_back(ui + sigma_u * gen.normal());
    }
  }
};

std::string g17(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

// Two comment lines, the header on line 3 (columns in another order than documented), samples
// from line 4 on.
std::string history_text(const Synthetic& s) {
  std::vector<double> t, f, u;
  s.generate(t, f, u);
  std::string out = "# synthetic test history\n# columns in any order\ndisplacement_m,time_s,force_N\n";
  for (std::size_t i = 0; i < t.size(); ++i) out += g17(u[i]) + "," + g17(t[i]) + "," + g17(f[i]) + "\n";
  return out;
}

using testing::error_of;

using testing::read_text;

const std::string kMeasured = "[measured]\nsample_length = 0.75\n";

// An index with one test of `s` (file h.csv) and the given extra [[test]] lines.
fs::path one_test(const testing::TempDir& dir, const Synthetic& s, const std::string& extra = "",
                  const std::string& history = "") {
  dir.write("h.csv", history.empty() ? history_text(s) : history);
  return dir.write("index.toml",
                   kMeasured + "[[test]]\nfile = \"h.csv\"\nfrequency = " + g17(s.freq) + "\n" + extra);
}

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

}  // namespace

TEST_CASE("histories: exact sinusoids with drifting means and a transient reduce exactly to k_eq, c_eq") {
  testing::TempDir dir("trackdyn_hist_test");
  // 1: 2 Hz, 8 cycles, transient in the first 2 (skip_cycles = 2, then all 6 whole cycles).
  Synthetic a;
  a.t0 = 0.0;
  a.clean_from = 1.0 - 0.5 / a.rate;
  // 2: 5 Hz, 8.6 cycles at 64.1 samples per cycle, transient up to 0.9 s: the last 3 cycles.
  Synthetic b;
  b.freq = 5.0, b.k = 7e7, b.c = 3e5, b.rate = 320.5, b.duration = 1.72, b.clean_from = 0.9 + b.t0;
  // 3: 20 Hz, displacement drifting the other way, clean from the start: all whole cycles.
  Synthetic c;
  c.freq = 20.0, c.k = 5e7, c.c = 8e5, c.rate = 1000.0, c.duration = 0.5, c.drift_u = -5e-6;
  dir.write("a.csv", history_text(a));
  dir.write("b.csv", history_text(b));
  fs::create_directories(dir.path() / "sub");  // paths are relative to the index
  dir.write("sub/c.csv", history_text(c));
  const auto index =
      dir.write("index.toml", kMeasured +
                                  "[[test]]\nfile = \"a.csv\"\nfrequency = 2.0\npreload = 6000.0\n"
                                  "amplitude = 5000.0\nskip_cycles = 2\n"
                                  "[[test]]\nfile = \"b.csv\"\nfrequency = 5\npreload = 6000\n"
                                  "amplitude = 5000.0\ncycles = 3\n"
                                  "[[test]]\nfile = \"sub/c.csv\"\nfrequency = 20.0\npreload = 0.0\n"
                                  "amplitude = 5000.0\n");
  const auto x = lab::extract_histories(index);
  REQUIRE(x.tests.size() == 3);
  REQUIRE(x.table.points.size() == 3);
  CHECK(*x.table.sample_length == 0.75);
  const Synthetic* s[] = {&a, &b, &c};
  for (std::size_t i = 0; i < 3; ++i) {
    CAPTURE(i);
    const auto& p = x.table.points[i];
    CHECK(p.row == i + 1);
    CHECK(p.frequency == s[i]->freq);
    CHECK(p.force_amplitude);
    CHECK(*p.nominal_amplitude == 5000.0);
    CHECK(rel(*p.amplitude, 5000.0) < 1e-9);  // measured: |F1| of the record
    CHECK(rel(p.k_eq, s[i]->k) < 1e-9);
    CHECK(rel(p.c_eq, s[i]->c) < 1e-9);
    const auto& q = x.tests[i].q;
    CHECK(std::abs(q.K - s[i]->K()) / std::abs(s[i]->K()) < 1e-9);
    CHECK(q.force_rms_residual < 1e-9 * s[i]->A);
  }
  // The measured mean force at the window's middle (P + drift t_mid), the label 0 kept.
  CHECK(*x.table.points[2].nominal_preload == 0.0);
  CHECK(rel(*x.table.points[2].preload, c.P + c.drift_f * (c.t0 + 0.5 * (c.duration - 1.0 / c.rate))) < 1e-9);
  // The windows: 6 whole cycles after the 2 skipped (100 samples each); the last 3 cycles
  // (3 x 64.1 samples and the sample one period before the last); 10 whole cycles at 50 per cycle.
  CHECK(x.tests[0].window.cycles == 6);
  CHECK(x.tests[0].window.first == 200);
  CHECK(x.tests[0].window.count == 600);
  CHECK(x.tests[1].window.cycles == 3);
  CHECK(x.tests[1].window.count == 193);
  CHECK(x.tests[2].window.cycles == 10);
  CHECK(x.tests[2].window.count == 500);

  // Without skip_cycles the steady criterion drops the transient cycles by itself; forced to take
  // the whole record (cycles = 8) the transient is in the window and the result is off.
  // (The transient ends one sample earlier here: the window's first sample, one period before its
  // last cycles, is sample 199.)
  Synthetic a2 = a;
  a2.clean_from = 1.0 - 1.5 / a.rate;
  const auto y = lab::extract_histories(one_test(dir, a2, "preload = 6000.0\n"));
  CHECK(y.tests[0].window.automatic);
  CHECK(y.tests[0].window.first == 199);
  CHECK(y.tests[0].window.cycles == 6);
  CHECK(rel(y.table.points[0].k_eq, a.k) < 1e-9);
  dir.write("h.csv", history_text(a2));
  const auto z = lab::extract_histories(dir.write(
      "z.toml",
      "[measured]\nsample_length = 0.75\nfit_rejection = 10\n[[test]]\nfile = \"h.csv\"\nfrequency = "
      "2.0\ncycles = 8\n"));
  CHECK(rel(z.table.points[0].k_eq, a.k) > 1e-3);
}

TEST_CASE("histories: noisy records stay within the least-squares bound") {
  testing::TempDir dir("trackdyn_hist_test");
  // White noise sigma on n samples of whole cycles: each first-harmonic component has standard
  // deviation sigma sqrt(2/n), so |dK/K| has rms  s = 2/sqrt(n) sqrt((sf/|F1|)^2 + (su/|U1|)^2).
  // Bound: 4 s (a 2-D normal exceeds it with probability exp(-8) ~ 3e-4), for 5 seeds.
  for (unsigned seed = 1; seed <= 5; ++seed) {
    CAPTURE(seed);
    Synthetic s;
    s.seed = seed;
    s.duration = 5.0;  // 10 cycles, 1000 samples
    s.t0 = 0.0;
    s.sigma_f = 25.0;                      // 0.5 % of the amplitude
    s.sigma_u = 0.005 * std::abs(s.U1());  // 0.5 %
    const auto x = lab::extract_histories(one_test(dir, s));
    const auto& e = x.tests.front();
    REQUIRE(e.window.cycles == 10);
    const double n = static_cast<double>(e.window.count);
    const double bound =
        4.0 * 2.0 / std::sqrt(n) * std::hypot(s.sigma_f / std::abs(s.F1()), s.sigma_u / std::abs(s.U1()));
    const cd K_per_m(x.table.points[0].k_eq, s.w() * x.table.points[0].c_eq);
    const double err = std::abs(K_per_m - cd(s.k, s.w() * s.c)) / std::abs(cd(s.k, s.w() * s.c));
    CHECK(err < bound);
    CHECK(err > 0.0);
    // The residual estimates the noise (n - 20 fitted values per signal: within 10 %).
    CHECK(e.q.force_rms_residual == doctest::Approx(s.sigma_f).epsilon(0.1));
    CHECK(e.q.displacement_rms_residual == doctest::Approx(s.sigma_u).epsilon(0.1));
  }
}

TEST_CASE("histories: the extract output reads back as a measured table, read_measured_data dispatches") {
  testing::TempDir dir("trackdyn_hist_test");
  Synthetic a, b;
  b.freq = 8.0, b.k = 9e7, b.c = 2e5, b.rate = 800.0, b.duration = 1.0;
  dir.write("a.csv", history_text(a));
  dir.write("b.csv", history_text(b));
  const auto index =
      dir.write("index.toml", kMeasured +
                                  "[[test]]\nfile = \"a.csv\"\nfrequency = 2.0\npreload = 6000.0\n"
                                  "amplitude = 5000.0\ntemperature = 23.5\n"
                                  "[[test]]\nfile = \"b.csv\"\nfrequency = 8.0\npreload = 18000.0\n"
                                  "amplitude = 5000.0\ntemperature = -10\n");
  const auto x = lab::extract_histories(index);
  const auto out = dir.path() / "out";
  lab::write_extraction(x, out, "test command line");
  const auto back = lab::read_measured_table(out / "table.csv");
  REQUIRE(back.points.size() == 2);
  CHECK(*back.sample_length == 0.75);
  for (std::size_t i = 0; i < 2; ++i) {
    CAPTURE(i);
    const auto &p = x.table.points[i], &r = back.points[i];
    CHECK(r.frequency == p.frequency);
    CHECK(*r.preload == *p.preload);
    CHECK(*r.amplitude == *p.amplitude);
    CHECK(r.force_amplitude);
    CHECK(*r.temperature == *p.temperature);
    CHECK(r.k_eq == p.k_eq);  // shortest exact decimals: the same doubles
    CHECK(r.c_eq == p.c_eq);
  }
  CHECK(rel(back.points[1].k_eq, 9e7) < 1e-9);
  // read_measured_data: the index and the written table give the same points.
  const auto via_toml = lab::read_measured_data(index);
  const auto via_csv = lab::read_measured_data(out / "table.csv");
  // A caller that also wants the histories (diagnose: the loops) tells the kinds apart.
  CHECK(lab::is_histories_index(index));
  CHECK_FALSE(lab::is_histories_index(out / "table.csv"));
  REQUIRE(via_toml.points.size() == 2);
  REQUIRE(via_csv.points.size() == 2);
  CHECK(via_toml.points[1].c_eq == via_csv.points[1].c_eq);
  CHECK_CONTAINS(error_of([&] { (void)lab::read_measured_data(dir.write("d.xlsx", "x")); }),
                 "a measured table (.csv, .tsv, .txt) or an index (.toml");

  // extraction.csv: every definition, one row per test.
  const std::string ex = read_text(out / "extraction.csv");
  for (const char* column :
       {"test,file,frequency_Hz,preload_N,amplitude_N,temperature_C,k_storage_N_per_m2,k_loss_N_per_m2",
        "loss_factor", "c_energy_Ns_per_m2", "k_secant_N_per_m2", "harmonics", "force_rms_residual_N",
        "displacement_rms_residual_m", "cycles", "window_samples"})
    CHECK_CONTAINS(ex, column);
  CHECK_CONTAINS(ex, "\n2,b.csv,8,18000,5000,-10,");
  // run.json: provenance with per-file hashes.
  const auto run = nlohmann::json::parse(read_text(out / "run.json"));
  CHECK(run["command_line"] == "test command line");
  CHECK(run["index_hash_fnv1a64"] == io::fnv1a64_file_hex(index));
  REQUIRE(run["histories"].size() == 2);
  CHECK(run["histories"][1]["file_hash_fnv1a64"] == io::fnv1a64_file_hex(dir.path() / "b.csv"));
  CHECK(run["histories"][0]["file_hash_fnv1a64"] != run["histories"][1]["file_hash_fnv1a64"]);
  CHECK(run["index"]["measured"]["harmonics"] == 9);

  // Per unit length histories: no sample length, the table has no '# sample_length_m'.
  Synthetic u = a;
  u.L = 1.0;  // the force per metre of a 1 m "sample"
  dir.write("pu.csv", history_text(u));
  const auto pu = lab::extract_histories(dir.write(
      "pu.toml", "[measured]\nper_unit_length = true\n[[test]]\nfile = \"pu.csv\"\nfrequency = 2.0\n"));
  CHECK_FALSE(pu.table.sample_length.has_value());
  lab::write_extraction(pu, dir.path() / "out_pu", "");
  CHECK(read_text(dir.path() / "out_pu" / "table.csv").find("sample_length_m") == std::string::npos);
  CHECK(rel(lab::read_measured_table(dir.path() / "out_pu" / "table.csv").points[0].k_eq, a.k) < 1e-9);

  // Atomic: a folder that is not a trackdyn result is refused and left as it was.
  fs::create_directories(dir.path() / "foreign");
  dir.write("foreign/notes.txt", "mine");
  CHECK_THROWS((void)lab::write_extraction(x, dir.path() / "foreign", ""));
  CHECK_FALSE(fs::exists(dir.path() / "foreign" / "table.csv"));
  CHECK(fs::exists(dir.path() / "foreign" / "notes.txt"));
}

TEST_CASE("histories: a virtual-bench record reduces to the bench's own k_eq, c_eq, loop and secant") {
  testing::TempDir dir("trackdyn_hist_test");
  const auto kv = testing::builtin_registry().find("kelvin_voigt").create(std::vector<double>{80e6, 2e4});
  const auto zener = testing::seed_zener();
  int n = 0;
  for (const plugin::LawInstance* law : std::vector<const plugin::LawInstance*>{kv.get(), zener.get()}) {
    for (const double f : {1.0, 10.0}) {
      lab::HarmonicTest t;
      t.sample_length = 0.75;
      t.preload = 18e3;
      t.amplitude = 5e3;
      t.frequency = f;
      t.cycles = 3;
      t.settle_cycles = 2;
      t.steps_per_cycle = 200;
      const auto r = lab::run_harmonic_test(*law, t);
      const std::string name = "bench" + std::to_string(++n) + ".csv";
      lab::write_history_csv(dir.path() / name, r.t, r.f, r.u, {"SYNTHETIC: virtual bench"});
      const auto x =
          lab::extract_histories(dir.write("b.toml", kMeasured + "[[test]]\nfile = \"" + name +
                                                         "\"\nfrequency = " + g17(f) + "\ncycles = 3\n"));
      CAPTURE(n);
      const auto& e = x.tests.front();
      CHECK(e.window.count == r.t.size());  // the whole record, not one sample less or more
      CHECK(x.table.points[0].k_eq == r.k_eq / 0.75);
      CHECK(x.table.points[0].c_eq == r.c_eq / 0.75);
      CHECK(e.q.loop_energy == r.loop_energy);
      CHECK(e.q.k_secant == r.k_secant);
    }
  }
}

TEST_CASE("histories: malformed history files name file:line, the column and the fix") {
  testing::TempDir dir("trackdyn_hist_test");
  const std::string f = (dir.path() / "h.csv").string();
  auto history_error = [&](const std::string& text) {
    const auto file = dir.write("h.csv", text);
    return error_of([&] { (void)lab::read_history(file); });
  };
  const std::string head = "# comment\ntime_s,force_N,displacement_m\n";
  CHECK_STARTS_WITH(history_error(""), f + ":1: empty history");
  CHECK_STARTS_WITH(history_error("# only\n# comments\n"), f + ":2: empty history");
  CHECK_STARTS_WITH(history_error(head + "0,1,1e-4\n0.01,abc,1e-4\n"),
                    f + ":4: column 'force_N': 'abc' is not a number");
  CHECK_STARTS_WITH(history_error(head + "0,1,1e-4\n0.01,2 kN,1e-4\n"), f + ":4: column 'force_N': '2 kN'");
  CHECK_STARTS_WITH(history_error(head + "0,1,nan\n"),
                    f + ":3: column 'displacement_m': 'nan' is not finite");
  CHECK_STARTS_WITH(history_error(head + "0,1,1e-4\n\n0.01,inf,1e-4\n"), f + ":5: column 'force_N': 'inf'");
  CHECK_STARTS_WITH(history_error("time_s,force_N\n"), f + ":1: missing column 'displacement_m'");
  const auto furlong = history_error("time_s,force_N,displacement_furlong\n");
  CHECK_STARTS_WITH(furlong,
                    f + ":1: column 'displacement_furlong': unit 'furlong' is not a unit of a length");
  CHECK_CONTAINS(furlong, "(known: m, cm, mm");
  CHECK_CONTAINS(history_error("time_s,force_kg,displacement_m\n"), "kg is a mass");
  CHECK_CONTAINS(history_error("time,force_N,displacement_m\n"),
                 "column 'time': the time needs its unit in the header, e.g. 'time_s' or 'time (s)'");
  CHECK_CONTAINS(history_error("time_s,force_N,dsplacement_m\n"),
                 "unknown column 'dsplacement_m' (did you mean 'displacement_m'?)");
  CHECK_CONTAINS(history_error("time_s,forse_N,displacement_m\n"),
                 "unknown column 'forse_N' (did you mean 'force_N'?)");
  CHECK_CONTAINS(history_error("time_s,force_N,displacement_m,strain\n"), "no other columns");
  CHECK_CONTAINS(history_error("time_s;force_N;displacement_m\n"), "the separator is ',' or a tab");
  CHECK_STARTS_WITH(history_error("time_s,force_N,displacement_m,force_kN\n"),
                    f + ":1: column 'force_kN' gives the force again (column 'force_N')");
  CHECK_STARTS_WITH(history_error("time_s,force_N,time_s\n"), f + ":1: column 'time_s' appears twice");
  CHECK_STARTS_WITH(history_error(head + "0,1,1e-4\n0,5,1,1e-4\n"),
                    f + ":4: expected 3 values, found 4 (a decimal comma?");
  CHECK_STARTS_WITH(history_error(head + "0,1,1e-4\n0.01,1\n"), f + ":4: expected 3 values, found 2");
  const auto back = history_error(head + "0,1,1e-4\n0.01,1,1e-4\n# gap\n0.01,1,1e-4\n");
  CHECK_STARTS_WITH(back, f + ":6: column 'time_s': 0.01 s does not follow 0.01 s of line 4");
  CHECK_CONTAINS(back, "time must increase strictly");
  std::string ten = head;
  for (int i = 0; i < 10; ++i) ten += std::to_string(0.01 * i) + ",1,1e-4\n";
  CHECK_STARTS_WITH(history_error(ten), f + ":12: only 10 samples; a history needs at least 16");
  CHECK_STARTS_WITH(history_error(head), f + ":2: only 0 samples");
  CHECK_STARTS_WITH(error_of([&] { (void)lab::read_history(dir.path() / "none.csv"); }),
                    (dir.path() / "none.csv").string() + ": cannot read history");
}

TEST_CASE("histories: records that cannot give the test's quantities name file:line and the fix") {
  testing::TempDir dir("trackdyn_hist_test");
  const std::string f = (dir.path() / "h.csv").string();
  Synthetic s;  // 2 Hz, 8 cycles at 100 samples per cycle, t = 0.3 .. 4.295 s: lines 4 .. 803
  auto extract_error = [&](const Synthetic& syn, const std::string& extra, const std::string& history = "") {
    const auto index = one_test(dir, syn, extra, history);
    return error_of([&] { (void)lab::extract_histories(index); });
  };
  {
    Synthetic slow = s;
    slow.freq = 0.2;  // 0.8 cycles
    const auto e = extract_error(slow, "");
    CHECK_STARTS_WITH(e, f + ":803: the record covers 0.8 cycles");
    CHECK_CONTAINS(e, "at least one whole cycle is needed: check the frequency (Hz), the time unit (s)");
    CHECK_CONTAINS(e, "index.toml:4:8");  // the [[test]] entry's file key
  }
  CHECK_STARTS_WITH(extract_error(s, "cycles = 9\n"),
                    f + ":803: the record holds 8 whole cycles (0.3 .. 4.295 s at 2 Hz) but cycles = 9");
  CHECK_STARTS_WITH(extract_error(s, "skip_cycles = 3\ncycles = 6\n"),
                    f + ":803: the record holds 5 whole cycles after skip_cycles = 3");
  CHECK_STARTS_WITH(extract_error(s, "skip_cycles = 9\n"),
                    f + ":803: skip_cycles = 9 at 2 Hz drops the whole record");
  {
    Synthetic coarse = s;
    coarse.rate = 10.0;  // 5 samples per cycle
    coarse.duration = 4.0;
    CHECK_CONTAINS(extract_error(coarse, ""), "samples per cycle; at least 8 are needed");
  }
  // Displacement with the wrong sign (tension positive): antiphase, k_eq < 0.
  {
    std::string text = history_text(s), flipped;
    std::stringstream in(text);
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      if (++n > 3) line = "-" + line;  // the first column is the displacement
      flipped += line + "\n";
    }
    const auto e = extract_error(s, "", flipped);
    CHECK_STARTS_WITH(e, f + ":4: the first harmonic gives k_eq = ");
    CHECK_CONTAINS(e, "both must be positive in compression");
  }
  // Force in kN written into force_N: the declared amplitude is 1000x off ...
  {
    Synthetic kn = s;
    kn.P *= 1e-3, kn.A *= 1e-3, kn.drift_f *= 1e-3;
    kn.k *= 1e-3, kn.c *= 1e-3;  // the same displacement
    const auto e = extract_error(kn, "amplitude = 5000.0\n");
    CHECK_STARTS_WITH(e, f + ":4: the record's first-harmonic force amplitude is 5 N but amplitude = 5000 N");
    CHECK_CONTAINS(e, "a unit mistake (kN for N, mm for m)");
    // ... and without a declared amplitude the stiffness is implausible.
    CHECK_CONTAINS(extract_error(kn, ""), "N/m^2 per unit length over 8 cycles from this line");
    CHECK_CONTAINS(extract_error(kn, ""), "is implausible for a resilient component");
  }
  // The force lagging the displacement (channels shifted in time): negative damping.
  {
    Synthetic lag = s;
    lag.c = -2e5;
    const auto e = extract_error(lag, "");
    CHECK_STARTS_WITH(e, f + ":4: c_eq = ");
    CHECK_CONTAINS(e, "a passive component dissipates");
  }
  // The history named in the index does not exist: the index's file key.
  {
    const auto index =
        dir.write("missing.toml", kMeasured + "[[test]]\nfile = \"nope.csv\"\nfrequency = 1.0\n");
    const auto e = error_of([&] { (void)lab::extract_histories(index); });
    CHECK_STARTS_WITH(e, index.string() + ":4:8: key 'test[0].file': cannot read 'nope.csv'");
  }
  // Two tests with byte-identical files: a copy.
  {
    dir.write("h.csv", history_text(s));
    dir.write("h2.csv", history_text(s));
    const auto index = dir.write("copy.toml", kMeasured +
                                                  "[[test]]\nfile = \"h.csv\"\nfrequency = 2.0\n"
                                                  "[[test]]\nfile = \"h2.csv\"\nfrequency = 2.0\n");
    CHECK_STARTS_WITH(error_of([&] { (void)lab::extract_histories(index); }),
                      index.string() + ":7:8: 'h2.csv' has the same bytes as the history of [[test]] 1");
  }
}

TEST_CASE("histories: a malformed index names file:line:column, the key and the allowed values") {
  testing::TempDir dir("trackdyn_hist_test");
  dir.write("h.csv", history_text(Synthetic{}));
  const std::string f = (dir.path() / "i.toml").string();
  auto index_error = [&](const std::string& text) {
    const auto file = dir.write("i.toml", text);
    return error_of([&] { (void)lab::load_history_index(file); });
  };
  const std::string test = "[[test]]\nfile = \"h.csv\"\nfrequency = 2.0\n";
  CHECK_STARTS_WITH(index_error("[measured\n"), f + ":1:");
  CHECK_CONTAINS(index_error("[measured\n"), "TOML syntax error");
  const auto typo = index_error(kMeasured + "[[test]]\nfile = \"h.csv\"\nfrequncy = 2.0\n");
  CHECK_STARTS_WITH(typo, f + ":5:1: unknown key 'test[0].frequncy' (did you mean 'frequency'?)");
  CHECK_STARTS_WITH(index_error(kMeasured + test + "preload = 6000.0\ncycels = 3\n"),
                    f + ":7:1: unknown key 'test[0].cycels' (did you mean 'cycles'?)");
  CHECK_STARTS_WITH(index_error("[measured]\nsample_lenght = 0.75\n" + test),
                    f + ":2:1: unknown key 'measured.sample_lenght' (did you mean 'sample_length'?)");
  CHECK_STARTS_WITH(index_error("[measure]\nsample_length = 0.75\n" + test),
                    f + ":1:2: unknown key 'measure' (did you mean 'measured'?)");
  const auto range = index_error(kMeasured + "[[test]]\nfile = \"h.csv\"\nfrequency = -2.0\n");
  CHECK_STARTS_WITH(range, f + ":5:13: key 'test[0].frequency': value -2 Hz is outside the allowed range");
  CHECK_STARTS_WITH(
      index_error("[measured]\nsample_length = 750.0e3\n" + test),
      f + ":2:17: key 'measured.sample_length': value 750000 m is outside the allowed range [1e-06, 1000] m");
  CHECK_STARTS_WITH(
      index_error(kMeasured + test + "amplitude = 5000.0\namplitude_m = 1e-4\n"),
      f + ":7:15: key 'test[0].amplitude_m': give either amplitude (N, force control) or amplitude_m");
  CHECK_CONTAINS(index_error(kMeasured + test + "amplitude = 0.0\n"), "an amplitude must be > 0");
  CHECK_STARTS_WITH(index_error(kMeasured + test + "cycles = 0\n"),
                    f + ":6:10: key 'test[0].cycles': value 0 is outside the allowed range [1, 1000000]");
  CHECK_STARTS_WITH(index_error(kMeasured + test + "skip_cycles = 1.5\n"),
                    f + ":6:15: key 'test[0].skip_cycles': expected an integer");
  CHECK_STARTS_WITH(index_error("[measured]\nsample_length = 0.75\nper_unit_length = true\n" + test),
                    f + ":3:19: key 'measured.per_unit_length': give either sample_length");
  CHECK_STARTS_WITH(index_error("[measured]\nharmonics = 3\n" + test),
                    f + ":1:1: missing required key 'measured.sample_length'");
  CHECK_STARTS_WITH(index_error(kMeasured), f + ":1:1: no [[test]] entries");
  CHECK_STARTS_WITH(index_error(kMeasured + "[[test]]\nfrequency = 2.0\n"),
                    f + ":3:1: missing required key 'test[0].file'");
  // One column per condition and one control per index.
  const auto cond = index_error(kMeasured + test + "preload = 6000.0\n" + test);
  CHECK_STARTS_WITH(cond, f + ":7:1: [[test]] 2 lacks the preload 'preload' but [[test]] 1 gives it");
  CHECK_CONTAINS(cond, "give it for every test or for none");
  CHECK_STARTS_WITH(index_error(kMeasured + test + "amplitude = 5000.0\n" + test + "amplitude_m = 1e-4\n"),
                    f + ":10:15: [[test]] 2 is displacement-controlled but [[test]] 1 is force-controlled");
  CHECK_STARTS_WITH(index_error(kMeasured + test + test), f + ":7:8: key 'test[1].file': 'h.csv' is already");
  CHECK_STARTS_WITH(error_of([&] { (void)lab::load_history_index(dir.path() / "none.toml"); }),
                    (dir.path() / "none.toml").string() + ": cannot read histories index");
}

TEST_CASE("histories: trackdyn extract writes the folder, or exits 2 with one error line and nothing") {
  testing::TempDir dir("trackdyn_hist_test");
  const auto index = one_test(dir, Synthetic{}, "preload = 6000.0\n");
  const auto out = dir.path() / "out";
  const auto err = dir.path() / "stderr.txt";
  auto run = [&](const fs::path& idx) {
    const std::string cmd = std::string(TRACKDYN_CLI) + " extract '" + idx.string() + "' --out '" +
                            out.string() + "' --quiet >/dev/null 2>'" + err.string() + "'";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  CHECK(run(index) == 0);
  CHECK(fs::exists(out / "table.csv"));
  CHECK(fs::exists(out / "extraction.csv"));
  CHECK(fs::exists(out / "run.json"));
  fs::remove_all(out);
  const auto bad =
      dir.write("bad.toml", kMeasured + "[[test]]\nfile = \"h.csv\"\nfrequency = 2.0\ncycles = 99\n");
  CHECK(run(bad) == 2);
  const std::string e = read_text(err);
  CHECK_STARTS_WITH(e, "error: " + (dir.path() / "h.csv").string() + ":803: the record holds 8 whole cycles");
  CHECK(std::count(e.begin(), e.end(), '\n') == 1);
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("histories: the synthetic example in scenarios/lab/example_histories extracts to its known law") {
  const auto x = lab::extract_histories(TRACKDYN_SOURCE_DIR "/scenarios/lab/example_histories/index.toml");
  REQUIRE(x.tests.size() == 3);
  // make_example.py: Kelvin-Voigt k = 6e7 N/m^2, c = 5e5 N s/m^2; noise 10 N and 0.3 % of |U1| on
  // >= 193 samples: the bound of the noise test, 4 s = 4 (2/sqrt(193)) hypot(0.002, 0.003), is 2e-3.
  for (const auto& p : x.table.points) {
    CAPTURE(p.frequency);
    const double w = 2.0 * M_PI * p.frequency;
    CHECK(std::abs(cd(p.k_eq, w * p.c_eq) - cd(6e7, w * 5e5)) / std::abs(cd(6e7, w * 5e5)) < 2e-3);
    CHECK(*p.temperature == 20.0);
  }
  CHECK(x.tests[0].window.cycles == 4);  // 6 recorded, 2 skipped
  CHECK(x.tests[2].window.cycles == 6);  // cycles = 6
}

TEST_CASE("histories: FNV-1a 64 file hashes match the reference values") {
  testing::TempDir dir("trackdyn_hist_test");
  CHECK(io::fnv1a64_file_hex(dir.write("e", "")) == "cbf29ce484222325");
  CHECK(io::fnv1a64_file_hex(dir.write("a", "a")) == "af63dc4c8601ec8c");
  CHECK(io::fnv1a64_file_hex(dir.write("f", "foobar")) == "85944171f73967e8");
}

namespace {

// A displacement-controlled record of a linear Zener (the seed law with x = 0: K*(w) = k1 + k2 i w
// c2 / (k2 + i w c2) per unit length, whatever the preload and amplitude) through the bench's law
// host, as a lab runs it: the preload displacement ramped up over t_pre and held for t_hold, the
// harmonic amplitude ramped up over t_ramp, held for t_steady, ramped down, the preload held and
// ramped down again. Force = the law's response (per sample of length L).
struct Ramped {
  double L = 0.75, freq = 5.0, uP = 2e-4, U = 1e-4;
  double t_pre = 1.0, t_hold = 1.0, t_ramp = 2.0, t_steady = 4.0;
  int per_cycle = 200;
  double k1 = 62e6, k2 = 9.6e6, c2 = 0.7e6;
  [[nodiscard]] cd K() const {
    const double w = 2.0 * M_PI * freq;
    return cd(k1, 0.0) + k2 * cd(0.0, w * c2) / cd(k2, w * c2);
  }
  [[nodiscard]] double duration() const { return 2.0 * (t_pre + t_hold + t_ramp) + t_steady; }
};

std::shared_ptr<const plugin::LawInstance> linear_zener(const Ramped& r) {
  return testing::builtin_registry()
      .find("zener_preload")
      .create(std::vector<double>{r.k1, r.k2, r.c2, 64e3, 0.0, 0.0, 1.0, 0.0});
}

std::string ramped_history(const Ramped& r, std::shared_ptr<const plugin::LawInstance> law = nullptr) {
  foundation::LawHost host(law ? law : linear_zener(r), {r.L});
  const double w = 2.0 * M_PI * r.freq, dt = 1.0 / (r.freq * r.per_cycle), T = r.duration();
  const double th = r.t_pre + r.t_hold, te = T - th;  // harmonic part [th, te]
  // Piecewise-linear ramps and their slopes.
  auto ramp = [](double t, double a, double b,
                 double len) {  // 0 -> 1 over [a, a+len], 1 -> 0 over [b-len, b]
    if (t <= a || t >= b) return std::pair{0.0, 0.0};
    if (t < a + len) return std::pair{(t - a) / len, 1.0 / len};
    if (t > b - len) return std::pair{(b - t) / len, -1.0 / len};
    return std::pair{1.0, 0.0};
  };
  std::vector<double> t, f, u;
  const auto steps = static_cast<long>(std::llround(T / dt));
  for (long i = 1; i < steps; ++i) {
    const double ti = static_cast<double>(i) * dt;
    const auto [s, ds] = ramp(ti, 0.0, T, r.t_pre);
    const auto [e, de] = ramp(ti, th, te, r.t_ramp);
    const double sn = std::sin(w * (ti - th)), cs = std::cos(w * (ti - th));
    host.u()[0] = r.uP * s + e * r.U * sn;
    host.v()[0] = r.uP * ds + de * r.U * sn + e * r.U * w * cs;
    if (host.evaluate(dt) != TD_OK) throw std::runtime_error(host.message());
    host.commit();
    t.push_back(ti), u.push_back(host.u()[0]), f.push_back(host.force()[0]);
  }
  std::string out =
      "# SYNTHETIC: linear Zener, ramped preload and amplitude\ntime_s,force_N,displacement_m\n";
  for (std::size_t i = 0; i < t.size(); ++i) out += g17(t[i]) + "," + g17(f[i]) + "," + g17(u[i]) + "\n";
  return out;
}

}  // namespace

TEST_CASE("histories: ramps at the start and the end are trimmed by the steady criterion (k_eq within 1 %)") {
  // A linear Zener: 59 whole cycles recorded, 20 steady. The steady window gives the closed form
  // K*(w); the whole record mixes the ramps in (the fit leaves more than the first harmonic's rms:
  // rejected by the default fit_rejection).
  testing::TempDir dir("trackdyn_hist_test");
  const Ramped r;
  dir.write("ramp.csv", ramped_history(r));
  const cd K = r.K();
  const double w = 2.0 * M_PI * r.freq;
  const auto x = lab::extract_histories(dir.write(
      "r.toml", kMeasured + "[[test]]\nfile = \"ramp.csv\"\nfrequency = 5.0\namplitude_m = 1e-4\n"));
  REQUIRE(x.tests.size() == 1);
  const auto& e = x.tests.front();
  const auto& p = x.table.points.front();
  CHECK(e.window.automatic);
  CHECK(e.window.record_cycles == 59);  // 11.999 s at 5 Hz: 59 whole cycles counted back from the end
  // The cycles of the 4 s at full amplitude (20), give or take the one the Maxwell branch settles
  // in; the ramps (10 cycles each) and the preload parts are out.
  CHECK(e.window.cycles >= 19);
  CHECK(e.window.cycles <= 21);
  CHECK(e.window_start >= r.t_pre + r.t_hold + r.t_ramp - 0.2);
  CHECK(e.window_end <= r.duration() - (r.t_pre + r.t_hold + r.t_ramp) + 0.2);
  const double k_err = p.k_eq / K.real() - 1.0, c_err = p.c_eq / (K.imag() / w) - 1.0;
  MESSAGE("linear Zener, steady window: k_eq error " << k_err << ", c_eq error " << c_err);
  CHECK(std::abs(k_err) < 0.01);
  CHECK(std::abs(c_err) < 0.01);
  REQUIRE(x.table.trimmed.size() == 1);
  CHECK_CONTAINS(x.table.trimmed[0], "[[test]] 1 (ramp.csv): steady window, cycles ");
  CHECK_CONTAINS(x.table.trimmed[0], "cycle(s) dropped at the start");
  // The measured displacement amplitude, the nominal label kept.
  CHECK(*p.amplitude == doctest::Approx(r.U).epsilon(1e-3));
  CHECK(*p.nominal_amplitude == 1e-4);
  CHECK_FALSE(p.force_amplitude);
  const std::string whole =
      "[[test]]\nfile = \"ramp.csv\"\nfrequency = 5.0\namplitude_m = 1e-4\ntime_window = [0, 12]\n";
  const auto rejected =
      error_of([&] { (void)lab::extract_histories(dir.write("v.toml", kMeasured + whole)); });
  CHECK_CONTAINS(rejected, "every record was left out: [[test]] 1 (ramp.csv): the harmonic fit leaves");

  // Berg friction (the amplitude dependence of rail pads and ERS): the ramp cycles at small
  // amplitudes are stiffer, so the whole record is far off the steady K*; the steady window is
  // not. Reference: the same law driven straight to full amplitude, its settled cycles.
  const auto friction =
      testing::builtin_registry()
          .find("friction_zener")
          .create(std::vector<double>{40e6, 9e6, 0.7e6, 8000.0, 1e-5, 64e3, 0.0, 0.0, 1.0, 0.0});
  Ramped f = r;
  f.t_ramp = 3.0, f.t_steady = 2.0;
  Ramped straight = f;
  straight.t_ramp = 1.0 / (f.freq * f.per_cycle), straight.t_steady = 4.0;
  dir.write("ref.csv", ramped_history(straight, friction));
  dir.write("f.csv", ramped_history(f, friction));
  const double settled = straight.t_pre + straight.t_hold + 1.0;
  const auto ref = lab::extract_histories(
      dir.write("ref.toml", kMeasured + "[[test]]\nfile = \"ref.csv\"\nfrequency = 5.0\ntime_window = [" +
                                g17(settled) + ", " + g17(settled + 3.0) + "]\n"));
  const auto steady = lab::extract_histories(
      dir.write("f.toml", kMeasured + "[[test]]\nfile = \"f.csv\"\nfrequency = 5.0\n"));
  const auto all = lab::extract_histories(
      dir.write("all.toml",
                "[measured]\nsample_length = 0.75\nfit_warning = 10\nfit_rejection = 10\n[[test]]\nfile = "
                "\"f.csv\"\nfrequency = 5.0\ntime_window = [0, 12]\n"));
  const double k_ref = ref.table.points[0].k_eq, c_ref = ref.table.points[0].c_eq;
  const double k_steady = steady.table.points[0].k_eq / k_ref - 1.0,
               k_all = all.table.points[0].k_eq / k_ref - 1.0;
  MESSAGE("friction: steady window (" << steady.tests[0].window.cycles << " cycles) k_eq error " << k_steady
                                      << ", c_eq error " << steady.table.points[0].c_eq / c_ref - 1.0
                                      << "; whole record k_eq error " << k_all << ", c_eq error "
                                      << all.table.points[0].c_eq / c_ref - 1.0);
  CHECK(std::abs(k_steady) < 0.01);
  CHECK(std::abs(steady.table.points[0].c_eq / c_ref - 1.0) < 0.01);
  CHECK(k_all > 0.2);
  CHECK_FALSE(all.tests[0].window.steady);
}

TEST_CASE("histories: the measured amplitude and mean force are the conditions, the nominal values labels") {
  // A cubic (amplitude- and preload-dependent) law on the bench, force-controlled at 90 % of the
  // nominal preload and 83 % of the nominal amplitude: the index says 3000 N and 5000 N. The
  // extracted point carries the measured 2700 N and 4150 N; the bench at the measured conditions
  // reproduces the record's k_eq, at the nominal ones it does not.
  testing::TempDir dir("trackdyn_hist_test");
  const auto cubic =
      testing::builtin_registry().find("cubic").create(std::vector<double>{6e7, 1.3e15, 5e5, 0.0, 0.0, 0.01});
  auto bench = [&](double P, double A) {
    lab::HarmonicTest t;
    t.sample_length = 0.75;
    t.preload = P;
    t.amplitude = A;
    t.frequency = 2.0;
    t.cycles = 4;
    t.settle_cycles = 4;
    t.steps_per_cycle = 200;
    return lab::run_harmonic_test(*cubic, t);
  };
  const auto r = bench(2700.0, 4150.0);
  lab::write_history_csv(dir.path() / "c.csv", r.t, r.f, r.u, {"SYNTHETIC: cubic law on the bench"});
  const auto x = lab::extract_histories(dir.write(
      "c.toml",
      kMeasured + "[[test]]\nfile = \"c.csv\"\nfrequency = 2.0\npreload = \"3 kN\"\namplitude = 5000\n"));
  const auto& p = x.table.points.front();
  CHECK(*p.preload == doctest::Approx(2700.0).epsilon(1e-6));
  CHECK(*p.amplitude == doctest::Approx(4150.0).epsilon(1e-6));
  CHECK(*p.nominal_preload == 3000.0);
  CHECK(*p.nominal_amplitude == 5000.0);
  CHECK(p.force_amplitude);
  std::string warnings;
  for (const auto& s : x.table.warnings) warnings += s + "\n";
  CHECK_CONTAINS(warnings, "the measured force amplitude 4150 N is -17 % off the nominal 5000");
  CHECK_CONTAINS(warnings, "the measured mean force 2700 N is off the nominal preload 3000 N");
  const double k_measured = bench(*p.preload, *p.amplitude).k_eq / 0.75;
  const double k_nominal = bench(*p.nominal_preload, *p.nominal_amplitude).k_eq / 0.75;
  MESSAGE("k_eq: record " << p.k_eq << ", bench at measured " << k_measured << ", at nominal " << k_nominal);
  CHECK(std::abs(k_measured / p.k_eq - 1.0) < 1e-4);
  CHECK(std::abs(k_nominal / p.k_eq - 1.0) > 0.03);
  // table.csv: labels and measured values side by side; reading it back gives the same conditions.
  lab::write_extraction(x, dir.path() / "out", "");
  const std::string table = read_text(dir.path() / "out" / "table.csv");
  CHECK_CONTAINS(table, "frequency_Hz,preload_N,mean_force_N,amplitude_N,measured_amplitude_N,k_eq_N_per_m2");
  const auto back = lab::read_measured_table(dir.path() / "out" / "table.csv");
  CHECK(*back.points[0].preload == *p.preload);
  CHECK(*back.points[0].nominal_preload == 3000.0);
  CHECK(*back.points[0].amplitude == *p.amplitude);
  CHECK(*back.points[0].nominal_amplitude == 5000.0);
}

TEST_CASE("histories: fit quality warns or rejects, a record without a steady part is left out and listed") {
  testing::TempDir dir("trackdyn_hist_test");
  // Noise on the force: the residual / first-harmonic rms is sigma / (A / sqrt 2).
  Synthetic quiet, noisy, bad;
  quiet.t0 = noisy.t0 = bad.t0 = 0.0;
  noisy.sigma_f = 0.08 * quiet.A / std::sqrt(2.0);  // 8 %: kept with a warning
  noisy.seed = 2;
  bad.sigma_f = 0.4 * quiet.A / std::sqrt(2.0);  // 40 %: rejected
  bad.seed = 3;
  // A record whose amplitude grows 5 % per cycle throughout: no steady part.
  dir.write("q.csv", history_text(quiet));
  dir.write("n.csv", history_text(noisy));
  dir.write("b.csv", history_text(bad));
  {
    std::string text = "time_s,force_N,displacement_m\n";
    Synthetic g;
    for (int i = 0; i < 800; ++i) {
      const double t = i / g.rate, e = std::exp(0.05 * g.freq * t);  // x 1.05 per cycle
      const cd E = std::exp(cd(0.0, g.w() * t));
      text += g17(t) + "," + g17(g.P + e * (g.F1() * E).real()) + "," +
              g17(g.P / (g.L * g.k) + e * (g.U1() * E).real()) + "\n";
    }
    dir.write("g.csv", text);
  }
  const std::string tests =
      "[[test]]\nfile = \"q.csv\"\nfrequency = 2.0\n[[test]]\nfile = \"n.csv\"\nfrequency = 2.0\n"
      "[[test]]\nfile = \"b.csv\"\nfrequency = 2.0\n[[test]]\nfile = \"g.csv\"\nfrequency = 2.0\n";
  const auto x = lab::extract_histories(dir.write("i.toml", kMeasured + tests));
  REQUIRE(x.tests.size() == 2);
  CHECK(x.tests[0].test.index == 1);
  CHECK(x.tests[1].test.index == 2);
  CHECK(x.tests[1].force_fit_residual == doctest::Approx(0.08).epsilon(0.1));
  REQUIRE(x.rejected.size() == 2);
  CHECK(x.rejected[0].test.index == 3);
  CHECK_CONTAINS(x.rejected[0].reason, "the harmonic fit leaves");
  CHECK_CONTAINS(x.rejected[0].reason, "in the force");
  CHECK(x.rejected[1].test.index == 4);
  CHECK_CONTAINS(x.rejected[1].reason, "no steady part: the longest run of cycles");
  REQUIRE(x.table.rejected.size() == 2);
  CHECK_STARTS_WITH(x.table.rejected[1], "[[test]] 4 (g.csv): no steady part");
  REQUIRE(x.table.warnings.size() == 1);
  CHECK_CONTAINS(x.table.warnings[0], "[[test]] 2 (n.csv): the harmonic fit leaves");
  CHECK(x.table.sources.size() == 4);
  CHECK(x.table.points[1].source == 1);
  // The outputs keep only the records kept; run.json lists the rest with the reason.
  lab::write_extraction(x, dir.path() / "out", "");
  const auto run = nlohmann::json::parse(read_text(dir.path() / "out" / "run.json"));
  REQUIRE(run["rejected"].size() == 2);
  CHECK(run["rejected"][1]["file"] == "g.csv");
  CHECK(run["trimmed"].size() == 2);
  CHECK(run["warnings"].size() == 1);
  CHECK(lab::read_measured_table(dir.path() / "out" / "table.csv").points.size() == 2);
  CHECK_CONTAINS(read_text(dir.path() / "out" / "table.csv"), "# rejected: [[test]] 3 (b.csv)");
  // A time window override: its last whole cycles; a non-steady choice is kept with a warning.
  const auto tw = lab::extract_histories(dir.write(
      "t.toml", kMeasured + "[[test]]\nfile = \"g.csv\"\nfrequency = 2.0\ntime_window = [1.0, 2.999]\n"));
  REQUIRE(tw.tests.size() == 1);
  CHECK_FALSE(tw.tests[0].window.automatic);
  CHECK(tw.tests[0].window.cycles == 4);
  CHECK(tw.tests[0].window_start == doctest::Approx(1.0));
  CHECK(tw.tests[0].window_end == doctest::Approx(2.995));
  CHECK_FALSE(tw.tests[0].window.steady);
  std::string tw_warnings;
  for (const auto& w : tw.table.warnings) tw_warnings += w + "\n";
  CHECK_CONTAINS(tw_warnings, "[[test]] 1 (g.csv): the window chosen by the index is not steady");
}

TEST_CASE(
    "histories: tab-separated records with units in the header are converted and the conversion named") {
  testing::TempDir dir("trackdyn_hist_test");
  Synthetic s;
  std::vector<double> t, f, u;
  s.generate(t, f, u);
  std::string text = "Time (ms)\tForce [kN]\tDisplacement (mm)\n";
  for (std::size_t i = 0; i < t.size(); ++i)
    text += g17(t[i] * 1e3) + "\t" + g17(f[i] * 1e-3) + "\t" + g17(u[i] * 1e3) + "\n";
  dir.write("h.tsv", text);
  const auto x = lab::extract_histories(dir.write(
      "i.toml", "[measured]\nsample_length = \"750 mm\"\n[[test]]\nfile = \"h.tsv\"\nfrequency = 2.0\n"));
  CHECK(rel(x.table.points[0].k_eq, s.k) < 1e-9);
  CHECK(rel(x.table.points[0].c_eq, s.c) < 1e-9);
  std::string all;
  for (const auto& c : x.table.conversions) all += c + "\n";
  CHECK_CONTAINS(all, "history column 'Time (ms)': ms -> s (x 0.001)");
  CHECK_CONTAINS(all, "history column 'Force [kN]': kN -> N (x 1000)");
  CHECK_CONTAINS(all, "history column 'Displacement (mm)': mm -> m (x 0.001)");
  // The index's new keys, malformed.
  const std::string test = "[[test]]\nfile = \"h.tsv\"\nfrequency = 2.0\n";
  auto index_error = [&](const std::string& body) {
    const auto file = dir.write("bad.toml", body);
    return error_of([&] { (void)lab::load_history_index(file); });
  };
  const std::string b = (dir.path() / "bad.toml").string();
  CHECK_STARTS_WITH(index_error(kMeasured + test + "skip_cycles = 1\ntime_window = [0, 1]\n"),
                    b + ":7:15: key 'test[0].time_window': give either skip_cycles or a time_window");
  CHECK_STARTS_WITH(
      index_error(kMeasured + test + "time_window = [2, 1]\n"),
      b + ":6:15: key 'test[0].time_window': a time window is [start, end] in s with start < end");
  CHECK_STARTS_WITH(
      index_error(kMeasured + "control = \"displacement\"\n" + test + "amplitude = 5000.0\n"),
      b + ":7:13: key 'test[0].amplitude': a force amplitude, but measured.control = \"displacement\"");
  CHECK_STARTS_WITH(index_error(kMeasured + "fit_warning = 0.3\nfit_rejection = 0.2\n" + test),
                    b + ":4:17: key 'measured.fit_rejection': 0.2 is below fit_warning = 0.3");
  CHECK_STARTS_WITH(index_error(kMeasured + "steady_tolerance = 0.9\n" + test),
                    b + ":3:20: key 'measured.steady_tolerance': value 0.9 1 is outside the allowed range");
  CHECK_STARTS_WITH(index_error(kMeasured + test + "preload = \"6 kNm\"\n"),
                    b + ":6:11: key 'test[0].preload': \"6 kNm\" has a unit that is not a force");
  CHECK(lab::load_history_index(dir.write("ok.toml", kMeasured + test + "preload = \"6 kN\"\n"))
            .tests[0]
            .preload == 6000.0);
}
