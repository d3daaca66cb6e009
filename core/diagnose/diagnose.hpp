// Diagnosis of a foundation law against measured lab data: what the baseline law gets wrong,
// which cause explains it, which library extension removes it, and what that gains on held-out
// data (DESIGN §10).
//
// Scale. Every judgement is made on log residuals r = ln(measured / model) of each response
// quantity (k_eq and c_eq per unit length), i.e. relative errors, divided by that quantity's noise
// level sigma. Candidates are fitted with the same weighting (fit::Objective::log, damping weight
// (sigma_k / sigma_c)^2).
//
// Noise. With replicates (several rows of one test condition) sigma is the pooled within-condition
// standard deviation of ln(measured) ("replicates", pure error). Without them, sigma is the
// residual standard deviation of an additive model of the baseline's log residuals in the test
// variables (one level effect per frequency, preload, amplitude and temperature: "additive
// model"); that counts any interaction-type misfit as noise, so it errs on the side of no alarm.
//
// Residual tests (a cause is a claim about one variable while the others are held fixed). For a
// model's log residuals of one quantity, two least-squares fits with categorical level effects:
// all variables, and all but V. F = [(SSR_without_V - SSR_all)/d_V] / s^2, with s^2 the pure
// error (replicates) or SSR_all/dof; p from the F distribution. The same test runs on a third
// series, ln(c_eq/k_eq) residuals (r_c - r_k: damping and stiffness moving apart, e.g. different
// preload exponents, which a common exponent splits into opposite halves). A variable is
// "systematic" when min(p_k, p_c, p_l) < alpha / 3 (Bonferroni over the three).
//
// Candidates. Each cause is tied to library extensions of the baseline (nested where possible):
//   frequency_dependence: zener_extended + a second Maxwell branch (k3_0, c3_0; +2 parameters),
//                         fractional_zener (variant zener, order alpha; +1);
//   amplitude_dependence: zener_extended + Berg friction (F_fmax, x2; +2);
//   preload_dependence:   zener_extended + its damping exponent offset dx_c (+1),
//                         zener_preload with P0 free (+1: the shape of g(P)).
// Held-out error: cross-validation grouped by the cause's variable (leave one level of it out,
// fit on the rest, predict the left-out level), E = sqrt(mean((r / sigma)^2)) over every held-out
// residual of both quantities (1 = as good as the noise), and per quantity the relative RMS
// sqrt(mean(r^2)). The baseline (or the current model) is scored on the same folds.
// Information criterion: BIC = chi^2 + p ln(n_residuals), chi^2 = sum((r / sigma)^2) of the
// full-data fit, p free parameters; reported, and the tiebreaker for parsimony.
//
// Decision ("extend, re-diagnose"): a cause is named when its variable is systematic in the
// current model's residuals AND its best extension lowers the held-out error on that variable's
// folds by at least min_gain (relative) AND lowers BIC by at least min_delta_bic. Among such
// causes the one with the largest gain 1 - E_after/E_before is named (within 0.05 the one with
// fewer added parameters, then the lower BIC); it becomes the current model and the remaining causes are
// tried again as combined extensions (zener_extended with both), up to max_causes. `cause` is
// `none` when nothing is named.
#pragma once

