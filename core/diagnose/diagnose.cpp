#include "diagnose/diagnose.hpp"

#include "diagnose/temperature_analysis.hpp"
#include "io/interrupt.hpp"
#include "io/text.hpp"

#include <Eigen/Dense>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/non_central_f.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>

namespace trackdyn::diagnose {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string fmt(double v, int digits = 4) {
  std::ostringstream o;
  o.precision(digits);
  o << v;
  return o.str();
}

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::optional<double> variable_value(const lab::MeasuredPoint& p, Variable v) {
  switch (v) {
    case Variable::frequency:
      return p.frequency;
    case Variable::preload:
      return p.preload;
    case Variable::amplitude:
      return p.amplitude;
    case Variable::temperature:
      return p.temperature;
  }
  return std::nullopt;
}

// Positive variables are judged on a log scale (ratios), temperature on a linear one (K).
bool log_scale(Variable v) { return v != Variable::temperature; }

const std::array<Variable, 4> kVariables{Variable::frequency, Variable::preload, Variable::amplitude,
                                         Variable::temperature};

// ---- least squares with categorical level effects -------------------------------------------

constexpr int kTrendLevels = 7;  // a variable with this many levels or more enters as a cubic trend

struct AdditiveFit {
  double ssr = 0.0;
  int rank = 0;
  Eigen::VectorXd fitted;
};

// y ~ intercept + level effects of the `use` variables (treatment coding) + with `pairs`, the
// two-way interactions of every pair of used variables (level x level cells).
AdditiveFit additive_fit(const std::vector<VariableLevels>& vars, const std::vector<bool>& use,
                         const std::vector<double>& y, bool pairs, std::size_t no_pairs_with = SIZE_MAX) {
  const auto n = static_cast<Eigen::Index>(y.size());
  std::vector<Eigen::VectorXd> columns;
  columns.push_back(Eigen::VectorXd::Ones(n));
  const auto indicator = [&](std::size_t v, int l) {
    Eigen::VectorXd c = Eigen::VectorXd::Zero(n);
    for (Eigen::Index i = 0; i < n; ++i)
      if (vars[v].level[static_cast<std::size_t>(i)] == l) c(i) = 1.0;
    return c;
  };
  // A sweep of many levels (kTrendLevels or more) enters as a cubic trend in its (log) level
  // value: a smooth effect then costs 3 degrees of freedom instead of L - 1, which is what gives
  // a one-factor sweep without replicates its power. Fewer levels enter as level effects.
  const auto main_columns = [&](std::size_t v) {
    std::vector<Eigen::VectorXd> cols;
    const auto L = static_cast<int>(vars[v].values.size());
    if (L < kTrendLevels) {
      for (int l = 1; l < L; ++l) cols.push_back(indicator(v, l));
      return cols;
    }
    const bool logs = log_scale(vars[v].variable);
    const auto at = [&](int l) {
      const double x = vars[v].values[static_cast<std::size_t>(l)];
      return logs && x > 0.0 ? std::log(x) : x;
    };
    const double lo = at(0), hi = at(L - 1), mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    Eigen::VectorXd z(n);
    for (Eigen::Index i = 0; i < n; ++i)
      z(i) = half > 0.0 ? (at(vars[v].level[static_cast<std::size_t>(i)]) - mid) / half : 0.0;
    cols.push_back(z);
    cols.push_back(z.cwiseProduct(z));
    cols.push_back(z.cwiseProduct(z).cwiseProduct(z));
    return cols;
  };
  std::vector<std::vector<Eigen::VectorXd>> mains(vars.size());
  for (std::size_t v = 0; v < vars.size(); ++v)
    if (use[v]) mains[v] = main_columns(v);
  for (const auto& m : mains)
    for (const auto& c : m) columns.push_back(c);
  if (pairs)
    for (std::size_t v = 0; v < vars.size(); ++v)
      for (std::size_t w = v + 1; w < vars.size(); ++w) {
        if (!use[v] || !use[w] || v == no_pairs_with || w == no_pairs_with) continue;
        for (const auto& a : mains[v])
          for (const auto& b : mains[w]) columns.push_back(a.cwiseProduct(b));
      }
  Eigen::MatrixXd X(n, static_cast<Eigen::Index>(columns.size()));
  for (std::size_t c = 0; c < columns.size(); ++c) X.col(static_cast<Eigen::Index>(c)) = columns[c];
  const Eigen::Map<const Eigen::VectorXd> Y(y.data(), n);
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(X);
  qr.setThreshold(1e-10);
  AdditiveFit out;
  out.fitted = X * qr.solve(Y);
  out.ssr = (Y - out.fitted).squaredNorm();
  out.rank = static_cast<int>(qr.rank());
  return out;
}

// Two-way interactions join the residual model when they leave at least 10 and a quarter of the
// points as residual degrees of freedom (a grid with room for them); otherwise main effects only.
bool use_pairs(const std::vector<VariableLevels>& vars, std::size_t n) {
  if (vars.size() < 2) return false;
  const std::vector<double> zero(n, 0.0);
  const AdditiveFit f = additive_fit(vars, std::vector<bool>(vars.size(), true), zero, true);
  const int dof = static_cast<int>(n) - f.rank;
  return dof >= std::max(10, static_cast<int>(n) / 4);
}

// Condition key of every point: its level in every variable.
std::vector<std::vector<int>> condition_groups(const std::vector<VariableLevels>& vars, std::size_t n) {
  std::map<std::vector<int>, std::vector<int>> groups;
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<int> key;
    for (const auto& v : vars) key.push_back(v.level[i]);
    groups[key].push_back(static_cast<int>(i));
  }
  std::vector<std::vector<int>> out;
  for (auto& [key, members] : groups) out.push_back(std::move(members));
  return out;
}

// Pooled within-condition variance of y and its degrees of freedom (0 without replicates).
std::pair<double, int> pure_error(const std::vector<std::vector<int>>& groups, const std::vector<double>& y) {
  double ss = 0.0;
  int dof = 0;
  for (const auto& g : groups) {
    if (g.size() < 2) continue;
    double m = 0.0;
    for (int i : g) m += y[static_cast<std::size_t>(i)] / static_cast<double>(g.size());
    for (int i : g) ss += (y[static_cast<std::size_t>(i)] - m) * (y[static_cast<std::size_t>(i)] - m);
    dof += static_cast<int>(g.size()) - 1;
  }
  return {dof > 0 ? ss / dof : kNaN, dof};
}

// Normalised second differences of y along every sweep of variable v: points sharing the levels
// of every other variable, ordered by v's measured value (one point per level: replicates are
// averaged first). e = (y_i - interpolation of the neighbours) / sqrt(1 + w1^2 + w2^2).
std::vector<double> sweep_differences(const std::vector<VariableLevels>& vars, std::size_t v,
                                      const std::vector<double>& y, const lab::MeasuredTable& table) {
  std::map<std::vector<int>, std::map<int, std::pair<double, std::vector<double>>>>
      series;  // key -> level -> (x, ys)
  for (std::size_t i = 0; i < y.size(); ++i) {
    std::vector<int> key;
    for (std::size_t w = 0; w < vars.size(); ++w)
      if (w != v) key.push_back(vars[w].level[i]);
    auto& cell = series[key][vars[v].level[i]];
    const double x = *variable_value(table.points[i], vars[v].variable);
    cell.first = log_scale(vars[v].variable)
                     ? std::log(vars[v].values[static_cast<std::size_t>(vars[v].level[i])])
                     : vars[v].values[static_cast<std::size_t>(vars[v].level[i])];
    (void)x;
    cell.second.push_back(y[i]);
  }
  std::vector<double> e;
  for (const auto& [key, levels] : series) {
    std::vector<std::pair<double, double>> xy;  // (x, mean y), ascending by level
    std::vector<std::size_t> counts;
    for (const auto& [l, cell] : levels) {
      double m = 0.0;
      for (double q : cell.second) m += q / static_cast<double>(cell.second.size());
      xy.emplace_back(cell.first, m);
      counts.push_back(cell.second.size());
    }
    for (std::size_t k = 1; k + 1 < xy.size(); ++k) {
      const double x0 = xy[k - 1].first, x1 = xy[k].first, x2 = xy[k + 1].first;
      if (!(x2 > x0)) continue;
      const double w0 = (x2 - x1) / (x2 - x0), w2 = (x1 - x0) / (x2 - x0);
      const double d = xy[k].second - (w0 * xy[k - 1].second + w2 * xy[k + 1].second);
      // Variance of d for independent noise of variance s^2/n per mean.
      const double var = 1.0 / static_cast<double>(counts[k]) + w0 * w0 / static_cast<double>(counts[k - 1]) +
                         w2 * w2 / static_cast<double>(counts[k + 1]);
      e.push_back(d / std::sqrt(var));
    }
  }
  return e;
}

