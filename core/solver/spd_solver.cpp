#include "solver/spd_solver.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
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

/// Forward (L y = b) and backward (L^T x = y) substitution for band width 3 with the band Cholesky factor
/// held pre-scaled by the pivots: lrow[j][k-1] = L(j, j-k) / L(j,j), lcol[j][k-1] = L(j+k, j) / L(j,j),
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

/// Pre-scaled band-3 Cholesky factor of one block (see band3_substitute).
struct Band3Factor {
  std::size_t n = 0;
  std::vector<double> lrow, lcol, inv_diag;

  void factor(const SymmetricBandMatrix& a, std::size_t first, std::size_t count) {
    n = count;
    const std::size_t kd = 3, ld = kd + 1;
    std::vector<double> ab(ld * n, 0.0);
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t k = 0; k <= kd && j + k < n; ++k) ab[k + j * ld] = a(first + j + k, first + j);
    int nn = static_cast<int>(n), kk = 3, ldab = 4, info = 0;
    dpbtrf_("L", &nn, &kk, ab.data(), &ldab, &info, 1);
    if (info != 0)
      throw std::runtime_error("banded Cholesky: matrix not positive definite (LAPACK dpbtrf info " +
                               std::to_string(info + static_cast<int>(first)) + ")");
    lrow.assign(n * kd, 0.0);
    lcol.assign(n * kd, 0.0);
    inv_diag.assign(n, 0.0);
    for (std::size_t j = 0; j < n; ++j) {
      inv_diag[j] = 1.0 / ab[j * ld];
      for (std::size_t k = 1; k <= kd; ++k) {
        if (j >= k) lrow[j * kd + k - 1] = ab[k + (j - k) * ld] * inv_diag[j];
        if (j + k < n) lcol[j * kd + k - 1] = ab[k + j * ld] * inv_diag[j];
      }
    }
  }
};

/// Forward and backward substitution of two independent band-3 systems in one loop: the two
/// dependency chains interleave, so the pair costs about as much as one (latency-bound) chain.
/// Coefficients outside a block are stored as zero, so the first rows need no special case.
void band3_substitute_pair(const Band3Factor& f1, double* __restrict b1, const Band3Factor& f2,
                           double* __restrict b2) {
  const std::size_t n = std::max(f1.n, f2.n);
  double a1 = 0, a2 = 0, a3 = 0, c1 = 0, c2 = 0, c3 = 0;  // x[j-1..j-3] of each system
  for (std::size_t j = 0; j < n; ++j) {
    if (j < f1.n) {
      const double* l = f1.lrow.data() + 3 * j;
      const double xj = b1[j] * f1.inv_diag[j] - l[2] * a3 - l[1] * a2 - l[0] * a1;
      b1[j] = xj;
      a3 = a2;
      a2 = a1;
      a1 = xj;
    }
    if (j < f2.n) {
      const double* l = f2.lrow.data() + 3 * j;
      const double xj = b2[j] * f2.inv_diag[j] - l[2] * c3 - l[1] * c2 - l[0] * c1;
      b2[j] = xj;
      c3 = c2;
      c2 = c1;
      c1 = xj;
    }
  }
  a1 = a2 = a3 = c1 = c2 = c3 = 0;
  for (std::size_t r = 0; r < n; ++r) {
    if (r < f1.n) {
      const std::size_t j = f1.n - 1 - r;
      const double* l = f1.lcol.data() + 3 * j;
      const double xj = b1[j] * f1.inv_diag[j] - l[2] * a3 - l[1] * a2 - l[0] * a1;
      b1[j] = xj;
      a3 = a2;
      a2 = a1;
      a1 = xj;
    }
    if (r < f2.n) {
      const std::size_t j = f2.n - 1 - r;
      const double* l = f2.lcol.data() + 3 * j;
      const double xj = b2[j] * f2.inv_diag[j] - l[2] * c3 - l[1] * c2 - l[0] * c1;
      b2[j] = xj;
      c3 = c2;
      c2 = c1;
      c1 = xj;
    }
  }
}

