// Output at a lower sampling rate than the time step's, with an anti-alias filter: a recorder's
// rows (one per step) go through a low-pass FIR filter and every M-th filtered row is written.
//
// The filter (design_anti_alias) is a linear-phase low-pass FIR designed by the window method
// with a Kaiser window (J. F. Kaiser, "Nonrecursive digital filter design using the I0-sinh window
// function", 1974; the design formulas as in Oppenheim and Schafer, "Discrete-Time Signal
// Processing", §7.5.3). With the output rate f_out = f_step / M (M the decimation, f_step = 1/dt):
//   passband   0 ... 0.4 f_out          gain within 1 +- 1e-3 (ripple 0.0087 dB)
//   stopband   0.5 f_out ... f_step/2   gain <= 1e-3 (attenuation >= 60 dB): everything above the
//                                       new Nyquist frequency, which would alias, is removed
//   transition 0.4 f_out ... 0.5 f_out  (content there is attenuated and may alias at <= 1)
// Ideal low-pass h_d[n] = sin(wc n)/(pi n) with wc = 2 pi 0.45 / M, times the Kaiser window
// w[n] = I0(beta sqrt(1 - (n/K)^2)) / I0(beta), n = -K ... K, beta = 0.1102 (A - 8.7) for the
// attenuation A = 60 dB, 2K = (A - 7.95) / (2.285 dw) rounded up, dw = 2 pi 0.1 / M; the taps are
// scaled to a DC gain of exactly 1 (a constant passes unchanged). Odd length 2K + 1, symmetric.
//
// Group delay: a symmetric FIR delays every frequency by K steps. The decimator centres the
// filter on the output instant instead (a zero-phase, non-causal filter: the row for step j M is
// written once step j M + K is known), so no delay is left: row j is the filtered value AT
// time j M dt, and the time column (column 0) is that step's time, unfiltered. Before the first
// step the input is taken as the first row, after the last step as the last row (edge hold: exact
// for a run that starts at rest; the last K steps' rows are approximate at the end of a run).
// The rows written are those of record_every = M: steps 0, M, 2M, ... up to the last step.
#pragma once

#include "io/table_writer.hpp"

#include <cstddef>
#include <memory>
#include <vector>

namespace trackdyn::recorder {

/// The stated design (see above): the bands as fractions of the output rate f_out.
struct AntiAliasDesign {
  static constexpr double passband_edge = 0.4;    ///< x f_out
  static constexpr double stopband_edge = 0.5;    ///< x f_out (the new Nyquist frequency)
  static constexpr double ripple = 1e-3;          ///< passband |gain - 1| and stopband gain
  static constexpr double attenuation_dB = 60.0;  ///< -20 log10(ripple)
};

/// The 2K + 1 taps of the anti-alias filter for decimation M >= 2 (symmetric, sum 1).
[[nodiscard]] std::vector<double> design_anti_alias(std::size_t decimation);

/// A TableWriter that filters its rows (all columns but column 0, the time) with
/// design_anti_alias(M) and passes every M-th filtered row to `out` (owned). close() flushes the
/// last rows (edge hold) and closes `out`. No allocation after construction.
class DecimatingWriter final : public io::TableWriter {
 public:
  DecimatingWriter(std::unique_ptr<io::TableWriter> out, std::size_t columns, std::size_t decimation);
  using TableWriter::row;
  void row(std::span<const double> values) override;
  void close() override;
  [[nodiscard]] std::size_t taps() const { return taps_.size(); }

 private:
  /// Writes the filtered row centred on input `centre` (inputs after the last one held).
  void emit(std::size_t centre);
  std::unique_ptr<io::TableWriter> out_;
  std::size_t columns_, decimation_, half_;
  std::vector<double> taps_;
  std::vector<double> ring_;   ///< the last taps_.size() rows, row-major; row i at slot i % size
  std::vector<double> first_;  ///< the first row (the input before the start)
  std::vector<double> result_;
  std::size_t received_ = 0, next_centre_ = 0;
  bool closed_ = false;
};

}  // namespace trackdyn::recorder