double robust_sigma(std::vector<double> e) {
  for (double& x : e) x = std::abs(x);
  return 1.4826 * median(std::move(e));
}

// Root mean square of the normalized differences (the Gasser-Sargent-Engel estimator), after
// setting aside those beyond 4 robust standard deviations (an outlying point, or a step in the
// residual). The mean square is about 2.7 times as efficient as the median absolute value, which
// matters on a single sweep of 10 to 20 points.
double difference_sigma(const std::vector<double>& e, std::size_t& used) {
  const double guard = 4.0 * robust_sigma(e);
  double s = 0.0;
  used = 0;
  for (double x : e)
    if (!(guard > 0.0) || std::abs(x) <= guard) {
      s += x * x;
      ++used;
    }
  return used > 0 ? std::sqrt(s / static_cast<double>(used)) : 0.0;
}

// ---- law values by name ----------------------------------------------------------------------

constexpr const char* kShiftPrefix = "T:";

bool is_shift_name(const std::string& name) { return name.rfind(kShiftPrefix, 0) == 0; }

std::optional<temperature::ShiftParameter> shift_parameter(const temperature::Shift& shift,
                                                           const std::string& name) {
  for (auto p : shift.parameters())
    if (name == kShiftPrefix + shift.name(p)) return p;
  return std::nullopt;
}

std::size_t schema_index(const plugin::Law& law, const std::string& name) {
  const auto schema = law.schema();
  for (std::size_t i = 0; i < schema.size(); ++i)
    if (name == schema[i].name) return i;
  throw std::invalid_argument("law '" + law.name() + "' has no parameter '" + name + "'");
}

double parse_value(const td_param_spec& spec, const std::string& text) {
  if (spec.kind == TD_PARAM_CHOICE) {
    const auto words = io::split(spec.choices ? spec.choices : "", '|');
    const auto it = std::find(words.begin(), words.end(), text);
    if (it == words.end())
      throw std::invalid_argument("parameter '" + std::string(spec.name) + "': '" + text +
                                  "' is not one of " + (spec.choices ? spec.choices : ""));
    return static_cast<double>(it - words.begin());
  }
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0')
    throw std::invalid_argument("parameter '" + std::string(spec.name) + "': '" + text + "' is not a number");
  return v;
}

std::vector<double> spec_values(const plugin::Law& law, const ModelSpec& spec,
                                const std::vector<std::pair<std::string, double>>& free_values) {
  const auto schema = law.schema();
  std::vector<double> values(schema.size(), 0.0);
  for (std::size_t i = 0; i < schema.size(); ++i) values[i] = schema[i].default_value;
  for (const auto& [name, text] : spec.fixed) {
    const std::size_t i = schema_index(law, name);
    values[i] = parse_value(schema[i], text);
  }
  for (const auto& [name, v] : free_values)
    if (!is_shift_name(name)) values[schema_index(law, name)] = v;
  return values;
}

temperature::Shift spec_shift(const ModelSpec& spec,
                              const std::vector<std::pair<std::string, double>>& values) {
  temperature::Shift s = spec.shift;
  for (const auto& [name, v] : values)
    if (const auto p = shift_parameter(s, name)) s.set(*p, v);
  return s;
}

}  // namespace

const char* to_string(Variable v) {
  switch (v) {
    case Variable::frequency:
      return "frequency";
    case Variable::preload:
      return "preload";
    case Variable::amplitude:
      return "amplitude";
    case Variable::temperature:
      return "temperature";
  }
  return "?";
}

const char* to_string(Cause c) {
  switch (c) {
    case Cause::frequency_dependence:
      return "frequency_dependence";
    case Cause::amplitude_dependence:
      return "amplitude_dependence";
    case Cause::preload_dependence:
      return "preload_dependence";
    case Cause::temperature_dependence:
      return "temperature_dependence";
  }
  return "?";
}

Variable variable_of(Cause c) {
  switch (c) {
    case Cause::frequency_dependence:
      return Variable::frequency;
    case Cause::amplitude_dependence:
      return Variable::amplitude;
    case Cause::preload_dependence:
      return Variable::preload;
    case Cause::temperature_dependence:
      return Variable::temperature;
  }
  return Variable::frequency;
}

Cause cause_of(Variable v) {
  switch (v) {
    case Variable::frequency:
      return Cause::frequency_dependence;
    case Variable::amplitude:
      return Cause::amplitude_dependence;
    case Variable::preload:
      return Cause::preload_dependence;
    case Variable::temperature:
      return Cause::temperature_dependence;
  }
  return Cause::frequency_dependence;
}

std::optional<Cause> cause_from_string(const std::string& effect) {
  for (Cause c : {Cause::frequency_dependence, Cause::amplitude_dependence, Cause::preload_dependence,
                  Cause::temperature_dependence})
    if (effect == to_string(c)) return c;
  return std::nullopt;
}

std::vector<VariableLevels> variables_of(const lab::MeasuredTable& table, const GroupingTolerance& tol) {
  std::vector<VariableLevels> out;
  for (Variable v : kVariables) {
    std::vector<double> vals;
    bool all = true;
    for (const auto& p : table.points) {
      const auto x = variable_value(p, v);
      if (!x) {
        all = false;
        break;
      }
      vals.push_back(*x);
    }
    if (!all || vals.empty()) continue;
    const bool relative = v != Variable::temperature;
    const double t = v == Variable::frequency   ? tol.frequency
                     : v == Variable::preload   ? tol.preload
                     : v == Variable::amplitude ? tol.amplitude
                                                : tol.temperature;
    std::vector<std::size_t> order(vals.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return vals[a] < vals[b]; });
    VariableLevels L;
    L.variable = v;
    L.tolerance = t;
    L.level.assign(vals.size(), 0);
    // A gap wider than the tolerance between neighbouring sorted values starts a new level (the
    // measured values of one nominal level scatter about it, closer to each other than to the
    // next level). A cluster that so spans more than kChainSpan tolerances is a continuous
    // scatter, not one level: it is cut again wherever a value leaves the tolerance of the
    // cluster's first member.
    const auto close = [&](double a, double b) {
      return relative ? std::abs(a - b) <= t * std::max(std::abs(a), std::abs(b)) : std::abs(a - b) <= t;
    };
    constexpr double kChainSpan = 3.0;
    std::vector<std::vector<std::size_t>> clusters;  // indices into order
    for (std::size_t k = 0; k < order.size(); ++k) {
      if (clusters.empty() || !close(vals[order[k]], vals[order[k - 1]])) clusters.emplace_back();
      clusters.back().push_back(k);
    }
    std::vector<std::vector<double>> members;
    for (const auto& cl : clusters) {
      const double lo = vals[order[cl.front()]], hi = vals[order[cl.back()]];
      const double span = relative ? (hi - lo) / std::max(std::abs(hi), std::abs(lo)) : hi - lo;
      const bool chain = span > kChainSpan * t;
      double first = 0.0;
      for (std::size_t j = 0; j < cl.size(); ++j) {
        const double x = vals[order[cl[j]]];
        if (j == 0 || (chain && !close(x, first))) {
          members.emplace_back();
          first = x;
        }
        members.back().push_back(x);
        L.level[order[cl[j]]] = static_cast<int>(members.size()) - 1;
      }
    }
    if (members.size() < 2) continue;
    for (const auto& m : members) {
      bool positive = relative;
      for (double x : m) positive = positive && x > 0.0;
      double c = 0.0;
      for (double x : m) c += (positive ? std::log(x) : x) / static_cast<double>(m.size());
      L.values.push_back(positive ? std::exp(c) : c);
    }
    for (std::size_t i = 0; i < vals.size(); ++i) {
      const double c = L.values[static_cast<std::size_t>(L.level[i])];
      const double d =
          relative ? (c != 0.0 ? std::abs(vals[i] / c - 1.0) : std::abs(vals[i])) : std::abs(vals[i] - c);
      L.spread = std::max(L.spread, d);
    }
    out.push_back(std::move(L));
  }
  return out;
}

// One noise for k_eq and c_eq where the data do not tell their levels apart (diagnose.hpp, "Noise").
void pool_if_consistent(NoiseEstimate& e) {
  if (e.dof < 1 || !(e.sigma_k > 0.0) || !(e.sigma_c > 0.0)) return;
  const double ratio = std::pow(e.sigma_k / e.sigma_c, 2);
  const boost::math::fisher_f_distribution<double> dist(e.dof, e.dof);
  const double p = std::min(1.0, 2.0 * std::min(boost::math::cdf(dist, ratio),
                                                boost::math::cdf(boost::math::complement(dist, ratio))));
  if (p < 0.05) {
    e.detail += "; k_eq and c_eq kept apart (their variance ratio " + fmt(ratio, 3) +
                ", F-test p = " + fmt(p, 3) + ")";
    return;
  }
  const double sk = e.sigma_k, sc = e.sigma_c;
  e.sigma_k = e.sigma_c = std::sqrt(0.5 * (sk * sk + sc * sc));
  e.dof *= 2;
  e.detail += "; pooled over k_eq and c_eq (separately " + fmt(100 * sk, 3) + " % and " + fmt(100 * sc, 3) +
              " %, not told apart: variance-ratio F-test p = " + fmt(p, 3) + "), " + std::to_string(e.dof) +
              " degrees of freedom";
}

