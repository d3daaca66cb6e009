// fractional_zener: a spring in parallel with a fractional element c D^alpha (fractional Kelvin),
// optionally in series with a spring (fractional Zener), with the preload dependence g(P) of
// zener_preload (trackdyn/sdk/preload.hpp). See README.md next to this file for the equations,
// units, parameters, references and verification.
//
// Reference (unit-length) law, D^alpha the Caputo/Grunwald-Letnikov derivative from a virgin
// (zero) past, 0 < alpha < 1:
//   variant = kelvin:  p_ref = k_0 u + c_0 D^alpha u                          K*_ref = k + c (iw)^alpha
//   variant = zener :  p_ref = k_s (u - q) = k_0 q + c_0 D^alpha q            K*_ref = k_s K_K / (k_s + K_K)
// (q: deflection of the fractional Kelvin element, K_K = k + c (iw)^alpha).
//
// method = soe (default): (iw)^alpha ~ a_0 + sum_j a_j iw/(iw + r_j) on a band [band_low, band_high]:
//   modes - 1 poles r_j log-uniform on [w_lo/10, 10 w_hi], one far pole 1e3 w_hi, residues a_j >= 0
//   (and a spring term a_0 >= 0) by non-negative least squares of the relative error on the band.
//   Every mode is a Maxwell branch dz_j/dt = dx/dt - r_j z_j (x = u or q), integrated with the
//   trapezoidal rule: z_j' = A_j z_j + B_j (x' - x), A_j = (1 - r_j h/2)/(1 + r_j h/2),
//   B_j = 1/(1 + r_j h/2). D^alpha x ~ a_0 x + sum_j a_j z_j. State: {x_n, p_n, s_1..s_N} with the
//   mode forces s_j = c_0 a_j z_j (N/m).
// method = grunwald: D^alpha x_{n+1} ~ h^-alpha sum_{k=0}^{M} w_k x_{n+1-k},
//   w_0 = 1, w_k = w_{k-1} (1 - (alpha+1)/k), with the last M = memory_steps values kept in the
//   state (full memory while the run has <= M steps). State: {h, p_n, x_n, ..., x_{n-M+1}}.
// Preload: p = Psi(p_ref) (incremental) or p = g(m p) p_ref (total), F = l p; K* = l G(P) K*_ref.
#include <trackdyn/sdk/law.hpp>
#include <trackdyn/sdk/preload.hpp>
#include <trackdyn/sdk/simd.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace trackdyn::sdk;

constexpr int kMaxModes = 32;
constexpr std::array<int, 6> kModeChoices{8, 12, 16, 20, 24, 32};
/// Largest relative error of the fitted soe kernel on the band that an instance accepts.
constexpr double kMaxKernelError = 2e-2;

constexpr std::array<td_param_spec, 10> own_schema{
    required_real("k_0", "N/m^2", "parallel spring per unit length at P = 0", 0.0, unbounded),
    required_real("c_0", "N s^alpha/m^2",
                  "coefficient of the fractional element c D^alpha per unit length at P = 0", 0.0, unbounded),
    required_real("alpha", "-", "order of the fractional derivative", 0.01, 0.99),
    choice_param("variant", "kelvin: k + c D^alpha; zener: k_series_0 in series with (k + c D^alpha)",
                 "kelvin|zener", 0),
    real_param("k_series_0", "N/m^2", "series spring per unit length at P = 0 (variant = zener only, > 0)",
               0.0, 0.0, unbounded),
    choice_param("method",
                 "time integration of D^alpha: soe (sum of exponentials, modes + 2 doubles per support) or "
                 "grunwald (Grunwald-Letnikov reference, memory_steps + 2 doubles per support)",
                 "soe|grunwald", 0),
    choice_param("modes", "exponential modes of the soe kernel", "8|12|16|20|24|32", 2),
    real_param("band_low", "Hz", "lower end of the band on which the soe kernel matches (i w)^alpha", 0.1,
               1e-4, 1e4),
    real_param("band_high", "Hz", "upper end of that band (>= 10 band_low)", 2000.0, 1e-2, 1e6),
    real_param("memory_steps", "-",
               "past values kept by method = grunwald (an integer; full memory while a run has at most this "
               "many steps)",
               4096.0, 8.0, 1048576.0)};

