// bouc_wen: the Bouc-Wen hysteretic support, per unit length: a rate-independent hysteretic
// element z in parallel with a spring and a dashpot, optionally preload dependent.
//
// References: R. Bouc, "Forced vibration of mechanical systems with hysteresis", Proc. 4th
// Conference on Nonlinear Oscillation, Prague (1967); Y.-K. Wen, "Method for random vibration of
// hysteretic systems", J. Engineering Mechanics Division (ASCE) 102 (1976) 249-263.
//
//   p_ref = alpha k u + (1 - alpha) k z + c v                                  (N/m)
//   dz/du = A - (beta sign(du z) + gamma) |z|^n,   A = 1                        (z in m)
// A = 1 because the law is redundant otherwise (A, beta, gamma, k scale into each other: with
// z' = z / A the law is the same with k' = A k, beta' = A^(n-1)... up to a change of z's unit).
// Relations: gamma <= beta (the branch towards z = 0 is at least as stiff as the initial one,
// which keeps every loop dissipative) and -gamma < beta (beta + gamma > 0: z is bounded by
// z_max = (beta + gamma)^(-1/n)).
//
// Update over a step (rate independent: it depends on du = u - u_n only, not on dt or v). With
// d = sign(du), s = |du| and w = d z (z seen in the direction of motion) the law is
// dw/ds = 1 - (beta sign(w) + gamma)|w|^n, the same ODE for both directions:
//   n = 1 (exact): piecewise linear ODEs, dw/ds = 1 - c w with c = beta + gamma for w >= 0 and
//     c = beta - gamma for w < 0, so w(s) = w0 + (1 - c w0) s phi(c s), phi(x) = (1 - e^-x)/x;
//     a step that crosses w = 0 is split there, at s* = ln(1 + (beta - gamma)|w0|)/(beta - gamma).
//   n != 1: the Dormand-Prince 5(4) Runge-Kutta pair in s with step-size control (local error
//     <= 1e-13 z_max, steps <= 0.1 z_max / n): |z - z_exact| <= 1e-10 z_max per update
//     (tests/laws/test_bouc_wen.cpp measures it against the closed-form branches of n = 2).
// Tangent: dz/du = dw/ds at the end of the step, 1 - (beta sign(du z) + gamma)|z|^n (the exact
// derivative of the exact update); at a hold (du = 0) the mean of the two one-sided slopes,
// 1 - gamma |z|^n. F = l Psi(p_ref), dF/du = l (dp/dp_ref) k (alpha + (1 - alpha) dz/du),
// dF/dv = l (dp/dp_ref) c. Preload: trackdyn/sdk/preload.hpp (x = 0: none), as friction_zener.
//
// K*(w; P) = l G(P) (k + i w c): a vanishing loop has dz/du = 1 (z = 0 is the centre of every
// steady loop). First harmonic of the steady loop under u = u0 + a sin(w t) (harmonic_stiffness):
// z oscillates between -z_a and z_a, with z_a from the loading branch covering 2a, and
//   K = l G(P) [alpha k + (1 - alpha) k K_z(a) + i w c],
//   K_z = (2 / (pi a)) int_{-pi/2}^{pi/2} z(theta) (sin theta + i cos theta) d theta,
// z(theta) the loading branch from (-a, -z_a), by Gauss-Legendre (32 nodes on each side of the
// branch's zero crossing, where z is smooth); for n = 1
//   ln(1 + (beta - gamma) z_a)/(beta - gamma) - ln(1 - (beta + gamma) z_a)/(beta + gamma) = 2a.
// The steady loop is the same about any u0 (z forgets the offset), so K does not depend on the
// static deflection, only on G(P).
//
// State per point: { u_n (m), z (m), p_n (N/m) }.
#include <trackdyn/sdk/law.hpp>
#include <trackdyn/sdk/preload.hpp>
#include <trackdyn/sdk/simd.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <numbers>