NoiseEstimate estimate_noise(const std::vector<VariableLevels>& vars, const std::vector<double>& rk,
                             const std::vector<double>& rc, const lab::MeasuredTable& table,
                             const NoiseOptions& options) {
  NoiseEstimate e;
  const auto stated = [&]() -> NoiseEstimate {
    NoiseEstimate s;
    s.sigma_k = *options.stated_k;
    s.sigma_c = options.stated_c.value_or(*options.stated_k);
    s.dof = 1000;  // a stated precision is taken as known
    s.method = "stated";
    s.detail = "the instrument's stated precision (k_eq " + fmt(100 * s.sigma_k, 3) + " %, c_eq " +
               fmt(100 * s.sigma_c, 3) + " %)";
    return s;
  };
  if (options.force_stated && options.stated_k) return stated();
  const auto groups = condition_groups(vars, table.points.size());
  for (const auto& g : groups)
    if (g.size() >= 2) ++e.replicate_groups;
  // Pure error of ln(measured) equals that of the log residuals (the model is the same within a
  // condition, up to the small differences of measured conditions within a level).
  const auto [pk, dk] = pure_error(groups, rk);
  const auto [pc, dc] = pure_error(groups, rc);
  if (dk >= 5) {
    e.sigma_k = std::sqrt(pk);
    e.sigma_c = std::sqrt(pc);
    e.dof = dk;
    e.method = "replicates";
    e.detail = std::to_string(e.replicate_groups) + " groups of replicates (pure error, " +
               std::to_string(dk) + " degrees of freedom)";
    pool_if_consistent(e);
    return e;
  }
  // Smoothness along the sweeps of each variable with three levels or more.
  double best = HUGE_VAL;
  for (std::size_t v = 0; v < vars.size(); ++v) {
    if (vars[v].values.size() < 3) continue;
    const auto ek = sweep_differences(vars, v, rk, table), ec = sweep_differences(vars, v, rc, table);
    if (ek.size() < 8) continue;
    std::size_t used_k = 0, used_c = 0;
    const double sk = difference_sigma(ek, used_k), sc = difference_sigma(ec, used_c);
    const double score = std::hypot(sk, sc);
    if (score < best) {
      best = score;
      e.sigma_k = sk;
      e.sigma_c = sc;
      // Neighbouring second differences share points (correlations -2/3 and 1/6), so m of them
      // carry about m / 1.94 degrees of freedom.
      e.dof = std::max(1, static_cast<int>(static_cast<double>(std::min(used_k, used_c)) / 1.94));
      e.method = "smoothness";
      e.detail = "smoothness along the " + std::string(to_string(vars[v].variable)) + " sweeps (" +
                 std::to_string(ek.size()) +
                 " second differences of the baseline's log residuals between neighbouring points, "
                 "root mean square; about " +
                 std::to_string(e.dof) + " degrees of freedom)";
    }
  }
  if (e.method == "smoothness") {
    pool_if_consistent(e);
    return e;
  }
  if (options.stated_k) return stated();
  if (dk >= 1) {
    e.sigma_k = std::sqrt(pk);
    e.sigma_c = std::sqrt(pc);
    e.dof = dk;
    e.method = "replicates";
    e.detail = std::to_string(e.replicate_groups) + " groups of replicates (pure error, only " +
               std::to_string(dk) + " degrees of freedom)";
    pool_if_consistent(e);
    return e;
  }
  e.method = "none";
  e.detail = "no replicates, no sweep of 3 or more points with 8 differences, no stated precision";
  return e;
}

std::vector<ResidualTest> residual_tests(const std::vector<VariableLevels>& vars,
                                         const std::vector<double>& rk, const std::vector<double>& rc,
                                         const lab::MeasuredTable& table, const NoiseEstimate& noise) {
  std::vector<ResidualTest> out;
  (void)table;
  std::vector<double> rl(rk.size());  // ln(c/k) residual: damping and stiffness moving apart
  for (std::size_t i = 0; i < rk.size(); ++i) rl[i] = rc[i] - rk[i];
  const bool pairs = use_pairs(vars, rk.size());
  for (char q : {'k', 'c', 'l'}) {
    const auto& y = q == 'k' ? rk : q == 'c' ? rc : rl;
    const double s2 = q == 'k'   ? noise.sigma_k * noise.sigma_k
                      : q == 'c' ? noise.sigma_c * noise.sigma_c
                                 : noise.sigma_k * noise.sigma_k + noise.sigma_c * noise.sigma_c;
    const bool have_noise = noise.dof > 0 && s2 > 0.0 && std::isfinite(s2);
    const std::vector<bool> all(vars.size(), true);
    const AdditiveFit full = additive_fit(vars, all, y, pairs);
    for (std::size_t v = 0; v < vars.size(); ++v) {
      ResidualTest t;
      t.variable = vars[v].variable;
      t.quantity = q;
      t.dof_error = noise.dof;
      std::vector<bool> without = all;
      without[v] = false;
      AdditiveFit with_v = full, reduced = additive_fit(vars, without, y, pairs);
      t.dof_effect = with_v.rank - reduced.rank;
      if (t.dof_effect <= 0) {  // confounded with the others: V alone
        std::vector<bool> only(vars.size(), false);
        only[v] = true;
        with_v = additive_fit(vars, only, y, false);
        reduced = additive_fit(vars, std::vector<bool>(vars.size(), false), y, false);
        t.dof_effect = with_v.rank - reduced.rank;
        t.marginal = true;
      }
      const Eigen::VectorXd effect = with_v.fitted - reduced.fitted;
      t.effect_rms = std::sqrt((effect.array() - effect.mean()).square().mean());
      t.testable = have_noise && t.dof_effect > 0;
      if (!t.testable) {
        t.p = kNaN;
        out.push_back(t);
        continue;
      }
      const auto f_test = [&](double ssr_without, double ssr_with, int dof_effect, double& F, double& p) {
        F = std::max(0.0, (ssr_without - ssr_with) / dof_effect) / s2;
        const boost::math::fisher_f_distribution<double> dist(dof_effect, noise.dof);
        p = boost::math::cdf(boost::math::complement(dist, F));
      };
      const auto own_test = [&](double ssr_without, const AdditiveFit& with, int dof_effect) {
        const int own_dof = static_cast<int>(y.size()) - with.rank;
        if (own_dof <= 0 || !(with.ssr > 0.0)) return 1.0;
        const double F_own = std::max(0.0, (ssr_without - with.ssr) / dof_effect) / (with.ssr / own_dof);
        return boost::math::cdf(
            boost::math::complement(boost::math::fisher_f_distribution<double>(dof_effect, own_dof), F_own));
      };
      f_test(reduced.ssr, with_v.ssr, t.dof_effect, t.F, t.p);
      t.p_own = own_test(reduced.ssr, with_v, t.dof_effect);
      if (pairs && !t.marginal) {
        // With interactions in the model, also the main effect alone (V's interactions left out of
        // both models): more power for an effect that is mostly a shift per level. The smaller p
        // of the two, doubled (Bonferroni).
        const AdditiveFit with_main = additive_fit(vars, all, y, true, v);
        const AdditiveFit without_main = additive_fit(vars, without, y, true, v);
        const int dm = with_main.rank - without_main.rank;
        if (dm > 0) {
          double Fm = 0.0, pm = 1.0;
          f_test(without_main.ssr, with_main.ssr, dm, Fm, pm);
          if (pm < t.p) {
            t.F = Fm;
            t.dof_effect = dm;
          }
          t.p = std::min(1.0, 2.0 * std::min(pm, t.p));
          t.p_own = std::min(1.0, 2.0 * std::min(own_test(without_main.ssr, with_main, dm), t.p_own));
        }
      }
      out.push_back(t);
    }
  }
  return out;
}

double ModelFit::value(const std::string& name) const {
  for (const auto& p : outcome.parameters)
    if (p.name == name || kShiftPrefix + p.name == name) return p.value;
  return kNaN;
}

std::string Diagnosis::cause() const { return named.empty() ? "none" : to_string(named.front().cause); }

