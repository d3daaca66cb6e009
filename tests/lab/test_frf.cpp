// Unit-length frequency response (the seed paper's Fig. 5) against closed forms: a Kelvin-Voigt
// sample with a rigid mass has H = 1/(k + i w c - M w^2); the seed Zener at a small dynamic force
// has H = 1/(g(P) K*_ref(w) - M w^2). Peaks are found on a grid and refined; bad input names
// file:line:column.
#include "lab/frf.hpp"
#include "support/message_checks.hpp"
#include "support/read_text.hpp"
#include "support/setups.hpp"
#include "support/temp_dir.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <fstream>
#include <sstream>
#include <string>

using namespace trackdyn;

namespace {

constexpr double kM = 60.21;  // kg, UIC60 rail per metre

using testing::read_text;

const lab::FrfPoint& at(const lab::FrfCurve& c, double f) {
  for (const auto& p : c.points)
    if (p.frequency == f) return p;
  throw std::runtime_error("no point at " + std::to_string(f) + " Hz");
}

}  // namespace

TEST_CASE("frf: golden-section refinement finds the maximum of a resonance to the resolution") {
  // |H| of 1/(k - M w^2 + i w c): maximum at w^2 = k/M - c^2/(2 M^2).
  const double k = 80e6, c = 1e3;
  auto H = [&](double f) {
    const double w = 2 * M_PI * f;
    return 1.0 / std::complex<double>(k - kM * w * w, w * c);
  };
  const double f_peak = std::sqrt(k / kM - c * c / (2 * kM * kM)) / (2 * M_PI);
  std::vector<lab::FrfPoint> grid;
  for (double f = 0.0; f <= 500.0; f += 5.0) grid.push_back({f, H(f)});
  const auto maxima = lab::local_maxima(grid);
  REQUIRE(maxima.size() == 1);
  std::vector<lab::FrfPoint> added;
  const auto peak = lab::refine_peak(
      grid, maxima[0],
      [&](double f) {
        return lab::FrfPoint{f, H(f)};
      },
      0.05, added);
  CHECK(peak.bracket_high - peak.bracket_low <= 0.05);
  CHECK(peak.bracket_low <= f_peak);
  CHECK(peak.bracket_high >= f_peak);
  CHECK(std::abs(peak.frequency - f_peak) <= 0.05);
  CHECK(added.size() == static_cast<std::size_t>(peak.evaluations));
  CHECK(peak.evaluations <= 20);
  CHECK(std::abs(lab::phase_delay_deg(H(10.0))) < 0.1);
  CHECK(lab::phase_delay_deg(H(f_peak)) == doctest::Approx(90.0).epsilon(0.01));
  CHECK(lab::phase_delay_deg(H(480.0)) > 179.0);
}

TEST_CASE("frf: Kelvin-Voigt with the rail mass: time domain = 1/(k + i w c - M w^2), peak within 0.1 Hz") {
  const double k = 80e6, c = 1e3;
  const std::shared_ptr<const plugin::LawInstance> law =
      testing::builtin_registry().find("kelvin_voigt").create(std::vector<double>{k, c});
  auto closed = [&](double f) {
    const double w = 2 * M_PI * f;
    return 1.0 / std::complex<double>(k - kM * w * w, w * c);
  };
  const double f_peak = std::sqrt(k / kM - c * c / (2 * kM * kM)) / (2 * M_PI);  // 183.45 Hz
  lab::FrfNumerics n;
  n.mass = kM;
  n.steps_per_cycle = 200;
  n.preload_hold = 0.2;
  lab::FrfCurveSpec s;
  s.case_name = "kv";
  s.law = law;
  s.preload = 6e3;
  s.amplitude = 1e3;
  s.grid = {0.0, 20.0, 80.0, 140.0, 175.0, 180.0, 185.0, 190.0, 230.0, 320.0, 480.0};
  s.settle_time = lab::automatic_settle_time(*law, s.preload, n);
  CHECK(s.settle_time == doctest::Approx(n.settle_decay_times * 2.0 * kM / c).epsilon(0.01));  // 1/(zeta w_n)
  std::vector<lab::FrfCurveSpec> specs{s, s};
  specs[1].method = lab::FrfMethod::analytic;
  specs[0].method = lab::FrfMethod::time_domain;
  const auto curves = lab::compute_curves(specs, n, 0);
  const auto& td = curves[0];
  const auto& an = curves[1];
  CHECK(at(an, 0.0).H.real() == doctest::Approx(1.0 / k).epsilon(1e-12));
  for (double f : {20.0, 80.0, 140.0, 230.0, 320.0, 480.0}) {
    CAPTURE(f);
    const auto H = closed(f);
    CHECK(std::abs(at(td, f).H - H) / std::abs(H) < 0.01);
    CHECK(std::abs(at(an, f).H - H) / std::abs(H) < 1e-12);
    CHECK(at(td, f).steady_change <= n.steady_tolerance);
  }
  REQUIRE(td.peaks.size() == 1);
  REQUIRE(an.peaks.size() == 1);
  CHECK(std::abs(td.peaks[0].frequency - f_peak) < 0.1);
  CHECK(std::abs(an.peaks[0].frequency - f_peak) <= 0.05);
  CHECK(std::abs(td.peaks[0].H) == doctest::Approx(std::abs(closed(f_peak))).epsilon(0.02));
  CHECK(td.peaks[0].bracket_high - td.peaks[0].bracket_low <= 0.05);
  // The time-domain curve has no f = 0 point; refinement points are marked and sorted in.
  CHECK(td.points.front().frequency == 20.0);
  CHECK(td.points.size() == 10 + static_cast<std::size_t>(td.peaks[0].evaluations));
  for (std::size_t i = 1; i < td.points.size(); ++i)
    CHECK(td.points[i - 1].frequency < td.points[i].frequency);
}