/// (i w)^alpha, e^{+iwt}.
std::complex<double> i_omega_pow(double omega, double alpha) {
  const double half_pi = 0.5 * std::numbers::pi;
  return std::polar(std::pow(std::abs(omega), alpha), (omega < 0.0 ? -1.0 : 1.0) * alpha * half_pi);
}

/// The sum-of-exponentials kernel: (iw)^alpha ~ a0 + sum_j a[j] iw/(iw + r[j]).
struct SoeKernel {
  std::array<double, kMaxModes> r{}, a{};
  double a0 = 0.0;
  double max_error = 0.0;  ///< max relative error over the band (checked on 100 points per decade)
};

/// Least squares min |A_P z - b| over the columns P of A (m rows, column-major), by Householder QR.
/// False when a column is numerically dependent on the others (relative pivot below 1e-13).
bool least_squares(const std::vector<double>& A, const std::vector<double>& b, std::size_t m,
                   const std::vector<std::size_t>& P, std::vector<double>& z) {
  const std::size_t n = P.size();
  std::vector<double> Q(m * n), y(b);
  for (std::size_t k = 0; k < n; ++k)
    std::copy_n(A.begin() + static_cast<std::ptrdiff_t>(P[k] * m), m,
                Q.begin() + static_cast<std::ptrdiff_t>(k * m));
  std::vector<double> diag(n);
  for (std::size_t k = 0; k < n; ++k) {
    double* q = Q.data() + k * m;
    double norm2 = 0.0, col2 = 0.0;
    for (std::size_t i = k; i < m; ++i) norm2 += q[i] * q[i];
    for (std::size_t i = 0; i < m; ++i) col2 += q[i] * q[i];
    const double norm = std::sqrt(norm2);
    if (!(norm > 1e-13 * std::sqrt(col2))) return false;
    const double d = q[k] > 0.0 ? -norm : norm;  // R_kk
    q[k] -= d;                                   // v = x - d e_k, |v|^2 = 2 norm (norm + |x_k|)
    const double vv = 2.0 * norm * (norm + std::abs(q[k] + d));
    for (std::size_t j = k + 1; j < n; ++j) {
      double* a = Q.data() + j * m;
      double dot = 0.0;
      for (std::size_t i = k; i < m; ++i) dot += q[i] * a[i];
      const double f = 2.0 * dot / vv;
      for (std::size_t i = k; i < m; ++i) a[i] -= f * q[i];
    }
    double dot = 0.0;
    for (std::size_t i = k; i < m; ++i) dot += q[i] * y[i];
    const double f = 2.0 * dot / vv;
    for (std::size_t i = k; i < m; ++i) y[i] -= f * q[i];
    diag[k] = d;
  }
  z.assign(n, 0.0);
  for (std::size_t k = n; k-- > 0;) {
    double s = y[k];
    for (std::size_t j = k + 1; j < n; ++j) s -= Q[j * m + k] * z[j];
    z[k] = s / diag[k];
  }
  return true;
}

