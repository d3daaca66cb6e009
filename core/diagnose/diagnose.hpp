// Diagnosis of a foundation law against measured lab data: what the baseline law gets wrong,
// which cause explains it, which library extension removes it, and what that gains on held-out
// data. It takes data as labs produce them: full factorial campaigns with
// replicates, one-factor sweeps (an amplitude sweep at one frequency, a master curve at one
// amplitude, a preload series), temperature–frequency isotherm grids, and conditions that are
// measured values rather than factor levels.
//
// Scale. Every judgement is made on log residuals r = ln(measured / model) of each response
// quantity (k_eq and c_eq per unit length), i.e. relative errors, divided by that quantity's
// noise level sigma. Candidates are fitted with the same weighting (fit::Objective::log, damping
// weight (sigma_k / sigma_c)^2).
//
// Conditions and levels. Test conditions are continuous values and the models are fitted to the
// values themselves. Only to test a variable are the values grouped into levels: a gap wider than
// a tolerance between neighbouring sorted values starts a new level (relative for frequency,
// preload and amplitude, in K for temperature; GroupingTolerance, config override), so a recorded
// amplitude or a temperature that scatters within an isotherm is one level. A group that would so
// span more than 3 tolerances is a continuous scatter, not a level, and is cut wherever a value
// leaves the tolerance of the group's first member (a chain of close points never merges).
//
// Noise: what repeats, never what the baseline fails to fit. In this order:
//   1. replicates: the pooled within-condition standard deviation of ln(measured) (pure error),
//      when there are at least 5 degrees of freedom;
//   2. smoothness: along every sweep (points that share the levels of all other variables, sorted
//      by the variable that changes, log scale for positive variables), each interior point's
//      residual against the straight line through its neighbours, e_i = d_i / sqrt(1 + w1^2 +
//      w2^2) (the weights of that interpolation, so Var e_i = sigma^2 for independent noise). It is
//      computed on the baseline's log residuals, which a smooth misfit does not inflate (only
//      its curvature between neighbouring points does); per variable, sigma = RMS of the e_i
//      after setting aside those beyond 4 x 1.4826 median |e_i| (an outlier, or a step where a
//      curve bends sharply), and the smallest over the variables with at least 8 differences is
//      used, with dof = m / 1.94 for m differences (neighbours share points: correlations -2/3
//      and 1/6);
//   3. stated: the instrument's precision (DiagnoseOptions::stated_noise, `--noise` or config).
//   From replicates or smoothness, k_eq and c_eq get one pooled noise, sigma^2 = (s_k^2 + s_c^2)
//   / 2 with twice the degrees of freedom, unless the two-sided F-test of s_k^2 / s_c^2 on
//   (dof, dof) rejects their equality at 5 %: with few degrees of freedom the ratio of two
//   separate estimates is itself noisy (F(4, 4) spans 0.10-9.6 at 95 %) and its error would
//   re-weight the two quantities in every fit.
//   A stated precision is used only when the data give neither (or when forced). Without any, a
//   variable is "untestable", never "within noise", and the diagnosis is refused when nothing at
//   all is testable.
//
// Residual tests (a cause is a claim about one variable while the others are held fixed). For a
// model's log residuals of one quantity, two least-squares fits with categorical level effects:
// all variables (with two-way interactions where the design leaves room), and all but V. F =
// [(SSR_without_V - SSR_all)/d_V] / sigma^2 with the noise estimate above (its dof in the
// denominator), p from the F distribution. Where V is confounded with the others (d_V = 0), the
// test is marginal (V alone) and says so. The same test runs on a third series, ln(c_eq/k_eq)
// residuals (r_c - r_k: damping and stiffness moving apart), sigma^2 = sigma_k^2 + sigma_c^2. A
// variable is "systematic" when min(p_k, p_c, p_l) < alpha / 3 (Bonferroni over the three); its
// effect size is the largest RMS of its fitted effect in noise units.
//
// Candidates: what the library offers for a cause, found from the laws' declarations (ABI 1.2,
// abi.h td_extension / td_nesting), never from law names here:
//   - the current law's own extensions for the cause (their parameters freed from the off values,
//     starting from the current fit);
//   - in the first round, every library law that contains the current law (td_nesting) and
//     declares an extension for the cause, started from the current fit (Law::from_nested);
//   - temperature_dependence: the host's time–temperature shift (temperature/shift.hpp) on the
//     current law — WLF and Arrhenius, each without and with a fitted vertical shift — started
//     from free shifts of the isotherms onto each other.
// The baseline's free parameters: the law's required real parameters, plus its "baseline"
// extensions whose condition varies; the rest stays at the schema defaults, overridden by
// [baseline.parameters]. Starts of a parameter come from its unit and the data (a stiffness from
// the measured k_eq, a damping from c_eq, a displacement from the amplitudes, a time from the
// frequencies) at several multiples, plus seeded random starts.
// Held-out error: cross-validation grouped by the cause's variable (leave one level out; with more
// than 8 levels, 8 folds of interleaved levels), E = sqrt(mean((r / sigma)^2)) over every
// held-out residual of both quantities (1 = as good as the noise). Information criterion: BIC =
// chi^2 + p ln(n_residuals).
//
// Decision ("name from the evidence, then search the extension"). Each round: the residual tests
// of the current model; for every systematic variable (and every testable one with p below
// examine_p) its candidates are fitted and scored. An extension is adopted when it lowers the
// held-out error on its variable's folds by at least min_gain and BIC by at least min_delta_bic,
// and passes a partial F-test of its added parameters at the test level. Two error estimates can
// carry that test, each at half the level (Bonferroni, so the pair keeps the level): the noise
// estimate, F = (chi^2_current - chi^2_candidate) / added against F(added, noise dof), and the
// candidate's own residuals, the textbook nested-model test F = [(chi^2_current -
// chi^2_candidate) / added] / [chi^2_candidate / (n - p_candidate)] against F(added, n -
// p_candidate), n the residuals of both quantities. The second does not depend on the noise
// estimate's scale (a short sweep's smoothness has ~4 degrees of freedom, so a noise that came
// out low by chance inflates chi^2 and BIC) and has n - p degrees of freedom; where the candidate
// leaves another effect in its residuals, that inflates its denominator and the test only gets
// stricter;
// among those the largest gain wins; within 0.05 the one whose law can still be extended for
// more of the other systematic variables, then the one with fewer parameters. Its cause is
// named and it becomes the current model. When no
// extension qualifies, every variable still systematic with an effect of at least min_effect
// noise units is named as a cause from the evidence alone, strongest first, with the best gain
// any candidate reached, the shape of its residual and the kind of law that would capture it:
// the cause is never hidden because the library lacks its extension. `cause` is `none` only when
// no variable is systematic.
#pragma once

