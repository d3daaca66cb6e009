// Columns of A^{-1} for a fixed, factorised effective matrix A (the modified Newton iteration of
// both rail paths): the response Y_j = A^{-1} B_j to a wheel's shape functions B_j is then a sum
// of four stored columns instead of a banded solve per wheel and step.
//
// Each column x = A^{-1} e_c is kept between its first and last entry above 1e-17 of its largest
// (a truncation below rounding: A is dominated by a0 M, whose inverse decays geometrically from the
// diagonal). When the columns do not decay (a large time step) keeping them would cost O(n^2)
// memory: past `budget` doubles none is kept, and the caller solves for Y_j instead.
//
// Also the norm used by the a-posteriori acceptance test of the fast path: with `norm_rows` the
// DOFs where a residual can live, norm() = max over unconstrained columns c of
// sum_{i in norm_rows} |A^{-1}_ic| (A symmetric: the row sums of those rows).
#pragma once

#include "solver/spd_solver.hpp"

#include <span>
#include <vector>

namespace trackdyn::engine {

class InverseColumns {
 public:
  /// n solves with the factorised `solver` (n = constrained.size()); constrained DOFs' columns are
  /// the unit vector (their rows are identity rows of A) and carry no norm.
  void build(const solver::SpdSolver& solver, std::span<const char> constrained, std::size_t budget,
             std::span<const char> norm_rows);
  /// True when the columns are kept (within the budget).
  [[nodiscard]] bool kept() const { return kept_; }
  [[nodiscard]] double norm() const { return norm_; }
  /// y[i] += w x_c[i] over column c's window [lo_c, lo_c + len_c); widens [lo, hi) to cover it.
  void add(std::size_t c, double w, std::span<double> y, std::size_t& lo, std::size_t& hi) const {
    const double* col = values_.data() + offset_[c];
    const std::size_t first = lo_[c], len = length_[c];
    for (std::size_t i = 0; i < len; ++i) y[first + i] += w * col[i];
    lo = std::min(lo, first);
    hi = std::max(hi, first + len);
  }

 private:
  bool kept_ = false;
  double norm_ = 0.0;
  std::vector<std::size_t> lo_, offset_, length_;
  std::vector<double> values_;
};

}  // namespace trackdyn::engine