/// Non-negative least squares min |A x - b|, x >= 0 (Lawson & Hanson 1974, ch. 23, algorithm
/// NNLS), every subproblem solved by least_squares(). A: m rows, n columns, column-major.
std::vector<double> nnls(const std::vector<double>& A, const std::vector<double>& b, std::size_t m,
                         std::size_t n) {
  std::vector<double> x(n, 0.0), zP;
  std::vector<char> in(n, 0), excluded(n, 0);
  double bnorm = 0.0;
  for (const double v : b) bnorm += v * v;
  const double tol = 1e-12 * std::sqrt(bnorm);
  std::vector<double> residual(b);
  const auto gradient = [&](std::size_t j) {  // (A^T (b - A x))_j
    double g = 0.0;
    for (std::size_t i = 0; i < m; ++i) g += A[j * m + i] * residual[i];
    return g;
  };
  const auto update_residual = [&]() {
    residual = b;
    for (std::size_t j = 0; j < n; ++j)
      if (x[j] != 0.0)
        for (std::size_t i = 0; i < m; ++i) residual[i] -= A[j * m + i] * x[j];
  };
  for (std::size_t outer = 0; outer < 3 * n; ++outer) {
    std::size_t t = n;
    double best = tol;
    for (std::size_t j = 0; j < n; ++j) {
      if (in[j] || excluded[j]) continue;
      const double g = gradient(j);
      if (g > best) {
        best = g;
        t = j;
      }
    }
    if (t == n) break;
    in[t] = 1;
    for (std::size_t inner = 0; inner < 3 * n; ++inner) {
      std::vector<std::size_t> P;
      for (std::size_t j = 0; j < n; ++j)
        if (in[j]) P.push_back(j);
      if (!least_squares(A, b, m, P, zP)) {  // dependent on the active columns: never again
        in[t] = 0;
        excluded[t] = 1;
        break;
      }
      std::vector<double> z(n, 0.0);
      for (std::size_t k = 0; k < P.size(); ++k) z[P[k]] = zP[k];
      bool positive = true;
      for (const std::size_t j : P) positive = positive && z[j] > 0.0;
      if (positive) {
        x = z;
        break;
      }
      // step from x towards z until the first active variable reaches zero; it leaves the set
      double step = 1.0;
      std::size_t q = n;
      for (const std::size_t j : P) {
        if (z[j] > 0.0) continue;
        const double s = x[j] / (x[j] - z[j]);
        if (s < step) {
          step = s;
          q = j;
        }
      }
      for (const std::size_t j : P) x[j] += step * (z[j] - x[j]);
      if (q < n) x[q] = 0.0;
      for (const std::size_t j : P)
        if (x[j] <= 0.0) {
          x[j] = 0.0;
          in[j] = 0;
        }
    }
    update_residual();
  }
  return x;
}

/// Fit the kernel: columns [1, iw/(iw + r_j)], rows Re and Im on `per_decade` log-uniform
/// frequencies per decade of [w_lo, w_hi], each divided by |w|^alpha (relative error), target
/// e^{i alpha pi/2}; columns scaled to unit norm for the solve.
SoeKernel fit_soe(double alpha, double w_lo, double w_hi, int modes, double per_decade = 30.0) {
  SoeKernel k;
  const auto nm = static_cast<std::size_t>(modes);
  const double y_a = std::log(w_lo / 10.0), y_b = std::log(10.0 * w_hi);
  for (std::size_t j = 0; j + 1 < nm; ++j)
    k.r[j] = std::exp(y_a + (y_b - y_a) * static_cast<double>(j) / static_cast<double>(nm - 2));
  k.r[nm - 1] = 1e3 * w_hi;
  const std::size_t n = nm + 1;  // column 0: the spring term
  const double decades = std::log10(w_hi / w_lo);
  const auto freqs = static_cast<std::size_t>(std::max(21.0, std::ceil(per_decade * decades) + 1.0));
  const std::size_t m = 2 * freqs;
  std::vector<double> A(m * n), b(m);
  const std::complex<double> target = std::polar(1.0, 0.5 * alpha * std::numbers::pi);
  for (std::size_t i = 0; i < freqs; ++i) {
    const double w = w_lo * std::pow(w_hi / w_lo, static_cast<double>(i) / static_cast<double>(freqs - 1));
    const double scale = std::pow(w, -alpha);
    A[2 * i] = scale;
    A[2 * i + 1] = 0.0;
    for (std::size_t j = 0; j < nm; ++j) {
      const std::complex<double> iw(0.0, w);
      const std::complex<double> c = scale * iw / (iw + k.r[j]);
      A[(j + 1) * m + 2 * i] = c.real();
      A[(j + 1) * m + 2 * i + 1] = c.imag();
    }
    b[2 * i] = target.real();
    b[2 * i + 1] = target.imag();
  }
  std::vector<double> norm(n, 0.0);
  for (std::size_t j = 0; j < n; ++j) {
    for (std::size_t i = 0; i < m; ++i) norm[j] += A[j * m + i] * A[j * m + i];
    norm[j] = std::sqrt(norm[j]);
    for (std::size_t i = 0; i < m; ++i) A[j * m + i] /= norm[j];
  }
  const std::vector<double> x = nnls(A, b, m, n);
  k.a0 = x[0] / norm[0];
  for (std::size_t j = 0; j < nm; ++j) k.a[j] = x[j + 1] / norm[j + 1];
  const auto check = static_cast<std::size_t>(std::max(101.0, std::ceil(100.0 * decades) + 1.0));
  for (std::size_t i = 0; i < check; ++i) {
    const double w = w_lo * std::pow(w_hi / w_lo, static_cast<double>(i) / static_cast<double>(check - 1));
    const std::complex<double> iw(0.0, w);
    std::complex<double> K = k.a0;
    for (std::size_t j = 0; j < nm; ++j) K += k.a[j] * iw / (iw + k.r[j]);
    const std::complex<double> exact = i_omega_pow(w, alpha);
    k.max_error = std::max(k.max_error, std::abs(K - exact) / std::abs(exact));
  }
  return k;
}

