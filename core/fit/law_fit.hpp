// Identification of a foundation law's parameters from a measured (or simulated) table of
// equivalent stiffness and damping, with Ceres (bounded trust-region least squares, numeric
// derivatives, covariance), several starts, and confidence intervals.
//
// Data: MeasuredTable points, per unit length (k_eq N/m^2, c_eq N s/m^2), each with a frequency
// f (Hz), an optional preload P (N, the force on the sample; 0 when absent) and amplitude.
// Model of one point, for parameter values p (schema order):
//   analytic: K* = law.complex_stiffness(w, P, L) / L        (the law's linearisation about P);
//             for an amplitude-dependent law (harmonic_stiffness, ABI 1.1) and a point with an
//             amplitude: its first-harmonic stiffness at that amplitude (a force amplitude Fa is
//             turned into the displacement amplitude a that solves a |K(a)| = Fa)
//   bench   : the virtual lab bench (lab/harmonic_test.hpp) on a sample of length L with the
//             point's preload and amplitude, same code path as a track support;
//   k_eq = Re K*, c_eq = Im K* / w, w = 2 pi f. L = the table's sample length (1 m if absent).
// Objectives (sum of squared residuals, two residuals per point):
//   eq2      : r_k = (k_model - k_meas) / 1e6,  r_c = sqrt(wc) (c_model - c_meas) / 1e6
//              — the seed paper's eq. (2) in MN units, damping weight wc = 10 by default;
//   relative : r_k = (k_model - k_meas) / k_meas,  r_c = sqrt(wc) (c_model - c_meas) / c_meas (wc = 1);
//   log      : r_k = ln(k_model / k_meas),           r_c = sqrt(wc) ln(c_model / c_meas) — relative
//              errors on the scale lab noise lives on (docs/design.md §10); wc = (sigma_k / sigma_c)^2.
// Free parameters are scaled by a typical magnitude (FreeParameter::scale, else the starting
// value) for the optimiser and by their optimum for the covariance; bounds come from the law's schema,
// narrowed by the user. Starts: the given initial point, then (starts - 1) points drawn
// log-uniformly within [initial/10, initial*10] ∩ bounds (uniform for non-positive ranges),
// seeded; the best final cost wins. Relations between parameters (the law's td_relation, e.g.
// gamma <= beta) are kept: a start that violates one is moved inside (plugin::Law::move_inside, its
// free values only), and every model evaluation projects the optimiser's values the same way, so
// the law is never evaluated outside them (a relation active at the optimum leaves a flat
// direction: the covariance then reports the parameters as not identifiable).
// Uncertainty: cov(p) = s^2 (J^T J)^-1 at the optimum (Ceres covariance, dense SVD), with
// s^2 = SSR / (n_residuals - n_free); intervals p ± t_{1-(1-c)/2, dof} sigma (Student t). A
// parameter at a bound gets no interval (marked). A singular J^T J (a parameter the data cannot
// determine) is reported, not hidden: intervals are NaN and `identifiable` is false.
#pragma once

#include "lab/harmonic_test.hpp"
#include "lab/measured_table.hpp"
#include "plugin/registry.hpp"
#include "temperature/shift.hpp"

#include <complex>
#include <optional>
#include <string>
#include <vector>