void log_residuals(const plugin::Law& law, std::span<const double> values, const temperature::Shift& shift,
                   const lab::MeasuredTable& table, std::vector<double>& rk, std::vector<double>& rc) {
  const auto instance = law.create(values);
  const double L = table.sample_length.value_or(1.0);
  rk.resize(table.points.size());
  rc.resize(table.points.size());
  for (std::size_t i = 0; i < table.points.size(); ++i) {
    const auto& p = table.points[i];
    const auto m = fit::analytic_point(*instance, p, L, shift);
    rk[i] = std::log(p.k_eq / m.k_eq);
    rc[i] = std::log(p.c_eq / m.c_eq);
  }
}

ModelFit fit_spec(const ModelSpec& spec, const lab::MeasuredTable& table, const plugin::Registry& registry,
                  double damping_weight, int random_starts, unsigned long long seed) {
  const plugin::Law& law = registry.find(spec.law);
  const auto schema = law.schema();
  ModelFit best;
  bool have = false;
  std::string last_error;
  for (std::size_t s = 0; s < spec.starts.size(); ++s) {
    fit::FitSetup setup;
    setup.law = &law;
    setup.values = spec_values(law, spec, spec.starts[s]);
    setup.shift = spec_shift(spec, spec.starts[s]);
    for (const auto& name : spec.free) {
      fit::FreeParameter fp;
      if (is_shift_name(name)) {
        const auto p = shift_parameter(setup.shift, name);
        if (!p) throw std::invalid_argument("model '" + spec.id + "': no shift parameter '" + name + "'");
        fp.shift = true;
        fp.index = static_cast<std::size_t>(*p);
        fp.initial = setup.shift.get(*p);
        fp.lower = *p == temperature::ShiftParameter::beta ? -1.0 : 1e-6;
        fp.upper = *p == temperature::ShiftParameter::beta                        ? 1.0
                   : *p == temperature::ShiftParameter::c2                        ? 1e4
                   : setup.shift.horizontal == temperature::Horizontal::arrhenius ? 2e6
                                                                                  : 1e3;
      } else {
        fp.index = schema_index(law, name);
        fp.initial = setup.values[fp.index];
        fp.lower = schema[fp.index].lower;
        fp.upper = schema[fp.index].upper;
      }
      for (const auto& [bn, b] : spec.bounds)
        if (bn == name) {
          fp.lower = std::max(fp.lower, b.first);
          fp.upper = std::min(fp.upper, b.second);
        }
      fp.initial = std::clamp(fp.initial, fp.lower, fp.upper);
      fp.scale = std::abs(fp.initial) > 0.0 ? std::abs(fp.initial) : 0.0;
      if (fp.scale == 0.0)  // a parameter starting at 0 (e.g. dx_c): a typical size from its range
        fp.scale = std::isfinite(fp.upper) && fp.upper > 0 ? std::min(fp.upper, 1.0) : 1.0;
      setup.free.push_back(fp);
    }
    setup.objective = fit::Objective::log;
    setup.damping_weight = damping_weight;
    setup.model = fit::ModelKind::analytic;
    setup.starts = s == 0 ? 1 + random_starts : 1;
    setup.seed = seed + s;
    setup.max_iterations = 100;
    try {
      fit::FitOutcome o = fit::fit_law(setup, table);
      if (!have || o.ssr < best.outcome.ssr) {
        best.outcome = std::move(o);
        have = true;
      }
    } catch (const io::Interrupted&) {
      throw;  // a signal stops the diagnosis; it is not a failed fit
    } catch (const std::exception& e) {
      last_error = e.what();
    }
  }
  if (!have)
    throw std::runtime_error("diagnose: model '" + spec.id + "' (" + spec.law +
                             ") could not be fitted: " + last_error);
  best.spec = spec;
  best.n_free = static_cast<int>(spec.free.size());
  log_residuals(law, best.outcome.values, best.outcome.shift, table, best.rk, best.rc);
  return best;
}

namespace {

struct Context {
  const lab::MeasuredTable& table;
  const plugin::Registry& registry;
  const DiagnoseOptions& options;
  std::vector<VariableLevels> vars;
  NoiseEstimate noise;
  double weight = 1.0;
  // Typical magnitudes of the data, for the starts of parameters by their unit.
  double k_typ = 1.0, c_typ = 1.0, a_typ = 1e-4, f_typ = 1.0, f_lo = 1.0, f_hi = 1.0;
  void say(const std::string& s) const {
    if (options.progress) options.progress(s);
  }
  const VariableLevels* levels(Variable v) const {
    for (const auto& l : vars)
      if (l.variable == v) return &l;
    return nullptr;
  }
};

void score(const Context& cx, ModelFit& m) {
  m.tests = residual_tests(cx.vars, m.rk, m.rc, cx.table, cx.noise);
  m.chi2 = 0.0;
  for (std::size_t i = 0; i < m.rk.size(); ++i)
    m.chi2 += std::pow(m.rk[i] / cx.noise.sigma_k, 2) + std::pow(m.rc[i] / cx.noise.sigma_c, 2);
  m.bic = m.chi2 + m.n_free * std::log(2.0 * static_cast<double>(m.rk.size()));
}

// The non-centrality lambda = sum of (effect / sigma)^2 over the points at which the F-test of d1
// effect and d2 error degrees of freedom at `level` has 80 % power (bisection in log lambda).
double lambda_for_power(int d1, int d2, double level) {
  const double critical = boost::math::quantile(
      boost::math::complement(boost::math::fisher_f_distribution<double>(d1, d2), level));
  double lo = 1e-3, hi = 1e5;
  for (int i = 0; i < 60 && hi / lo > 1.0001; ++i) {
    const double mid = std::sqrt(lo * hi);
    const boost::math::non_central_f_distribution<double> nc(d1, d2, mid);
    (boost::math::cdf(boost::math::complement(nc, critical)) < 0.8 ? lo : hi) = mid;
  }
  return hi;
}

Evidence evidence_of(const Context& cx, const ModelFit& m, Variable v, int round) {
  Evidence e;
  e.variable = v;
  e.round = round;
  for (const auto& t : m.tests) {
    if (t.variable != v || !t.testable) continue;
    e.testable = true;
    e.p = std::min(e.p, t.p);
    e.p_own = std::min(e.p_own, t.p_own);
    const double s = t.quantity == 'k'   ? cx.noise.sigma_k
                     : t.quantity == 'c' ? cx.noise.sigma_c
                                         : std::hypot(cx.noise.sigma_k, cx.noise.sigma_c);
    e.effect = std::max(e.effect, t.effect_rms / s);
    const double lambda =
        lambda_for_power(t.dof_effect, std::min(t.dof_error, 100000), cx.options.alpha / 3.0);
    const double n = static_cast<double>(m.rk.size());
    e.detectable = std::min(e.detectable, std::sqrt(lambda / n));
  }
  e.systematic = e.testable && e.p < cx.options.alpha / 3.0;
  if (!e.testable)
    e.verdict = cx.noise.dof == 0
                    ? "untestable: no noise estimate (no replicates, no sweep, no stated precision)"
                    : "untestable: no degree of freedom for its effect";
  else
    e.verdict = e.systematic ? "systematic"
                             : "within noise (this design detects, with 80 % power, an effect of " +
                                   fmt(e.detectable, 3) + " noise units RMS or more)";
  return e;
}

// Grouped cross-validation folds of variable v: each level alone, or with more than 8 levels, 8
// folds of interleaved levels (level index mod 8).
std::vector<int> folds_of(const VariableLevels& L, int& n_folds) {
  const int n = static_cast<int>(L.values.size());
  n_folds = std::min(n, 8);
  std::vector<int> fold(L.level.size());
  for (std::size_t i = 0; i < L.level.size(); ++i) fold[i] = L.level[i] % n_folds;
  return fold;
}

HeldOut held_out(const Context& cx, const ModelFit& full, Variable v) {
  const VariableLevels* L = cx.levels(v);
  HeldOut h;
  h.variable = v;
  if (!L) return h;
  ModelSpec spec = full.spec;
  std::vector<std::pair<std::string, double>> start;
  for (const auto& name : spec.free) start.emplace_back(name, full.value(name));
  spec.starts = {start};
  const plugin::Law& law = cx.registry.find(spec.law);
  int n_folds = 0;
  const auto fold = folds_of(*L, n_folds);
  double sum = 0.0, sk = 0.0, sc = 0.0;
  std::size_t count = 0;
  for (int f = 0; f < n_folds; ++f) {
    lab::MeasuredTable train, test;
    train.file = test.file = cx.table.file;
    train.sample_length = test.sample_length = cx.table.sample_length;
    for (std::size_t i = 0; i < cx.table.points.size(); ++i)
      (fold[i] == f ? test : train).points.push_back(cx.table.points[i]);
    double e = 0.0;
    try {
      const ModelFit t = fit_spec(spec, train, cx.registry, cx.weight, 0, cx.options.seed);
      std::vector<double> rk, rc;
      log_residuals(law, t.outcome.values, t.outcome.shift, test, rk, rc);
      for (std::size_t i = 0; i < rk.size(); ++i) {
        const double ek = rk[i] / cx.noise.sigma_k, ec = rc[i] / cx.noise.sigma_c;
        if (!std::isfinite(ek) || !std::isfinite(ec))
          throw std::runtime_error("non-finite held-out residual");
        e += ek * ek + ec * ec;
        sk += rk[i] * rk[i];
        sc += rc[i] * rc[i];
      }
      sum += e;
      count += rk.size();
      h.fold_error.push_back(std::sqrt(e / (2.0 * static_cast<double>(rk.size()))));
    } catch (const io::Interrupted&) {
      throw;
    } catch (const std::exception&) {
      // A fold that cannot be fitted (too few points left, a shift that diverges there) counts as
      // infinitely bad.
      h.fold_error.push_back(HUGE_VAL);
      sum = HUGE_VAL;
    }
  }
  h.error = count ? std::sqrt(sum / (2.0 * static_cast<double>(count))) : kNaN;
  h.rel_k = count ? std::sqrt(sk / static_cast<double>(count)) : kNaN;
  h.rel_c = count ? std::sqrt(sc / static_cast<double>(count)) : kNaN;
  return h;
}

using Starts = std::vector<std::vector<std::pair<std::string, double>>>;

// Cartesian product of start lists, capped.
Starts combine(const Starts& a, const Starts& b, std::size_t cap = 8) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  Starts out;
  for (const auto& x : a)
    for (const auto& y : b) {
      auto z = x;
      z.insert(z.end(), y.begin(), y.end());
      out.push_back(z);
      if (out.size() >= cap) return out;
    }
  return out;
}