using simd::load4;
using simd::shuffle4;
using simd::store4;
using simd::v4;

/// Per-time-step coefficients of the soe update (computed once per batch). The state holds the
/// mode forces s_j = c a_j z_j (N/m), so that s_j' = A_j s_j + (c a_j B_j) dx and
/// c sum_j a_j z_j' = H + Phi dx with H = sum_j A_j s_j.
struct SoeStep {
  alignas(32) std::array<double, kMaxModes> A{}, cB{};       // A_j, c a_j B_j
  double Phi = 0.0;                                          // c sum a_j B_j, N/m^2
  double Kp = 0.0;                                           // k_eff + Phi
  double ks_inv_den = 0.0, inv_ks = 0.0, tangent_ref = 0.0;  // zener: k_s/(k_s + Kp), 1/k_s
};

struct FractionalZener {
  static constexpr const char* name = "fractional_zener";
  static constexpr const char* summary =
      "fractional Kelvin (k + c D^alpha) or fractional Zener (series spring) law with preload-dependent "
      "parameters; sum-of-exponentials or Grunwald-Letnikov time integration";
  static constexpr const char* equations =
      "kelvin: p_ref = k_0 u + c_0 D^alpha u;  zener: p_ref = k_series_0 (u - q) = k_0 q + c_0 D^alpha q\n"
      "  K*_ref = K_K = k_0 + c_0 (iw)^alpha (kelvin), k_s K_K/(k_s + K_K) (zener); e^{+iwt}, 0 < alpha < 1\n"
      "method = soe: (iw)^alpha ~ a_0 + sum_j a_j iw/(iw + r_j) (j = 1..modes, a_j >= 0 fitted on\n"
      "  [band_low, band_high]); each mode dz/dt = dx/dt - r z by the trapezoidal rule (x = u or q)\n"
      "method = grunwald: D^alpha x_n ~ dt^-alpha sum_{k<=memory_steps} w_k x_{n-k}, w_k = "
      "w_{k-1}(1-(alpha+1)/k)\n"
      "preload: all parameters scale with g(P) = (1 + max(P,0)/P0)^x, as zener_preload:\n"
      "  p = (P0/m) [(1 + (1-x) m p_ref/P0)^(1/(1-x)) - 1] (incremental), p = g(m p) p_ref (total)\n"
      "support force F = l p (N); u: deflection (m, + = compression), l: support length (m)\n"
      "K*(w;P) = l G(P) K*_ref(w) with the soe kernel for method = soe, G = g(P) (incremental),\n"
      "  g(P)/(1 - x P/(P0+P)) (total)";
  static constexpr auto schema = concat(own_schema, PreloadDependence::schema);
  // For fits (abi.h): the exponent of g(P) when the preload varies; the fractional order broadens
  // a Zener's relaxation (frequency dependence); it contains zener_preload as alpha -> 1; a fit
  // through K* may use the exact Grunwald kernel (the same (i w)^alpha, no kernel fit per create).
  static constexpr std::array<td_extension, 2> extensions{
      {{"baseline", "preload_exponent", "x", "x=0", "preload",
        "the exponent of g(P) = (1 + P/P0)^x is fitted whenever the preload varies"},
       {"frequency_dependence", "fractional_order", "alpha,k_series_0", "", "",
        "a fractional order alpha < 1: a relaxation broader than one Zener corner (Cole-Cole)"}}};
  static constexpr std::array<td_nesting, 1> nestings{{{"zener_preload",
                                                        "variant = zener as alpha -> 1: k_series_0 = k1 + "
                                                        "k2, k_0 = k1 (k1 + k2)/k2, relaxation time c2/k2"}}};
  static constexpr const char* fit_choices = "method=grunwald";
  /// zener_preload (k1_0, k2_0, c2_0, P0, x, preload_measure, reference_length, form) as variant
  /// zener at the order alpha in `values`: k_s = k1 + k2, k_0 = k1 k_s / k2, and c_0 keeping the
  /// Zener's corner 1/tau, tau = c2/k2: c_0 = tau^alpha (k_0 + k_s) (exactly the Zener at alpha = 1).
  static void from_nested(int, const double* zener, double* values) {
    const double k1 = zener[0], k2 = zener[1], c2 = zener[2];
    if (!(k2 > 0.0) || !(c2 > 0.0))
      throw InvalidParameter("from_nested: zener_preload needs k2_0 > 0 and c2_0 > 0");
    const double ks = k1 + k2, k0 = k1 * ks / k2, tau = c2 / k2, a = values[2];
    values[0] = k0;
    values[1] = std::pow(tau, a) * (k0 + ks);
    values[3] = 1.0;  // variant = zener
    values[4] = ks;
    for (std::size_t i = 0; i < PreloadDependence::schema.size(); ++i)
      values[own_schema.size() + i] = zener[3 + i];
  }

