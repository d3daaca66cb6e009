// `trackdyn fit DATA --law NAME --out DIR [--config FIT.toml]`: identification of a law from a
// measured table, the outputs a user needs to judge it, and an optional noise study.
//
// FIT.toml (every key optional; command-line options override it):
//   [fit]   law, objective ("eq2" | "relative" | "log"), damping_weight (10 for eq2, else 1),
//           model ("auto" | "analytic" | "bench"; auto = analytic when the law offers K*),
//           starts (6), seed (1), confidence (0.95), max_iterations (200)
//   [fit.parameters]  fixed values, as in a scenario's [law.parameters] (choices included)
//   [fit.free]        the free parameters: NAME = initial, or NAME = { initial, lower, upper }
//                     (bounds within the schema's). Without [fit.free] every real parameter not
//                     in [fit.parameters] is free.
//   [bench]  cycles, settle_cycles, steps_per_cycle, preload_ramp, preload_hold (model = bench)
//   [noise]  relative (0: no study), draws (200), seed (7)
// Initial values when not given: the schema default; for a required parameter without one, or a
// stiffness- or damping-like one whose default is 0, the median measured k_eq (unit N/m^2) or
// c_eq (N s/m^2), else 1. The same magnitude scales the parameter for the optimiser.
//
// DIR (atomic): parameters.csv (value, status, std error, confidence interval), residuals.csv
// (every point: measured, model, relative errors, objective residuals), starts.csv,
// correlation.csv, model_curves.csv (analytic model on a frequency grid per preload),
// fitted_law.toml (paste into a scenario), fit.gp + fit.png (the paper's Fig. 4 layout: k_eq and
// c_eq against frequency, one column per preload; PNG when gnuplot is installed), run.json
// (provenance + goodness of fit). With [noise] relative > 0: noise_draws.csv (the refit of every
// noisy copy: k_eq, c_eq each times (1 + relative N(0,1))) and noise_summary.csv (mean, spread,
// coverage of the stated intervals of the reference = the clean fit).
#pragma once

#include "plugin/registry.hpp"

#include <filesystem>
#include <optional>
#include <string>

namespace trackdyn::fit {

struct FitRequest {
  std::filesystem::path data, out;
  std::optional<std::filesystem::path> config;
  std::string law;  ///< empty: taken from the config
  std::optional<std::string> objective, model;
  std::optional<double> damping_weight;
  std::optional<int> starts;
  std::optional<double> noise;  ///< relative noise of the noise study
  std::optional<int> draws;
  bool figure = true;
  bool quiet = false;
  std::string command_line;
};

struct FitSummary {
  std::string law;
  double ssr = 0.0;
  std::size_t points = 0;
};

/// Everything; input errors throw input::InputError (file:line:column), plugin problems
/// plugin::PluginError, fit failures std::runtime_error. Nothing is left in `out` on failure.
FitSummary run_fit(const FitRequest& request, const plugin::Registry& registry);

}  // namespace trackdyn::fit
