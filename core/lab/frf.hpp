// Frequency response of a unit-length sample with a rigid mass on top (the seed paper's Fig. 5):
// `trackdyn frf FILE --out DIR`.
//
// Model: a sample of length L = 1 m of a foundation law (so per-sample and per-unit-length
// quantities coincide) carries a rigid mass M (kg; UIC60 rail: 60.21 kg per metre). The actuator
// force on the mass is F_a(t) = P + A sin(w t) (N, + = compression, downward), a static preload P
// (ramped, then held) plus a harmonic force of amplitude A. u (m) is the compression of the
// sample = the downward displacement of the mass.
//
// Receptance (m/N), complex amplitudes with e^{+i w t}, w = 2 pi f:
//   H(f) = U1 / Fa1,  U1 and Fa1 the first harmonics of u and of F_a.
//   amplitude ratio |H| (m/N); phase delay = -arg H (degrees; the response lags the force by it),
//   reported in (-90, 270]: 0 below resonance, 90 at resonance, -> 180 above for a passive sample.
// Two ways (`method` in the output):
//   time_domain: lab::run_harmonic_test (force control, mass M, L = 1) run until steady (window-
//     to-window change of K* and U1 <= steady_tolerance), H = the test's `receptance`;
//   analytic: the law's linearisation about the preload, H = 1 / (K*(w; P) - M w^2) with
//     K* = LawInstance::complex_stiffness(w, P, 1 m); only when the law provides K*. At f = 0 it is
//     the static compliance 1 / K*(0; P) (the time-domain curve starts at the first f > 0).
// For a linear law (and for a non-linear one at a small amplitude A) the two agree up to the
// Newmark (trapezoidal) frequency warp: the discrete steady response at f equals the exact one at
// f (1 + e), e = tan(pi/N)/(pi/N) - 1 ~ pi^2/(3 N^2), N = steps per cycle, so a time-domain peak
// sits at f_peak / (1 + e) (N = 200: e = 8.2e-5, -0.015 Hz at 180 Hz; N = 400: e = 2.1e-5,
// -0.004 Hz). The peak height is not changed by the warp. For a non-linear law at a
// large A they differ: that is the point of comparing them.
//
// Frequency grid: frequency_min, frequency_min + step, ..., frequency_max (Hz). Peaks: every
// strict interior local maximum of |H| on the grid, refined by golden-section search on |H| in the
// bracket of its two neighbours until the bracket is <= peak_resolution (Hz), separately for each
// method; the refinement points join the curve. The reported peak is the evaluated point of
// largest |H| (within the final bracket).
//
// Settling: the free vibration started by the preload ramp and the onset of the harmonic force
// decays with tau = 2 / (eta w_n) (w_n: undamped natural frequency of M on Re K*, eta = Im K* /
// Re K* there). With settle_time absent the time-domain test first runs settle_decay_times * tau
// (from the law's K*; 0 if it has none or M = 0) without measuring, then windows of `cycles`
// cycles until steady. Settling is cheap (no fitting) and it matters: a window-to-window change
// of a transient decaying over tau >> one window is only ~(window / tau) of what remains of it.
//
// Input (TOML; every error names file:line:column, key, value and the allowed range):
//   description = "..."
//   [sample]    mass (kg, 60.21)          -- the sample length is fixed at 1 m
//   [numerics]  steps_per_cycle (200), steady_tolerance (1e-5), cycles (8), preload_ramp (s, 1),
//               preload_hold (s, 1), max_time (s of harmonic forcing, 60),
//               settle_decay_times (10), peak_resolution (Hz, 0.05)
//   [[cases]]   name, law + [cases.parameters] (the law's schema), preloads (N, list),
//               amplitude (N, 1000), frequency_min/frequency_max/frequency_step (Hz),
//               settle_time (s, optional), time_domain (true), analytic (true)
// Output (DIR, written atomically): frf.csv (every curve point), peaks.csv, run.json.
#pragma once

#include "plugin/registry.hpp"
#include "scenario/scenario.hpp"

#include <nlohmann/json.hpp>

#include <complex>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace trackdyn::lab {

enum class FrfMethod { time_domain, analytic };
[[nodiscard]] const char* method_name(FrfMethod m);

struct FrfNumerics {
  double mass = 60.21;  ///< kg, rigid mass on the 1 m sample
  int steps_per_cycle = 200;
  double steady_tolerance = 1e-5;  ///< relative window-to-window change of K* and U1
  int cycles = 8;                  ///< cycles per measured window
  double preload_ramp = 1.0;       ///< s
  double preload_hold = 1.0;       ///< s
  double max_time = 60.0;          ///< s of harmonic forcing allowed to reach steady state
  double settle_decay_times = 10.0;
  double peak_resolution = 0.05;  ///< Hz, final bracket of each peak
};

