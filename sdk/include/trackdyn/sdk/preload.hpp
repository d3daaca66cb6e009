// trackdyn SDK: the preload dependence g(P) = (1 + P/P0)^x of resilient-component laws, written once.
//
// A preload-dependent law is built from a linear *reference* law (per unit length, parameters
// k_{i,0}, c_{i,0}) whose force per unit length is p_ref. The preload P is the law's own
// instantaneous load, expressed in a documented measure:
//
//   preload_measure = "per_unit_length"      P = p            (force / support length, N/m)
//                   = "per_support"          P = l * p        (force on the support, N)
//                   = "per_reference_length" P = l_ref * p    (force on a length l_ref, N)
//
// so P = m * p with m = 1, l or l_ref. Only compression stiffens: g uses max(P, 0).
//
// Two time-domain forms (docs/design.md §6):
//   form = "incremental" (default): dp = g(P) dp_ref. The ODE dp/dp_ref = g(m p) is autonomous,
//          so it integrates exactly, with no time-step error, to
//              p = Psi(p_ref) = (P0/m) [ (1 + (1-x) m p_ref / P0)^(1/(1-x)) - 1 ]  (p_ref >= 0),
//              p = p_ref                                                       (p_ref <  0),
//          and dp/dp_ref = g(P). Small-amplitude stiffness about P: g(P) K*_ref(w) — eq. (1).
//   form = "total": p = g(m p) p_ref, solved for p by a local Newton iteration. Its
//          small-amplitude stiffness about P is g(P) K*_ref / (1 - x P / (P0 + P)).
#pragma once

#include <trackdyn/sdk/law.hpp>
#include <trackdyn/sdk/simd.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace trackdyn::sdk {

/// sum_{k=1}^{14} c[k] s^k by Estrin's scheme (dependency depth 5; Horner: 14), c[0] unused. A
/// template so that scalar and SIMD callers (T = double or simd::v4) evaluate exactly the same
/// operations, in the same order.
template <class T>
[[nodiscard, gnu::always_inline]] inline T estrin14(const double* c, T s) {
  const T s2 = s * s, s4 = s2 * s2, s8 = s4 * s4;
  const T p12 = c[1] + c[2] * s, p34 = c[3] + c[4] * s, p56 = c[5] + c[6] * s;
  const T p78 = c[7] + c[8] * s, p910 = c[9] + c[10] * s, p1112 = c[11] + c[12] * s;
  const T p1314 = c[13] + c[14] * s;
  const T q1 = p12 + p34 * s2, q2 = p56 + p78 * s2, q3 = p910 + p1112 * s2;
  const T r1 = q1 + q2 * s4, r2 = q3 + p1314 * s4;
  return s * (r1 + r2 * s8);
}

/// (1 + z)^d for |d| <= 1 without pow() where z is small: (1 + z)^d - 1 = sum_k C(d, k) z^k,
/// C(d, k) = prod_{i<k} (d - i) / k!, truncated after k = 14. |C(d, k)| <= 1 for |d| <= 1, so for
/// 0 <= z <= limit = 0.05 the remainder is below z^15 / (1 - z) < 3.3e-20, far below one ulp of
/// (1 + z)^d >= 0.95: the series and std::pow agree to rounding (a test checks <= 2 ulp). Larger z
/// (and negative z) use std::pow. Used for preload factors of a law's own, e.g. zener_extended's
/// relaxation-time factor (1 + P/P0)^dx_c.
struct PowerSeries {
  static constexpr double limit = 0.05;
  double d = 0.0;  ///< exponent, |d| <= 1
  std::array<double, 15> c{};

  PowerSeries() = default;
  explicit PowerSeries(double exponent) : d(exponent) {
    double ck = 1.0;
    for (int k = 1; k <= 14; ++k) {
      ck *= (exponent - (k - 1)) / k;
      c[static_cast<std::size_t>(k)] = ck;
    }
  }
  /// (1 + z)^d - 1 by the series: valid (to rounding) for 0 <= z <= limit.
  template <class T>
  [[nodiscard, gnu::always_inline]] inline T series_m1(T z) const {
    return estrin14(c.data(), z);
  }
  /// (1 + z)^d for z >= 0: the series up to `limit`, std::pow(1 + z, d) above.
  [[nodiscard]] double operator()(double z) const {
    return z <= limit ? 1.0 + series_m1(z) : std::pow(1.0 + z, d);
  }
};

