#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/signal.hpp"

namespace an = trackdyn::analysis;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDt = 2e-5;  // seed-study sample interval

// n samples of sum_i a_i sin(2 pi f_i t + phase_i), t = i*dt.
struct Tone {
  double amplitude;
  double frequency_Hz;
  double phase = 0.0;
};

std::vector<double> tones(std::size_t n, double dt, const std::vector<Tone>& parts) {
  std::vector<double> x(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * dt;
    for (const Tone& p : parts) x[i] += p.amplitude * std::sin(2.0 * kPi * p.frequency_Hz * t + p.phase);
  }
  return x;
}

std::size_t samples(double duration_s, double dt) {
  return static_cast<std::size_t>(std::llround(duration_s / dt));
}

std::size_t argmax_row(const an::Spectrogram& s, std::size_t j) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < s.frequencies_Hz.size(); ++k)
    if (s.at(j, k) > s.at(j, best)) best = k;
  return best;
}

}  // namespace

TEST_CASE("dominant_frequency: pure sines are found within 0.05 Hz") {
  const std::size_t n = samples(0.9, kDt);
  for (const double f : {60.0, 183.3}) {
    CAPTURE(f);
    const auto x = tones(n, kDt, {{1.0, f, 0.3}});
    CHECK(std::abs(an::dominant_frequency(x, kDt, 1.0, 500.0, false) - f) < 0.05);
    CHECK(std::abs(an::dominant_frequency(x, kDt, 1.0, 500.0, true) - f) < 0.05);
  }
}

TEST_CASE("dominant_frequency: amplitude, offset and phase do not matter") {
  const std::size_t n = samples(0.9, kDt);
  auto x = tones(n, kDt, {{1.2e-3, 97.0, 1.1}});
  for (double& v : x) v += 5e-3;  // static deflection offset
  CHECK(std::abs(an::dominant_frequency(x, kDt, 1.0, 500.0, false) - 97.0) < 0.05);
}

TEST_CASE("dominant_frequency: linear trend is removed when asked") {
  const std::size_t n = samples(0.9, kDt);
  auto x = tones(n, kDt, {{0.1, 45.0}});
  for (std::size_t i = 0; i < n; ++i) x[i] += 2.0 + 10.0 * static_cast<double>(i) * kDt;  // ramp 0..9
  CHECK(std::abs(an::dominant_frequency(x, kDt, 0.5, 500.0, true) - 45.0) < 0.05);
  // Without detrending the ramp's leakage dominates the low end of the band.
  CHECK(an::dominant_frequency(x, kDt, 0.5, 500.0, false) < 10.0);
}

TEST_CASE("dominant_frequency: the stronger of two sines wins, band limits are honoured") {
  const std::size_t n = samples(0.9, kDt);
  const auto a = tones(n, kDt, {{1.0, 80.0}, {0.3, 150.0}});
  CHECK(std::abs(an::dominant_frequency(a, kDt, 1.0, 500.0, false) - 80.0) < 0.05);
  const auto b = tones(n, kDt, {{0.3, 80.0}, {1.0, 150.0}});
  CHECK(std::abs(an::dominant_frequency(b, kDt, 1.0, 500.0, false) - 150.0) < 0.05);
  // Restrict the band so that the weaker line is the only one inside it.
  CHECK(std::abs(an::dominant_frequency(a, kDt, 100.0, 500.0, false) - 150.0) < 0.05);
  CHECK(std::abs(an::dominant_frequency(b, kDt, 1.0, 120.0, false) - 80.0) < 0.05);
}

TEST_CASE("dominant_frequency: without padding the parabolic refinement still resolves a sine") {
  // pad_factor 1: 65536-point FFT, bin spacing 0.76 Hz; the raw bin would be up to 0.38 Hz off.
  const std::size_t n = samples(0.9, kDt);
  for (const double f : {60.0, 183.3}) {
    CAPTURE(f);
    const auto x = tones(n, kDt, {{1.0, f}});
    CHECK(std::abs(an::dominant_frequency(x, kDt, 1.0, 500.0, false, 1) - f) < 0.02);
  }
}