  double k, c, alpha, ks;
  bool zener, soe;
  int modes;  // soe
  double band_lo_hz, band_hi_hz;
  int memory;  // grunwald
  PreloadDependence preload;
  SoeKernel kernel;
  double k_eff;              // k + c a_0 (soe), k (grunwald)
  std::vector<double> gl_w;  // grunwald weights w_0..w_M

  explicit FractionalZener(const Parameters<FractionalZener>& p)
      : k(p.get<"k_0">()),
        c(p.get<"c_0">()),
        alpha(p.get<"alpha">()),
        ks(p.get<"k_series_0">()),
        zener(p.is<"variant", "zener">()),
        soe(p.is<"method", "soe">()),
        modes(kModeChoices.at(static_cast<std::size_t>(p.choice<"modes">()))),
        band_lo_hz(p.get<"band_low">()),
        band_hi_hz(p.get<"band_high">()),
        memory(static_cast<int>(p.get<"memory_steps">())),
        preload(p),
        k_eff(k) {
    if (!(alpha > 0.0 && alpha < 1.0)) throw InvalidParameter("alpha must be in (0, 1)");
    if (zener && !(ks > 0.0)) throw InvalidParameter("variant = zener needs k_series_0 > 0 (N/m^2)");
    if (static_cast<double>(memory) != p.get<"memory_steps">())
      throw InvalidParameter("memory_steps must be an integer");
    if (soe) {
      if (!(band_hi_hz >= 10.0 * band_lo_hz))
        throw InvalidParameter("band_high must be at least 10 band_low (Hz)");
      const double two_pi = 2.0 * std::numbers::pi;
      kernel = fit_soe(alpha, two_pi * band_lo_hz, two_pi * band_hi_hz, modes);
      if (!(kernel.max_error <= kMaxKernelError)) {
        char text[256];
        std::snprintf(text, sizeof text,
                      "%d soe modes match (i w)^%g on %g..%g Hz only to %.2g relative (> %.2g): use more "
                      "modes or a narrower band",
                      modes, alpha, band_lo_hz, band_hi_hz, kernel.max_error, kMaxKernelError);
        throw InvalidParameter(text);
      }
      k_eff = k + c * kernel.a0;
    } else {
      gl_w.resize(static_cast<std::size_t>(memory) + 1);
      gl_w[0] = 1.0;
      for (std::size_t i = 1; i < gl_w.size(); ++i)
        gl_w[i] = gl_w[i - 1] * (1.0 - (alpha + 1.0) / static_cast<double>(i));
    }
  }

  [[nodiscard]] int state_size() const { return soe ? modes + 2 : memory + 2; }
  void init_state(double /*length*/, double* state) const { std::fill(state, state + state_size(), 0.0); }

  // ------------------------------------------------------------------------------------ soe
  [[nodiscard]] SoeStep soe_step(double dt) const {
    SoeStep s;
    double Phi = 0.0;
    for (int j = 0; j < modes; ++j) {
      const auto J = static_cast<std::size_t>(j);
      const double half = 0.5 * kernel.r[J] * dt;
      const double B = 1.0 / (1.0 + half);
      s.A[J] = (1.0 - half) * B;
      s.cB[J] = c * kernel.a[J] * B;
      Phi += s.cB[J];
    }
    s.Phi = Phi;
    s.Kp = k_eff + Phi;
    if (zener) {
      s.ks_inv_den = ks / (ks + s.Kp);
      s.inv_ks = 1.0 / ks;
      s.tangent_ref = s.ks_inv_den * s.Kp;
    } else {
      s.tangent_ref = s.Kp;
    }
    return s;
  }