namespace {

using namespace trackdyn::sdk;

/// (1 - e^-x) / x = sum_{k>=0} (-x)^k / (k + 1)! below x = 0.05, by Horner's scheme on the 13
/// terms k <= 12 (remainder < 1e-19 relative). A template so that the per-point update and the
/// batch path (T = simd::v4) evaluate exactly the same operations (no multiply-add contraction).
template <class T>
[[gnu::always_inline]] inline T phi_series(T x) {
  static constexpr std::array<double, 13> c = [] {
    std::array<double, 13> out{};
    double factorial = 1.0;
    for (std::size_t k = 0; k < out.size(); ++k) {
      factorial *= static_cast<double>(k + 1);
      out[k] = (k % 2 == 0 ? 1.0 : -1.0) / factorial;
    }
    return out;
  }();
  T r = x * 0.0 + c[12];
  for (std::size_t k = 12; k-- > 0;) r = simd::no_contract(r * x) + c[k];
  return r;
}
constexpr double kPhiSeriesLimit = 0.05;

/// (1 - e^-x) / x for x >= 0 (1 at x = 0): the series below 0.05, -expm1(-x)/x above.
inline double phi(double x) { return x < kPhiSeriesLimit ? phi_series(x) : -std::expm1(-x) / x; }

/// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_N from Chebyshev guesses).
template <int N>
struct GaussLegendre {
  std::array<double, N> x{}, w{};
  GaussLegendre() {
    for (int i = 0; i < N; ++i) {
      double t = std::cos(std::numbers::pi * (i + 0.75) / (N + 0.5));
      double dp = 1.0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1.0, p1 = t;
        for (int k = 2; k <= N; ++k) {
          const double p2 = ((2.0 * k - 1.0) * t * p1 - (k - 1.0) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = N * (t * p1 - p0) / (t * t - 1.0);
        const double dt = p1 / dp;
        t -= dt;
        if (std::abs(dt) <= 1e-16) break;
      }
      x[static_cast<std::size_t>(i)] = t;
      w[static_cast<std::size_t>(i)] = 2.0 / ((1.0 - t * t) * dp * dp);
    }
  }
};

/// The hysteretic variable: dw/ds = 1 - (beta sign(w) + gamma)|w|^n (see the header).
struct Hysteresis {
  double beta = 0.0, gamma = 0.0, n = 1.0;
  double c_load = 0.0, c_unload = 0.0;  ///< beta + gamma, beta - gamma
  double z_max = 0.0;                   ///< (beta + gamma)^(-1/n), m
  double h_max = 0.0;                   ///< largest Runge-Kutta step, m
  bool linear = true;                   ///< n = 1

  Hysteresis() = default;
  Hysteresis(double b, double g, double exponent)
      : beta(b),
        gamma(g),
        n(exponent),
        c_load(b + g),
        c_unload(b - g),
        z_max(std::pow(b + g, -1.0 / exponent)),
        h_max(0.1 * std::pow(b + g, -1.0 / exponent) / exponent),
        linear(exponent == 1.0) {}

  struct Step {
    double z;     ///< m
    double dzdu;  ///< -
  };

  /// z after du from z0, and dz/du (the mean of the one-sided slopes at du = 0).
  [[nodiscard]] Step step(double z0, double du) const {
    if (du == 0.0) return {z0, 1.0 - gamma * (linear ? std::abs(z0) : std::pow(std::abs(z0), n))};
    const double d = du > 0.0 ? 1.0 : -1.0, s = std::abs(du);
    const double w0 = d * z0;
    double w;
    if (linear) {
      // c = beta + gamma on the branch away from z = 0, beta - gamma towards it (as lanes()).
      const double c = w0 >= 0.0 ? c_load : c_unload;
      w = w0 + simd::no_contract(simd::no_contract((1.0 - simd::no_contract(c * w0)) * s) * phi(c * s));
      if (w0 < 0.0 && w > 0.0) {  // crossed w = 0: the rest of the step on the loading branch
        const double s0 = c_unload > 0.0 ? std::log1p(-c_unload * w0) / c_unload : -w0;
        const double r = std::max(s - s0, 0.0);
        w = r * phi(c_load * r);
      }
    } else {
      w = integrate(w0, s);
    }
    return {d * w, g(w)};
  }