enum class PreloadMeasure : int { per_unit_length = 0, per_support = 1, per_reference_length = 2 };
enum class PreloadForm : int { incremental = 0, total = 1 };

struct PreloadDependence {
  double P0 = 64e3;  ///< reference preload, in the unit of the measure (N/m or N)
  double x = 0.0;    ///< exponent, -
  PreloadMeasure measure = PreloadMeasure::per_unit_length;
  double reference_length = 1.0;  ///< l_ref, m (per_reference_length only)
  PreloadForm form = PreloadForm::incremental;

  /// Schema block, appended to a law's own entries with sdk::concat.
  static constexpr std::array<td_param_spec, 5> schema{
      real_param("P0", "N/m or N", "reference preload of g(P) = (1 + P/P0)^x, in the preload measure", 64e3,
                 1e-6, unbounded),
      real_param("x", "-", "preload exponent of g(P) = (1 + P/P0)^x (0: no preload dependence)", 0.0, -1.0,
                 1.0),
      choice_param("preload_measure",
                   "what P is: force per unit length (N/m), force on the support (N), or force on "
                   "reference_length (N)",
                   "per_unit_length|per_support|per_reference_length", 0),
      real_param("reference_length", "m", "length l_ref for preload_measure = per_reference_length", 1.0,
                 1e-6, unbounded),
      choice_param("form", "time-domain form: dF = g dF_ref (incremental) or F = g F_ref (total)",
                   "incremental|total", 0)};

  /// Series coefficients of y - 1 = sum_k c_k s^k (see map()), c_k = prod_{i<k} (1 - i e) / k!.
  static constexpr int series_terms = 14;  // Estrin evaluation below is written for 14
  std::array<double, series_terms + 1> series{};
  double series_limit = 0.0;  ///< the series is used for s <= series_limit
  double inv_P0 = 1.0 / 64e3;

  PreloadDependence() { prepare(); }
  /// Read the block by name from a law's parameters (its schema includes PreloadDependence::schema).
  template <class L>
  explicit PreloadDependence(const Parameters<L>& p)
      : P0(p.template get<"P0">()),
        x(p.template get<"x">()),
        measure(static_cast<PreloadMeasure>(p.template choice<"preload_measure">())),
        reference_length(p.template get<"reference_length">()),
        form(static_cast<PreloadForm>(p.template choice<"form">())) {
    if (!(P0 > 0.0)) throw InvalidParameter("P0 must be > 0");
    prepare();
  }
  /// Read the block from `values` starting at schema index `first` (the positional API).
  PreloadDependence(const Values& values, std::size_t first)
      : P0(values[first]),
        x(values[first + 1]),
        measure(static_cast<PreloadMeasure>(values.choice(first + 2))),
        reference_length(values[first + 3]),
        form(static_cast<PreloadForm>(values.choice(first + 4))) {
    if (!(P0 > 0.0)) throw InvalidParameter("P0 must be > 0");
    prepare();
  }
  void prepare() {
    inv_P0 = 1.0 / P0;
    const double e = 1.0 - x;
    series[0] = 0.0;
    double c = 1.0;
    for (int k = 1; k <= series_terms; ++k) {
      series[static_cast<std::size_t>(k)] = c;  // c_k
      c *= (1.0 - k * e) / (k + 1);
    }
    // |c_k| <= max(1, e)^(k-1) / k, so the remainder after K = 14 terms is below
    // (max(1,e) s)^15 / 15 relative to y - 1 ~ s: < 3e-21 for max(1,e) s <= 0.05.
    series_limit = 0.05 / std::max(1.0, std::abs(e));
  }

  /// m in P = m p, for a support of length l (m).
  [[nodiscard]] double measure_factor(double length) const {
    switch (measure) {
      case PreloadMeasure::per_support:
        return length;
      case PreloadMeasure::per_reference_length:
        return reference_length;
      case PreloadMeasure::per_unit_length:
        break;
    }
    return 1.0;
  }

