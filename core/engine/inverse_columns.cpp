#include "engine/inverse_columns.hpp"

#include <algorithm>
#include <cmath>

namespace trackdyn::engine {

void InverseColumns::build(const solver::SpdSolver& solver, std::span<const char> constrained,
                           std::size_t budget, std::span<const char> norm_rows) {
  const std::size_t n = constrained.size();
  kept_ = true;
  norm_ = 0.0;
  lo_.assign(n, 0);
  offset_.assign(n, 0);
  length_.assign(n, 0);
  values_.clear();
  std::vector<double> x(n);
  for (std::size_t c = 0; c < n; ++c) {
    std::fill(x.begin(), x.end(), 0.0);
    x[c] = 1.0;
    if (!constrained[c]) solver.solve_in_place(x);
    double xmax = 0.0, rows = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      xmax = std::max(xmax, std::abs(x[i]));
      if (!norm_rows.empty() && norm_rows[i] && !constrained[i]) rows += std::abs(x[i]);
    }
    // Symmetric A: row sums = column sums. Constrained DOFs carry no residual (R = 0 there).
    if (!constrained[c]) norm_ = std::max(norm_, rows);
    std::size_t lo = 0, hi = n;
    while (lo < hi && std::abs(x[lo]) <= 1e-17 * xmax) ++lo;
    while (hi > lo && std::abs(x[hi - 1]) <= 1e-17 * xmax) --hi;
    if (!kept_) continue;  // over budget: only the norm is still needed
    if (values_.size() + (hi - lo) > budget) {
      kept_ = false;
      std::vector<double>().swap(values_);
      continue;
    }
    lo_[c] = lo;
    length_[c] = hi - lo;
    offset_[c] = values_.size();
    values_.insert(values_.end(), x.begin() + static_cast<std::ptrdiff_t>(lo),
                   x.begin() + static_cast<std::ptrdiff_t>(hi));
  }
}

}  // namespace trackdyn::engine
