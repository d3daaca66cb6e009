#include "solver/spd_solver.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCore>

#include <stdexcept>
#include <vector>

extern "C" {
// LAPACK (Fortran) banded Cholesky; the trailing size_t is gfortran's hidden string length.
void dpbtrf_(const char* uplo, const int* n, const int* kd, double* ab, const int* ldab, int* info,
             std::size_t uplo_len);
void dpbtrs_(const char* uplo, const int* n, const int* kd, const int* nrhs, const double* ab,
             const int* ldab, double* b, const int* ldb, int* info, std::size_t uplo_len);
}

namespace trackdyn::solver {
namespace {

/// Forward (L y = b) and backward (L^T x = y) substitution for band width 3 with the band Cholesky factor held
/// pre-scaled by the pivots: lrow[j][k-1] = L(j, j-k) / L(j,j), lcol[j][k-1] = L(j+k, j) / L(j,j),
/// inv_diag[j] = 1 / L(j,j), k = 1..KD. Pre-scaling leaves one fused multiply-add on the
/// dependency chain from x[j-1] to x[j], which halves the latency-bound cost of a row.
template <int NRHS>
void band3_substitute(std::size_t n, const double* lrow, const double* lcol, const double* inv_diag,
                      double* const* b) {
  // The last three unknowns are kept in registers (x1 = x[j-1], ...): through memory, the store
  // of x[j] and the load of x[j-1] would add the store-forwarding latency to every row.
  if (n < 4) {
    for (int r = 0; r < NRHS; ++r) {
      double* x = b[r];
      for (std::size_t j = 0; j < n; ++j) {
        double acc = x[j] * inv_diag[j];
        for (std::size_t k = j; k >= 1; --k) acc -= lrow[j * 3 + k - 1] * x[j - k];
        x[j] = acc;
      }
      for (std::size_t j = n; j-- > 0;) {
        double acc = x[j] * inv_diag[j];
        for (std::size_t k = n - 1 - j; k >= 1; --k) acc -= lcol[j * 3 + k - 1] * x[j + k];
        x[j] = acc;
      }
    }
    return;
  }
  double x1[NRHS], x2[NRHS], x3[NRHS];
  for (int r = 0; r < NRHS; ++r) {
    double* x = b[r];
    x[0] = x[0] * inv_diag[0];
    x[1] = x[1] * inv_diag[1] - lrow[3] * x[0];
    x[2] = x[2] * inv_diag[2] - lrow[7] * x[0] - lrow[6] * x[1];
    x3[r] = x[0];
    x2[r] = x[1];
    x1[r] = x[2];
  }
  for (std::size_t j = 3; j < n; ++j) {
    const double* l = lrow + j * 3;
    const double d = inv_diag[j];
    for (int r = 0; r < NRHS; ++r) {
      const double xj = b[r][j] * d - l[2] * x3[r] - l[1] * x2[r] - l[0] * x1[r];
      b[r][j] = xj;
      x3[r] = x2[r];
      x2[r] = x1[r];
      x1[r] = xj;
    }
  }
  for (int r = 0; r < NRHS; ++r) {
    double* x = b[r];
    const std::size_t m = n - 1;
    x[m] = x[m] * inv_diag[m];
    x[m - 1] = x[m - 1] * inv_diag[m - 1] - lcol[(m - 1) * 3] * x[m];
    x[m - 2] = x[m - 2] * inv_diag[m - 2] - lcol[(m - 2) * 3 + 1] * x[m] - lcol[(m - 2) * 3] * x[m - 1];
    x3[r] = x[m];
    x2[r] = x[m - 1];
    x1[r] = x[m - 2];
  }
  for (std::size_t j = n - 3; j-- > 0;) {
    const double* l = lcol + j * 3;
    const double d = inv_diag[j];
    for (int r = 0; r < NRHS; ++r) {
      const double xj = b[r][j] * d - l[2] * x3[r] - l[1] * x2[r] - l[0] * x1[r];
      b[r][j] = xj;
      x3[r] = x2[r];
      x2[r] = x1[r];
      x1[r] = xj;
    }
  }
}

class BandedCholesky final : public SpdSolver {
 public:
  void factor(const SymmetricBandMatrix& a) override {
    n_ = static_cast<int>(a.size());
    kd_ = static_cast<int>(a.bandwidth());
    factor_.assign(a.data().begin(), a.data().end());
    const int ld = kd_ + 1;
    int info = 0;
    dpbtrf_("L", &n_, &kd_, factor_.data(), &ld, &info, 1);
    if (info != 0)
      throw std::runtime_error("banded Cholesky: matrix not positive definite (LAPACK dpbtrf info " +
                               std::to_string(info) + ")");
    const auto n = static_cast<std::size_t>(n_);
    const auto kd = static_cast<std::size_t>(kd_);
    if (kd_ == 3) {
      lrow_.assign(n * kd, 0.0);
      lcol_.assign(n * kd, 0.0);
      inv_diag_.assign(n, 0.0);
      for (std::size_t j = 0; j < n; ++j) {
        inv_diag_[j] = 1.0 / factor_[j * (kd + 1)];
        for (std::size_t k = 1; k <= kd; ++k) {
          if (j >= k) lrow_[j * kd + k - 1] = factor_[k + (j - k) * (kd + 1)] * inv_diag_[j];
          if (j + k < n) lcol_[j * kd + k - 1] = factor_[k + j * (kd + 1)] * inv_diag_[j];
        }
      }
    }
  }
  void solve_in_place(std::span<double> b) const override {
    if (kd_ == 3) {
      double* rhs[1] = {b.data()};
      band3_substitute<1>(static_cast<std::size_t>(n_), lrow_.data(), lcol_.data(), inv_diag_.data(), rhs);
      return;
    }
    const int ld = kd_ + 1, nrhs = 1, ldb = n_;
    int info = 0;
    dpbtrs_("L", &n_, &kd_, &nrhs, factor_.data(), &ld, b.data(), &ldb, &info, 1);
    if (info != 0) throw std::runtime_error("banded Cholesky: dpbtrs failed");
  }
  void solve_in_place(std::span<double> b1, std::span<double> b2) const override {
    if (kd_ != 3) {
      solve_in_place(b1);
      solve_in_place(b2);
      return;
    }
    double* rhs[2] = {b1.data(), b2.data()};
    band3_substitute<2>(static_cast<std::size_t>(n_), lrow_.data(), lcol_.data(), inv_diag_.data(), rhs);
  }
  [[nodiscard]] std::string name() const override { return "banded (LAPACK dpbtrf)"; }