namespace trackdyn::fit {

enum class Objective { eq2, relative, log };
enum class ModelKind { analytic, bench };

struct FreeParameter {
  std::size_t index = 0;  ///< position in the law's schema (shift: a temperature::ShiftParameter)
  bool shift = false;     ///< a parameter of FitSetup::shift, not of the law
  double initial = 0.0;
  double lower = 0.0, upper = 0.0;  ///< bounds used (schema ∩ user)
  double scale = 0.0;               ///< typical magnitude (0: |initial|, or 1 when that is 0)
};

struct FitSetup {
  const plugin::Law* law = nullptr;
  std::vector<double> values;  ///< every schema value (fixed ones final, free ones = initial)
  std::vector<FreeParameter> free;
  Objective objective = Objective::eq2;
  double damping_weight = 10.0;
  ModelKind model = ModelKind::analytic;
  lab::HarmonicTest bench;  ///< numerics of the bench model (preload/amplitude/frequency per point)
  /// Time–temperature shift of the analytic model (temperature/shift.hpp): each point's K* is
  /// b_T K*_law(a_T w; P / b_T) at its temperature; free shift parameters are FreeParameters with
  /// shift = true. Inactive by default.
  temperature::Shift shift{};
  int starts = 6;
  unsigned long long seed = 1;
  double confidence = 0.95;
  int max_iterations = 200;
};

struct PointModel {
  double k_eq = 0.0, c_eq = 0.0;  ///< per unit length
};

struct ParameterEstimate {
  std::string name, unit;
  double value = 0.0;
  bool free = false;
  bool at_bound = false;
  double std_error = 0.0;  ///< NaN when fixed, at a bound or not identifiable
  double ci_lower = 0.0, ci_upper = 0.0;
  double initial = 0.0, lower = 0.0, upper = 0.0;
};

struct PointResidual {
  PointModel model;
  double r_k = 0.0, r_c = 0.0;  ///< objective residuals
};

struct StartOutcome {
  std::vector<double> start, end;  ///< free values
  double cost = 0.0;               ///< sum of squared residuals
  int iterations = 0;
  bool usable = false;
  std::string termination;
};

struct FitOutcome {
  std::vector<double> values;  ///< every schema value at the optimum
  temperature::Shift shift{};  ///< the shift at the optimum (FitSetup::shift with its free values)
  std::vector<ParameterEstimate> parameters;  ///< the schema's, then the shift's (named wlf_C1, ...)
  std::vector<PointResidual> residuals;       ///< one per table point
  std::vector<StartOutcome> starts;
  double ssr = 0.0;  ///< sum of squared residuals (objective units)
  int n_residuals = 0, n_free = 0, dof = 0;
  bool identifiable = true;
  std::string identifiability_note;
  std::vector<std::vector<double>> correlation;  ///< free x free (NaN when not identifiable)
  // Goodness of fit (per unit length, over all points):
  double rms_k = 0.0, rms_c = 0.0;          ///< N/m^2, N s/m^2
  double rms_rel_k = 0.0, rms_rel_c = 0.0;  ///< relative
  double max_rel_k = 0.0, max_rel_c = 0.0;
  double r2_k = 0.0, r2_c = 0.0;  ///< coefficient of determination
};

/// The model's k_eq, c_eq at one point for parameter values `values`; throws
/// plugin::PluginError when the law rejects the values, std::runtime_error when the bench fails.
[[nodiscard]] PointModel model_point(const FitSetup& setup, std::span<const double> values,
                                     const lab::MeasuredPoint& point, double sample_length);

/// First-harmonic stiffness (N/m, per sample of `sample_length`) of `law` at a point's frequency,
/// preload and amplitude, as the analytic model above; throws std::runtime_error without K*.
[[nodiscard]] std::complex<double> first_harmonic_stiffness(const plugin::LawInstance& law,
                                                            const lab::MeasuredPoint& point,
                                                            double sample_length);
/// k_eq, c_eq per unit length from first_harmonic_stiffness.
[[nodiscard]] PointModel analytic_point(const plugin::LawInstance& law, const lab::MeasuredPoint& point,
                                        double sample_length);
/// The same at the point's temperature under a time–temperature shift: b_T K(a_T w; P/b_T, a)
/// (a force amplitude divided by b_T as well); throws std::invalid_argument when the point has
/// no temperature and the shift is active.
[[nodiscard]] std::complex<double> first_harmonic_stiffness(const plugin::LawInstance& law,
                                                            const lab::MeasuredPoint& point,
                                                            double sample_length,
                                                            const temperature::Shift& shift);
[[nodiscard]] PointModel analytic_point(const plugin::LawInstance& law, const lab::MeasuredPoint& point,
                                        double sample_length, const temperature::Shift& shift);

/// Fit; throws std::invalid_argument for an impossible setup (no free parameter, fewer residuals
/// than free parameters, a bench model without amplitudes) and std::runtime_error when no start
/// produced a usable fit.
[[nodiscard]] FitOutcome fit_law(const FitSetup& setup, const lab::MeasuredTable& table);

[[nodiscard]] const char* to_string(Objective o);
[[nodiscard]] const char* to_string(ModelKind m);

}  // namespace trackdyn::fit
