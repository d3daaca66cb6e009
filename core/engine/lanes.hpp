// Four doubles as one AVX2 vector (GCC/clang vector extension) for the step loops' O(n) passes,
// and the two reductions both rail paths need every iteration: max |x_i| and max |x_i - y_i|.
//
// The reductions keep eight independent maxima (two vectors), so a long vector is not one chain
// of dependent max operations, and they return NaN when any input is NaN (a max would otherwise
// drop it: max(a, NaN) = a), so a non-finite state is seen by the caller's check.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

namespace trackdyn::engine::lanes {

using v4 = double __attribute__((vector_size(32)));
/// Unaligned loads and stores by memcpy (an under-aligned vector typedef is GCC-only).
inline v4 load4(const double* p) {
  v4 r;
  __builtin_memcpy(&r, p, sizeof r);
  return r;
}
inline void store4(double* p, v4 x) { __builtin_memcpy(p, &x, sizeof x); }
inline v4 abs4(v4 x) { return x < 0.0 ? -x : x; }
inline v4 max4(v4 x, v4 y) { return x > y ? x : y; }
/// The largest lane; NaN if `poison` (sum of |x| * 0 over the values seen) is not zero.
inline double reduce_max(v4 m, v4 poison) {
  if (poison[0] + poison[1] + poison[2] + poison[3] != 0.0) return std::numeric_limits<double>::quiet_NaN();
  return std::max(std::max(m[0], m[1]), std::max(m[2], m[3]));
}

/// max_i |x_i - y_i| (x, y the same length; y empty: max_i |x_i|); NaN if any term is NaN or
/// infinite. 0 for empty x.
inline double max_abs_difference(std::span<const double> x, std::span<const double> y) {
  const std::size_t n = x.size();
  const bool diff = !y.empty();
  const double* X = x.data();
  const double* Y = y.data();
  v4 m = {0.0, 0.0, 0.0, 0.0}, m2 = m, poison = m, poison2 = m;
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    v4 a = load4(X + i), b = load4(X + i + 4);
    if (diff) {
      a -= load4(Y + i);
      b -= load4(Y + i + 4);
    }
    a = abs4(a);
    b = abs4(b);
    poison += a * 0.0;
    poison2 += b * 0.0;
    m = max4(m, a);
    m2 = max4(m2, b);
  }
  m = max4(m, m2);
  poison += poison2;
  for (; i < n; ++i) {
    const double e = std::abs(diff ? X[i] - Y[i] : X[i]);
    poison[0] += e * 0.0;
    m[0] = e > m[0] ? e : m[0];
  }
  return reduce_max(m, poison);
}
inline double max_abs(std::span<const double> x) { return max_abs_difference(x, {}); }

}  // namespace trackdyn::engine::lanes
