// `trackdyn diagnose DATA --law NAME [--scenario FILE] [--config DIAG.toml] --out DIR`: what a
// law gets wrong on measured data, the named cause, the extended law and the gain (the method is
// in diagnose/diagnose.hpp).
//
// DATA: a measured table (.csv, lab/measured_table.hpp) or a time-history index (.toml,
// lab/measured_histories.hpp). NAME: the baseline law (default zener_preload).
// DIAG.toml (every key optional):
//   [diagnose]  alpha (1e-3), min_gain (0.10), min_delta_bic (10), max_causes (2), starts (4), seed (1)
//   [baseline.parameters]  fixed values of the baseline law (defaults: P0 = 64e3 N,
//               preload_measure = "per_reference_length", reference_length = the sample length,
//               form = "incremental" — P is then the force on the sample, as in the table)
//
// DIR (written atomically; nothing on error):
//   diagnosis.json     cause, causes (ranked: effect, evidence, extension {law, parameters},
//                      heldout_error_before/after, gain, ...), candidates (every one tried, scored),
//                      gain, noise, baseline/extended fits with residual tests, notes, provenance
//   report.md          the diagnosis for a person, with the figures
//   residuals.csv      every point: conditions, measured, baseline and extended model, log residuals
//   residual_tests.csv the residual tests of the baseline and of the extended model
//   candidates.csv     every candidate: cause, law, added parameters, held-out errors, gain, dBIC
//   curves.csv         baseline and extended k_eq, c_eq on a frequency grid per preload/amplitude
//   extended_law.toml  the extended law with its fitted parameters (scenario snippet)
//   residual_map.png, curves.png (+ .gp)     when gnuplot is installed
//   loops.csv, loop_shape.csv, loops.png     time histories only: measured vs model loops
//   with --scenario: extended_scenario.toml (the user's scenario with the extended law),
//                    passage_study.toml (baseline and extended as two variants) and passage/ (its
//                    results), passage_comparison.csv (every summary metric, both, change)
//   run.json           provenance
#pragma once

#include "plugin/registry.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace trackdyn::diagnose {

struct DiagnoseRequest {
  std::filesystem::path data, out;
  std::string law = "zener_preload";
  std::optional<std::filesystem::path> scenario, config;
  /// The instrument's precision (relative, both quantities), used where the data give no noise
  /// estimate; overrides [diagnose] noise of the configuration.
  std::optional<double> stated_noise;
  bool figure = true;
  bool quiet = false;
  std::string command_line;
};

struct DiagnoseSummary {
  std::string cause;                ///< primary cause or "none"
  std::vector<std::string> causes;  ///< named causes, strongest first
  double gain = 0.0;                ///< relative held-out error reduction of the primary cause
};

/// Everything; input errors throw input::InputError, plugin problems plugin::PluginError,
/// numerical failures std::runtime_error. Nothing is left in `out` on failure.
DiagnoseSummary run_diagnose(const DiagnoseRequest& request, const plugin::Registry& registry);

}  // namespace trackdyn::diagnose