 private:
  int n_ = 0, kd_ = 0;
  std::vector<double> factor_, lrow_, lcol_, inv_diag_;
};

class SparseCholesky final : public SpdSolver {
 public:
  void factor(const SymmetricBandMatrix& a) override {
    const auto n = static_cast<Eigen::Index>(a.size());
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(a.size() * (a.bandwidth() + 1));
    for (std::size_t j = 0; j < a.size(); ++j)
      for (std::size_t i = j; i <= std::min(a.size() - 1, j + a.bandwidth()); ++i) {
        const double v = a(i, j);
        if (v != 0.0)
          entries.emplace_back(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j), v);
      }
    matrix_.resize(n, n);
    matrix_.setFromTriplets(entries.begin(), entries.end());
    llt_.compute(matrix_);
    if (llt_.info() != Eigen::Success)
      throw std::runtime_error("sparse Cholesky (CHOLMOD): matrix not positive definite");
  }
  void solve_in_place(std::span<double> b) const override {
    Eigen::Map<Eigen::VectorXd> v(b.data(), static_cast<Eigen::Index>(b.size()));
    const Eigen::VectorXd x = llt_.solve(v);
    v = x;
  }
  [[nodiscard]] std::string name() const override { return "sparse (CHOLMOD)"; }

 private:
  Eigen::SparseMatrix<double> matrix_;  // lower triangle
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> llt_;
};

}  // namespace

std::unique_ptr<SpdSolver> make_spd_solver(SolverKind kind) {
  if (kind == SolverKind::sparse) return std::make_unique<SparseCholesky>();
  return std::make_unique<BandedCholesky>();
}

}  // namespace trackdyn::solver