  /// w after a distance s from w0 (n != 1): the Dormand-Prince 5(4) pair with step-size control,
  /// local error <= 1e-13 z_max per step (first step min(s, h_max)). |w|^n is not smooth at w = 0
  /// (for non-integer n its derivatives are singular there, for integer n >= 2 a higher one jumps):
  /// the control shortens the steps there instead of losing accuracy.
  [[nodiscard]] double integrate(double w0, double s) const {
    const double tol = 1e-13 * z_max;
    double w = w0, left = s, h = std::min(s, h_max);
    for (int it = 0; it < 100000 && left > 0.0; ++it) {
      h = std::min(h, left);
      const double k1 = g(w);
      const double k2 = g(w + h * (k1 / 5.0));
      const double k3 = g(w + h * (3.0 / 40.0 * k1 + 9.0 / 40.0 * k2));
      const double k4 = g(w + h * (44.0 / 45.0 * k1 - 56.0 / 15.0 * k2 + 32.0 / 9.0 * k3));
      const double k5 = g(w + h * (19372.0 / 6561.0 * k1 - 25360.0 / 2187.0 * k2 + 64448.0 / 6561.0 * k3 -
                                   212.0 / 729.0 * k4));
      const double k6 = g(w + h * (9017.0 / 3168.0 * k1 - 355.0 / 33.0 * k2 + 46732.0 / 5247.0 * k3 +
                                   49.0 / 176.0 * k4 - 5103.0 / 18656.0 * k5));
      const double next = w + h * (35.0 / 384.0 * k1 + 500.0 / 1113.0 * k3 + 125.0 / 192.0 * k4 -
                                   2187.0 / 6784.0 * k5 + 11.0 / 84.0 * k6);
      const double k7 = g(next);
      const double err =
          std::abs(h * ((35.0 / 384.0 - 5179.0 / 57600.0) * k1 + (500.0 / 1113.0 - 7571.0 / 16695.0) * k3 +
                        (125.0 / 192.0 - 393.0 / 640.0) * k4 + (-2187.0 / 6784.0 + 92097.0 / 339200.0) * k5 +
                        (11.0 / 84.0 - 187.0 / 2100.0) * k6 - 1.0 / 40.0 * k7));
      if (err <= tol || h <= 1e-12 * z_max) {
        w = next;
        left -= h;
      }
      h *= std::clamp(0.9 * std::pow(tol / std::max(err, 1e-300), 0.2), 0.2, 5.0);
      h = std::min(h, h_max);
    }
    return w;
  }

  /// dw/ds = 1 - (beta sign(w) + gamma)|w|^n.
  [[nodiscard]] double g(double w) const {
    const double m = std::abs(w);
    const double p = linear ? m : std::pow(m, n);
    return w >= 0.0 ? 1.0 - simd::no_contract(c_load * p) : 1.0 + simd::no_contract(c_unload * p);
  }

  /// step() for n = 1 on four points at once (simd.hpp): du = u - u_n and z0 in the lanes; the
  /// same operations as step() per lane. Lanes set in `slow` are not given: a hold (du = 0), a long
  /// step (c s beyond the series of phi) or one that crosses z = 0 (they take step()).
  struct Step4 {
    simd::v4 z, dzdu;
    simd::m4 slow;
  };
  [[nodiscard, gnu::always_inline]] inline Step4 step4(simd::v4 z0, simd::v4 du) const {
    using simd::no_contract;
    using simd::v4;
    const v4 one = simd::splat4(1.0);
    const v4 d = du > 0.0 ? one : -one;
    const v4 s = d * du, w0 = d * z0;
    const auto away = w0 >= 0.0;
    const v4 c = away ? simd::splat4(c_load) : simd::splat4(c_unload);
    const v4 x = c * s;
    const v4 w = w0 + no_contract(no_contract((1.0 - no_contract(c * w0)) * s) * phi_series(x));
    const auto ahead = w >= 0.0;
    const v4 m = ahead ? w : -w;
    const v4 g_w = ahead ? 1.0 - no_contract(c_load * m) : 1.0 + no_contract(c_unload * m);
    return {d * w, g_w, (du == 0.0) | !(x < kPhiSeriesLimit) | ((w0 < 0.0) & (w > 0.0))};
  }

