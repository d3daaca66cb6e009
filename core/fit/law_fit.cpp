#include "fit/law_fit.hpp"

#include <ceres/ceres.h>
#include <glog/logging.h>
#include <boost/math/distributions/students_t.hpp>
#include "io/interrupt.hpp"
#include "random/rng.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>

namespace trackdyn::fit {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMega = 1e6;

// Moves the free law values of `values` (full schema values) inside the law's relations
// (plugin::Law::move_inside; a no-op for a law without relations; the shift's parameters are not
// the law's and take no part). Values it cannot move are left, and the law refuses them.
void inside_relations(const FitSetup& setup, std::vector<double>& values) {
  if (setup.law->relations().empty()) return;
  std::vector<bool> adjustable(values.size(), false);
  for (const auto& fp : setup.free)
    if (!fp.shift) adjustable[fp.index] = true;
  (void)setup.law->move_inside(values, adjustable);
}

double sample_length_of(const lab::MeasuredTable& table) { return table.sample_length.value_or(1.0); }

// Everything the cost functor needs, shared by all starts.
struct Problem {
  const FitSetup& setup;
  const lab::MeasuredTable& table;
  double length;
  std::vector<double> scales;  // physical value = theta * scale

  // Full schema values from the scaled free values theta (clamped into the schema bounds and moved
  // inside the law's relations, so that neither a step nor a finite-difference probe leaves the
  // law's domain: the model is only evaluated on values the law accepts).
  std::vector<double> values_of(double const* const* theta) const {
    std::vector<double> v = setup.values;
    for (std::size_t i = 0; i < setup.free.size(); ++i) {
      const auto& fp = setup.free[i];
      if (!fp.shift) v[fp.index] = std::clamp(theta[i][0] * scale(i), fp.lower, fp.upper);
    }
    inside_relations(setup, v);
    return v;
  }
  // The temperature shift from theta (its free parameters follow FreeParameter::shift).
  temperature::Shift shift_of(double const* const* theta) const {
    temperature::Shift t = setup.shift;
    for (std::size_t i = 0; i < setup.free.size(); ++i) {
      const auto& fp = setup.free[i];
      if (fp.shift)
        t.set(static_cast<temperature::ShiftParameter>(fp.index),
              std::clamp(theta[i][0] * scale(i), fp.lower, fp.upper));
    }
    return t;
  }
  double scale(std::size_t i) const { return scales[i]; }
  // The last plugin error met during the search (the law refused values or failed): a search in
  // which no start succeeds reports it.
  mutable std::mutex failure_mutex;
  mutable std::string last_failure;
  void note_failure(const std::string& what) const {
    const std::lock_guard<std::mutex> lock(failure_mutex);
    last_failure = what;
  }
  // Residuals for full values; false when the law rejects them or the bench fails.
  bool residuals(std::span<const double> values, const temperature::Shift& shift, double* r,
                 std::vector<PointResidual>* out) const {
    std::shared_ptr<plugin::LawInstance> instance;
    try {
      if (setup.model == ModelKind::analytic) instance = setup.law->create(values);
    } catch (const plugin::PluginError& e) {
      note_failure(e.what());
      return false;
    }
    for (std::size_t k = 0; k < table.points.size(); ++k) {
      const auto& p = table.points[k];
      PointModel m;
      try {
        m = instance ? fit::analytic_point(*instance, p, length, shift)
                     : model_point(setup, values, p, length);
      } catch (const plugin::PluginError& e) {
        note_failure(e.what());
        return false;
      } catch (const std::exception&) {
        return false;
      }
      double rk, rc;
      const double wc = std::sqrt(setup.damping_weight);
      if (setup.objective == Objective::eq2) {
        rk = (m.k_eq - p.k_eq) / kMega;
        rc = wc * (m.c_eq - p.c_eq) / kMega;
      } else if (setup.objective == Objective::log) {
        rk = std::log(m.k_eq / p.k_eq);
        rc = wc * std::log(m.c_eq / p.c_eq);
      } else {
        rk = (m.k_eq - p.k_eq) / p.k_eq;
        rc = wc * (m.c_eq - p.c_eq) / p.c_eq;
      }
      if (!std::isfinite(rk) || !std::isfinite(rc)) return false;
      r[2 * k] = rk;
      r[2 * k + 1] = rc;
      if (out) (*out)[k] = {m, rk, rc};
    }
    return true;
  }
};

struct CostFunctor {
  const Problem* problem;
  bool operator()(double const* const* theta, double* r) const {
    const auto v = problem->values_of(theta);
    return problem->residuals(v, problem->shift_of(theta), r, nullptr);
  }
};

struct SolvedStart {
  std::vector<double> theta;  // scaled free values
  StartOutcome outcome;
};

// One bounded Ceres solve from `start` (physical free values).
SolvedStart solve_from(const Problem& prob, const std::vector<double>& start) {
  const auto& setup = prob.setup;
  const std::size_t nf = setup.free.size();
  SolvedStart s;
  s.outcome.start = start;
  s.theta.resize(nf);
  for (std::size_t i = 0; i < nf; ++i) s.theta[i] = start[i] / prob.scale(i);

  ceres::NumericDiffOptions nd;
  nd.relative_step_size = 1e-6;
  auto* cost = new ceres::DynamicNumericDiffCostFunction<CostFunctor, ceres::CENTRAL>(
      new CostFunctor{&prob}, ceres::TAKE_OWNERSHIP, nd);
  for (std::size_t i = 0; i < nf; ++i) cost->AddParameterBlock(1);
  cost->SetNumResiduals(static_cast<int>(2 * prob.table.points.size()));
  ceres::Problem problem;
  std::vector<double*> blocks;
  for (std::size_t i = 0; i < nf; ++i) blocks.push_back(&s.theta[i]);
  problem.AddResidualBlock(cost, nullptr, blocks);
  for (std::size_t i = 0; i < nf; ++i) {
    const auto& fp = setup.free[i];
    if (std::isfinite(fp.lower)) problem.SetParameterLowerBound(blocks[i], 0, fp.lower / prob.scale(i));
    if (std::isfinite(fp.upper)) problem.SetParameterUpperBound(blocks[i], 0, fp.upper / prob.scale(i));
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = setup.max_iterations;
  options.function_tolerance = 1e-15;
  options.gradient_tolerance = 1e-16;
  options.parameter_tolerance = 1e-12;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  s.outcome.usable = summary.IsSolutionUsable() && std::isfinite(summary.final_cost);
  s.outcome.cost = 2.0 * summary.final_cost;  // Ceres minimises half the sum of squares
  s.outcome.iterations = static_cast<int>(summary.iterations.size());
  s.outcome.termination = ceres::TerminationTypeToString(summary.termination_type);
  s.outcome.end.resize(nf);
  for (std::size_t i = 0; i < nf; ++i) s.outcome.end[i] = s.theta[i] * prob.scale(i);
  return s;
}

std::vector<std::vector<double>> start_points(const FitSetup& setup) {
  std::vector<std::vector<double>> starts;
  std::vector<double> first;
  for (const auto& fp : setup.free) first.push_back(std::clamp(fp.initial, fp.lower, fp.upper));
  starts.push_back(first);
  // A start that violates a relation is moved inside it (only its free values change).
  const auto inside = [&](std::vector<double>& start) {
    std::vector<double> v = setup.values;
    for (std::size_t i = 0; i < setup.free.size(); ++i)
      if (!setup.free[i].shift) v[setup.free[i].index] = start[i];
    inside_relations(setup, v);
    for (std::size_t i = 0; i < setup.free.size(); ++i)
      if (!setup.free[i].shift) start[i] = v[setup.free[i].index];
  };
  random::Rng rng = random::Rng::unmixed(setup.seed);
  for (int s = 1; s < setup.starts; ++s) {
    std::vector<double> p;
    for (const auto& fp : setup.free) {
      const double a = std::abs(fp.initial) > 0 ? std::abs(fp.initial) : 1.0;
      double lo = std::max(fp.lower, fp.initial > 0 ? fp.initial / 10.0 : fp.initial - 10.0 * a);
      double hi = std::min(fp.upper, fp.initial > 0 ? fp.initial * 10.0 : fp.initial + 10.0 * a);
      const double u = rng.unit_rounded();
      double v = lo > 0.0 ? lo * std::pow(hi / lo, u) : lo + u * (hi - lo);
      p.push_back(std::clamp(v, fp.lower, fp.upper));
    }
    starts.push_back(p);
  }
  for (auto& start : starts) inside(start);
  return starts;
}

}  // namespace

const char* to_string(Objective o) {
  switch (o) {
    case Objective::eq2:
      return "eq2";
    case Objective::relative:
      return "relative";
    case Objective::log:
      return "log";
  }
  return "?";
}

std::complex<double> first_harmonic_stiffness(const plugin::LawInstance& law, const lab::MeasuredPoint& point,
                                              double sample_length) {
  const double w = 2.0 * M_PI * point.frequency;
  const double P = point.preload.value_or(0.0);
  const bool amplitude_law = law.law().has_harmonic_stiffness() && point.amplitude && *point.amplitude > 0.0;
  if (!amplitude_law) {
    const auto K = law.complex_stiffness(w, P, sample_length);
    if (!K) throw std::runtime_error("law '" + law.law().name() + "' has no analytic complex stiffness");
    return *K;
  }
  const double amp = *point.amplitude;
  if (!point.force_amplitude) return *law.harmonic_stiffness(w, P, amp, sample_length);
  // Force control: the displacement amplitude a solves a |K(a)| = Fa. g(a) = a |K(a)| increases
  // with a for a passive law (the first-harmonic force grows with the amplitude), so a
  // bracketed secant/bisection on ln a converges; start from the small-amplitude K*.
  const auto K0 = law.complex_stiffness(w, P, sample_length);
  double a = K0 && std::abs(*K0) > 0.0 ? amp / std::abs(*K0) : amp * 1e-8;
  std::complex<double> K = *law.harmonic_stiffness(w, P, a, sample_length);
  for (int it = 0; it < 200; ++it) {  // fixed point a <- Fa/|K(a)|: a contraction when |K| varies slowly
    const double next = amp / std::abs(K);
    const bool done = std::abs(next - a) <= 1e-13 * a;
    a = next;
    K = *law.harmonic_stiffness(w, P, a, sample_length);
    if (done) return K;
  }
  // Not contracting: bisection on ln a for a|K(a)| = Fa.
  double lo = a * 1e-3, hi = a * 1e3;
  for (int it = 0; it < 200 && hi - lo > 1e-13 * hi; ++it) {
    const double mid = std::sqrt(lo * hi);
    (mid * std::abs(*law.harmonic_stiffness(w, P, mid, sample_length)) < amp ? lo : hi) = mid;
  }
  return *law.harmonic_stiffness(w, P, std::sqrt(lo * hi), sample_length);
}

PointModel analytic_point(const plugin::LawInstance& law, const lab::MeasuredPoint& point,
                          double sample_length) {
  const double w = 2.0 * M_PI * point.frequency;
  const auto K = first_harmonic_stiffness(law, point, sample_length);
  return {K.real() / sample_length, K.imag() / (w * sample_length)};
}

std::complex<double> first_harmonic_stiffness(const plugin::LawInstance& law, const lab::MeasuredPoint& point,
                                              double sample_length, const temperature::Shift& shift) {
  if (!shift.active()) return first_harmonic_stiffness(law, point, sample_length);
  if (!point.temperature)
    throw std::invalid_argument("a temperature shift needs every point's temperature (row " +
                                std::to_string(point.row) + " has none)");
  // K*(w; T) = b_T K*_ref(a_T w; P / b_T): the law at the reduced frequency, its force scaled by
  // b_T (so the law's own preload measure is the force divided by b_T), the displacement
  // amplitude unchanged (a force amplitude is divided by b_T like the preload).
  const double aT = shift.a(*point.temperature), bT = shift.b(*point.temperature);
  lab::MeasuredPoint reduced = point;
  reduced.frequency = point.frequency * aT;
  if (point.preload) reduced.preload = *point.preload / bT;
  if (point.amplitude && point.force_amplitude) reduced.amplitude = *point.amplitude / bT;
  return bT * first_harmonic_stiffness(law, reduced, sample_length);
}

PointModel analytic_point(const plugin::LawInstance& law, const lab::MeasuredPoint& point,
                          double sample_length, const temperature::Shift& shift) {
  const double w = 2.0 * M_PI * point.frequency;
  const auto K = first_harmonic_stiffness(law, point, sample_length, shift);
  return {K.real() / sample_length, K.imag() / (w * sample_length)};
}
const char* to_string(ModelKind m) { return m == ModelKind::analytic ? "analytic" : "bench"; }

PointModel model_point(const FitSetup& setup, std::span<const double> values, const lab::MeasuredPoint& point,
                       double sample_length) {
  const auto law = setup.law->create(values);
  if (setup.model == ModelKind::analytic) return analytic_point(*law, point, sample_length);
  lab::HarmonicTest t = setup.bench;
  t.sample_length = sample_length;
  t.frequency = point.frequency;
  t.preload = point.preload.value_or(0.0);
  if (!point.amplitude) throw std::invalid_argument("the bench model needs each point's amplitude");
  t.amplitude = *point.amplitude;
  t.control = point.force_amplitude ? lab::Control::force : lab::Control::displacement;
  const auto r = lab::run_harmonic_test(*law, t);
  return {r.k_eq / sample_length, r.c_eq / sample_length};
}

FitOutcome fit_law(const FitSetup& setup, const lab::MeasuredTable& table) {
  // Ceres reports through glog; trackdyn reports every outcome itself (a singular covariance is
  // part of the result), so glog is kept quiet.
  static std::once_flag quiet_glog;
  std::call_once(quiet_glog, [] {
    FLAGS_minloglevel = 3;  // FATAL only
    if (!google::IsGoogleLoggingInitialized()) google::InitGoogleLogging("trackdyn");
  });
  if (!setup.law) throw std::invalid_argument("fit: no law");
  const std::size_t nf = setup.free.size();
  if (nf == 0) throw std::invalid_argument("fit: no free parameter (every parameter is fixed)");
  const std::size_t nr = 2 * table.points.size();
  if (nr <= nf)
    throw std::invalid_argument("fit: " + std::to_string(table.points.size()) + " points give " +
                                std::to_string(nr) + " residuals, not more than the " + std::to_string(nf) +
                                " free parameters");
  if (setup.model == ModelKind::bench)
    for (const auto& p : table.points)
      if (!p.amplitude)
        throw std::invalid_argument("fit: the bench model needs an amplitude for every point (row " +
                                    std::to_string(p.row) + " has none)");
  if (setup.model == ModelKind::analytic && !setup.law->has_complex_stiffness())
    throw std::invalid_argument("fit: law '" + setup.law->name() +
                                "' has no analytic complex stiffness; use model = \"bench\"");
  std::vector<double> scales;
  for (const auto& fp : setup.free)
    scales.push_back(fp.scale > 0.0 ? fp.scale : std::abs(fp.initial) > 0.0 ? std::abs(fp.initial) : 1.0);
  const Problem prob{setup, table, sample_length_of(table), scales, {}, {}};

  FitOutcome out;
  SolvedStart best;
  bool have = false;
  for (const auto& start : start_points(setup)) {
    io::throw_if_interrupted();  // SIGINT/SIGTERM stop between starts
    SolvedStart s = solve_from(prob, start);
    out.starts.push_back(s.outcome);
    if (s.outcome.usable && (!have || s.outcome.cost < best.outcome.cost)) {
      best = std::move(s);
      have = true;
    }
  }
  if (!have && !prob.last_failure.empty())
    throw plugin::PluginError("fit: no start converged to a usable solution; the law's last error: " +
                              prob.last_failure);
  if (!have) throw std::runtime_error("fit: no start converged to a usable solution (see the starts)");

  // Final values and residuals.
  std::vector<const double*> ptrs;
  for (auto& th : best.theta) ptrs.push_back(&th);
  out.values = prob.values_of(ptrs.data());
  out.shift = prob.shift_of(ptrs.data());
  std::vector<double> r(nr);
  out.residuals.resize(table.points.size());
  if (!prob.residuals(out.values, out.shift, r.data(), &out.residuals))
    throw std::runtime_error("fit: the model failed at the optimum");
  out.ssr = 0.0;
  for (double x : r) out.ssr += x * x;
  out.n_residuals = static_cast<int>(nr);
  out.n_free = static_cast<int>(nf);
  out.dof = out.n_residuals - out.n_free;

  // Covariance in variables scaled by the optimum (columns dr/dln p: the singularity test is then
  // independent of units), a fresh problem at the optimum, bound-active blocks constant.
  const auto free_value = [&](std::size_t i) {
    const auto& fp = setup.free[i];
    return fp.shift ? out.shift.get(static_cast<temperature::ShiftParameter>(fp.index))
                    : out.values[fp.index];
  };
  std::vector<double> cov_scales = scales;
  for (std::size_t i = 0; i < nf; ++i)
    if (const double v = std::abs(free_value(i)); v > 0.0) cov_scales[i] = v;
  const Problem cprob{setup, table, prob.length, cov_scales, {}, {}};
  std::vector<double> theta(nf);
  for (std::size_t i = 0; i < nf; ++i) theta[i] = free_value(i) / cov_scales[i];
  std::vector<bool> at_bound(nf, false);
  for (std::size_t i = 0; i < nf; ++i) {
    const auto& fp = setup.free[i];
    const double v = free_value(i);
    const double tol = 1e-9 * std::max(std::abs(v), scales[i]);
    at_bound[i] =
        (std::isfinite(fp.lower) && v - fp.lower <= tol) || (std::isfinite(fp.upper) && fp.upper - v <= tol);
  }
  ceres::NumericDiffOptions nd;
  nd.relative_step_size = 1e-6;
  auto* cost = new ceres::DynamicNumericDiffCostFunction<CostFunctor, ceres::CENTRAL>(
      new CostFunctor{&cprob}, ceres::TAKE_OWNERSHIP, nd);
  for (std::size_t i = 0; i < nf; ++i) cost->AddParameterBlock(1);
  cost->SetNumResiduals(static_cast<int>(nr));
  ceres::Problem cp;
  std::vector<double*> blocks;
  for (auto& th : theta) blocks.push_back(&th);
  cp.AddResidualBlock(cost, nullptr, blocks);
  for (std::size_t i = 0; i < nf; ++i)
    if (at_bound[i]) cp.SetParameterBlockConstant(blocks[i]);
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance covariance(co);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (std::size_t i = 0; i < nf; ++i)
    for (std::size_t j = 0; j < nf; ++j) pairs.emplace_back(blocks[i], blocks[j]);
  std::vector<std::vector<double>> cov(nf, std::vector<double>(nf, kNaN));
  const double s2 = out.dof > 0 ? out.ssr / out.dof : kNaN;
  if (covariance.Compute(pairs, &cp)) {
    for (std::size_t i = 0; i < nf; ++i)
      for (std::size_t j = 0; j < nf; ++j) {
        double c = 0.0;
        covariance.GetCovarianceBlock(blocks[i], blocks[j], &c);
        cov[i][j] = c * s2 * cov_scales[i] * cov_scales[j];
      }
  } else {
    out.identifiable = false;
    out.identifiability_note =
        "J^T J is singular at the optimum (condition beyond 1e14): some combination of the free parameters "
        "is not determined by these data; fix one of them or add data that separates them";
  }
  out.correlation.assign(nf, std::vector<double>(nf, kNaN));
  for (std::size_t i = 0; i < nf; ++i)
    for (std::size_t j = 0; j < nf; ++j)
      if (!at_bound[i] && !at_bound[j] && out.identifiable)
        out.correlation[i][j] = cov[i][j] / std::sqrt(cov[i][i] * cov[j][j]);

  const double alpha = 1.0 - setup.confidence;
  const double tq =
      out.dof > 0
          ? boost::math::quantile(boost::math::complement(boost::math::students_t(out.dof), alpha / 2.0))
          : kNaN;
  const auto schema = setup.law->schema();
  const auto shift_parameters = out.shift.parameters();
  for (std::size_t k = 0; k < schema.size() + shift_parameters.size(); ++k) {
    const bool is_shift = k >= schema.size();
    const std::size_t index = is_shift ? static_cast<std::size_t>(shift_parameters[k - schema.size()])
                                       : k;  // schema or ShiftParameter
    ParameterEstimate e;
    e.name = is_shift ? out.shift.name(shift_parameters[k - schema.size()]) : std::string(schema[k].name);
    e.unit = is_shift ? temperature::Shift::unit(shift_parameters[k - schema.size()], out.shift.horizontal)
                      : std::string(schema[k].unit);
    e.value = is_shift ? out.shift.get(shift_parameters[k - schema.size()]) : out.values[k];
    e.std_error = e.ci_lower = e.ci_upper = kNaN;
    e.initial = e.lower = e.upper = kNaN;
    for (std::size_t i = 0; i < nf; ++i) {
      if (setup.free[i].index != index || setup.free[i].shift != is_shift) continue;
      e.free = true;
      e.at_bound = at_bound[i];
      e.initial = setup.free[i].initial;
      e.lower = setup.free[i].lower;
      e.upper = setup.free[i].upper;
      if (!at_bound[i] && out.identifiable && cov[i][i] >= 0.0) {
        e.std_error = std::sqrt(cov[i][i]);
        e.ci_lower = e.value - tq * e.std_error;
        e.ci_upper = e.value + tq * e.std_error;
      }
    }
    out.parameters.push_back(e);
  }

  // Goodness of fit.
  const auto n = static_cast<double>(table.points.size());
  double mk = 0, mc = 0;
  for (const auto& p : table.points) mk += p.k_eq / n, mc += p.c_eq / n;
  double sk = 0, sc = 0, tk = 0, tc = 0, rk = 0, rc = 0;
  for (std::size_t k = 0; k < table.points.size(); ++k) {
    const auto& p = table.points[k];
    const auto& m = out.residuals[k].model;
    sk += (m.k_eq - p.k_eq) * (m.k_eq - p.k_eq);
    sc += (m.c_eq - p.c_eq) * (m.c_eq - p.c_eq);
    tk += (p.k_eq - mk) * (p.k_eq - mk);
    tc += (p.c_eq - mc) * (p.c_eq - mc);
    const double ek = (m.k_eq - p.k_eq) / p.k_eq, ec = (m.c_eq - p.c_eq) / p.c_eq;
    rk += ek * ek;
    rc += ec * ec;
    out.max_rel_k = std::max(out.max_rel_k, std::abs(ek));
    out.max_rel_c = std::max(out.max_rel_c, std::abs(ec));
  }
  out.rms_k = std::sqrt(sk / n);
  out.rms_c = std::sqrt(sc / n);
  out.rms_rel_k = std::sqrt(rk / n);
  out.rms_rel_c = std::sqrt(rc / n);
  out.r2_k = tk > 0 ? 1.0 - sk / tk : kNaN;
  out.r2_c = tc > 0 ? 1.0 - sc / tc : kNaN;
  return out;
}

}  // namespace trackdyn::fit