// Typical values of a parameter from its unit and the data, several multiples apart: the starts
// of a parameter that a fit frees from an off (or default) value.
std::vector<double> typical_values(const Context& cx, const td_param_spec& p, double off, bool has_off) {
  const std::string u = p.unit ? p.unit : "";
  std::vector<double> base;
  const double tau_lo = 1.0 / (2 * M_PI * cx.f_hi), tau_hi = 1.0 / (2 * M_PI * cx.f_lo),
               tau_mid = 1.0 / (2 * M_PI * cx.f_typ);
  if (u == "N/m^2")
    base = {0.3 * cx.k_typ, 0.05 * cx.k_typ, 1.0 * cx.k_typ};
  else if (u == "N s/m^2")
    base = {0.3 * cx.k_typ * tau_mid, 0.3 * cx.k_typ * tau_lo, 0.3 * cx.k_typ * tau_hi};
  else if (u == "N/m")  // a force per unit length (e.g. a friction force)
    base = {0.2 * cx.k_typ * cx.a_typ, 0.05 * cx.k_typ * cx.a_typ, 0.6 * cx.k_typ * cx.a_typ};
  else if (u == "m")
    base = {cx.a_typ, cx.a_typ / 3.0, 3.0 * cx.a_typ};
  else if (u == "s")
    base = {tau_mid, tau_lo, tau_hi};
  else if (u == "Hz")
    base = {cx.f_typ, cx.f_lo, cx.f_hi};
  else {  // dimensionless or another unit: around the off value / default, within the bounds
    const double c = has_off ? off : p.default_value;
    const double w = std::isfinite(p.upper - p.lower) ? std::min(1.0, p.upper - p.lower) : 1.0;
    base = {c, c + 0.25 * w, c - 0.25 * w, c - 0.55 * w};
    if (c >= p.upper) base = {c - 0.05 * w, c - 0.3 * w, c - 0.55 * w};
    if (c <= p.lower) base = {c + 0.05 * w, c + 0.3 * w, c + 0.55 * w};
  }
  std::vector<double> out;
  for (double v : base) {
    const double x = std::clamp(v, p.lower, p.upper);
    if (std::isfinite(x) && std::none_of(out.begin(), out.end(), [&](double y) { return y == x; }))
      out.push_back(x);
  }
  return out;
}

// Starts of the parameters of `extension` (a law's declared group): for a parameter with an off
// value, the typical values (it must leave the off value to do anything); for the others, the
// typical values too. Combined across the group one-to-one (k-th value of each), not as a full
// product, so the starts stay few.
Starts extension_starts(const Context& cx, const plugin::Law& law, const plugin::Extension& e) {
  std::vector<std::vector<double>> per;
  std::size_t n = 0;
  for (const auto& name : e.parameters) {
    const auto& p = law.schema()[schema_index(law, name)];
    double off = 0.0;
    bool has_off = false;
    for (const auto& [o, v] : e.off)
      if (o == name) off = v, has_off = true;
    per.push_back(typical_values(cx, p, off, has_off));
    n = std::max(n, per.back().size());
  }
  Starts out;
  for (std::size_t k = 0; k < n; ++k) {
    std::vector<std::pair<std::string, double>> st;
    for (std::size_t j = 0; j < e.parameters.size(); ++j)
      if (!per[j].empty()) st.emplace_back(e.parameters[j], per[j][k % per[j].size()]);
    out.push_back(st);
  }
  return out;
}

bool condition_varies(const Context& cx, const std::string& varies) {
  if (varies.empty()) return true;
  for (Variable v : kVariables)
    if (varies == to_string(v)) return cx.levels(v) != nullptr;
  return false;
}

// Whether a schema parameter is fixed by the user ([baseline.parameters]).
bool user_fixed(const DiagnoseOptions& o, const std::string& name) {
  return std::any_of(o.baseline_fixed.begin(), o.baseline_fixed.end(),
                     [&](const auto& f) { return f.first == name; });
}

// The free parameters of a law as a fit of the plain law frees them: required real parameters and
// baseline extensions whose condition varies, less what the user fixed.
std::vector<std::string> plain_free(const Context& cx, const plugin::Law& law) {
  std::vector<std::string> free;
  for (const auto& p : law.schema())
    if (p.kind == TD_PARAM_REAL && p.required && !user_fixed(cx.options, p.name)) free.emplace_back(p.name);
  for (const auto& e : law.extensions())
    if (e.effect == "baseline" && condition_varies(cx, e.varies))
      for (const auto& n : e.parameters)
        if (std::find(free.begin(), free.end(), n) == free.end() && !user_fixed(cx.options, n))
          free.push_back(n);
  return free;
}

// The law's fit_choices as fixed values, and their time-domain defaults as scenario overrides.
void apply_fit_choices(const plugin::Law& law, ModelSpec& s) {
  for (const auto& [name, word] : law.fit_choices()) {
    bool fixed_already = false;
    for (auto& f : s.fixed)
      if (f.first == name) fixed_already = true;
    if (fixed_already) continue;
    const auto& p = law.schema()[schema_index(law, name)];
    const auto words = io::split(p.choices ? p.choices : "", '|');
    s.fixed.emplace_back(name, word);
    s.scenario_overrides.emplace_back(name, words[static_cast<std::size_t>(p.default_value)]);
  }
}

// The shared preload mechanism of the SDK (trackdyn/sdk/preload.hpp: P0, preload_measure,
// reference_length) reads the preload as the table states it: the force on the sample of the
// table's sample length.
void table_preload_convention(const plugin::Law& law, double sample_length, ModelSpec& s,
                              const DiagnoseOptions& o) {
  bool has_measure = false, has_reference = false;
  for (const auto& p : law.schema()) {
    has_measure |= std::string(p.name) == "preload_measure";
    has_reference |= std::string(p.name) == "reference_length";
  }
  if (!has_measure || !has_reference || user_fixed(o, "preload_measure")) return;
  s.fixed.emplace_back("preload_measure", "per_reference_length");
  if (!user_fixed(o, "reference_length"))
    s.fixed.emplace_back("reference_length", io::round_trip_text(sample_length));
}