  /// Amplitude z_a of the steady loop of displacement amplitude a: the loading branch from -z_a
  /// reaches z_a after 2a.
  [[nodiscard]] double loop_amplitude(double a) const {
    if (linear) {
      // q = -ln(1 - c_load z): q / c_load + ln(1 + c_unload z)/c_unload = 2a, monotone in q;
      // bracketed Newton on q in [0, 2 a c_load] (z = -expm1(-q)/c_load never rounds to z_max).
      const auto z_of = [&](double q) { return -std::expm1(-q) / c_load; };
      const auto unload = [&](double z) { return c_unload > 0.0 ? std::log1p(c_unload * z) / c_unload : z; };
      double lo = 0.0, hi = 2.0 * a * c_load, q = std::min(hi, 2.0 * a * c_load);
      for (int it = 0; it < 200; ++it) {
        const double z = z_of(q);
        const double F = q / c_load + unload(z) - 2.0 * a;
        (F > 0.0 ? hi : lo) = q;
        const double dF = 1.0 / c_load + std::exp(-q) / (c_load * (1.0 + c_unload * z));
        double next = q - F / dF;
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
        if (std::abs(next - q) <= 1e-15 * std::max(q, 1e-300) || hi - lo <= 1e-15 * hi) return z_of(next);
        q = next;
      }
      return z_of(q);
    }
    // n != 1: the root of z_a - step(-z_a, 2a) on (0, z_max) (negative at 0, positive at z_max),
    // regula falsi (Illinois).
    const auto f = [&](double za) { return za - step(-za, 2.0 * a).z; };
    return root(f, 0.0, z_max * (1.0 - 1e-12), std::min(a, z_max) * 1e-15);
  }

  /// Where the loading branch from -z_a crosses z = 0: the distance s* from its start.
  [[nodiscard]] double crossing(double za, double a) const {
    if (linear) return c_unload > 0.0 ? std::log1p(c_unload * za) / c_unload : za;
    const auto f = [&](double s) { return step(-za, s).z; };
    return root(f, 0.0, 2.0 * a, a * 1e-15);
  }

  /// A root of f (f(lo) < 0 < f(hi)) by the Illinois variant of regula falsi.
  template <class F>
  static double root(F f, double lo, double hi, double tol) {
    double flo = f(lo), fhi = f(hi);
    if (!(flo < 0.0)) return lo;
    if (!(fhi > 0.0)) return hi;
    int side = 0;
    for (int it = 0; it < 200 && hi - lo > tol; ++it) {
      const double x = (lo * fhi - hi * flo) / (fhi - flo);
      const double fx = f(x);
      if (fx == 0.0) return x;
      if (fx < 0.0) {
        lo = x;
        flo = fx;
        if (side == -1) fhi *= 0.5;
        side = -1;
      } else {
        hi = x;
        fhi = fx;
        if (side == 1) flo *= 0.5;
        side = 1;
      }
    }
    return 0.5 * (lo + hi);
  }