  /// measure_factor() of four supports of lengths l (one branch for the four).
  [[nodiscard, gnu::always_inline]] inline simd::v4 measure_factor4(simd::v4 l) const {
    switch (measure) {
      case PreloadMeasure::per_support:
        return l;
      case PreloadMeasure::per_reference_length:
        return simd::splat4(reference_length);
      case PreloadMeasure::per_unit_length:
        break;
    }
    return simd::splat4(1.0);
  }

  /// g(P) = (1 + max(P,0)/P0)^x.
  [[nodiscard]] double g(double P) const { return std::pow(1.0 + std::max(P, 0.0) / P0, x); }
  /// dg/dP (0 for P < 0).
  [[nodiscard]] double dg(double P) const {
    if (P <= 0.0) return 0.0;
    return x / P0 * std::pow(1.0 + P / P0, x - 1.0);
  }

  struct Mapped {
    double p;        ///< actual force per unit length, N/m
    double dp_dref;  ///< dp / dp_ref
    bool ok;
  };

  /// y - 1 by the 14-term series (see map()), Estrin's scheme. A template so that scalar and
  /// SIMD callers (T = double or a GCC vector of doubles) evaluate exactly the same operations.
  template <class T>
  [[nodiscard, gnu::always_inline]] inline T series_ym1(T s) const {
    return estrin14(series.data(), s);
  }

  /// Map the reference force per unit length p_ref to the actual one. `p_guess` (e.g. the
  /// committed value) starts the local Newton iteration of the total form.
  [[nodiscard, gnu::always_inline]] inline Mapped map(double p_ref, double length, double p_guess) const {
    if (x == 0.0 || p_ref <= 0.0) return {p_ref, 1.0, true};
    const double m = measure_factor(length);
    const double s = m * p_ref * inv_P0;  // reference load in units of P0
    if (form == PreloadForm::incremental && s <= series_limit) {
      // y = 1 + P/P0 = (1 + e s)^(1/e), e = 1 - x; g = y^x = y / (1 + e s). Small loads: the
      // series y - 1 = sum_{k>=1} c_k s^k, c_k = prod_{i<k} (1 - i e) / k!, truncated after
      // k = 14: for max(1, e) s <= 0.05 the relative remainder is below 3e-21, far below one ulp,
      // so both branches agree to rounding (a test checks it). Away from the wheel nearly all
      // supports take this branch, several times cheaper than log1p + expm1. Estrin's scheme
      // keeps the dependency depth at 5 (Horner: 14), so consecutive supports overlap.
      const double e = 1.0 - x;
      const double ym1 = series_ym1(s);
      const double gP = (1.0 + ym1) / (1.0 + e * s);
      return {measure == PreloadMeasure::per_unit_length ? ym1 * P0 : ym1 * P0 / m, gP, true};
    }
    return map_general(p_ref, m, s, p_guess);
  }

  /// map() for four points at once (p_ref and the support lengths in the lanes), with the same
  /// operations per lane as map()'s series branch. Lanes set in `slow` need map_general (a large
  /// load, or the total form): the caller evaluates those points through its per-point path.
  struct Mapped4 {
    simd::v4 p;        ///< actual force per unit length, N/m (lanes not in `slow`)
    simd::v4 dp_dref;  ///< dp / dp_ref (lanes not in `slow`)
    simd::m4 slow;     ///< lanes map4 does not give
    /// Outputs of points i..i+3 of batch b with support lengths l and reference tangents
    /// kt = dp_ref/du (N/m^2): F = l p (N), dF/du = l (dp/dp_ref) kt (N/m), dF/dv = 0.
    [[gnu::always_inline]] inline void store(const td_batch& b, int64_t i, simd::v4 l, simd::v4 kt) const {
      simd::store4(b.force + i, l * p);
      simd::store4(b.dfdu + i, l * dp_dref * kt);
      simd::store4(b.dfdv + i, simd::splat4(0.0));
    }
  };
  [[nodiscard, gnu::always_inline]] inline Mapped4 map4(simd::v4 p_ref, simd::v4 length) const {
    using simd::v4;
    const v4 one = simd::splat4(1.0);
    if (x == 0.0) return {p_ref, one, simd::m4{}};
    const v4 m = measure_factor4(length);
    const v4 s = m * p_ref * inv_P0;
    const double e = 1.0 - x;
    const v4 ym1 = series_ym1(s);
    const v4 g_fast = (1.0 + ym1) / (1.0 + e * s);
    const v4 p_fast = measure == PreloadMeasure::per_unit_length ? ym1 * P0 : ym1 * P0 / m;
    const auto tension = p_ref <= 0.0;
    const auto compression = p_ref > 0.0;
    return {tension ? p_ref : p_fast, tension ? one : g_fast,
            form == PreloadForm::incremental ? compression & !(s <= series_limit) : compression};
  }