ModelSpec baseline_spec(const Context& cx) {
  const plugin::Law& law = cx.registry.find(cx.options.baseline_law);
  ModelSpec s;
  s.id = "baseline";
  s.law = law.name();
  for (const auto& kv : cx.options.baseline_fixed) s.fixed.push_back(kv);
  table_preload_convention(law, cx.table.sample_length.value_or(1.0), s, cx.options);
  apply_fit_choices(law, s);
  s.free = cx.options.baseline_free.empty() ? plain_free(cx, law) : cx.options.baseline_free;
  if (s.free.empty())
    throw std::invalid_argument("the baseline law '" + law.name() +
                                "' has no free parameter (none required, no baseline extension): name them "
                                "in the config, [baseline] free = [...]");
  // Starts by unit from the data: every free parameter at its first typical value, then two
  // variations (each parameter's 2nd, 3rd typical value together).
  std::vector<std::vector<double>> per;
  for (const auto& name : s.free) {
    const auto& p = law.schema()[schema_index(law, name)];
    auto t = typical_values(cx, p, 0.0, false);
    // A law's leading spring usually carries the level of k_eq: start the first stiffness at it.
    if (std::string(p.unit) == "N/m^2" && &name == &s.free.front())
      t = {0.8 * cx.k_typ, 0.5 * cx.k_typ, cx.k_typ};
    if (t.empty()) t = {p.default_value};
    per.push_back(t);
  }
  for (std::size_t k = 0; k < 3; ++k) {
    std::vector<std::pair<std::string, double>> st;
    for (std::size_t j = 0; j < s.free.size(); ++j) st.emplace_back(s.free[j], per[j][k % per[j].size()]);
    s.starts.push_back(st);
  }
  return s;
}

// The current model's values of its free parameters (a start for a candidate built on it).
std::vector<std::pair<std::string, double>> current_values(const ModelFit& m) {
  std::vector<std::pair<std::string, double>> out;
  for (const auto& name : m.spec.free) out.emplace_back(name, m.value(name));
  return out;
}

// Candidates adding `cause` to the current model.
std::vector<ModelSpec> candidates_for(const Context& cx, Cause cause, const ModelFit& current, int round) {
  std::vector<ModelSpec> out;
  const plugin::Law& law = cx.registry.find(current.spec.law);
  const std::string cause_name = to_string(cause);
  if (cause == Cause::temperature_dependence) {
    if (current.spec.shift.active()) return out;
    const auto* T = cx.levels(Variable::temperature);
    if (!T) return out;
    const auto free = free_shifts(cx.table, *T);
    for (auto h : {temperature::Horizontal::wlf, temperature::Horizontal::arrhenius})
      for (auto vert : {temperature::Vertical::none, temperature::Vertical::fitted}) {
        ModelSpec s = current.spec;
        s.causes.push_back(cause);
        s.id = current.spec.id == "baseline" ? law.name() : current.spec.id;
        s.id += std::string("+") + (h == temperature::Horizontal::wlf ? "wlf" : "arrhenius") +
                (vert == temperature::Vertical::fitted ? "+vertical" : "");
        s.shift = starting_shift(free, h, vert);
        for (auto p : s.shift.parameters()) s.free.push_back(kShiftPrefix + s.shift.name(p));
        s.added = current.spec.added + static_cast<int>(s.shift.parameters().size());
        // Starts: the current law's values with the shift from the free shifts, and the
        // universal WLF constants at the reference.
        auto base = current_values(current);
        std::vector<std::pair<std::string, double>> st1 = base, st2 = base;
        for (auto p : s.shift.parameters()) st1.emplace_back(kShiftPrefix + s.shift.name(p), s.shift.get(p));
        temperature::Shift universal = s.shift;
        if (h == temperature::Horizontal::wlf) universal.c1 = 8.86, universal.c2 = 101.6;
        for (auto p : s.shift.parameters())
          st2.emplace_back(kShiftPrefix + s.shift.name(p), universal.get(p));
        s.starts = {st1, st2};
        out.push_back(s);
      }
    return out;
  }
  // The current law's own extensions for the cause.
  for (const auto& e : law.extensions()) {
    if (e.effect != cause_name) continue;
    if (std::find(current.spec.extensions.begin(), current.spec.extensions.end(), e.id) !=
        current.spec.extensions.end())
      continue;
    ModelSpec s = current.spec;
    s.causes.push_back(cause);
    s.extensions.push_back(e.id);
    s.id = (current.spec.id == "baseline" ? law.name() : current.spec.id) + "+" + e.id;
    int added = 0;
    for (const auto& n : e.parameters)
      if (std::find(s.free.begin(), s.free.end(), n) == s.free.end()) s.free.push_back(n), ++added;
    // Parameters the extension frees are no longer fixed.
    std::erase_if(s.fixed, [&](const auto& f) {
      return std::find(e.parameters.begin(), e.parameters.end(), f.first) != e.parameters.end();
    });
    s.added = current.spec.added + added;
    s.starts = combine(Starts{current_values(current)}, extension_starts(cx, law, e));
    out.push_back(s);
  }
  // Library laws that contain the current law, while the current law is plain (no extension of
  // its own adopted; a temperature shift is carried over).
  (void)round;
  if (current.spec.extensions.empty())
    for (const auto& other : cx.registry.laws()) {
      const auto nested = other.nested_laws();
      if (std::find(nested.begin(), nested.end(), law.name()) == nested.end()) continue;
      for (const auto& e : other.extensions()) {
        if (e.effect != cause_name) continue;
        ModelSpec s;
        s.law = other.name();
        s.causes = current.spec.causes;
        s.causes.push_back(cause);
        s.extensions = {e.id};
        s.id = other.name() + "+" + e.id;
        s.free = plain_free(cx, other);
        for (const auto& n : e.parameters)
          if (std::find(s.free.begin(), s.free.end(), n) == s.free.end()) s.free.push_back(n);
        for (const auto& kv : cx.options.baseline_fixed)
          for (const auto& p : other.schema())
            if (kv.first == p.name && std::find(s.free.begin(), s.free.end(), kv.first) == s.free.end())
              s.fixed.push_back(kv);
        apply_fit_choices(other, s);
        // The current model's temperature shift, with its fitted values as the start.
        s.shift = current.outcome.shift;
        std::vector<std::pair<std::string, double>> shift_start;
        for (auto p : s.shift.parameters()) {
          s.free.push_back(kShiftPrefix + s.shift.name(p));
          shift_start.emplace_back(kShiftPrefix + s.shift.name(p), s.shift.get(p));
        }
        if (s.shift.active()) s.id += "+" + std::string(to_string(s.shift.horizontal));
        s.added =
            current.spec.added + static_cast<int>(s.free.size()) - static_cast<int>(current.spec.free.size());
        // Starts: the extension's typical values, the rest from the current fit through
        // from_nested (which also sets what the nesting needs, e.g. a variant or the preload block).
        std::vector<double> nested_values;
        for (const auto& ext_start : extension_starts(cx, other, e)) {
          ModelSpec probe = s;
          probe.free.clear();
          std::vector<double> values = spec_values(other, probe, ext_start);
          try {
            other.from_nested(law, current.outcome.values, values);
          } catch (const plugin::PluginError&) {
            continue;
          }
          if (nested_values.empty()) nested_values = values;
          std::vector<std::pair<std::string, double>> st = shift_start;
          for (const auto& n : s.free)
            if (!is_shift_name(n)) st.emplace_back(n, values[schema_index(other, n)]);
          s.starts.push_back(st);
        }
        if (s.starts.empty()) continue;
        // What from_nested set and the fit does not free is fixed: choices (e.g. a variant) and
        // real values other than the defaults (e.g. the preload block of the current law).
        for (std::size_t i = 0; i < nested_values.size(); ++i) {
          const auto& p = other.schema()[i];
          if (std::find(s.free.begin(), s.free.end(), p.name) != s.free.end()) continue;
          if (std::any_of(s.fixed.begin(), s.fixed.end(), [&](const auto& f) { return f.first == p.name; }))
            continue;
          if (p.kind == TD_PARAM_CHOICE) {
            const auto words = io::split(p.choices ? p.choices : "", '|');
            s.fixed.emplace_back(p.name, words[static_cast<std::size_t>(nested_values[i])]);
          } else if (nested_values[i] != p.default_value) {
            s.fixed.emplace_back(p.name, io::round_trip_text(nested_values[i]));
          }
        }
        out.push_back(s);
      }
    }
  return out;
}

// How the residual moves with the variable, from the current model's level means, in words.
std::string residual_shape(const Context& cx, const ModelFit& m, Variable v) {
  const auto* L = cx.levels(v);
  if (!L) return "";
  const auto shape_of = [&](const std::vector<double>& r) {
    std::vector<double> mean(L->values.size(), 0.0), count(L->values.size(), 0.0);
    for (std::size_t i = 0; i < r.size(); ++i) {
      mean[static_cast<std::size_t>(L->level[i])] += r[i];
      count[static_cast<std::size_t>(L->level[i])] += 1.0;
    }
    for (std::size_t l = 0; l < mean.size(); ++l) mean[l] /= count[l];
    const double first = mean.front(), last = mean.back();
    const auto [lo, hi] = std::minmax_element(mean.begin(), mean.end());
    std::ostringstream o;
    o << "from " << fmt(100 * (std::exp(first) - 1), 3) << " % at the lowest to "
      << fmt(100 * (std::exp(last) - 1), 3) << " % at the highest " << to_string(v);
    const bool interior =
        (lo != mean.begin() && lo != mean.end() - 1) || (hi != mean.begin() && hi != mean.end() - 1);
    if (interior && mean.size() >= 3)
      o << " (not monotonic: extreme " << fmt(100 * (std::exp(*hi) - 1), 3) << " % / "
        << fmt(100 * (std::exp(*lo) - 1), 3) << " % inside the range)";
    return o.str();
  };
  return "measured/model of k_eq " + shape_of(m.rk) + "; of c_eq " + shape_of(m.rc);
}

