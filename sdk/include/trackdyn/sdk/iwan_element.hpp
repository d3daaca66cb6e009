// trackdyn SDK: an Iwan (distributed-friction, Masing) element -- n = 16 Jenkins elements in
// parallel, each a linear spring in series with a Coulomb slider, with a log-logistic
// distribution of slip displacements -- written once for every law that uses it
// (plugins/zener_extended): its exact discrete update, its virgin curve and the closed-form
// describing function of its steady loop. It gives Payne-type amplitude softening: the storage
// stiffness falls along a sigmoid in log amplitude from k (small amplitudes) to 0, with a loss
// peak near the knee, as the Kraus model G'(a) = G'inf + (G'0 - G'inf) / (1 + (a/a_c)^(2m))
// describes such data.
//
// References: W. D. Iwan, "A distributed-element model for hysteresis and its steady-state
// dynamic response", J. Appl. Mech. 33 (1966) 893-900; T. K. Caughey, "Sinusoidal excitation of a
// system with bilinear hysteresis", J. Appl. Mech. 27 (1960) 640-643 (the describing function of
// one Jenkins element); G. Masing (1926, the reversal rule); G. Kraus, "Mechanical losses in
// carbon-black-filled rubbers", J. Appl. Polym. Sci.: Appl. Polym. Symp. 39 (1984) 75-92; A. R.
// Payne, "The dynamic properties of carbon black-loaded natural rubber vulcanizates", J. Appl.
// Polym. Sci. 6 (1962) 57-63; Abramowitz & Stegun, Handbook of Mathematical Functions, Table 25.4
// (Gauss-Legendre nodes).
//
// Units and signs: everything per unit length of support. u deflection (m, + = compression),
// force F (N/m, + = compressive), stiffness k (N/m^2), slip displacements (m); complex stiffness
// N/m^2, e^{+i w t} (Im K >= 0: the element dissipates).
//
// Parameters: k > 0 the initial (small-amplitude) stiffness of the whole element, delta_c > 0 the
// median slip displacement (half of k belongs to elements slipping below it), m > 0 the
// sharpness. The continuous element: stiffness density over the slip displacement delta with
// cumulative distribution Q(delta) = 1 / (1 + (delta/delta_c)^(-2m)) (log-logistic of shape 2m:
// ln(delta/delta_c) is logistic with standard deviation pi/(2m sqrt 3)). Discretised by
// Gauss-Legendre quadrature in q = Q(delta) on (0, 1) with n = 16 nodes:
//   element j: stiffness k_j = k w_j / 2, slip displacement delta_j = delta_c ((1+x_j)/(1-x_j))^(1/(2m))
// (x_j, w_j the 16-point Gauss-Legendre nodes and weights on (-1, 1)); sum k_j = k. Measured
// against the continuous element (tests/laws/test_iwan_element.cpp, amplitudes 1e-4..1e4 delta_c):
// max |k'_16 - k'| and |k''_16 - k''| = 0.67 % and 0.82 % of k at m = 0.2, 0.44 / 0.56 % at
// m = 0.3, 0.26 / 0.36 % at m = 0.5, 0.16 / 0.13 % at m = 1, 0.03 % at m = 5 -- largest where the
// smallest or the largest element starts to slip.
// Against Kraus' storage curve 1/(1 + (a/a_c)^(2 m_K)) (over a_c/100..100 a_c): the 16 elements come
// within 1.1 % of k at m_K = 0.3 (m = 0.325, delta_c = 0.41 a_c), 0.9 % at m_K = 0.5 (m = 0.55,
// delta_c = 0.43 a_c) and 1.2 % at m_K = 0.7 (m = 0.85): m ~ m_K for broad curves, and the storage
// halves at a ~ 2.3 delta_c. The loss peaks near the knee, at a ~ 3 delta_c, with k''max = 0.13 k
// (m = 0.5); its flanks rise as a^(2m) and fall as a^-min(2m, 1) (Masing: the loss follows the
// storage deficit), steeper than Kraus' loss model (a^+-m), whose peak height is a free parameter.
//
// Jenkins element j (state: its spring's elongation z_j, m; slider force k_j delta_j):
//   F_j = k_j z_j,  |z_j| <= delta_j.
// Discrete update (exact: the element is rate independent and piecewise linear in u):
//   z_j = clamp(z_j,n + (u - u_n), -delta_j, delta_j),   F = sum_j k_j z_j,
//   dF/du = sum_j k_j s_j,  s_j = 1 (sticking: the clamp leaves z_j), 0 (slipping: clamped), and
//   at a hold (u = u_n) 1/2 for an element at its limit (|z_j| = delta_j): the mean of its
//   one-sided slopes 0 and k_j, what a central difference sees, as Berg's element at a hold.
// Virgin state z = 0; virgin curve F_v(u) = sum_j k_j clamp(u, -delta_j, delta_j). Reversals follow
// Masing's rule by construction: from a reversal (u_r, F_r) reached from the virgin state, the
// branch is F = F_r - 2 F_v((u_r - u)/2) (closed loops: the parallel elements remember every
// reversal, the "perfect memory" of the Iwan model).
// Steady loop under u = u0 + a sin(w t), about any offset u0 and after any history: after the
// first cycle each element with delta_j >= a sticks (stiffness k_j, no loss) and each with
// delta_j < a runs its symmetric loop (shakedown in one cycle). Its describing function (Caughey):
//   a <= delta:  k' = k_j,  k'' = 0;
//   a >  delta:  k' = (k_j / pi) (phi - sin(2 phi)/2),  cos phi = 1 - 2 delta/a  (phi in (0, pi]),
//                k'' = W / (pi a^2) = (4 k_j delta / (pi a)) (1 - delta/a),
//                W = 4 k_j delta (a - delta) (the loop area, J/m);
// summed over the elements (phi = 2 asin(sqrt(delta/a)), no cancellation as a -> delta). The mean
// force of the steady loop is 0 for the slipping elements and history dependent (the offset the
// preload left) for the sticking ones.
//
// State: 16 doubles {z_1..z_16} (m), ordered by delta_j ascending. k = 0 switches the element off.
// Thread safety: an immutable value type; every member function is const and pure.
#pragma once

