#include "solver/spd_solver.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include <array>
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

/// Forward and backward substitution of NB independent band-3 systems in one loop, so their
/// dependency chains interleave (the group costs about as much as its longest chain).
template <std::size_t NB>
void band3_substitute_group(const std::array<const Band3Factor*, NB>& f, const std::array<double*, NB>& b) {
  std::size_t n = 0, nmin = f[0]->n;
  const double* lr[NB];
  const double* lc[NB];
  const double* dg[NB];
  double* x[NB];
  std::size_t len[NB];
  for (std::size_t k = 0; k < NB; ++k) {
    lr[k] = f[k]->lrow.data();
    lc[k] = f[k]->lcol.data();
    dg[k] = f[k]->inv_diag.data();
    x[k] = b[k];
    len[k] = f[k]->n;
    n = std::max(n, len[k]);
    nmin = std::min(nmin, len[k]);
  }
  double x1[NB] = {}, x2[NB] = {}, x3[NB] = {};
  // One row of block k: x_j = b_j / L_jj - sum_{i=1..3} (L_{j,j-+i} / L_jj) x_{j-+i}, with the three
  // previous unknowns of that block in registers; `coef` is lrow (forward) or lcol (backward).
  auto row = [&](const double* const* coef, std::size_t k, std::size_t j) {
    const double* l = coef[k] + 3 * j;
    const double xj = x[k][j] * dg[k][j] - l[2] * x3[k] - l[1] * x2[k] - l[0] * x1[k];
    x[k][j] = xj;
    x3[k] = x2[k];
    x2[k] = x1[k];
    x1[k] = xj;
  };
  auto fwd = [&](std::size_t k, std::size_t j) { row(lr, k, j); };
  auto bwd = [&](std::size_t k, std::size_t j) { row(lc, k, j); };
  for (std::size_t j = 0; j < nmin; ++j)
    for (std::size_t k = 0; k < NB; ++k) fwd(k, j);
  for (std::size_t j = nmin; j < n; ++j)
    for (std::size_t k = 0; k < NB; ++k)
      if (j < len[k]) fwd(k, j);
  for (std::size_t k = 0; k < NB; ++k) x1[k] = x2[k] = x3[k] = 0.0;
  // Backward: rows counted from each block's end, so the common part is again check-free.
  for (std::size_t r = 0; r < nmin; ++r)
    for (std::size_t k = 0; k < NB; ++k) bwd(k, len[k] - 1 - r);
  for (std::size_t r = nmin; r < n; ++r)
    for (std::size_t k = 0; k < NB; ++k)
      if (r < len[k]) bwd(k, len[k] - 1 - r);
}

/// Banded Cholesky in one block: LAPACK dpbtrf; band width 3 substitutes with the specialised
/// kernel (one chain, or two fused right-hand sides), other widths with LAPACK dpbtrs.
class BandedCholesky final : public SpdSolver {
 public:
  void factor(const SymmetricBandMatrix& a) override {
    n_ = static_cast<int>(a.size());
    kd_ = static_cast<int>(a.bandwidth());
    if (kd_ == 3) {
      f3_.factor(a, 0, a.size());
      return;
    }
    factor_.assign(a.data().begin(), a.data().end());
    const int ld = kd_ + 1;
    int info = 0;
    dpbtrf_("L", &n_, &kd_, factor_.data(), &ld, &info, 1);
    if (info != 0)
      throw std::runtime_error("banded Cholesky: matrix not positive definite (LAPACK dpbtrf info " +
                               std::to_string(info) + ")");
  }
  void solve_in_place(std::span<double> b) const override {
    if (kd_ == 3) {
      band3_substitute_group<1>({&f3_}, {b.data()});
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
    band3_substitute_group<2>({&f3_, &f3_}, {b1.data(), b2.data()});
  }
  [[nodiscard]] std::string name() const override { return "banded (LAPACK dpbtrf)"; }

 private:
  int n_ = 0, kd_ = 0;
  Band3Factor f3_;
  std::vector<double> factor_;
};

/// Band-3 SPD solve split by NS = NB - 1 separators of 3 DOFs into NB independent blocks (a
/// Schur complement / domain decomposition), so one right-hand side runs as NB interleaved
/// dependency chains:
///   y_b = A_bb^{-1} r_b (all blocks together),  x_s = S^{-1} (r_s - sum_b A_sb y_b),
///   S = A_ss - sum_b A_sb Z_b,  Z_b = A_bb^{-1} A_bs,  x_b = y_b - Z_b x_s.
/// Exact (no approximation); the extra work is O(n) updates with the Z columns, which vectorise.
template <std::size_t NB>
class SplitBandedCholesky final : public SpdSolver {
  static constexpr std::size_t NS = NB - 1;   // separators
  static constexpr std::size_t NSD = 3 * NS;  // separator DOFs