#include "fit/law_fit.hpp"
#include "lab/measured_table.hpp"
#include "plugin/registry.hpp"
#include "temperature/shift.hpp"

#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace trackdyn::diagnose {

enum class Variable { frequency, preload, amplitude, temperature };
[[nodiscard]] const char* to_string(Variable v);  ///< "frequency", ...

enum class Cause { frequency_dependence, amplitude_dependence, preload_dependence, temperature_dependence };
[[nodiscard]] const char* to_string(Cause c);  ///< "frequency_dependence", ...
[[nodiscard]] Variable variable_of(Cause c);
[[nodiscard]] Cause cause_of(Variable v);
/// The cause named by a declaration's effect string, or nullopt ("baseline", unknown).
[[nodiscard]] std::optional<Cause> cause_from_string(const std::string& effect);

/// Grouping tolerances (levels are formed only to test a variable; models use the values).
struct GroupingTolerance {
  double frequency = 0.02;   ///< relative
  double preload = 0.05;     ///< relative
  double amplitude = 0.10;   ///< relative
  double temperature = 1.0;  ///< K
};

/// A test variable with its levels.
struct VariableLevels {
  Variable variable = Variable::frequency;
  std::vector<double>
      values;              ///< level values, ascending (Hz, N, N or m, deg C): the members' (geometric) mean
  std::vector<int> level;  ///< level index of every table point
  double tolerance = 0.0;  ///< the grouping tolerance used (relative, or K for temperature)
  double spread = 0.0;     ///< largest deviation of a member from its level (relative, or K)
};