#include <trackdyn/sdk/simd.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <numbers>
#if defined(__AVX__)
#include <immintrin.h>
#endif

namespace trackdyn::sdk {

class IwanElement {
 public:
  static constexpr int elements = 16;
  static constexpr int state_size = elements;  ///< {z_1..z_16}, m

  /// The 16-point Gauss-Legendre nodes on (-1, 1), ascending, and their weights (A&S Table 25.4).
  static constexpr std::array<double, elements> gauss_nodes{
      -0.9894009349916499325962, -0.9445750230732325760780, -0.8656312023878317438805,
      -0.7554044083550030338951, -0.6178762444026437484467, -0.4580167776572273863424,
      -0.2816035507792589132305, -0.0950125098376374401853, 0.0950125098376374401853,
      0.2816035507792589132305,  0.4580167776572273863424,  0.6178762444026437484467,
      0.7554044083550030338951,  0.8656312023878317438805,  0.9445750230732325760780,
      0.9894009349916499325962};
  static constexpr std::array<double, elements> gauss_weights{
      0.0271524594117540948518, 0.0622535239386478928628, 0.0951585116824927848099, 0.1246289712555338720525,
      0.1495959888165767320815, 0.1691565193950025381893, 0.1826034150449235888668, 0.1894506104550684962854,
      0.1894506104550684962854, 0.1826034150449235888668, 0.1691565193950025381893, 0.1495959888165767320815,
      0.1246289712555338720525, 0.0951585116824927848099, 0.0622535239386478928628, 0.0271524594117540948518};

  IwanElement() = default;
  /// k >= 0 (N/m^2, 0: no element), delta_c > 0 (m), m > 0 (-). The caller validates them.
  IwanElement(double k, double delta_c, double m) : k_(k), delta_c_(delta_c), m_(m) {
    for (int j = 0; j < elements; ++j) {
      const double x = gauss_nodes[static_cast<std::size_t>(j)];
      stiffness_[static_cast<std::size_t>(j)] = 0.5 * k * gauss_weights[static_cast<std::size_t>(j)];
      slip_[static_cast<std::size_t>(j)] = delta_c * std::pow((1.0 + x) / (1.0 - x), 0.5 / m);
      neg_slip_[static_cast<std::size_t>(j)] = -slip_[static_cast<std::size_t>(j)];
    }
  }

