#include "diagnose/kramers_kronig.hpp"

#include "random/rng.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

namespace trackdyn::diagnose {

namespace {

double maxwell_storage(double omega, double tau) {
  const double x = omega * tau;
  return x * x / (1.0 + x * x);
}

double maxwell_loss(double omega, double tau) {
  const double x = omega * tau;
  return x / (1.0 + x * x);
}

// Non-negative least squares min |A x - b|, x >= 0: the active-set method of Lawson and Hanson
// ("Solving Least Squares Problems", ch. 23). Eigen 3.4.0 (Debian 12) has no NNLS, and a bounded
// trust-region solver (ceres) stops far from the optimum of this ill-conditioned problem.
Eigen::VectorXd nnls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  const Eigen::Index n = A.cols();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  std::vector<bool> passive(static_cast<std::size_t>(n), false);
  const double tol = 1e-12 * A.cwiseAbs().maxCoeff() * std::max(1.0, b.cwiseAbs().maxCoeff()) *
                     static_cast<double>(A.rows());
  const auto solve_passive = [&](Eigen::VectorXd& z) {
    std::vector<Eigen::Index> idx;
    for (Eigen::Index j = 0; j < n; ++j)
      if (passive[static_cast<std::size_t>(j)]) idx.push_back(j);
    Eigen::MatrixXd Ap(A.rows(), static_cast<Eigen::Index>(idx.size()));
    for (std::size_t k = 0; k < idx.size(); ++k) Ap.col(static_cast<Eigen::Index>(k)) = A.col(idx[k]);
    const Eigen::VectorXd zp = Ap.colPivHouseholderQr().solve(b);
    z.setZero(n);
    for (std::size_t k = 0; k < idx.size(); ++k) z(idx[k]) = zp(static_cast<Eigen::Index>(k));
  };
  for (int outer = 0; outer < 3 * static_cast<int>(n) + 10; ++outer) {
    const Eigen::VectorXd w = A.transpose() * (b - A * x);
    Eigen::Index best = -1;
    for (Eigen::Index j = 0; j < n; ++j)
      if (!passive[static_cast<std::size_t>(j)] && w(j) > tol && (best < 0 || w(j) > w(best))) best = j;
    if (best < 0) break;
    passive[static_cast<std::size_t>(best)] = true;
    Eigen::VectorXd z;
    for (int inner = 0; inner < 3 * static_cast<int>(n) + 10; ++inner) {
      solve_passive(z);
      double alpha = 1.0;
      bool feasible = true;
      for (Eigen::Index j = 0; j < n; ++j)
        if (passive[static_cast<std::size_t>(j)] && z(j) <= 0.0) {
          feasible = false;
          alpha = std::min(alpha, x(j) / (x(j) - z(j)));
        }
      if (feasible) break;
      x += alpha * (z - x);
      for (Eigen::Index j = 0; j < n; ++j)
        if (passive[static_cast<std::size_t>(j)] && x(j) <= tol) {
          passive[static_cast<std::size_t>(j)] = false;
          x(j) = 0.0;
        }
    }
    for (Eigen::Index j = 0; j < n; ++j)
      x(j) = passive[static_cast<std::size_t>(j)] ? std::max(0.0, z(j)) : 0.0;
  }
  return x;
}

std::vector<double> log_grid(double omega_min, double omega_max) {
  const double lo = std::log10(1.0 / omega_max) - kGridExtension;
  const double hi = std::log10(1.0 / omega_min) + kGridExtension;
  const int n = std::max(2, static_cast<int>(std::ceil((hi - lo) * kModesPerDecade)) + 1);
  std::vector<double> tau;
  for (int j = 0; j < n; ++j) tau.push_back(std::pow(10.0, lo + (hi - lo) * j / (n - 1)));
  return tau;
}

void require_positive(std::span<const double> v, const char* what) {
  for (double x : v)
    if (!(x > 0.0) || !std::isfinite(x))
      throw std::invalid_argument(std::string("Kramers-Kronig check: every ") + what + " must be positive");
}

}  // namespace

double RelaxationSpectrum::storage(double omega) const {
  double s = equilibrium;
  for (std::size_t j = 0; j < tau.size(); ++j) s += weight[j] * maxwell_storage(omega, tau[j]);
  return s;
}

double RelaxationSpectrum::loss(double omega) const {
  double s = 0.0;
  for (std::size_t j = 0; j < tau.size(); ++j) s += weight[j] * maxwell_loss(omega, tau[j]);
  return s;
}