 public:
  void factor(const SymmetricBandMatrix& a) override {
    n_ = a.size();
    if (a.bandwidth() != 3 || n_ < 32 * NB)
      throw std::invalid_argument("split solver: band width 3, n >= 32 NB");
    const std::size_t interior = n_ - NSD;
    for (std::size_t k = 0, start = 0; k < NB; ++k) {
      const std::size_t len = interior / NB + (k < interior % NB ? 1 : 0);
      lo_[k] = start;
      len_[k] = len;
      start += len + (k < NS ? 3 : 0);
      if (k < NS) sep_[k] = lo_[k] + len;
    }
    for (std::size_t k = 0; k < NB; ++k) f_[k].factor(a, lo_[k], len_[k]);
    // Z columns: block k touches separator k-1 (its first rows) and k (its last rows).
    for (std::size_t k = 0; k < NB; ++k) {
      z_[k].assign(NSD * len_[k], 0.0);
      for (std::size_t c = 0; c < NSD; ++c) {
        double* z = z_[k].data() + c * len_[k];
        const std::size_t col = sep_[c / 3] + c % 3;
        bool any = false;
        for (std::size_t i = 0; i < len_[k]; ++i) {
          z[i] = a(lo_[k] + i, col);
          any = any || z[i] != 0.0;
        }
        touches_[k][c] = any;
      }
    }
    for (std::size_t c = 0; c < NSD; ++c) {
      std::array<const Band3Factor*, NB> fs;
      std::array<double*, NB> bs;
      for (std::size_t k = 0; k < NB; ++k) {
        fs[k] = &f_[k];
        bs[k] = z_[k].data() + c * len_[k];
      }
      band3_substitute_group<NB>(fs, bs);
    }
    // S = A_ss - sum_k A_sk Z_k (A_sk non-zero only within 3 rows of the separator).
    Eigen::Matrix<double, NSD, NSD> S;
    for (std::size_t r = 0; r < NSD; ++r) {
      const std::size_t row = sep_[r / 3] + r % 3;
      for (std::size_t c = 0; c < NSD; ++c) {
        double v = a(row, sep_[c / 3] + c % 3);
        for (std::size_t k = 0; k < NB; ++k)
          for (std::size_t i = 0; i < len_[k]; ++i) {
            const std::size_t gi = lo_[k] + i;
            if (gi + 3 < row || gi > row + 3) continue;
            v -= a(row, gi) * z_[k][c * len_[k] + i];
          }
        S(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = v;
      }
    }
    Eigen::LLT<Eigen::Matrix<double, NSD, NSD>> llt(S);
    if (llt.info() != Eigen::Success)
      throw std::runtime_error("banded Cholesky: matrix not positive definite");
    s_inv_ = llt.solve(Eigen::Matrix<double, NSD, NSD>::Identity());
    // Coupling of each separator row to the block rows next to it (for r_s - A_sb y_b).
    for (std::size_t r = 0; r < NSD; ++r) {
      const std::size_t row = sep_[r / 3] + r % 3;
      coupling_[r].clear();
      for (std::size_t gi = (row > 3 ? row - 3 : 0); gi <= std::min(n_ - 1, row + 3); ++gi) {
        bool is_sep = false;
        for (std::size_t j = 0; j < NS; ++j) is_sep = is_sep || (gi >= sep_[j] && gi < sep_[j] + 3);
        if (!is_sep && a(row, gi) != 0.0) coupling_[r].push_back({gi, a(row, gi)});
      }
    }
  }
  void solve_in_place(std::span<double> b) const override {
    std::array<const Band3Factor*, NB> fs;
    std::array<double*, NB> bs;
    for (std::size_t k = 0; k < NB; ++k) {
      fs[k] = &f_[k];
      bs[k] = b.data() + lo_[k];
    }
    band3_substitute_group<NB>(fs, bs);
    Eigen::Matrix<double, NSD, 1> r;
    for (std::size_t i = 0; i < NSD; ++i) {
      double v = b[sep_[i / 3] + i % 3];
      for (const auto& [gi, coef] : coupling_[i]) v -= coef * b[gi];
      r(static_cast<Eigen::Index>(i)) = v;
    }
    const Eigen::Matrix<double, NSD, 1> xs = s_inv_ * r;
    for (std::size_t k = 0; k < NB; ++k) {
      double* __restrict x = b.data() + lo_[k];
      for (std::size_t c = 0; c < NSD; ++c) {
        if (!touches_[k][c]) continue;
        const double w = xs(static_cast<Eigen::Index>(c));
        const double* __restrict z = z_[k].data() + c * len_[k];
        for (std::size_t i = 0; i < len_[k]; ++i) x[i] -= z[i] * w;
      }
    }
    for (std::size_t i = 0; i < NSD; ++i) b[sep_[i / 3] + i % 3] = xs(static_cast<Eigen::Index>(i));
  }
  [[nodiscard]] std::string name() const override {
    return "banded, " + std::to_string(NB) + " interleaved chains (LAPACK dpbtrf)";
  }

 private:
  std::size_t n_ = 0;
  std::array<std::size_t, NB> lo_{}, len_{};
  std::array<std::size_t, NS> sep_{};
  std::array<Band3Factor, NB> f_;
  std::array<std::vector<double>, NB> z_;
  std::array<std::array<bool, NSD>, NB> touches_{};
  std::array<std::vector<std::pair<std::size_t, double>>, NSD> coupling_;
  Eigen::Matrix<double, NSD, NSD> s_inv_;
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
/// Banded: the split four-chain solver for the rail's band width 3 when the system is large
/// enough, otherwise LAPACK + the single-chain kernel.
class AutoBanded final : public SpdSolver {
 public:
  void factor(const SymmetricBandMatrix& a) override {
    use_split_ = a.bandwidth() == 3 && a.size() >= 128;  // 4 blocks of >= 32 rows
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
  SplitBandedCholesky<4> split_;
  BandedCholesky plain_;
};
}  // namespace

std::unique_ptr<SpdSolver> make_spd_solver(SolverKind kind) {
  if (kind == SolverKind::sparse) return std::make_unique<SparseCholesky>();
  return std::make_unique<AutoBanded>();
}

}  // namespace trackdyn::solver