  /// K_z(a) = (2/(pi a)) int z (sin + i cos) over the loading branch (1 for a -> 0).
  [[nodiscard]] std::complex<double> describing_function(double a) const {
    if (!(a > 0.0)) return {1.0, 0.0};
    static const GaussLegendre<32> gl;
    const double pi = std::numbers::pi;
    const double za = loop_amplitude(a);
    const double t_star = std::asin(std::clamp(crossing(za, a) / a - 1.0, -1.0, 1.0));
    std::complex<double> sum = 0.0;
    for (const auto& [lo, hi] : {std::pair{-0.5 * pi, t_star}, std::pair{t_star, 0.5 * pi}}) {
      const double half = 0.5 * (hi - lo), mid = 0.5 * (hi + lo);
      for (std::size_t i = 0; i < gl.x.size(); ++i) {
        const double t = mid + half * gl.x[i];
        const double z = step(-za, a * (1.0 + std::sin(t))).z;
        sum += half * gl.w[i] * z * std::complex<double>(std::sin(t), std::cos(t));
      }
    }
    return 2.0 / (pi * a) * sum;
  }
};

constexpr std::array<td_param_spec, 6> own_schema{
    real_param("k", "N/m^2", "small-amplitude stiffness per unit length (alpha k + (1 - alpha) k)", 80e6, 0.0,
               unbounded),
    real_param("alpha", "-",
               "share of k in the elastic spring: post-yield stiffness ratio (1: no hysteresis)", 0.5, 0.0,
               1.0),
    real_param("beta", "1/m^n", "shape of the hysteresis: with gamma, z_max = (beta + gamma)^(-1/n)", 6e3,
               0.0, unbounded),
    real_param("gamma", "1/m^n", "shape of the hysteresis (gamma <= beta, -gamma < beta)", 4e3, -unbounded,
               unbounded),
    real_param("n", "-", "sharpness of the yield (1: exact update; larger: sharper)", 1.0, 1.0, 10.0),
    real_param("c", "N s/m^2", "viscous damping per unit length (parallel dashpot)", 0.0, 0.0, unbounded)};

struct BoucWen {
  static constexpr const char* name = "bouc_wen";
  static constexpr const char* summary =
      "Bouc-Wen hysteretic support: spring alpha k + hysteretic element (1 - alpha) k z + dashpot, per unit "
      "length; rate independent; optional g(P)";
  static constexpr const char* equations =
      "p_ref = alpha k u + (1 - alpha) k z + c v (N/m);  dz/du = 1 - (beta sign(du z) + gamma)|z|^n\n"
      "  (A = 1; z in m, bounded by z_max = (beta + gamma)^(-1/n); gamma <= beta, -gamma < beta)\n"
      "update from du = u - u_n (rate independent): n = 1 exact (w = sign(du) z:\n"
      "  w' = w0 + (1 - c w0) s (1 - e^(-c s))/(c s), c = beta + gamma (w >= 0), beta - gamma (w < 0),\n"
      "  split at w = 0); n != 1 Dormand-Prince 5(4), local error <= 1e-13 z_max\n"
      "tangent dz/du = 1 - (beta sign(du z) + gamma)|z|^n at the end; at a hold 1 - gamma |z|^n (mean)\n"
      "preload: p = Psi(p_ref) (incremental, dp = g(P) dp_ref) or p = g(m p) p_ref (total),\n"
      "  g(P) = (1 + max(P,0)/P0)^x, P = m p (x = 0: p = p_ref)\n"
      "support force F = l p (N); u: deflection (m, + = compression), l: support length (m)\n"
      "K*(w;P) = l G(P) (k + i w c) (vanishing loops: dz/du = 1), e^{+iwt}\n"
      "first harmonic of the steady loop, amplitude a: K = l G(P) [alpha k + (1 - alpha) k K_z(a) + i w c],\n"
      "  K_z = (2/(pi a)) int z (sin + i cos) over the loading branch from (-a, -z_a) to (a, z_a);\n"
      "  n = 1: ln(1 + (beta-gamma) z_a)/(beta-gamma) - ln(1 - (beta+gamma) z_a)/(beta+gamma) = 2a";
  static constexpr auto schema = concat(own_schema, PreloadDependence::schema);
  static constexpr std::array<td_relation, 2> relations{
      {{"gamma <= beta", "the branch towards z = 0 is at least as stiff as the initial one: loops dissipate"},
       {"-gamma < beta", "beta + gamma > 0: the hysteretic variable is bounded by (beta + gamma)^(-1/n)"}}};
  static constexpr std::array<const char*, 3> state_names{"u_n", "z", "p_n"};

  double k, alpha, c;
  double k_el, k_hys;  ///< alpha k, (1 - alpha) k
  Hysteresis hysteresis;
  PreloadDependence preload;

