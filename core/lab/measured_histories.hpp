// Measured time histories in: one record of sampled force and displacement per harmonic test,
// with the test conditions in a TOML index. Each record is trimmed to its steady part and reduced
// by lab/periodic_fit.hpp — the same least-squares first-harmonic fit as the virtual lab bench —
// to the measured-table quantities (lab/measured_table.hpp), so a fitter can take measured tables
// or raw histories alike.
//
// Index (TOML; history paths are relative to the index file):
//
//   [measured]
//   sample_length = 0.75     # m (or "750 mm"): the histories are per sample (N, m), divided by L;
//                            # or per_unit_length = true: the force column is already per metre
//   harmonics = 9            # optional: harmonics H of the fit model (1..50)
//   control = "force"        # optional: "force" or "displacement", when no test gives an amplitude
//   steady_tolerance = 0.02  # optional: the steady-window criterion below (0.001 .. 0.5)
//   fit_warning = 0.05       # optional: fit quality below which a record is kept with a warning
//   fit_rejection = 0.25     # optional: ... and above which it is left out (rejected)
//   [[test]]
//   file = "p6_f1.csv"
//   frequency = 1.0          # Hz, required
//   preload = 6000.0         # N (or "6 kN"), optional: the nominal preload (a label)
//   amplitude = 5000.0       # N, force control, or amplitude_m = 5e-5 (m, displacement control):
//                            # the nominal amplitude (a label), optional
//   temperature = 20.0       # deg C, optional
//   skip_cycles = 2          # optional window overrides: cycles dropped at the start,
//   cycles = 4               #   the last N whole cycles,
//   time_window = [2.0, 9.5] #   or a time window (s; with cycles: its last N whole cycles)
//
// A condition (preload, amplitude, temperature) is given for every test or for none, and all
// tests use the same control: the table has one column per condition.
//
// History file: comma- or tab-separated (the header's separator), '#' lines and blank lines are
// comments; a header naming the time, the force and the displacement with their units in any
// spelling of lab/measured_columns.hpp ("time_s", "Time (s)", "force_kN", "Force [lbf]",
// "displacement_mm", "Stroke (in)"), any order, no other columns; then one sample per line,
// converted to s, N, m (each conversion is recorded). Sign convention: force positive in
// compression (the sample pushes back), displacement positive in compression (the sample
// shortens), as everywhere in trackdyn; time strictly increasing, any sampling (uniform or not),
// at least 16 samples and 8 samples per cycle.
//
// Window. With dt the median sampling interval and T = 1/frequency, a stretch of samples from t_a
// to t_b holds n = floor((t_b - t_a + dt) / T) whole cycles, counted back from t_b (a record of m
// uniform samples counts as m dt long); cycle j of n starts at the first sample with
// t >= t_b - (n - j) T - dt/2.
//  - Default, the steady criterion: every whole cycle of the record is fitted on its own (same
//    model), giving |F1|, |U1| and K* = F1/U1; a cycle with |F1| or |U1| below 10 % of its
//    largest value is never steady; the window is the longest run of consecutive cycles in which
//    each of x = |F1|, |U1|, Re K*, Im K* satisfies max - min <= tol |max + min| + 2 a_x, i.e.
//    stays within +-tol of the run's mid-range plus the noise allowance a_x = 4 s_x (s_x the
//    median standard error of one cycle's value from its fit residual: rms sqrt(2 / samples),
//    propagated to K*; plus 1e-6 |K*| for Re and Im K*), with tol = steady_tolerance. Ties go to
//    the later run. Ramps of the preload or of the amplitude at the start and at the end, and
//    start-up transients, are thereby dropped. A run shorter than min(3, n) cycles: the record
//    has no steady part and is rejected (left out, with the reason).
//  - skip_cycles / cycles: the last `cycles` (default: all) whole cycles after the first
//    skip_cycles T of the record, i.e. every sample with t >= t_end - N T - dt/2.
//  - time_window = [t0, t1]: the samples in [t0, t1], then the last `cycles` (default all) of
//    its whole cycles. With an override, the steadiness of the chosen window is checked with the
//    same criterion and a warning is recorded when it fails.
// fit_periodic on the window gives K* = F1/U1 per sample (or per metre); per unit length
// k_eq = Re K* / L (N/m^2), c_eq = Im K* / (w L) (N s/m^2), w = 2 pi frequency.
//
// Fit quality: r = max over force and displacement of (rms residual of the fit) / (rms of the
// first harmonic, |X1| / sqrt 2). r > fit_rejection: the record is rejected; r > fit_warning: it
// is kept and a warning recorded.
//
// Measured conditions: the point's preload is the window's measured mean force (the fitted mean
// at the window's middle) and its amplitude the measured first-harmonic amplitude of the
// controlled channel (|F1| under force control, |U1| under displacement control; none when the
// control is not known); the index's preload and amplitude are the labels (nominal_preload,
// nominal_amplitude). A measured value more than 5 % off its label (the preload: off by more than
// 5 % of the larger of the label and |F1|) is recorded as a warning.
//
// Every error is a input::InputError naming the file and line (index: file:line:column, key,
// value, allowed range, "did you mean"; history: file:line, the column and the fix): non-numeric,
// NaN/Inf, missing, unknown or repeated columns, a unit that is not known, non-increasing time,
// too few samples, a record or time window shorter than one cycle (after skip_cycles), fewer
// cycles than `cycles`, a negative stiffness (sign convention), a negative damping, an
// implausible stiffness (unit) and, for per-sample histories, a measured amplitude 10x off its
// label (unit). Every record left out is listed in MeasuredTable::rejected with the reason; the
// extraction fails only when every record is left out.
#pragma once