  /// The mode update of one point: writes trial {x, -, s_1..s_N}, returns p_ref (N/m). NV = modes/4.
  template <int NV>
  [[gnu::always_inline]] inline double soe_point(const SoeStep& s, const double* cm, double* tr,
                                                 double u) const {
    v4 m[NV];
#pragma GCC unroll 8
    for (int i = 0; i < NV; ++i) m[i] = load4(s.A.data() + 4 * i) * load4(cm + 2 + 4 * i);
    // H = sum_j A_j s_j: a fixed pairwise reduction
    v4 acc[NV];
#pragma GCC unroll 8
    for (int i = 0; i < NV; ++i) acc[i] = m[i];
#pragma GCC unroll 8
    for (int w = 1; w < NV; w *= 2)
#pragma GCC unroll 8
      for (int i = 0; i + w < NV; i += 2 * w) acc[i] += acc[i + w];
    const double H = (acc[0][0] + acc[0][1]) + (acc[0][2] + acc[0][3]);
    const double x_n = cm[0];
    double p_ref, x;
    if (zener) {
      // k_s (u - q) = k_eff q + H + Phi (q - q_n)  =>  p_ref = k_s/(k_s + Kp) (Kp u + H - Phi q_n)
      p_ref = s.ks_inv_den * ((s.Kp * u + H) - s.Phi * x_n);
      x = u - p_ref * s.inv_ks;
    } else {
      p_ref = k_eff * u + (H + s.Phi * (u - x_n));
      x = u;
    }
    const double dx = x - x_n;
#pragma GCC unroll 8
    for (int i = 0; i < NV; ++i) store4(tr + 2 + 4 * i, m[i] + load4(s.cB.data() + 4 * i) * dx);
    tr[0] = x;
    return p_ref;
  }

  /// soe_point for four consecutive points (stride ss), the per-point scalar work done across the
  /// four as one vector: every lane performs the operations of soe_point in the same order.
  template <int NV>
  [[gnu::always_inline]] inline void soe_point4(const SoeStep& s, const double* cm, double* tr, int64_t ss,
                                                const double* u_in, double* p_out) const {
    v4 m[4][NV], acc[4];
#pragma GCC unroll 4
    for (int q = 0; q < 4; ++q) {
      v4 a[NV];
#pragma GCC unroll 8
      for (int i = 0; i < NV; ++i)
        a[i] = m[q][i] = load4(s.A.data() + 4 * i) * load4(cm + ss * q + 2 + 4 * i);
#pragma GCC unroll 8
      for (int w = 1; w < NV; w *= 2)
#pragma GCC unroll 8
        for (int i = 0; i + w < NV; i += 2 * w) a[i] += a[i + w];
      acc[q] = a[0];
    }
    // lane q of H = (acc_q[0] + acc_q[1]) + (acc_q[2] + acc_q[3]), as in soe_point
    const v4 t0 = shuffle4<0, 4, 2, 6>(acc[0], acc[1]) + shuffle4<1, 5, 3, 7>(acc[0], acc[1]);
    const v4 t1 = shuffle4<0, 4, 2, 6>(acc[2], acc[3]) + shuffle4<1, 5, 3, 7>(acc[2], acc[3]);
    const v4 H = shuffle4<0, 1, 4, 5>(t0, t1) + shuffle4<2, 3, 6, 7>(t0, t1);
    const v4 x_n = {cm[0], cm[ss], cm[2 * ss], cm[3 * ss]};
    const v4 u = load4(u_in);
    v4 p_ref, x;
    if (zener) {
      p_ref = s.ks_inv_den * ((s.Kp * u + H) - s.Phi * x_n);
      x = u - p_ref * s.inv_ks;
    } else {
      p_ref = k_eff * u + (H + s.Phi * (u - x_n));
      x = u;
    }
    const v4 dx = x - x_n;
#pragma GCC unroll 4
    for (int q = 0; q < 4; ++q) {
#pragma GCC unroll 8
      for (int i = 0; i < NV; ++i)
        store4(tr + ss * q + 2 + 4 * i, m[q][i] + load4(s.cB.data() + 4 * i) * dx[q]);
      tr[ss * q] = x[q];
    }
    store4(p_out, p_ref);
  }