/// One receptance value.
struct FrfPoint {
  double frequency = 0.0;            ///< Hz
  std::complex<double> H{0.0, 0.0};  ///< m/N
  bool refined = false;              ///< added by the peak refinement
  int harmonic_cycles = 0;           ///< time domain: cycles of harmonic forcing run
  double steady_change = 0.0;        ///< time domain: last window-to-window change
  double sample_force = 0.0;         ///< N, |F1| of the law force (analytic: |K* H| A)
};

struct FrfPeak {
  double frequency = 0.0;  ///< Hz, evaluated point of largest |H|
  std::complex<double> H{0.0, 0.0};
  double bracket_low = 0.0, bracket_high = 0.0;  ///< Hz, final bracket (<= peak_resolution wide)
  int evaluations = 0;                           ///< receptance evaluations of the refinement
};

/// What to compute for one curve (one law, preload, amplitude and method).
struct FrfCurveSpec {
  std::string case_name;
  std::shared_ptr<const plugin::LawInstance> law;
  double preload = 0.0;    ///< N
  double amplitude = 0.0;  ///< N
  FrfMethod method = FrfMethod::analytic;
  std::vector<double> grid;  ///< Hz, ascending (f <= 0 is skipped by the time-domain method)
  double settle_time = 0.0;  ///< s, time domain: harmonic forcing before the first window
};

struct FrfCurve {
  FrfCurveSpec spec;
  std::vector<FrfPoint> points;  ///< grid + refinement, ascending in frequency
  std::vector<FrfPeak> peaks;
};

/// phase delay = -arg H in degrees, in (-90, 270].
[[nodiscard]] double phase_delay_deg(std::complex<double> H);

/// 1 / (K*(w; P) - M w^2) with K* of a 1 m sample; nullopt when the law has no K*.
[[nodiscard]] std::optional<std::complex<double>> analytic_receptance(const plugin::LawInstance& law,
                                                                      double frequency, double preload,
                                                                      double mass);

/// One steady time-domain test (frequency > 0); throws std::runtime_error on failure.
[[nodiscard]] FrfPoint time_domain_receptance(const plugin::LawInstance& law, double frequency,
                                              double preload, double amplitude, double settle_time,
                                              const FrfNumerics& n);

/// Automatic settle time settle_decay_times * 2 / (eta w_n) (s), capped at max_time / 2; 0 when
/// the law has no K*, M = 0 or no natural frequency is found.
[[nodiscard]] double automatic_settle_time(const plugin::LawInstance& law, double preload,
                                           const FrfNumerics& n);

/// Indices of strict interior local maxima of |H| in `points` (ascending in frequency).
[[nodiscard]] std::vector<std::size_t> local_maxima(const std::vector<FrfPoint>& points);

/// Golden-section refinement of the maximum of |H| bracketed by points[i-1], points[i],
/// points[i+1]; the evaluated points are appended to `added`.
[[nodiscard]] FrfPeak refine_peak(const std::vector<FrfPoint>& points, std::size_t i,
                                  const std::function<FrfPoint(double)>& evaluate, double resolution,
                                  std::vector<FrfPoint>& added);

/// Every curve: the grid points (all curves' points in parallel on `jobs` threads, 0: one per
/// core), then every peak refined (peaks in parallel). Throws on the first failure.
/// `progress` (may be empty) is called with a message after each curve's grid and each peak.
[[nodiscard]] std::vector<FrfCurve> compute_curves(
    const std::vector<FrfCurveSpec>& specs, const FrfNumerics& n, unsigned jobs,
    const std::function<void(const std::string&)>& progress = {});

struct FrfCase {
  std::string name;
  scenario::LawChoice law;
  std::vector<double> preloads;                                           ///< N
  double amplitude = 1e3;                                                 ///< N
  double frequency_min = 0.0, frequency_max = 0.0, frequency_step = 0.0;  ///< Hz
  std::optional<double> settle_time;                                      ///< s; nullopt: automatic
  bool time_domain = true, analytic = true;
};

struct FrfProtocol {
  std::filesystem::path file;
  FrfNumerics numerics;
  std::vector<FrfCase> cases;
  nlohmann::json resolved;
};

/// Parse and validate; every error is a input::InputError naming file:line:column and key.
[[nodiscard]] FrfProtocol load_frf(const std::filesystem::path& file, const plugin::Registry& registry);

/// The grid of a case: frequency_min + k step, k = 0, 1, ... up to frequency_max (Hz).
[[nodiscard]] std::vector<double> frequency_grid(const FrfCase& c);

struct FrfRunOptions {
  unsigned jobs = 0;  ///< threads (0: one per core)
  bool quiet = false;
  std::string command_line;  ///< for run.json
};

/// Run every case into `out` (DIR/frf.csv, DIR/peaks.csv, DIR/run.json, atomically); returns the
/// curves (for the caller's summary).
std::vector<FrfCurve> run_frf(const FrfProtocol& protocol, const std::filesystem::path& out,
                              const FrfRunOptions& options);

/// The peaks of `curves` as a printable table.
[[nodiscard]] std::string format_peaks(const std::vector<FrfCurve>& curves);

}  // namespace trackdyn::lab