/// The variables that vary (two levels or more) in `table`.
[[nodiscard]] std::vector<VariableLevels> variables_of(const lab::MeasuredTable& table,
                                                       const GroupingTolerance& tolerance = {});

struct NoiseEstimate {
  double sigma_k = 0.0, sigma_c = 0.0;  ///< relative (log) standard deviations
  int dof = 0;                          ///< degrees of freedom of the estimate (0: none)
  std::string method;                   ///< "replicates", "smoothness", "stated" or "none"
  std::size_t replicate_groups = 0;
  std::string detail;  ///< how it was obtained, in words (for the report)
};

/// How the noise may be estimated.
struct NoiseOptions {
  std::optional<double> stated_k, stated_c;  ///< the instrument's precision (relative), if known
  bool force_stated = false;                 ///< use the stated precision even where data give one
};

/// Noise from replicates, else smoothness along sweeps, else the stated precision (see above);
/// method "none" with dof 0 when nothing is available.
[[nodiscard]] NoiseEstimate estimate_noise(const std::vector<VariableLevels>& variables,
                                           const std::vector<double>& rk, const std::vector<double>& rc,
                                           const lab::MeasuredTable& table, const NoiseOptions& options = {});

struct ResidualTest {
  Variable variable = Variable::frequency;
  char quantity = 'k';  ///< 'k' (k_eq), 'c' (c_eq) or 'l' (ln(c_eq/k_eq))
  double F = 0.0, p = 1.0;
  int dof_effect = 0, dof_error = 0;
  /// The same effect against the residuals' own scatter instead of the noise estimate (the
  /// regression F-test: [(SSR_without_V - SSR_with_V) / d_V] / [SSR_with_V / (n - rank_with_V)]);
  /// 1 where the model with V leaves no degree of freedom.
  double p_own = 1.0;
  double effect_rms = 0.0;  ///< RMS over points of the fitted effect of this variable (log units)
  bool testable = true;     ///< false: no noise estimate, or no degree of freedom for the effect
  bool marginal = false;    ///< V confounded with the others: tested alone
};

/// Residual tests of every variable for each quantity against the noise estimate.
[[nodiscard]] std::vector<ResidualTest> residual_tests(const std::vector<VariableLevels>& variables,
                                                       const std::vector<double>& rk,
                                                       const std::vector<double>& rc,
                                                       const lab::MeasuredTable& table,
                                                       const NoiseEstimate& noise);

/// A law (and optionally the host's temperature shift) with named values and free parameters.
/// Shift parameters are named "T:wlf_C1", "T:wlf_C2", "T:arrhenius_Ea", "T:vertical_beta".
struct ModelSpec {
  std::string id;                                          ///< e.g. "baseline", "zener_extended+maxwell2"
  std::vector<Cause> causes;                               ///< effects added to the baseline
  std::vector<std::string> extensions;                     ///< declared extension ids switched on
  std::string law;                                         ///< plugin law name
  std::vector<std::pair<std::string, std::string>> fixed;  ///< name = value text
  std::vector<std::string> free;                           ///< free parameters
  std::vector<std::vector<std::pair<std::string, double>>> starts;        ///< free values per start
  std::vector<std::pair<std::string, std::pair<double, double>>> bounds;  ///< narrowed bounds
  /// Choice values replaced when the fitted law runs in the time domain (the law's fit_choices
  /// undone: e.g. an exact kernel used for the fit, the default kernel for a passage).
  std::vector<std::pair<std::string, std::string>> scenario_overrides;
  temperature::Shift shift{};  ///< inactive unless temperature is a named cause
  int added = 0;               ///< parameters added to the baseline's (for parsimony)
};

struct ModelFit {
  ModelSpec spec;
  fit::FitOutcome outcome;
  std::vector<double> rk, rc;  ///< log residuals ln(measured/model) per point
  std::vector<ResidualTest> tests;
  double chi2 = 0.0, bic = 0.0;
  int n_free = 0;
  [[nodiscard]] double value(const std::string& name) const;  ///< fitted value by name (law or "T:...")
};