  explicit BoucWen(const Parameters<BoucWen>& p)
      : k(p.get<"k">()),
        alpha(p.get<"alpha">()),
        c(p.get<"c">()),
        k_el(alpha * k),
        k_hys((1.0 - alpha) * k),
        hysteresis(p.get<"beta">(), p.get<"gamma">(), p.get<"n">()),
        preload(p) {}

  [[nodiscard]] int state_size() const { return 3; }
  void init_state(double /*length*/, double* state) const { std::fill(state, state + 3, 0.0); }

  [[nodiscard]] bool evaluate(Point& p) const {
    const double u_n = p.committed[0], z_n = p.committed[1];
    const Hysteresis::Step h = hysteresis.step(z_n, p.u - u_n);
    using simd::no_contract;
    const double p_ref = no_contract(k_el * p.u) + no_contract(k_hys * h.z) + no_contract(c * p.v);
    const auto mapped = preload.map(p_ref, p.length, p.committed[2]);
    p.trial[0] = p.u;
    p.trial[1] = h.z;
    p.trial[2] = mapped.p;
    p.force = p.length * mapped.p;
    p.dfdu = p.length * mapped.dp_dref * (k_el + no_contract(k_hys * h.dzdu));
    p.dfdv = p.length * mapped.dp_dref * c;
    return mapped.ok;
  }

  /// The same update four points at a time for n = 1 (Hysteresis::step4, PreloadDependence::map4);
  /// holds, long steps, crossings of z = 0, large loads, the total form and n != 1 go through
  /// evaluate(). Every operation is evaluate()'s, in the same order and without contraction, so
  /// the results are identical bit for bit (tests/laws/test_bouc_wen.cpp).
  [[nodiscard]] int64_t evaluate_batch(const td_batch& b) const {
    using namespace trackdyn::sdk::simd;
    const auto lanes = [&](int64_t i) -> m4 {
      if (!hysteresis.linear) return splat4(0.0) == splat4(0.0);  // every lane per point
      const double* cm = b.committed + 3 * i;
      const v4 u = load4(b.u + i), v = load4(b.v + i), l = load4(b.length + i);
      const Hysteresis::Step4 h = hysteresis.step4(gather4(cm + 1, 3), u - gather4(cm, 3));
      const v4 p_ref = no_contract(k_el * u) + no_contract(k_hys * h.z) + no_contract(c * v);
      const auto mapped = preload.map4(p_ref, l);
      const v4 ldp = l * mapped.dp_dref;
      store4(b.force + i, l * mapped.p);
      store4(b.dfdu + i, ldp * (k_el + no_contract(k_hys * h.dzdu)));
      store4(b.dfdv + i, ldp * c);
      double* t = b.trial + 3 * i;
      scatter4(t, 3, u);
      scatter4(t + 1, 3, h.z);
      scatter4(t + 2, 3, mapped.p);
      return h.slow | mapped.slow;
    };
    return batch4(b, lanes, [&](Point& p) { return evaluate(p); });
  }

  [[nodiscard]] std::complex<double> complex_stiffness(double omega, double static_force,
                                                       double length) const {
    return length * preload.small_signal_factor(static_force / length, length) *
           std::complex<double>(k, omega * c);
  }

  [[nodiscard]] std::complex<double> harmonic_stiffness(double omega, double static_force, double amplitude,
                                                        double length) const {
    if (!std::isfinite(amplitude) || amplitude < 0.0)
      throw InvalidParameter("bouc_wen: the amplitude must be finite and >= 0");
    return length * preload.small_signal_factor(static_force / length, length) *
           (k_el + k_hys * hysteresis.describing_function(amplitude) + std::complex<double>(0.0, omega * c));
  }
};

}  // namespace

TRACKDYN_PLUGIN(
    "trackdyn.bouc_wen", "1.0.0",
    "Bouc-Wen hysteretic support (rate-independent hysteresis with an elastic spring and a dashpot)", BoucWen)