TEST_CASE("dominant_frequency: degenerate input") {
  CHECK(std::isnan(an::dominant_frequency(std::vector<double>{}, kDt, 1.0, 500.0, false)));
  CHECK(std::isnan(an::dominant_frequency(std::vector<double>(1000, 0.0), kDt, 1.0, 500.0, false)));
  CHECK(std::isnan(an::dominant_frequency(std::vector<double>(1000, 3.0), kDt, 1.0, 500.0, false)));
  const auto x = tones(1000, kDt, {{1.0, 60.0}});
  CHECK_THROWS_AS(an::dominant_frequency(x, 0.0, 1.0, 500.0, false), std::invalid_argument);
  CHECK_THROWS_AS(an::dominant_frequency(x, kDt, 500.0, 1.0, false), std::invalid_argument);
}

TEST_CASE("spectrogram: window count, centre times and bins for 0.1 s / 50 % over 2.88 s") {
  const std::size_t n = samples(2.88, kDt) + 1;  // 0..2.88 s inclusive, 144001 samples
  REQUIRE(n == 144001);
  const auto x = tones(n, kDt, {{1.0, 100.0}});
  const an::Spectrogram s = an::spectrogram(x, kDt, 0.0, 0.1, 0.5);
  // 5000-sample windows, hop 2500: starts 0, 0.05, ..., 2.75 s (the last that fits).
  REQUIRE(s.times_s.size() == 56);
  for (std::size_t j = 0; j < s.times_s.size(); ++j)
    CHECK(s.times_s[j] == doctest::Approx(0.05 + 0.05 * static_cast<double>(j)).epsilon(1e-12));
  CHECK(s.times_s.back() == doctest::Approx(2.80));
  REQUIRE(s.frequencies_Hz.size() == 2501);
  CHECK(s.frequencies_Hz[0] == 0.0);
  CHECK(s.frequencies_Hz[1] == doctest::Approx(10.0));
  CHECK(s.frequencies_Hz.back() == doctest::Approx(25000.0));  // fs / 2
  CHECK(s.magnitude.size() == 56 * 2501);

  // t0 shifts the centre times.
  const an::Spectrogram s1 = an::spectrogram(x, kDt, 1.5, 0.1, 0.5);
  CHECK(s1.times_s.front() == doctest::Approx(1.55));
  // No overlap: 28 windows.
  CHECK(an::spectrogram(x, kDt, 0.0, 0.1, 0.0).times_s.size() == 28);
}

TEST_CASE("spectrogram: amplitude of a unit sine reads 1.0 (Hann-corrected)") {
  const std::size_t n = samples(1.0, kDt);
  for (const double amplitude : {1.0, 2.5e-3}) {
    CAPTURE(amplitude);
    const auto x = tones(n, kDt, {{amplitude, 100.0, 0.7}});  // on bin 10 of a 0.1 s window
    const an::Spectrogram s = an::spectrogram(x, kDt, 0.0, 0.1, 0.5);
    REQUIRE(!s.times_s.empty());
    for (std::size_t j = 0; j < s.times_s.size(); ++j) {
      CAPTURE(j);
      REQUIRE(argmax_row(s, j) == 10);
      CHECK(s.at(j, 10) == doctest::Approx(amplitude).epsilon(0.02));
    }
  }
  // A constant reads as its value in the DC bin.
  const an::Spectrogram dc = an::spectrogram(std::vector<double>(20000, 0.75), kDt, 0.0, 0.1, 0.5);
  CHECK(dc.at(0, 0) == doctest::Approx(0.75).epsilon(1e-9));
  CHECK(dc.at(0, 3) == doctest::Approx(0.0).scale(1.0));
}

TEST_CASE("spectrogram: step-frequency signal peaks in the right bin per window") {
  // 0-1 s at 50 Hz, 1-2 s at 200 Hz, 2-2.88 s at 370 Hz (phase-continuous).
  const std::size_t n = samples(2.88, kDt) + 1;
  std::vector<double> x(n);
  double phase = 0.0;
  auto freq_at = [](double t) { return t < 1.0 ? 50.0 : (t < 2.0 ? 200.0 : 370.0); };
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = std::sin(phase);
    phase += 2.0 * kPi * freq_at(static_cast<double>(i) * kDt) * kDt;
  }
  const an::Spectrogram s = an::spectrogram(x, kDt, 0.0, 0.1, 0.5);
  REQUIRE(s.times_s.size() == 56);
  std::size_t checked = 0;
  for (std::size_t j = 0; j < s.times_s.size(); ++j) {
    const double lo = s.times_s[j] - 0.05, hi = s.times_s[j] + 0.05;
    if (freq_at(lo) != freq_at(hi - 1e-9)) continue;  // window straddles a step
    CAPTURE(s.times_s[j]);
    CHECK(s.frequencies_Hz[argmax_row(s, j)] == doctest::Approx(freq_at(lo)));
    ++checked;
  }
  CHECK(checked >= 50);
}