std::string suggestion_for(Cause c) {
  switch (c) {
    case Cause::frequency_dependence:
      return "a law with a broader relaxation spectrum: more Maxwell branches (prony), a fractional element "
             "(fractional_zener), or a power-law (constant-loss) element";
    case Cause::amplitude_dependence:
      return "an amplitude-dependent element: distributed friction (Iwan/Masing), a Kraus-type softening "
             "with an "
             "amplitude state, or a hysteretic element (Bouc-Wen); check that the tests' control (force or "
             "displacement) is declared";
    case Cause::preload_dependence:
      return "a preload dependence of another shape: a stiffening with the static deflection (exponential or "
             "cubic spring), or separate exponents for stiffness and damping";
    case Cause::temperature_dependence:
      return "a time-temperature shift (WLF or Arrhenius) on a law with a broad enough relaxation spectrum; "
             "if the "
             "isotherms do not superpose, a thermorheologically complex law (two shifted mechanisms)";
  }
  return "";
}

}  // namespace

Diagnosis diagnose(const lab::MeasuredTable& table, const plugin::Registry& registry,
                   const DiagnoseOptions& options) {
  Diagnosis d;
  d.variables = variables_of(table, options.grouping);
  d.test_level = options.alpha / 3.0;
  d.force_amplitude = table.points.empty() || table.points.front().force_amplitude;
  if (table.points.size() < 6)
    throw std::invalid_argument("diagnose: " + std::to_string(table.points.size()) +
                                " points are too few (at least 6 test conditions)");
  if (d.variables.empty())
    throw std::invalid_argument(
        "diagnose: no test condition varies (every point has the same frequency, preload, amplitude and "
        "temperature within the grouping tolerances): a diagnosis compares conditions; add a sweep of "
        "frequency, amplitude, preload or temperature");
  Context cx{table, registry, options, d.variables, {}, 1.0};
  {
    std::vector<double> k, c, a, f;
    const double L = table.sample_length.value_or(1.0);
    for (const auto& p : table.points) {
      k.push_back(p.k_eq);
      c.push_back(p.c_eq);
      f.push_back(p.frequency);
      if (p.amplitude)
        a.push_back(p.force_amplitude
                        ? *p.amplitude / (L * std::hypot(p.k_eq, 2 * M_PI * p.frequency * p.c_eq))
                        : *p.amplitude);
    }
    cx.k_typ = median(k);
    cx.c_typ = median(c);
    cx.a_typ = a.empty() ? 1e-4 : median(a);
    cx.f_lo = *std::min_element(f.begin(), f.end());
    cx.f_hi = *std::max_element(f.begin(), f.end());
    cx.f_typ = std::sqrt(cx.f_lo * cx.f_hi);
  }
  for (const auto& L : d.variables)
    if (L.spread > 0.0)
      d.notes.push_back(
          std::string(to_string(L.variable)) + ": " + std::to_string(L.values.size()) +
          " levels, measured values grouped within " +
          (L.variable == Variable::temperature ? fmt(L.tolerance, 3) + " K"
                                               : fmt(100 * L.tolerance, 3) + " %") +
          " (largest deviation from its level " +
          (L.variable == Variable::temperature ? fmt(L.spread, 3) + " K" : fmt(100 * L.spread, 3) + " %") +
          "); the models use the measured values");
  for (Variable v : {Variable::frequency, Variable::amplitude, Variable::preload})
    if (!cx.levels(v))
      d.notes.push_back(std::string(to_string(v)) + " does not vary in the data: " + to_string(cause_of(v)) +
                        " cannot be tested");

  // Baseline: a first pass with equal weights gives the noise levels, then the weighted fit.
  const ModelSpec bspec = baseline_spec(cx);
  cx.say("diagnose: fitting the baseline " + bspec.law);
  ModelFit base = fit_spec(bspec, table, registry, 1.0, options.starts, options.seed);
  d.noise = estimate_noise(d.variables, base.rk, base.rc, table, options.noise);
  if (d.noise.method == "none")
    throw std::invalid_argument(
        "diagnose: the noise cannot be estimated (" + d.noise.detail +
        "), so no variable can be tested: add replicates of some conditions, measure a sweep of at least "
        "5 points, or state the instrument's precision (--noise 0.01, or [diagnose] noise = 0.01)");
  if (!(d.noise.sigma_k > 0.0) || !(d.noise.sigma_c > 0.0)) {
    // Noise-free data (e.g. a clean synthetic campaign): judge against a nominal 0.1 %.
    d.notes.push_back("the estimated noise is zero; residuals are judged against a nominal 0.1 %");
  }
  const auto floor_noise = [](NoiseEstimate& n) {
    n.sigma_k = std::max(n.sigma_k, 1e-3);
    n.sigma_c = std::max(n.sigma_c, 1e-3);
  };
  floor_noise(d.noise);
  cx.noise = d.noise;
  d.damping_weight = cx.weight = std::clamp(std::pow(d.noise.sigma_k / d.noise.sigma_c, 2), 0.1, 10.0);
  if (std::abs(cx.weight - 1.0) > 1e-12)
    base = fit_spec(bspec, table, registry, cx.weight, options.starts, options.seed);
  if (d.noise.method == "smoothness") {  // re-estimate from the weighted baseline
    d.noise = estimate_noise(d.variables, base.rk, base.rc, table, options.noise);
    floor_noise(d.noise);
    cx.noise = d.noise;
  }
  score(cx, base);
  d.baseline = base;
  if (cx.levels(Variable::temperature)) {
    const auto check = van_gurp_palmen(table, *cx.levels(Variable::temperature), d.noise);
    d.notes.push_back(
        "thermorheological simplicity (van Gurp-Palmen: loss angle against |K*| of neighbouring "
        "isotherms): " +
        check.verdict);
  }

  ModelFit current = base;
  std::map<Variable, HeldOut> current_heldout;
  std::vector<Cause> named_causes;
  for (int round = 1; round <= options.max_causes && static_cast<int>(d.named.size()) < options.max_causes;
       ++round) {
    std::vector<std::size_t> this_round;
    std::vector<Evidence> round_evidence;
    for (const auto& L : d.variables) {
      const Variable v = L.variable;
      const Cause c = cause_of(v);
      if (std::find(named_causes.begin(), named_causes.end(), c) != named_causes.end()) continue;
      Evidence ev = evidence_of(cx, current, v, round);
      round_evidence.push_back(ev);
      d.evidence.push_back(ev);
      const auto specs = candidates_for(cx, c, current, round);
      const bool examine = ev.systematic || (ev.testable && ev.p < options.examine_p);
      if (examine && !current_heldout.count(v) && !specs.empty()) {
        cx.say(std::string("diagnose: held-out error of the current model, folds by ") + to_string(v));
        current_heldout[v] = held_out(cx, current, v);
      }
      for (const ModelSpec& spec : specs) {
        CandidateScore cs;
        cs.cause = c;
        cs.round = round;
        cs.variable_systematic = ev.systematic;
        if (!examine) {
          cs.fit.spec = spec;
          cs.fit.n_free = static_cast<int>(spec.free.size());
          cs.before = current_heldout.count(v) ? current_heldout[v] : HeldOut{v, kNaN, kNaN, kNaN, {}};
          cs.after = HeldOut{v, kNaN, kNaN, kNaN, {}};
          cs.gain = cs.delta_bic = kNaN;
          cs.verdict = std::string("not fitted: ") + to_string(v) + " is " + ev.verdict;
          d.candidates.push_back(std::move(cs));
          continue;
        }
        cx.say("diagnose: round " + std::to_string(round) + ", " + to_string(c) + ": " + spec.id);
        try {
          cs.fit = fit_spec(spec, table, registry, cx.weight, options.starts, options.seed);
        } catch (const io::Interrupted&) {
          throw;
        } catch (const std::exception& e) {
          cs.fit.spec = spec;
          cs.fit.n_free = static_cast<int>(spec.free.size());
          cs.gain = cs.delta_bic = kNaN;
          cs.verdict = std::string("not fitted: ") + e.what();
          d.candidates.push_back(std::move(cs));
          continue;
        }
        score(cx, cs.fit);
        cs.before = current_heldout[v];
        cs.after = held_out(cx, cs.fit, v);
        cs.gain = 1.0 - cs.after.error / cs.before.error;
        cs.delta_bic = cs.fit.bic - current.bic;
        d.candidates.push_back(std::move(cs));
        this_round.push_back(d.candidates.size() - 1);
      }
    }
    // How many of this round's other systematic variables a candidate's model could still be
    // extended for: of two that gain alike, the one that leaves the other causes a law wins (a
    // dead end would name them without an extension although the library has one).
    const auto openings = [&](const CandidateScore& cs) {
      int n = 0;
      for (const auto& ev : round_evidence) {
        const Cause other = cause_of(ev.variable);
        if (other == cs.cause || !ev.systematic || other == Cause::temperature_dependence) continue;
        if (!candidates_for(cx, other, cs.fit, round + 1).empty()) ++n;
      }
      return n;
    };
    // Verdicts, then the strongest eligible candidate.
    std::optional<std::size_t> pick;
    for (std::size_t i : this_round) {
      auto& cs = d.candidates[i];
      const bool gain_ok = cs.gain >= options.min_gain;
      const bool bic_ok = cs.delta_bic <= -options.min_delta_bic;
      // chi^2 and BIC take the noise as known; estimated with few degrees of freedom (a short
      // sweep's smoothness), a noise that came out low by chance inflates both. So the extension
      // must also pass a partial F-test of its added parameters (diagnose.hpp, "Decision"): against
      // the noise estimate's degrees of freedom, or against the candidate's own residuals (the
      // nested-model test, free of the noise estimate's scale), each at half the test level.
      const int added = std::max(1, cs.fit.n_free - current.n_free);
      const double f_improvement = std::max(0.0, current.chi2 - cs.fit.chi2) / added;
      const auto f_quantile = [&](int dof_error) {
        return boost::math::quantile(boost::math::complement(
            boost::math::fisher_f_distribution<double>(added, std::max(1, dof_error)), 0.5 * d.test_level));
      };
      const double f_needed = f_quantile(d.noise.dof);
      // (Not with a stated precision: it is taken as known, and the noise-based test is exact.)
      const int nested_dof =
          d.noise.method == "stated" ? 0 : 2 * static_cast<int>(cs.fit.rk.size()) - cs.fit.n_free;
      const double nested_scale = nested_dof > 0 ? cs.fit.chi2 / nested_dof : kNaN;
      const double f_nested = nested_dof > 0 && nested_scale > 0.0 ? f_improvement / nested_scale : 0.0;
      const double f_nested_needed = nested_dof > 0 ? f_quantile(nested_dof) : HUGE_VAL;
      const bool f_ok = f_improvement >= f_needed || f_nested >= f_nested_needed;
      std::ostringstream why;
      why << "residual depends on " << to_string(variable_of(cs.cause)) << "; held-out error "
          << fmt(cs.before.error, 3) << " -> " << fmt(cs.after.error, 3) << " (gain " << fmt(100 * cs.gain, 3)
          << " %, needed " << fmt(100 * options.min_gain, 3) << " %); dBIC " << fmt(cs.delta_bic, 4)
          << " (needed <= -" << fmt(options.min_delta_bic, 3) << "); F " << fmt(f_improvement, 3)
          << " (needed " << fmt(f_needed, 3) << ", " << added << " and " << d.noise.dof
          << " dof) or nested F " << fmt(f_nested, 3) << " (needed " << fmt(f_nested_needed, 3) << ", "
          << added << " and " << nested_dof << " dof)";
      cs.verdict = why.str();
      if (!(gain_ok && bic_ok && f_ok)) continue;
      if (!pick) {
        pick = i;
        continue;
      }
      // The share of the held-out misfit an extension removes is comparable across causes (each
      // on its own folds); within 0.05 the more parsimonious one wins.
      const auto& best = d.candidates[*pick];
      const bool close = std::abs(cs.gain - best.gain) <= 0.05;
      if (!close) {
        if (cs.gain > best.gain) pick = i;
        continue;
      }
      const int open_cs = openings(cs), open_best = openings(best);
      if (open_cs != open_best ? open_cs > open_best
                               : (cs.fit.spec.added < best.fit.spec.added ||
                                  (cs.fit.spec.added == best.fit.spec.added && cs.fit.bic < best.fit.bic)))
        pick = i;
    }
    if (pick) {
      auto& chosen = d.candidates[*pick];
      chosen.named = true;
      chosen.verdict = "NAMED: " + chosen.verdict;
      NamedCause nc;
      nc.cause = chosen.cause;
      nc.candidate = *pick;
      for (const auto& ev : round_evidence)
        if (ev.variable == variable_of(chosen.cause)) nc.evidence = ev;
      nc.residual_shape = residual_shape(cx, current, variable_of(chosen.cause));
      nc.best_gain = chosen.gain;
      nc.best_candidate = chosen.fit.spec.id;
      d.named.push_back(nc);
      named_causes.push_back(chosen.cause);
      current = chosen.fit;
      current_heldout.clear();
      cx.say(std::string("diagnose: named ") + to_string(chosen.cause) + " (" + chosen.fit.spec.id + ")");
      continue;
    }
    // No extension gains: name from the evidence the variables that are still systematic and
    // large, strongest first.
    // A cause without a model needs the trend to stand out also from the residuals' own scatter:
    // against a noise estimated from few degrees of freedom that came out low by chance, every
    // residual looks systematic, but its trend then explains no more than the scatter around it.
    std::vector<Evidence> strong;
    for (const auto& ev : round_evidence) {
      if (!ev.systematic || ev.effect < options.min_effect) continue;
      if (ev.p_own < d.test_level) {
        strong.push_back(ev);
        continue;
      }
      d.notes.push_back(
          std::string(to_string(ev.variable)) +
          " is systematic against the estimated noise (p = " + fmt(ev.p, 3) +
          ") but its trend does not stand out from the residuals' own scatter (p = " + fmt(ev.p_own, 3) +
          ") and no extension gains: not named (the noise estimate may be low; " +
          "replicates or the instrument's precision, --noise, would settle it)");
    }
    std::sort(strong.begin(), strong.end(), [](const auto& a, const auto& b) { return a.effect > b.effect; });
    for (const auto& ev : strong) {
      if (static_cast<int>(d.named.size()) >= options.max_causes) break;
      NamedCause nc;
      nc.cause = cause_of(ev.variable);
      nc.evidence = ev;
      nc.residual_shape = residual_shape(cx, current, ev.variable);
      nc.suggestion = suggestion_for(nc.cause);
      nc.best_gain = -HUGE_VAL;
      for (std::size_t i : this_round)
        if (d.candidates[i].cause == nc.cause && d.candidates[i].gain > nc.best_gain) {
          nc.best_gain = d.candidates[i].gain;
          nc.best_candidate = d.candidates[i].fit.spec.id;
        }
      if (nc.best_candidate.empty()) nc.best_gain = kNaN;
      d.named.push_back(nc);
      named_causes.push_back(nc.cause);
      d.notes.push_back(
          std::string(to_string(nc.cause)) + " is named from the evidence (effect " + fmt(ev.effect, 3) +
          " noise units, p = " + fmt(ev.p, 3) + "), but no library extension generalises across its levels" +
          (nc.best_candidate.empty()
               ? " (the library offers none for this baseline)"
               : " (best: " + nc.best_candidate + ", held-out gain " + fmt(100 * nc.best_gain, 3) + " %)") +
          ": the library lacks its law");
      for (std::size_t i : this_round)
        if (d.candidates[i].cause == nc.cause && d.candidates[i].gain < 0.0)
          d.notes.push_back("warning: " + d.candidates[i].fit.spec.id +
                            " fits the held-out data worse than the " + "current model (gain " +
                            fmt(100 * d.candidates[i].gain, 3) + " %)");
    }
    break;
  }
  // Where nothing in the library nests the baseline, say so.
  bool any_candidate = false;
  for (const auto& c : d.candidates)
    any_candidate |= c.fit.spec.law != base.spec.law || !c.fit.spec.extensions.empty();
  const plugin::Law& blaw = registry.find(base.spec.law);
  bool offers = false;
  for (const auto& e : blaw.extensions()) offers |= e.effect != "baseline";
  for (const auto& other : registry.laws()) {
    const auto nested = other.nested_laws();
    offers |= std::find(nested.begin(), nested.end(), blaw.name()) != nested.end();
  }
  if (!offers)
    d.notes.push_back("no library law nests the baseline '" + blaw.name() +
                      "' and it declares no extension: only the host's temperature shift can be tried");
  (void)any_candidate;
  for (auto it = d.named.rbegin(); it != d.named.rend(); ++it)
    if (it->candidate) {
      d.extended = d.candidates[*it->candidate].fit;
      break;
    }
  return d;
}

}  // namespace trackdyn::diagnose