  /// The preload map and the outputs of one point from its p_ref (scalar).
  [[gnu::always_inline]] inline bool soe_finish(const SoeStep& s, double p_ref, double length, double p_n,
                                                double* trial, double& force, double& dfdu,
                                                double& dfdv) const {
    const auto mapped = preload.map(p_ref, length, p_n);
    trial[1] = mapped.p;
    force = length * mapped.p;
    dfdu = length * mapped.dp_dref * s.tangent_ref;
    dfdv = 0.0;
    return mapped.ok;
  }

  template <int NV>
  [[nodiscard]] bool soe_evaluate(const SoeStep& s, Point& p) const {
    const double p_ref = soe_point<NV>(s, p.committed, p.trial, p.u);
    return soe_finish(s, p_ref, p.length, p.committed[1], p.trial, p.force, p.dfdu, p.dfdv);
  }

  /// Two passes: the modes of every point (p_ref parked in b.force), then the preload map four
  /// points at a time (PreloadDependence::map4, as zener_preload's batch: the map's series, the
  /// same operations as the scalar map); a point with a large load, and every point of the total
  /// form, goes through the scalar map. Bit for bit the single-point results.
  template <int NV>
  [[nodiscard]] int64_t soe_batch(const td_batch& b) const {
    const SoeStep s = soe_step(b.dt);
    const int64_t n = b.count;
    const int64_t ss = modes + 2;
    const double* __restrict cm = b.committed;
    double* __restrict tr = b.trial;
    double* pr = b.force;  // scratch for p_ref until the map overwrites it
    int64_t i0 = 0;
    for (; i0 + 4 <= n; i0 += 4) soe_point4<NV>(s, cm + ss * i0, tr + ss * i0, ss, b.u + i0, pr + i0);
    for (; i0 < n; ++i0) pr[i0] = soe_point<NV>(s, cm + ss * i0, tr + ss * i0, b.u[i0]);
    int64_t failed = -1;
    int64_t i = 0;
    for (; i + 4 <= n; i += 4) {
      const v4 p_ref = load4(pr + i), l = load4(b.length + i);
      const auto mapped = preload.map4(p_ref, l);
      mapped.store(b, i, l, simd::splat4(s.tangent_ref));  // force over the parked p_ref
      simd::scatter4(tr + ss * i + 1, ss, mapped.p);
      if (simd::any4(mapped.slow))
        for (int q = 0; q < 4; ++q)
          if (mapped.slow[q] &&
              !soe_finish(s, p_ref[q], l[q], cm[ss * (i + q) + 1], tr + ss * (i + q), b.force[i + q],
                          b.dfdu[i + q], b.dfdv[i + q]) &&
              failed < 0)
            failed = i + q;
    }
    for (; i < n; ++i)
      if (!soe_finish(s, pr[i], b.length[i], cm[ss * i + 1], tr + ss * i, b.force[i], b.dfdu[i], b.dfdv[i]) &&
          failed < 0)
        failed = i;
    return failed;
  }