namespace {

// Non-negative spectrum on the grid of the window. Rows: relative storage residuals / sigma_s, with
// `loss` relative loss residuals / sigma_l, then (ladder) mu / sigma_s times the second differences
// of the weights (zero beyond the grid, so the spectrum fades at its ends): the largest mu of the
// ladder whose data residuals stay within the noise (mean square <= 1 noise unit) is kept.
RelaxationSpectrum fit_spectrum(std::span<const double> omega, std::span<const double> storage,
                                std::span<const double> loss, double sigma_storage, double sigma_loss,
                                std::span<const double> ladder) {
  if (omega.size() != storage.size() || omega.size() < 3)
    throw std::invalid_argument("Kramers-Kronig check: at least 3 frequencies with a storage part each");
  require_positive(omega, "frequency");
  require_positive(storage, "storage part");
  const double ss = std::max(sigma_storage, 1e-3), sl = std::max(sigma_loss, 1e-3);
  RelaxationSpectrum sp;
  sp.tau =
      log_grid(*std::min_element(omega.begin(), omega.end()), *std::max_element(omega.begin(), omega.end()));
  const std::size_t m = sp.tau.size(), cols = m + 1, n = omega.size(), rows = n + loss.size();
  std::vector<double> sorted(storage.begin(), storage.end());
  std::sort(sorted.begin(), sorted.end());
  const double scale = sorted[n / 2];  // unknowns in units of the median storage: a well-scaled problem
  Eigen::MatrixXd A =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(rows + m), static_cast<Eigen::Index>(cols));
  Eigen::VectorXd b = Eigen::VectorXd::Zero(A.rows());
  for (std::size_t i = 0; i < n; ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    const double w = scale / (ss * storage[i]);
    A(r, 0) = w;  // K_e
    for (std::size_t j = 0; j < m; ++j)
      A(r, static_cast<Eigen::Index>(j + 1)) = w * maxwell_storage(omega[i], sp.tau[j]);
    b(r) = 1.0 / ss;
  }
  for (std::size_t i = 0; i < loss.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(n + i);
    const double w = scale / (sl * loss[i]);
    for (std::size_t j = 0; j < m; ++j)
      A(r, static_cast<Eigen::Index>(j + 1)) = w * maxwell_loss(omega[i], sp.tau[j]);
    b(r) = 1.0 / sl;
  }
  const Eigen::MatrixXd data = A.topRows(static_cast<Eigen::Index>(rows));
  const Eigen::VectorXd target = b.head(static_cast<Eigen::Index>(rows));
  Eigen::VectorXd x;
  for (double mu : ladder) {
    const double w = mu / ss;
    A.bottomRows(static_cast<Eigen::Index>(m)).setZero();
    for (std::size_t j = 0; j < m; ++j) {
      const auto r = static_cast<Eigen::Index>(rows + j), c = static_cast<Eigen::Index>(j + 1);
      if (j > 0) A(r, c - 1) += w;  // g_{j-1}
      A(r, c) -= 2.0 * w;
      if (j + 1 < m) A(r, c + 1) += w;
    }
    x = nnls(A, b);
    sp.smoothing = mu;
    if ((data * x - target).squaredNorm() <= static_cast<double>(rows)) break;
  }
  sp.equilibrium = x(0) * scale;
  for (std::size_t j = 0; j < m; ++j) sp.weight.push_back(x(static_cast<Eigen::Index>(j + 1)) * scale);
  return sp;
}

constexpr std::array<double, 1> kNoSmoothing{0.0};

}  // namespace

RelaxationSpectrum fit_storage_spectrum(std::span<const double> omega, std::span<const double> storage,
                                        double sigma_storage) {
  return fit_spectrum(omega, storage, {}, sigma_storage, 1.0, kSmoothingLadder);
}

ConsistencyCheck storage_loss_consistency(std::span<const double> omega, std::span<const double> storage,
                                          std::span<const double> loss, double sigma_storage,
                                          double sigma_loss, unsigned long long seed) {
  if (loss.size() != omega.size())
    throw std::invalid_argument("Kramers-Kronig check: a loss part for every frequency");
  require_positive(loss, "loss part");
  ConsistencyCheck c;
  c.points = omega.size();
  c.omega_min = *std::min_element(omega.begin(), omega.end());
  c.omega_max = *std::max_element(omega.begin(), omega.end());
  const std::size_t n = omega.size();
  const auto nd = static_cast<double>(n);
  const double sk = std::max(sigma_storage, 1e-3), sc = std::max(sigma_loss, 1e-3);
  // The test: one non-negative spectrum for both parts.
  c.joint = fit_spectrum(omega, storage, loss, sigma_storage, sigma_loss, kNoSmoothing);
  double s2 = 0.0, l2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    s2 += std::pow(c.joint.storage(omega[i]) / storage[i] - 1.0, 2) / nd;
    const double r = c.joint.loss(omega[i]) / loss[i] - 1.0;
    l2 += r * r / nd;
    c.fitted_loss.push_back(c.joint.loss(omega[i]));
  }
  c.storage_rms = std::sqrt(s2);
  c.loss_rms = std::sqrt(l2);
  c.z = std::sqrt(0.5 * (s2 / (sk * sk) + l2 / (sc * sc)));
  c.consistent = !(c.z > kMaxZ && std::max(c.storage_rms, c.loss_rms) > kMinDeviation);
  // The classic transform: the loss predicted from the storage alone, and the spread the storage
  // noise alone gives it (parametric bootstrap).
  c.storage_spectrum = fit_storage_spectrum(omega, storage, sigma_storage);
  std::vector<double> fitted(n), rel(n);
  for (std::size_t i = 0; i < n; ++i) {
    fitted[i] = c.storage_spectrum.storage(omega[i]);
    c.predicted_loss.push_back(c.storage_spectrum.loss(omega[i]));
    rel[i] = c.predicted_loss[i] / loss[i] - 1.0;
    c.predicted_rms += rel[i] * rel[i] / nd;
  }
  c.predicted_rms = std::sqrt(c.predicted_rms);
  random::Rng rng = random::Rng::unmixed(seed);
  std::vector<double> sum(n, 0.0), sum2(n, 0.0), perturbed(n);
  for (int k = 0; k < kBootstrap; ++k) {
    for (std::size_t i = 0; i < n; ++i) perturbed[i] = fitted[i] * std::exp(sk * rng.normal());
    const RelaxationSpectrum s = fit_storage_spectrum(omega, perturbed, sigma_storage);
    for (std::size_t i = 0; i < n; ++i) {
      const double r = s.loss(omega[i]) / loss[i];
      sum[i] += r;
      sum2[i] += r * r;
    }
  }
  double e2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double mean = sum[i] / kBootstrap;
    e2 += std::max(0.0, (sum2[i] / kBootstrap - mean * mean) * kBootstrap / (kBootstrap - 1.0)) / nd;
  }
  c.predicted_spread = std::sqrt(e2);
  return c;
}