  [[nodiscard]] double k() const { return k_; }
  [[nodiscard]] double delta_c() const { return delta_c_; }
  [[nodiscard]] double m() const { return m_; }
  [[nodiscard]] bool active() const { return k_ > 0.0; }
  /// k_j (N/m^2) and delta_j (m) of the Jenkins elements, delta ascending.
  [[nodiscard]] const std::array<double, elements>& stiffness() const { return stiffness_; }
  [[nodiscard]] const std::array<double, elements>& slip() const { return slip_; }

  /// The virgin state (every spring unstretched).
  static void init_state(double* state) { std::fill(state, state + state_size, 0.0); }

  struct Result {
    double force;  ///< F, N/m
    double slope;  ///< dF/du of the update, N/m^2
  };

  /// The update from the committed state (16 doubles) by du = u - u_n (m); writes the trial state
  /// (may not alias the committed one). Exact; pure. Four elements per vector operation, two
  /// accumulators; a sticking element is one the clamp leaves alone (slope k_j), a slipping one
  /// is clamped (0); at a hold (du = 0) an element at its limit has the one-sided slopes 0 and k_j,
  /// and counts k_j/2. Partial: force and slope as four partial sums, F = (F[0] + F[1]) + (F[2] +
  /// F[3]) (update() sums them; a batch of four points sums four partials at once, sum4()).
  struct Partial {
    simd::v4 force, slope;
  };
  [[nodiscard, gnu::always_inline]] inline Partial update_partial(const double* committed, double du,
                                                                  double* trial) const {
    using namespace simd;
    const v4 d = splat4(du), zero{};
    v4 f[2] = {zero, zero}, s[2] = {zero, zero};
    for (int c = 0; c < elements; c += 4) {
      const v4 z = load4(committed + c) + d;
      const v4 lim = load4(slip_.data() + c), neg = load4(neg_slip_.data() + c);
      const v4 k = load4(stiffness_.data() + c);
      const v4 zc = clamp(z, neg, lim);
      store4(trial + c, zc);
      const int acc = (c / 4) & 1;
      f[acc] += k * zc;
      s[acc] += zc == z ? k : zero;
    }
    Partial r{f[0] + f[1], s[0] + s[1]};
    if (du == 0.0) {
      v4 at_limit = zero;
      for (int c = 0; c < elements; c += 4) {
        const v4 z = load4(committed + c);
        const v4 lim = load4(slip_.data() + c), neg = load4(neg_slip_.data() + c);
        const m4 limit = (z == lim) | (z == neg);
        at_limit += limit ? load4(stiffness_.data() + c) : zero;
      }
      r.slope -= 0.5 * at_limit;
    }
    return r;
  }
  [[nodiscard, gnu::always_inline]] inline Result update(const double* committed, double du,
                                                         double* trial) const {
    const Partial p = update_partial(committed, du, trial);
    return {(p.force[0] + p.force[1]) + (p.force[2] + p.force[3]),
            (p.slope[0] + p.slope[1]) + (p.slope[2] + p.slope[3])};
  }
  /// Lane q = (x_q[0] + x_q[1]) + (x_q[2] + x_q[3]): four partial sums reduced at once, in
  /// update()'s order (bit for bit).
  [[nodiscard, gnu::always_inline]] static inline simd::v4 sum4(simd::v4 x0, simd::v4 x1, simd::v4 x2,
                                                                simd::v4 x3) {
    simd::transpose4(x0, x1, x2, x3);
    return (x0 + x1) + (x2 + x3);
  }

  /// clamp(z, lo, hi) lane by lane, as (lo > z ? lo : z) then (hi < . ? hi : .): one vmaxpd and one
  /// vminpd where AVX is there (the same selections, NaN included), else the selects.
  [[nodiscard, gnu::always_inline]] static inline simd::v4 clamp(simd::v4 z, simd::v4 lo, simd::v4 hi) {
#if defined(__AVX__)
    return reinterpret_cast<simd::v4>(
        _mm256_min_pd(reinterpret_cast<__m256d>(hi),
                      _mm256_max_pd(reinterpret_cast<__m256d>(lo), reinterpret_cast<__m256d>(z))));
#else
    const simd::v4 t = z < lo ? lo : z;
    return hi < t ? hi : t;
#endif
  }