TEST_CASE("frf: seed Zener, 1 N on 37 kN: time domain = 1/(g(P) K*_ref - M w^2), peak within 0.1 Hz") {
  const auto law = testing::seed_zener();  // per unit length, incremental
  const double P = 37e3;
  const double g = std::pow(1.0 + P / 64e3, 0.21);
  auto closed = [&](double f) {
    const double w = 2 * M_PI * f;
    const std::complex<double> iwc(0.0, w * 0.7e6);
    const std::complex<double> K = g * (62e6 + 9.6e6 * iwc / (9.6e6 + iwc));
    return 1.0 / (K - kM * w * w);
  };
  // Closed-form peak: maximum of |H| by a fine scan of the closed form (0.001 Hz).
  double f_peak = 0.0, best = 0.0;
  for (double f = 180.0; f <= 184.0; f += 1e-3)
    if (std::abs(closed(f)) > best) best = std::abs(closed(f)), f_peak = f;
  lab::FrfNumerics n;
  n.mass = kM;
  n.steps_per_cycle = 200;
  n.steady_tolerance = 1e-4;
  n.preload_hold = 0.5;
  lab::FrfCurveSpec s;
  s.case_name = "zener";
  s.law = law;
  s.preload = P;
  s.amplitude = 1.0;
  s.method = lab::FrfMethod::time_domain;
  s.grid = {60.0, 150.0, 176.0, 179.0, 182.0, 185.0, 188.0, 215.0, 300.0};
  s.settle_time = lab::automatic_settle_time(*law, P, n);
  const auto curves = lab::compute_curves({s}, n, 0);
  const auto& td = curves[0];
  for (double f : {60.0, 150.0, 215.0, 300.0}) {
    CAPTURE(f);
    const auto H = closed(f);
    CHECK(std::abs(at(td, f).H - H) / std::abs(H) < 0.01);
    CHECK(std::abs(*lab::analytic_receptance(*law, f, P, kM) - H) / std::abs(H) < 1e-12);
  }
  REQUIRE(td.peaks.size() == 1);
  CHECK(std::abs(td.peaks[0].frequency - f_peak) < 0.1);
  // The resonant amplification of the lightly damped Zener (loss factor ~0.0016 at 180 Hz).
  const double amplification = std::abs(td.peaks[0].H) * g * 62e6;
  CHECK(amplification > 400.0);
  CHECK(amplification == doctest::Approx(std::abs(closed(f_peak)) * g * 62e6).epsilon(0.05));
}

TEST_CASE("frf: run_frf writes frf.csv, peaks.csv and run.json with the documented columns") {
  testing::TempDir dir("trackdyn_frf_test");
  const auto file = dir.write("frf.toml", R"(description = "small"
[sample]
mass = 60.21
[numerics]
steps_per_cycle = 200
preload_hold = 0.2
peak_resolution = 0.5
[[cases]]
name = "kv"
law = "kelvin_voigt"
preloads = [1e3, 2e3]
amplitude = 1e3
frequency_min = 0.0
frequency_max = 300.0
frequency_step = 60.0
parameters = { k = 80e6, c = 1e3 }
)");
  const auto p = lab::load_frf(file, testing::builtin_registry());
  REQUIRE(p.cases.size() == 1);
  CHECK(lab::frequency_grid(p.cases[0]).size() == 6);
  const auto out = dir.path() / "out";
  const auto curves = lab::run_frf(p, out, {0, true, "test"});
  CHECK(curves.size() == 4);  // 2 preloads x 2 methods
  const std::string frf = read_text(out / "frf.csv");
  CHECK_STARTS_WITH(
      frf,
      "case,preload_N,frequency_Hz,method,amplitude_ratio_m_per_N,phase_deg,receptance_real_m_per_N,"
      "receptance_imag_m_per_N,");
  CHECK_CONTAINS(frf, "\nkv,1000,0,analytic,");
  CHECK_CONTAINS(frf, "\nkv,2000,60,time_domain,");
  const std::string peaks = read_text(out / "peaks.csv");
  CHECK_STARTS_WITH(peaks, "case,preload_N,peak_frequency_Hz,peak_amplitude_m_per_N,method,");
  CHECK_CONTAINS(peaks, "\nkv,1000,183.");
  const std::string run = read_text(out / "run.json");
  CHECK_CONTAINS(run, "\"file_hash_fnv1a64\"");
  CHECK_CONTAINS(run, "\"command_line\": \"test\"");
}