#include "fit/law_fit.hpp"
#include "lab/measured_table.hpp"
#include "plugin/registry.hpp"

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace trackdyn::diagnose {

enum class Variable { frequency, preload, amplitude, temperature };
[[nodiscard]] const char* to_string(Variable v);  ///< "frequency", ...

enum class Cause { frequency_dependence, amplitude_dependence, preload_dependence };
[[nodiscard]] const char* to_string(Cause c);  ///< "frequency_dependence", ...
[[nodiscard]] Variable variable_of(Cause c);

/// A test variable with its levels (values grouped within 1e-3 relative).
struct VariableLevels {
  Variable variable = Variable::frequency;
  std::vector<double> values;  ///< level values, ascending (Hz, N, N or m, deg C)
  std::vector<int> level;      ///< level index of every table point
};

/// The variables that vary (two levels or more) in `table`.
[[nodiscard]] std::vector<VariableLevels> variables_of(const lab::MeasuredTable& table);

struct NoiseEstimate {
  double sigma_k = 0.0, sigma_c = 0.0;  ///< relative (log) standard deviations
  int dof = 0;
  std::string method;  ///< "replicates" or "additive model"
  std::size_t replicate_groups = 0;
};

struct ResidualTest {
  Variable variable = Variable::frequency;
  char quantity = 'k';  ///< 'k' (k_eq), 'c' (c_eq) or 'l' (ln(c_eq/k_eq), the loss-factor-like ratio)
  double F = 0.0, p = 1.0;
  int dof_effect = 0, dof_error = 0;
  double effect_rms = 0.0;  ///< RMS over points of the fitted level effect of this variable (log units)
};

/// Residual tests of every variable for each quantity (log residuals rk, rc per point).
[[nodiscard]] std::vector<ResidualTest> residual_tests(const std::vector<VariableLevels>& variables,
                                                       const std::vector<double>& rk,
                                                       const std::vector<double>& rc,
                                                       const lab::MeasuredTable& table);

/// Noise from replicates when the table has them, else from the additive model of (rk, rc).
[[nodiscard]] NoiseEstimate estimate_noise(const std::vector<VariableLevels>& variables,
                                           const std::vector<double>& rk, const std::vector<double>& rc,
                                           const lab::MeasuredTable& table);

/// A law with named values (numbers, or choice words) and free parameters.
struct ModelSpec {
  std::string id;             ///< e.g. "baseline", "frequency_maxwell2"
  std::vector<Cause> causes;  ///< the effects it adds to the baseline (empty: the baseline)
  std::string law;            ///< plugin law name
  std::vector<std::pair<std::string, std::string>> fixed;                 ///< name = value text
  std::vector<std::string> free;                                          ///< free parameters (schema names)
  std::vector<std::vector<std::pair<std::string, double>>> starts;        ///< free values per start
  std::vector<std::pair<std::string, std::pair<double, double>>> bounds;  ///< narrowed bounds
  /// Values replaced when the fitted law is written for a time-domain run (a scenario): e.g. a
  /// fractional law fitted with its exact Gruenwald K* (cheap to create) runs with its O(1)-memory
  /// soe kernel, whose K* matches in its band.
  std::vector<std::pair<std::string, std::string>> scenario_overrides;
};

struct ModelFit {
  ModelSpec spec;
  fit::FitOutcome outcome;
  std::vector<double> rk, rc;  ///< log residuals ln(measured/model) per point
  std::vector<ResidualTest> tests;
  double chi2 = 0.0, bic = 0.0;
  int n_free = 0;
  [[nodiscard]] double value(const std::string& name) const;  ///< fitted value by schema name
};

struct HeldOut {
  Variable variable = Variable::frequency;
  double error = 0.0;               ///< E, noise units
  double rel_k = 0.0, rel_c = 0.0;  ///< relative RMS per quantity
  std::vector<double> fold_error;   ///< E per left-out level
};

struct CandidateScore {
  ModelFit fit;
  Cause cause = Cause::frequency_dependence;
  int round = 1;
  HeldOut before, after;   ///< current model and this candidate on the cause variable's folds
  double gain = 0.0;       ///< 1 - E_after / E_before
  double delta_bic = 0.0;  ///< BIC(candidate) - BIC(current)
  bool variable_systematic = false;
  bool named = false;
  std::string verdict;  ///< why it is (not) named
};

struct DiagnoseOptions {
  std::string baseline_law = "zener_preload";
  std::vector<std::pair<std::string, std::string>> baseline_fixed;  ///< overrides of the defaults below
  double alpha = 1e-2;          ///< significance of a residual test (family over the two quantities)
  double min_gain = 0.10;       ///< held-out error reduction required to name a cause
  double min_delta_bic = 10.0;  ///< BIC reduction required to name a cause
  int max_causes = 2;
  int starts = 4;  ///< random starts added to each spec's own starts (full-data fits)
  unsigned long long seed = 1;
  std::function<void(const std::string&)> progress;  ///< optional progress lines
};

struct Diagnosis {
  std::vector<VariableLevels> variables;
  NoiseEstimate noise;
  double damping_weight = 1.0;
  bool force_amplitude = true;  ///< the data's amplitudes are forces (N), else displacements (m)
  double test_level = 0.0;      ///< p below which one residual test calls its variable systematic (alpha / 3)
  ModelFit baseline;
  std::vector<CandidateScore> candidates;   ///< every candidate tried, in order
  std::vector<std::size_t> named;           ///< indices into candidates, strongest first
  std::optional<ModelFit> extended;         ///< the final model (the last named candidate)
  std::vector<std::string> notes;           ///< what could not be tested and why
  [[nodiscard]] std::string cause() const;  ///< the primary cause or "none"
};

/// Run the whole diagnosis. Throws std::invalid_argument for unusable data (too few points, no
/// frequency variation) and plugin::PluginError when a law of the library is missing.
[[nodiscard]] Diagnosis diagnose(const lab::MeasuredTable& table, const plugin::Registry& registry,
                                 const DiagnoseOptions& options);

/// Fit one spec (its starts, plus `random_starts` seeded ones) to `table`; sigma-weighted log
/// objective. Exposed for tests.
[[nodiscard]] ModelFit fit_spec(const ModelSpec& spec, const lab::MeasuredTable& table,
                                const plugin::Registry& registry, double damping_weight, int random_starts,
                                unsigned long long seed);

/// Log residuals of `values` of `law` at the points of `table`.
void log_residuals(const plugin::Law& law, std::span<const double> values, const lab::MeasuredTable& table,
                   std::vector<double>& rk, std::vector<double>& rc);

}  // namespace trackdyn::diagnose