TEST_CASE("spectrogram: linear chirp peak tracks the instantaneous frequency") {
  // f(t) = 20 + 150 t Hz over 2.88 s (20 -> 452 Hz); phase = 2 pi (20 t + 75 t^2).
  const std::size_t n = samples(2.88, kDt) + 1;
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * kDt;
    x[i] = std::sin(2.0 * kPi * (20.0 * t + 75.0 * t * t));
  }
  const an::Spectrogram s = an::spectrogram(x, kDt, 0.0, 0.1, 0.5);
  for (std::size_t j = 0; j < s.times_s.size(); ++j) {
    CAPTURE(s.times_s[j]);
    const double f_inst = 20.0 + 150.0 * s.times_s[j];
    CHECK(std::abs(s.frequencies_Hz[argmax_row(s, j)] - f_inst) <= 5.0 + 1e-9);  // nearest 10 Hz bin
  }
}

TEST_CASE("spectrogram: short input and bad arguments") {
  const auto x = tones(100, kDt, {{1.0, 100.0}});
  const an::Spectrogram s = an::spectrogram(x, kDt, 0.0, 0.1, 0.5);  // 5000-sample window
  CHECK(s.times_s.empty());
  CHECK(s.magnitude.empty());
  CHECK(s.frequencies_Hz.size() == 2501);
  CHECK_THROWS_AS(an::spectrogram(x, kDt, 0.0, 0.1, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(an::spectrogram(x, kDt, 0.0, 0.1, -0.1), std::invalid_argument);
  CHECK_THROWS_AS(an::spectrogram(x, 0.0, 0.0, 0.1, 0.5), std::invalid_argument);
  CHECK_THROWS_AS(an::spectrogram(x, kDt, 0.0, kDt, 0.5), std::invalid_argument);  // 1 sample
}

TEST_CASE("write_spectrogram_csv: header, time blocks, frequency limit, I/O error") {
  const auto x = tones(samples(0.3, kDt), kDt, {{1.0, 100.0}});
  const an::Spectrogram s = an::spectrogram(x, kDt, 0.0, 0.1, 0.5);  // 5 windows
  REQUIRE(s.times_s.size() == 5);
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "trackdyn_test_spectrogram.csv";
  an::write_spectrogram_csv(s, path.string(), 500.0);

  std::ifstream in(path);
  REQUIRE(in.good());
  std::string line;
  std::getline(in, line);
  CHECK(line == "time_s,frequency_Hz,magnitude");
  std::size_t rows = 0, blanks = 0, peak_rows = 0;
  double last_time = -1.0;
  while (std::getline(in, line)) {
    if (line.empty()) {
      ++blanks;
      continue;
    }
    std::istringstream ls(line);
    double t = 0.0, f = 0.0, m = 0.0;
    char c1 = 0, c2 = 0;
    ls >> t >> c1 >> f >> c2 >> m;
    REQUIRE(!ls.fail());
    CHECK(c1 == ',');
    CHECK(c2 == ',');
    CHECK(f <= 500.0);
    CHECK(t >= last_time);
    last_time = t;
    if (f == doctest::Approx(100.0)) {
      CHECK(m == doctest::Approx(1.0).epsilon(0.02));
      ++peak_rows;
    }
    ++rows;
  }
  CHECK(rows == 5 * 51);  // 0, 10, ..., 500 Hz
  CHECK(blanks == 4);     // between the 5 time blocks
  CHECK(peak_rows == 5);
  in.close();
  std::filesystem::remove(path);

  const std::string bad = "/nonexistent_dir_trackdyn/sub/spec.csv";
  CHECK_THROWS_AS(an::write_spectrogram_csv(s, bad, 500.0), std::runtime_error);
  try {
    an::write_spectrogram_csv(s, bad, 500.0);
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find(bad) != std::string::npos);
  }
}
