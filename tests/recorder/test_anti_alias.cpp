// The anti-alias decimation of [output] sample_rate (recorder/anti_alias.hpp): the Kaiser-window
// FIR meets its stated bands (passband 0.4 f_out within 1 +- 1e-3, >= 60 dB from the new Nyquist
// frequency 0.5 f_out up), and through the decimator closed-form tones come out as stated at
// their own instants (no group delay left).
#include "io/table_writer.hpp"
#include "recorder/anti_alias.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

using namespace trackdyn;

namespace {

/// A TableWriter that keeps its rows (the test's window into the decimator).
class AntiAliasCapture final : public io::TableWriter {
 public:
  using TableWriter::row;
  void row(std::span<const double> values) override { rows.emplace_back(values.begin(), values.end()); }
  void close() override { closed = true; }
  std::vector<std::vector<double>> rows;
  bool closed = false;
};

/// The zero-phase gain of symmetric taps h at f (cycles per input step): sum h[n] cos(2 pi f (n - K)).
double fir_gain(const std::vector<double>& h, double f) {
  const double k = static_cast<double>(h.size() / 2);
  double g = 0.0;
  for (std::size_t n = 0; n < h.size(); ++n)
    g += h[n] * std::cos(2.0 * std::numbers::pi * f * (static_cast<double>(n) - k));
  return g;
}

}  // namespace

TEST_CASE("anti-alias filter: the passband within 1 +- 1e-3, the stopband from the new Nyquist down 60 dB") {
  // The stated design on a grid of 4 000 frequencies from 0 to the step rate's Nyquist 0.5/dt,
  // for decimations 2, 10 and 37 (an odd one): |H - 1| <= 1e-3 for f <= 0.4 f_out, |H| <= 1e-3 for
  // f >= 0.5 f_out, with f_out = 1/(M dt). The taps are symmetric (linear phase) with DC gain 1.
  for (const std::size_t m : {2u, 10u, 37u}) {
    const auto h = recorder::design_anti_alias(m);
    REQUIRE(h.size() % 2 == 1);
    for (std::size_t n = 0; n < h.size(); ++n)
      CHECK(h[n] == doctest::Approx(h[h.size() - 1 - n]).epsilon(1e-12));
    CHECK(fir_gain(h, 0.0) == doctest::Approx(1.0).epsilon(1e-14));
    const double f_out = 1.0 / static_cast<double>(m);
    double pass = 0.0, stop = 0.0;
    for (int i = 0; i <= 4000; ++i) {
      const double f = 0.5 * i / 4000.0;
      if (f <= recorder::AntiAliasDesign::passband_edge * f_out)
        pass = std::max(pass, std::abs(fir_gain(h, f) - 1.0));
      if (f >= recorder::AntiAliasDesign::stopband_edge * f_out)
        stop = std::max(stop, std::abs(fir_gain(h, f)));
    }
    CAPTURE(m);
    CHECK(pass <= recorder::AntiAliasDesign::ripple);
    CHECK(stop <= recorder::AntiAliasDesign::ripple);
  }
}

TEST_CASE("decimating writer: a tone below the cut-off is kept, one above the new Nyquist is removed") {
  // dt = 1e-4 s (10 kHz), M = 10: f_out = 1 kHz, passband to 400 Hz, new Nyquist 500 Hz.
  // Column 1 sin(2 pi 300 t) must come out as itself at the row's own time within the ripple 1e-3
  // (zero phase: no delay); column 2 sin(2 pi 700 t), which plain subsampling would alias to
  // 300 Hz at full amplitude, must come out below 1e-3; column 3, a constant, exactly. Rows are
  // those of record_every = 10 (steps 0, 10, ...), the time column unfiltered. Checked away from
  // the run's ends (edge hold) by the filter's half length.
  const double dt = 1e-4;
  const std::size_t m = 10, steps = 20001;
  auto capture = std::make_unique<AntiAliasCapture>();
  AntiAliasCapture& out = *capture;
  recorder::DecimatingWriter writer(std::move(capture), 4, m);
  const double w1 = 2.0 * std::numbers::pi * 300.0, w2 = 2.0 * std::numbers::pi * 700.0;
  for (std::size_t i = 0; i < steps; ++i) {
    const double t = static_cast<double>(i) * dt;
    writer.row({t, std::sin(w1 * t), std::sin(w2 * t), 2.5});
  }
  writer.close();
  CHECK(out.closed);
  REQUIRE(out.rows.size() == (steps - 1) / m + 1);
  // Plain subsampling of column 2 would be as large as column 1: the alias is real.
  CHECK(std::abs(std::sin(w2 * 10.0 * dt * 3.0)) > 0.5);
  const std::size_t margin = writer.taps() / 2 / m + 1;
  double kept = 0.0, leaked = 0.0;
  for (std::size_t k = 0; k < out.rows.size(); ++k) {
    const double t = static_cast<double>(k * m) * dt;
    CHECK(out.rows[k][0] == t);
    CHECK(out.rows[k][3] == doctest::Approx(2.5).epsilon(1e-13));
    if (k < margin || k + margin >= out.rows.size()) continue;
    kept = std::max(kept, std::abs(out.rows[k][1] - std::sin(w1 * t)));
    leaked = std::max(leaked, std::abs(out.rows[k][2]));
  }
  CHECK(kept <= recorder::AntiAliasDesign::ripple);
  CHECK(leaked <= recorder::AntiAliasDesign::ripple);
}

TEST_CASE("decimating writer: a run shorter than the filter gives the rows of record_every, edges held") {
  // 25 steps of a ramp x = step through M = 4, whose filter is longer than the run: the rows of
  // steps 0, 4, ..., 24 with their exact times; each value is sum h_j x_j over held and real
  // inputs in [0, 24], so within [24 sum(h < 0), 24 sum(h > 0)], and it rises with the step (the
  // held ramp is monotonic and the filter's centre dominates).
  const std::size_t m = 4;
  auto capture = std::make_unique<AntiAliasCapture>();
  AntiAliasCapture& out = *capture;
  recorder::DecimatingWriter writer(std::move(capture), 2, m);
  REQUIRE(writer.taps() > 25);
  for (std::size_t i = 0; i < 25; ++i) writer.row({static_cast<double>(i), static_cast<double>(i)});
  writer.close();
  writer.close();  // idempotent
  REQUIRE(out.rows.size() == 7);
  double positive = 0.0, negative = 0.0;
  for (const double h : recorder::design_anti_alias(m)) (h > 0.0 ? positive : negative) += h;
  for (std::size_t k = 0; k < out.rows.size(); ++k) {
    CHECK(out.rows[k][0] == static_cast<double>(4 * k));
    CHECK(out.rows[k][1] >= 24.0 * negative);
    CHECK(out.rows[k][1] <= 24.0 * positive);
    if (k > 0) CHECK(out.rows[k][1] > out.rows[k - 1][1]);
  }
}