std::size_t TableConsistency::flagged() const {
  return static_cast<std::size_t>(
      std::count_if(series.begin(), series.end(), [](const auto& s) { return !s.check.consistent; }));
}

TableConsistency kramers_kronig_check(const lab::MeasuredTable& table, const Diagnosis& d) {
  TableConsistency out;
  const auto fv = std::find_if(d.variables.begin(), d.variables.end(),
                               [](const auto& v) { return v.variable == Variable::frequency; });
  if (fv == d.variables.end()) {
    out.reason =
        "the frequency does not vary: the storage and loss parts cannot be compared across frequency";
    return out;
  }
  std::map<std::vector<int>, std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < table.points.size(); ++i) {
    std::vector<int> key;
    for (const auto& v : d.variables)
      if (v.variable != Variable::frequency) key.push_back(v.level[i]);
    groups[key].push_back(i);
  }
  const auto rms_rel = [](const std::vector<double>& r, const std::vector<std::size_t>& members) {
    double s = 0.0;
    for (std::size_t i : members) s += std::pow(std::exp(-r[i]) - 1.0, 2);
    return std::sqrt(s / static_cast<double>(members.size()));
  };
  const ModelFit& fin = d.final_model();
  unsigned long long seed = 1;
  for (auto& [key, members] : groups) {
    std::sort(members.begin(), members.end(), [&](std::size_t a, std::size_t b) {
      return table.points[a].frequency < table.points[b].frequency;
    });
    std::vector<int> levels;
    for (std::size_t i : members) levels.push_back(fv->level[i]);
    std::sort(levels.begin(), levels.end());
    if (std::unique(levels.begin(), levels.end()) - levels.begin() < kMinFrequencies) continue;
    SeriesConsistency s;
    s.members = members;
    std::ostringstream label;
    std::size_t k = 0;
    for (const auto& v : d.variables) {
      if (v.variable == Variable::frequency) continue;
      const double value = v.values[static_cast<std::size_t>(key[k++])];
      label << (label.tellp() > 0 ? ", " : "") << to_string(v.variable) << " ";
      if (v.variable == Variable::temperature)
        label << value << " deg C";
      else if (v.variable == Variable::amplitude && !d.force_amplitude)
        label << value << " m";
      else
        label << value << " N";
    }
    s.label = label.tellp() > 0 ? label.str() : "all points";
    std::vector<double> omega, storage, loss;
    for (std::size_t i : members) {
      const auto& p = table.points[i];
      omega.push_back(2.0 * M_PI * p.frequency);
      storage.push_back(p.k_eq);
      loss.push_back(2.0 * M_PI * p.frequency * p.c_eq);
    }
    try {
      s.check = storage_loss_consistency(omega, storage, loss, d.noise.sigma_k, d.noise.sigma_c, seed++);
    } catch (const std::invalid_argument&) {
      continue;  // a non-positive loss (no damping measured): nothing to compare
    }
    s.baseline_storage_rms = rms_rel(d.baseline.rk, members);
    s.baseline_loss_rms = rms_rel(d.baseline.rc, members);
    s.final_storage_rms = rms_rel(fin.rk, members);
    s.final_loss_rms = rms_rel(fin.rc, members);
    out.series.push_back(std::move(s));
  }
  out.applicable = !out.series.empty();
  if (!out.applicable)
    out.reason = "no frequency sweep of " + std::to_string(kMinFrequencies) +
                 " frequencies or more at fixed other conditions";
  return out;
}

}  // namespace trackdyn::diagnose