TEST_CASE("frf: a law without complex stiffness gives the time-domain curve only, and says so") {
  testing::TempDir dir("trackdyn_frf_test");
  // test_spring (tests/plugins/good_extra): F = l k u, no K*. Without a mass the response is static:
  // H = 1/k at every frequency.
  const plugin::Registry registry({std::filesystem::path(TRACKDYN_BUILTIN_PLUGIN_DIR),
                                   std::filesystem::path(TRACKDYN_TEST_PLUGIN_DIR) / "good_extra"});
  const auto file = dir.write("spring.toml", R"([sample]
mass = 0.0
[[cases]]
name = "spring"
law = "test_spring"
preloads = [1e3]
frequency_min = 10.0
frequency_max = 30.0
frequency_step = 10.0
parameters = { k = 5e7 }
)");
  const auto p = lab::load_frf(file, registry);
  const auto out = dir.path() / "out";
  const auto curves = lab::run_frf(p, out, {0, true, "test"});
  REQUIRE(curves.size() == 1);
  CHECK(curves[0].spec.method == lab::FrfMethod::time_domain);
  REQUIRE(curves[0].points.size() == 3);
  for (const auto& pt : curves[0].points) CHECK(std::abs(pt.H - 1.0 / 5e7) * 5e7 < 1e-6);
  CHECK_CONTAINS(read_text(out / "run.json"), "has no complex stiffness K*: only the time-domain curve");
  CHECK(read_text(out / "frf.csv").find(",analytic,") == std::string::npos);
  // Nothing left to compute: an input error at the key.
  std::string text = read_text(file);
  text.replace(text.find("parameters ="), 0, "time_domain = false\n");
  const auto bad = dir.write("bad.toml", text);
  try {
    (void)lab::load_frf(bad, registry);
    FAIL("a case with nothing to compute must be refused");
  } catch (const input::InputError& e) {
    CHECK_STARTS_WITH(e.what(), bad.string() + ":10:15:");
    CHECK_CONTAINS(e.what(),
                   "key 'cases[0].time_domain': false leaves nothing to compute (law 'test_spring' has "
                   "no complex stiffness K*)");
  }
}

TEST_CASE("frf: bad input names file:line:column, the key, the value and the allowed range") {
  testing::TempDir dir("trackdyn_frf_test");
  const std::string good = read_text(TRACKDYN_SOURCE_DIR "/scenarios/seed/ers_frf.toml");
  auto expect_error = [&](const std::string& from, const std::string& to, const std::string& key,
                          const std::string& what) {
    std::string text = good;
    const auto at_pos = text.find(from);
    REQUIRE(at_pos != std::string::npos);
    text.replace(at_pos, from.size(), to);
    // The line of the edit, 1-based.
    const long line = 1 + static_cast<long>(std::count(text.begin(), text.begin() + at_pos, '\n'));
    const auto file = dir.write("bad.toml", text);
    try {
      (void)lab::load_frf(file, testing::builtin_registry());
      FAIL("bad input accepted: " << to);
    } catch (const input::InputError& e) {
      CHECK_STARTS_WITH(e.what(), file.string() + ":" + std::to_string(line) + ":");
      CHECK_CONTAINS(e.what(), key);
      CHECK_CONTAINS(e.what(), what);
    }
  };
  expect_error("frequency_step = 5.0", "frequency_step = -5.0", "key 'cases[0].frequency_step'",
               "value -5 Hz is outside the allowed range [1e-06, 10000] Hz");
  expect_error("frequency_max = 210.0", "frequency_max = 140.0", "key 'cases[2].frequency_max'",
               "below frequency_min = 150 Hz");
  expect_error("steps_per_cycle = 200", "steps_per_cycle = 50", "key 'numerics.steps_per_cycle'",
               "value 50 is outside the allowed range [200, 100000]");
  expect_error("amplitude = 1e3 ", "amplitud = 1e3 ", "unknown key 'cases[0].amplitud'",
               "did you mean 'amplitude'");
  expect_error("name = \"linear\"", "name = \"nonlinear\"", "key 'cases[1].name'", "used twice");
  expect_error("k = 80e6", "k = -80e6", "key 'cases[1].parameters.k'", "outside the allowed range");
}