#include "lab/measured_data.hpp"
#include "lab/measured_table.hpp"
#include "lab/periodic_fit.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace trackdyn::lab {

/// One [[test]] of the index.
struct HistoryTest {
  std::size_t index = 0;            ///< 1-based position among the [[test]] entries
  std::string entry;                ///< 'file' as written in the index
  std::filesystem::path file;       ///< resolved against the index's folder
  std::string where;                ///< "index:line:column: " of the 'file' key
  double frequency = 0.0;           ///< Hz
  std::optional<double> preload;    ///< N
  std::optional<double> amplitude;  ///< N (force_amplitude) or m
  bool force_amplitude = true;
  std::optional<double> temperature;  ///< deg C
  std::optional<int> cycles;          ///< last N whole cycles; all whole cycles when absent
  int skip_cycles = 0;                ///< cycles dropped at the start
  std::optional<std::pair<double, double>> time_window;  ///< s, [t0, t1]
  /// An override of the steady criterion (skip_cycles, cycles or time_window) is given.
  [[nodiscard]] bool window_given() const { return cycles || skip_cycles > 0 || time_window; }
};

struct HistoryIndex {
  std::filesystem::path file;
  std::optional<double> sample_length;  ///< m; absent with per_unit_length = true
  PeriodicFitOptions fit;
  std::optional<bool> force_control;  ///< from the amplitudes or `control`; none: not known
  double steady_tolerance = 0.02;
  double fit_warning = 0.05, fit_rejection = 0.25;
  std::vector<HistoryTest> tests;
  nlohmann::json resolved;  ///< every value used, defaults included
};

/// Parse and validate an index (does not read the histories).
[[nodiscard]] HistoryIndex load_history_index(const std::filesystem::path& file);

/// One sampled record (s, N, m; + = compression) with the file line of each sample.
struct History {
  std::filesystem::path file;
  std::vector<double> t, f, u;
  std::vector<std::size_t> line;
  std::vector<std::string> conversions;  ///< unit conversions of the columns, in words
};

/// Read and validate a history CSV.
[[nodiscard]] History read_history(const std::filesystem::path& file);

/// The samples [first, first + count) a test reduces (see the window rule above).
struct HistoryWindow {
  std::size_t first = 0, count = 0;
  int cycles = 0;         ///< whole cycles N
  int record_cycles = 0;  ///< whole cycles of the record (of the time window)
  int first_cycle = 0;    ///< the window's first cycle among them (0-based)
  bool automatic = true;  ///< chosen by the steady criterion (false: an override)
  /// Spread over the window's cycles, (max - min) / |max + min|, of |F1|, |U1|, Re K* (k_eq) and
  /// Im K* (c_eq); the criterion's tolerance.
  double force_spread = 0.0, displacement_spread = 0.0, stiffness_spread = 0.0, damping_spread = 0.0;
  double tolerance = 0.0;
  bool steady = true;    ///< the window passes the steady criterion
  std::string unsteady;  ///< automatic only: why no steady window exists (the record is rejected)
};

struct WindowOptions {
  double steady_tolerance = 0.02;  ///< relative, the steady criterion's tol
  int harmonics = 9;               ///< of the per-cycle fits
};

/// Select the window of `history` for `test`; throws input::InputError naming the history
/// file:line and the index entry when the record is too short or too coarsely sampled.
[[nodiscard]] HistoryWindow select_window(const History& history, const HistoryTest& test,
                                          const WindowOptions& options = {});

/// A reduced test: its conditions, the window and every quantity of the fit (per sample, or per
/// metre with per_unit_length; divide by HistoryIndex::sample_length for per unit length).
struct ExtractedTest {
  HistoryTest test;
  HistoryWindow window;
  HarmonicQuantities q;
  double window_start = 0.0, window_end = 0.0;                       ///< s
  std::size_t samples = 0;                                           ///< rows of the history file
  std::string file_hash;                                             ///< FNV-1a 64 of the file bytes, hex
  double force_fit_residual = 0.0, displacement_fit_residual = 0.0;  ///< rms residual / (|X1|/sqrt 2)
};

/// A record left out, and why.
struct RejectedTest {
  HistoryTest test;
  std::string reason;
};

struct ExtractedHistories {
  HistoryIndex index;
  std::string index_hash;            ///< FNV-1a 64 of the index file bytes, hex
  MeasuredTable table;               ///< per unit length; point.row = the [[test]] index (1-based)
  std::vector<ExtractedTest> tests;  ///< the records kept, in the order of table.points
  std::vector<RejectedTest> rejected;
};

/// Read the index and every history and reduce them.
[[nodiscard]] ExtractedHistories extract_histories(const std::filesystem::path& index_file);

/// Write `out` atomically (nothing on error): table.csv (the measured-table format, per unit
/// length: frequency_Hz, the labels preload_N, amplitude_N|_m when the index gives them, the
/// measured mean_force_N and measured_amplitude_N|_m, temperature_C, k_eq_N_per_m2,
/// c_eq_Ns_per_m2, with the '# sample_length_m' comment when known), extraction.csv (every
/// quantity per test, per unit length, with its window and fit quality) and run.json (version,
/// index and per-file hashes, resolved index, conversions, windows, rejected records, warnings,
/// command line).
void write_extraction(const ExtractedHistories& extraction, const std::filesystem::path& out,
                      const std::string& command_line);

/// Write one history CSV (time_s, force_N, displacement_m; shortest exact decimals) after `comment`
/// lines (each written as '# ...'); throws std::runtime_error on a write failure.
void write_history_csv(const std::filesystem::path& file, std::span<const double> t,
                       std::span<const double> f, std::span<const double> u,
                       const std::vector<std::string>& comment);

}  // namespace trackdyn::lab