  /// The virgin curve F_v(u) = sum_j k_j clamp(u, -delta_j, delta_j) (N/m) and its slope (N/m^2,
  /// one-sided from above at a kink), the force after a monotonic load from the virgin state.
  [[nodiscard]] Result virgin(double u) const {
    Result r{0.0, 0.0};
    for (int j = 0; j < elements; ++j) {
      const double lim = slip_[static_cast<std::size_t>(j)], k = stiffness_[static_cast<std::size_t>(j)];
      r.force += k * std::clamp(u, -lim, lim);
      r.slope += std::abs(u) < lim ? k : 0.0;
    }
    return r;
  }

  /// The mean force (N/m) of the steady loops of amplitude a (m) about the mean deflection u0 (m),
  /// reached by a monotonic preload from the virgin state and then cycling (either direction
  /// first, displacement or force control: while the mean deflection creeps, it creeps one way),
  /// and its slope in u0 (N/m^2): the sliding elements (delta_j < a) run symmetric loops with mean
  /// force 0, each sticking one holds z_j = clamp(u0, -(delta_j - a), delta_j - a) on average (its
  /// spring follows u from its last slip, at the top of the preload's last cycle):
  ///   F_mean(u0, a) = sum_{delta_j >= a} k_j clamp(u0, -(delta_j - a), delta_j - a).
  /// a = 0: the virgin curve.
  [[nodiscard]] Result steady_mean(double u0, double amplitude) const {
    const double a = std::abs(amplitude);
    Result r{0.0, 0.0};
    for (int j = 0; j < elements; ++j) {
      const double lim = slip_[static_cast<std::size_t>(j)] - a, k = stiffness_[static_cast<std::size_t>(j)];
      if (!(lim >= 0.0)) continue;
      r.force += k * std::clamp(u0, -lim, lim);
      r.slope += std::abs(u0) < lim ? k : 0.0;
    }
    return r;
  }

  /// The describing function of one Jenkins element of unit stiffness and slip displacement
  /// delta at amplitude a (Caughey): {k'/k, k''/k}.
  [[nodiscard]] static std::complex<double> jenkins(double amplitude, double delta) {
    const double a = std::abs(amplitude);
    if (!(a > delta)) return {1.0, 0.0};
    const double r = delta / a;                                          // in (0, 1)
    const double phi = 2.0 * std::asin(std::sqrt(r));                    // cos phi = 1 - 2r
    const double sc = 2.0 * std::sqrt(r * (1.0 - r)) * (1.0 - 2.0 * r);  // sin phi cos phi = sin(2 phi)/2
    return {(phi - sc) / std::numbers::pi, 4.0 / std::numbers::pi * r * (1.0 - r)};
  }

  /// The describing function K(a) = k' + i k'' (N/m^2, e^{+i w t}) of the steady loop of
  /// amplitude a (m), about any offset: rate independent; K(a) = k for a <= min delta_j.
  [[nodiscard]] std::complex<double> describing_function(double amplitude) const {
    std::complex<double> K{0.0, 0.0};
    if (!active()) return K;
    for (int j = 0; j < elements; ++j)
      K += stiffness_[static_cast<std::size_t>(j)] * jenkins(amplitude, slip_[static_cast<std::size_t>(j)]);
    return K;
  }

  /// The loop area of the steady loop of amplitude a (J/m per cycle): sum_j 4 k_j delta_j (a - delta_j)+.
  [[nodiscard]] double loop_energy(double amplitude) const {
    const double a = std::abs(amplitude);
    double W = 0.0;
    for (int j = 0; j < elements; ++j) {
      const double lim = slip_[static_cast<std::size_t>(j)];
      if (a > lim) W += 4.0 * stiffness_[static_cast<std::size_t>(j)] * lim * (a - lim);
    }
    return W;
  }

 private:
  double k_ = 0.0, delta_c_ = 1.0, m_ = 1.0;
  std::array<double, elements> stiffness_{}, slip_{}, neg_slip_{};
};

}  // namespace trackdyn::sdk
