// Comparing two traces of the same quantity in tests. Traces of different lengths are never the
// same trace (one run stopped early or ran on): every measure is then +infinity, so a comparison
// `measure < tolerance` fails instead of looking at the overlap only.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace trackdyn::testing {

/// max_i |x_i|.
inline double max_abs(const std::vector<double>& x) {
  double m = 0.0;
  for (double v : x) m = std::max(m, std::abs(v));
  return m;
}

/// max_i |x_i - reference_i|; +infinity when the lengths differ or either trace is empty.
inline double max_abs_diff(const std::vector<double>& reference, const std::vector<double>& x) {
  if (reference.size() != x.size() || reference.empty()) return std::numeric_limits<double>::infinity();
  double d = 0.0;
  for (std::size_t i = 0; i < reference.size(); ++i) d = std::max(d, std::abs(x[i] - reference[i]));
  return d;
}

/// max_i |x_i - reference_i| / max_i |reference_i|; +infinity when the lengths differ, either trace
/// is empty, or the reference is zero while x is not (0 for two zero traces).
inline double max_rel_diff(const std::vector<double>& reference, const std::vector<double>& x) {
  const double d = max_abs_diff(reference, x);
  if (d == 0.0) return 0.0;
  return d / max_abs(reference);
}

/// sqrt(sum_i (x_i - reference_i)^2 / sum_i reference_i^2), the normalised RMS difference;
/// +infinity when the lengths differ, either trace is empty, or the reference is zero while x is
/// not (0 for two zero traces).
inline double nrms_diff(const std::vector<double>& reference, const std::vector<double>& x) {
  if (reference.size() != x.size() || reference.empty()) return std::numeric_limits<double>::infinity();
  double d = 0.0, r = 0.0;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    d += (x[i] - reference[i]) * (x[i] - reference[i]);
    r += reference[i] * reference[i];
  }
  if (d == 0.0) return 0.0;
  return r > 0.0 ? std::sqrt(d / r) : std::numeric_limits<double>::infinity();
}

}  // namespace trackdyn::testing