struct HeldOut {
  Variable variable = Variable::frequency;
  double error = 0.0;               ///< E, noise units
  double rel_k = 0.0, rel_c = 0.0;  ///< relative RMS per quantity
  std::vector<double> fold_error;   ///< E per fold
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
  std::string verdict;  ///< why it is (not) adopted
};

/// What the evidence says about one variable in one round.
struct Evidence {
  Variable variable = Variable::frequency;
  int round = 1;
  bool testable = false;
  bool systematic = false;
  double p = 1.0;       ///< smallest p over the quantities
  double p_own = 1.0;   ///< smallest p against the residuals' own scatter (ResidualTest::p_own)
  double effect = 0.0;  ///< largest effect RMS in noise units
  /// The smallest effect (RMS over the points, noise units) the residual test detects with 80 %
  /// power at the test level (non-central F, the test's degrees of freedom), over the quantities:
  /// a design's power, stated where a variable is "within noise".
  double detectable = HUGE_VAL;
  std::string verdict;  ///< "systematic", "within noise (...)", "untestable: ..."
};

/// A named cause: with the adopted extension (candidate) or, when the library has none that
/// gains, from the evidence alone.
struct NamedCause {
  Cause cause = Cause::frequency_dependence;
  std::optional<std::size_t> candidate;  ///< index into Diagnosis::candidates of the adopted extension
  Evidence evidence;
  double best_gain = 0.0;      ///< the best held-out gain any candidate reached (no extension)
  std::string best_candidate;  ///< its id ("" when none could be fitted)
  std::string residual_shape;  ///< how the residual moves with the variable, in words
  std::string suggestion;      ///< what kind of law would capture it
};

struct DiagnoseOptions {
  std::string baseline_law = "zener_preload";
  std::vector<std::pair<std::string, std::string>> baseline_fixed;  ///< overrides of the schema defaults
  std::vector<std::string> baseline_free;  ///< replaces the default free set if given
  double alpha = 1e-2;          ///< significance of a residual test (family over the three quantities)
  double min_gain = 0.10;       ///< held-out error reduction required to adopt an extension
  double min_delta_bic = 10.0;  ///< BIC reduction required to adopt an extension
  double min_effect = 2.0;      ///< effect (noise units) required to name a cause without an extension
  /// Candidates are also fitted for a variable whose residual test falls below this p without
  /// reaching the test level (a short sweep's noise estimate has few degrees of freedom); they
  /// are adopted only on their own held-out gain and BIC.
  double examine_p = 0.05;
  int max_causes = 2;
  int starts = 4;  ///< random starts added to each spec's own starts (full-data fits)
  unsigned long long seed = 1;
  GroupingTolerance grouping;
  NoiseOptions noise;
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
  std::vector<Evidence> evidence;           ///< per round and variable
  std::vector<NamedCause> named;            ///< strongest first
  std::optional<ModelFit> extended;         ///< the final model when an extension was adopted
  std::vector<std::string> notes;           ///< what could not be tested and why; warnings
  [[nodiscard]] std::string cause() const;  ///< the primary cause or "none"
  /// The final model: the last adopted extension, else the baseline.
  [[nodiscard]] const ModelFit& final_model() const { return extended ? *extended : baseline; }
};

/// Run the whole diagnosis. Throws std::invalid_argument for unusable data (too few points,
/// nothing that varies, no way to estimate the noise) naming the reason and what to add, and
/// plugin::PluginError when a law of the library is missing.
[[nodiscard]] Diagnosis diagnose(const lab::MeasuredTable& table, const plugin::Registry& registry,
                                 const DiagnoseOptions& options);

/// Fit one spec (its starts, plus `random_starts` seeded ones) to `table`; sigma-weighted log
/// objective. Exposed for tests.
[[nodiscard]] ModelFit fit_spec(const ModelSpec& spec, const lab::MeasuredTable& table,
                                const plugin::Registry& registry, double damping_weight, int random_starts,
                                unsigned long long seed);

/// Log residuals of `values` of `law` (with `shift`) at the points of `table`.
void log_residuals(const plugin::Law& law, std::span<const double> values, const temperature::Shift& shift,
                   const lab::MeasuredTable& table, std::vector<double>& rk, std::vector<double>& rc);

}  // namespace trackdyn::diagnose