  // ------------------------------------------------------------------------------- grunwald
  struct GlStep {
    double hma;                                     // dt^-alpha
    double ks_inv_den, inv_ks, tangent_ref, c_hma;  // as in SoeStep, with Phi -> c dt^-alpha
  };
  [[nodiscard]] GlStep gl_step(double dt) const {
    GlStep s{};
    s.hma = std::pow(dt, -alpha);
    s.c_hma = c * s.hma;
    const double Kp = k + s.c_hma;
    if (zener) {
      s.ks_inv_den = ks / (ks + Kp);
      s.inv_ks = 1.0 / ks;
      s.tangent_ref = s.ks_inv_den * Kp;
    } else {
      s.tangent_ref = Kp;
    }
    return s;
  }
  [[nodiscard]] bool gl_evaluate(const GlStep& s, Point& p) const {
    const double h_n = p.committed[0];
    if (h_n != 0.0 && std::abs(h_n - p.dt) > 1e-12 * p.dt) {
      char text[200];
      std::snprintf(text, sizeof text,
                    "fractional_zener (method = grunwald): the time step changed from %.9g s to %.9g s; the "
                    "Grunwald-Letnikov reference needs a uniform time step",
                    h_n, p.dt);
      throw Unsupported(text);
    }
    const double* past = p.committed + 2;  // x_n, x_{n-1}, ...
    const std::size_t M = static_cast<std::size_t>(memory);
    double S = 0.0;  // sum_{k>=1} w_k x_{n+1-k}
    for (std::size_t i = 0; i < M; ++i) S += gl_w[i + 1] * past[i];
    double p_ref, x;
    if (zener) {
      // k_s (u - q) = k q + c h^-a (q + S)  =>  p_ref = k_s/(k_s + k + c h^-a) ((k + c h^-a) u + c h^-a S)
      p_ref = s.ks_inv_den * ((k + s.c_hma) * p.u + s.c_hma * S);
      x = p.u - p_ref * s.inv_ks;
    } else {
      p_ref = k * p.u + s.c_hma * (p.u + S);
      x = p.u;
    }
    p.trial[0] = p.dt;
    p.trial[2] = x;
    std::copy(past, past + (M - 1), p.trial + 3);
    const auto mapped = preload.map(p_ref, p.length, p.committed[1]);
    p.trial[1] = mapped.p;
    p.force = p.length * mapped.p;
    p.dfdu = p.length * mapped.dp_dref * s.tangent_ref;
    p.dfdv = 0.0;
    return mapped.ok;
  }

  // --------------------------------------------------------------------------------- ABI
  template <class F>
  decltype(auto) dispatch(F&& f) const {
    switch (modes) {
      case 8:
        return f.template operator()<2>();
      case 12:
        return f.template operator()<3>();
      case 16:
        return f.template operator()<4>();
      case 20:
        return f.template operator()<5>();
      case 24:
        return f.template operator()<6>();
      default:
        return f.template operator()<8>();
    }
  }

  [[nodiscard]] bool evaluate(Point& p) const {
    if (!soe) return gl_evaluate(gl_step(p.dt), p);
    const SoeStep s = soe_step(p.dt);
    return dispatch([&]<int NV>() { return soe_evaluate<NV>(s, p); });
  }

  [[nodiscard]] int64_t evaluate_batch(const td_batch& b) const {
    if (soe) return dispatch([&]<int NV>() { return soe_batch<NV>(b); });
    const GlStep s = gl_step(b.dt);
    const int64_t ss = memory + 2;
    int64_t failed = -1;
    for (int64_t i = 0; i < b.count; ++i) {
      Point p{b.committed + ss * i, b.trial + ss * i, b.u[i], b.v[i], b.length[i], b.dt};
      const bool ok = gl_evaluate(s, p);
      b.force[i] = p.force;
      b.dfdu[i] = p.dfdu;
      b.dfdv[i] = p.dfdv;
      if (!ok && failed < 0) failed = i;
    }
    return failed;
  }

  /// K*_ref per unit length: the soe kernel's (method = soe) or the exact (iw)^alpha (grunwald).
  [[nodiscard]] std::complex<double> reference_stiffness(double omega) const {
    std::complex<double> frac;
    if (soe) {
      const std::complex<double> iw(0.0, omega);
      frac = kernel.a0;
      for (int j = 0; j < modes; ++j) {
        const auto J = static_cast<std::size_t>(j);
        frac += kernel.a[J] * iw / (iw + kernel.r[J]);
      }
    } else {
      frac = i_omega_pow(omega, alpha);
    }
    const std::complex<double> kk = k + c * frac;
    return zener ? ks * kk / (ks + kk) : kk;
  }

  [[nodiscard]] std::complex<double> complex_stiffness(double omega, double static_force,
                                                       double length) const {
    return length * preload.small_signal_factor(static_force / length, length) * reference_stiffness(omega);
  }
};

}  // namespace

TRACKDYN_PLUGIN("trackdyn.fractional_zener", "1.1.0",
                "Fractional Kelvin / fractional Zener law (k + c D^alpha, optional series spring) with the "
                "preload dependence of zener_preload; sum-of-exponentials or Grunwald-Letnikov integration",
                FractionalZener)