/// Band-3 SPD solve split at a separator of 3 DOFs into two independent halves (a Schur
/// complement / domain decomposition), so one right-hand side runs as two interleaved chains:
///   A = [A11 A1s 0; As1 Ass As2; 0 A2s A22],  y_i = A_ii^{-1} b_i (together),
///   x_s = S^{-1} (b_s - As1 y1 - As2 y2),  S = Ass - As1 Z1 - As2 Z2,  Z_i = A_ii^{-1} A_is,
///   x_i = y_i - Z_i x_s.
/// Exact (no approximation); the extra work is two 3-column updates of O(n), which vectorise.
class SplitBandedCholesky final : public SpdSolver {
 public:
  void factor(const SymmetricBandMatrix& a) override {
    n_ = a.size();
    if (a.bandwidth() != 3 || n_ < 64)
      throw std::invalid_argument("split solver needs band width 3, n >= 64");
    n1_ = (n_ - 3) / 2;
    s0_ = n1_;
    n2_ = n_ - n1_ - 3;
    f1_.factor(a, 0, n1_);
    f2_.factor(a, s0_ + 3, n2_);
    // Z_i = A_ii^{-1} A_is, solved column by column with the pair kernel.
    z1_.assign(3 * n1_, 0.0);
    z2_.assign(3 * n2_, 0.0);
    for (std::size_t c = 0; c < 3; ++c) {
      double* z1 = z1_.data() + c * n1_;
      double* z2 = z2_.data() + c * n2_;
      for (std::size_t i = 0; i < n1_; ++i) z1[i] = a(i, s0_ + c);
      for (std::size_t i = 0; i < n2_; ++i) z2[i] = a(s0_ + 3 + i, s0_ + c);
      band3_substitute_pair(f1_, z1, f2_, z2);
    }
    // Coupling rows (only the 3 DOFs next to the separator on each side are non-zero).
    for (std::size_t r = 0; r < 3; ++r)
      for (std::size_t k = 0; k < 3; ++k) {
        c1_[r][k] = a(s0_ + r, n1_ - 3 + k);  // A_s1 restricted to the last 3 rows of block 1
        c2_[r][k] = a(s0_ + r, s0_ + 3 + k);  // A_s2 restricted to the first 3 rows of block 2
      }
    double S[3][3];
    for (std::size_t r = 0; r < 3; ++r)
      for (std::size_t c = 0; c < 3; ++c) {
        double v = a(s0_ + r, s0_ + c);
        for (std::size_t k = 0; k < 3; ++k) {
          v -= c1_[r][k] * z1_[c * n1_ + n1_ - 3 + k];
          v -= c2_[r][k] * z2_[c * n2_ + k];
        }
        S[r][c] = v;
      }
    // S is SPD (a Schur complement of an SPD matrix): invert by Cholesky.
    Eigen::Matrix3d Sm;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) Sm(r, c) = S[r][c];
    Eigen::LLT<Eigen::Matrix3d> llt(Sm);
    if (llt.info() != Eigen::Success)
      throw std::runtime_error("banded Cholesky: matrix not positive definite");
    const Eigen::Matrix3d Si = llt.solve(Eigen::Matrix3d::Identity());
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) s_inv_[r][c] = Si(r, c);
  }
  void solve_in_place(std::span<double> b) const override {
    double* b1 = b.data();
    double* bs = b.data() + s0_;
    double* b2 = b.data() + s0_ + 3;
    band3_substitute_pair(f1_, b1, f2_, b2);
    double r[3];
    for (std::size_t i = 0; i < 3; ++i) {
      double v = bs[i];
      for (std::size_t k = 0; k < 3; ++k) v -= c1_[i][k] * b1[n1_ - 3 + k] + c2_[i][k] * b2[k];
      r[i] = v;
    }
    double xs[3];
    for (std::size_t i = 0; i < 3; ++i)
      xs[i] = s_inv_[i][0] * r[0] + s_inv_[i][1] * r[1] + s_inv_[i][2] * r[2];
    const double* __restrict z10 = z1_.data();
    const double* __restrict z11 = z1_.data() + n1_;
    const double* __restrict z12 = z1_.data() + 2 * n1_;
    for (std::size_t i = 0; i < n1_; ++i) b1[i] -= z10[i] * xs[0] + z11[i] * xs[1] + z12[i] * xs[2];
    const double* __restrict z20 = z2_.data();
    const double* __restrict z21 = z2_.data() + n2_;
    const double* __restrict z22 = z2_.data() + 2 * n2_;
    for (std::size_t i = 0; i < n2_; ++i) b2[i] -= z20[i] * xs[0] + z21[i] * xs[1] + z22[i] * xs[2];
    bs[0] = xs[0];
    bs[1] = xs[1];
    bs[2] = xs[2];
  }
  [[nodiscard]] std::string name() const override { return "banded, split in two chains (LAPACK dpbtrf)"; }

 private:
  std::size_t n_ = 0, n1_ = 0, n2_ = 0, s0_ = 0;
  Band3Factor f1_, f2_;
  std::vector<double> z1_, z2_;
  double c1_[3][3]{}, c2_[3][3]{}, s_inv_[3][3]{};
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
        if (v != 0.0) entries.emplace_back(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j), v);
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

namespace {
/// Banded: the split two-chain solver for the rail's band width 3 when the system is large
/// enough, otherwise LAPACK + the single-chain kernel.
class AutoBanded final : public SpdSolver {
 public:
  void factor(const SymmetricBandMatrix& a) override {
    use_split_ = a.bandwidth() == 3 && a.size() >= 64;
    if (use_split_)
      split_.factor(a);
    else
      plain_.factor(a);
  }
  void solve_in_place(std::span<double> b) const override {
    if (use_split_)
      split_.solve_in_place(b);
    else
      plain_.solve_in_place(b);
  }
  void solve_in_place(std::span<double> b1, std::span<double> b2) const override {
    if (use_split_) {
      split_.solve_in_place(b1);
      split_.solve_in_place(b2);
    } else {
      plain_.solve_in_place(b1, b2);
    }
  }
  [[nodiscard]] std::string name() const override { return use_split_ ? split_.name() : plain_.name(); }

 private:
  bool use_split_ = false;
  SplitBandedCholesky split_;
  BandedCholesky plain_;
};
}  // namespace

std::unique_ptr<SpdSolver> make_spd_solver(SolverKind kind) {
  if (kind == SolverKind::sparse) return std::make_unique<SparseCholesky>();
  return std::make_unique<AutoBanded>();
}

}  // namespace trackdyn::solver