  /// The branches of map() for large loads (incremental, log1p/expm1) and the total form.
  [[nodiscard, gnu::noinline]] Mapped map_general(double p_ref, double m, double s, double p_guess) const {
    if (form == PreloadForm::incremental) {
      const double e = 1.0 - x;
      double ym1;
      if (e == 0.0) {
        ym1 = std::expm1(s);
      } else {
        const double base = 1.0 + e * s;
        if (!(base > 0.0)) return {0.0, 0.0, false};
        ym1 = std::expm1(std::log1p(e * s) / e);
      }
      const double gP = (1.0 + ym1) / (1.0 + e * s);
      return {ym1 * P0 / m, gP, std::isfinite(ym1)};
    }
    // total form: solve h(p) = p - g(m p) p_ref = 0 (root p* >= p_ref, unique for x < 1).
    // 1) Newton on p from max(p_guess, p_ref): quadratic, and monotone once right of the root
    //    (h is convex for 0 < x < 1).
    // 2) If an iterate lands where h' <= 0 (left of h's minimum, possible for large s), Newton on
    //    q = log(1 + P/P0): phi(q) = log(expm1(q)) - x q - log(s), phi' = e^q/(e^q - 1) - x >= 1 - x,
    //    phi concave, so it converges from any start.
    // For x >= 1 and s >= 1 there is no solution (x = 1: p = p_ref / (1 - s)): a failure.
    if (x >= 1.0 && s >= 1.0) return {0.0, 0.0, false};
    auto finish = [&](double p) -> Mapped {
      const double P = m * p;
      return {p, g(P) / (1.0 - m * dg(P) * p_ref), true};  // implicit differentiation
    };
    double p = std::max(p_guess, p_ref);
    for (int it = 0; it < 60; ++it) {
      const double P = m * p;
      const double h = p - g(P) * p_ref;
      const double dh = 1.0 - m * dg(P) * p_ref;
      if (!(dh > 0.0)) break;
      const double step = h / dh;
      p -= step;
      if (std::abs(step) <= 1e-14 * std::abs(p)) return finish(p);
    }
    const double log_s = std::log(s);
    double q = std::log1p(std::max(p, p_ref) * m * inv_P0);
    for (int it = 0; it < 200; ++it) {
      const double em1 = std::expm1(q);
      const double phi = std::log(em1) - x * q - log_s;
      const double dphi = (em1 + 1.0) / em1 - x;
      if (!(dphi > 0.0) || !std::isfinite(phi)) return {0.0, 0.0, false};
      double step = phi / dphi;
      if (q - step <= 0.0) step = 0.5 * q;  // stay in q > 0 (P > 0)
      q -= step;
      if (std::abs(step) <= 1e-13 * q) return finish(P0 * std::expm1(q) / m);
    }
    return {0.0, 0.0, false};
  }

  /// Small-amplitude factor about a static force per unit length p_static: K* = factor * K*_ref.
  [[nodiscard]] double small_signal_factor(double p_static, double length) const {
    const double P = measure_factor(length) * p_static;
    const double gP = g(P);
    if (form == PreloadForm::incremental || P <= 0.0) return gP;
    return gP / (1.0 - x * P / (P0 + P));
  }
};

}  // namespace trackdyn::sdk
