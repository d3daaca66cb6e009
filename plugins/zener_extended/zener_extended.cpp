// zener_extended: the seed paper's preload-dependent Zener law (zener_preload) with five optional
// extensions, each off by default -- with the defaults this IS zener_preload, operation for
// operation (the tests find no differing bit; they require 1e-14).
//
//   1. a second Maxwell branch (spring k3_0 in series with a dashpot c3_0; k3_0 = 0: off);
//   2. Berg's smooth friction element (F_fmax, x2; F_fmax = 0: off), trackdyn/sdk/berg_friction.hpp
//      (the same code as plugins/friction_zener);
//   3. a preload-dependent relaxation time: the dashpots scale with (1 + P/P0)^(x + dx_c) while the
//      springs scale with (1 + P/P0)^x, i.e. tau_i(P) = (c_i0/k_i0) (1 + P/P0)^dx_c (dx_c = 0: off).
//
// Reference (unit-length) law, p_ref in N/m:
//   p_ref = k1_0 u + F_f(u) + f2 + f3
//   f_i: df_i/dt = k_i0 du/dt - f_i / tau_i(P),  trapezoidal rule as in zener_preload:
//     f_i,n+1 = [(1 - a_i) f_i,n + k_i0 (u_n+1 - u_n)] / (1 + a_i),   a_i = k_i0 dt / (2 c_i0 h),
//     h = (1 + max(P_n, 0)/P0)^dx_c,  P_n = m p_n (the preload measure of the COMMITTED force).
//   The relaxation time is taken at the start of the step (lagged): the update stays explicit in P
//   and its tangent simple. Against the trapezoidal rule with tau at both ends it differs per step
//   by O(dt * dx_c * (dP/dt) / (P0 + P)) relative in the relaxation term, so it is first order in dt
//   where the preload changes and second order where it does not (a steady harmonic test about a
//   preload: no first-order effect on K*). With dx_c = 0, h = 1 and this is zener_preload's update.
// Preload map (shared SDK mechanism, trackdyn/sdk/preload.hpp, as zener_preload): p = Psi(p_ref)
// (incremental, dp = g(P) dp_ref) or p = g(m p) p_ref (total), g(P) = (1 + max(P,0)/P0)^x.
// Support force F = l p (N); dF/du = l (dp/dp_ref) (k1_0 (1 + (kappa_u u+)^2) + dF_f/du + dF_I/du +
// k2_0/(1 + a_2) + k3_0/(1 + a_3)), dF/dv = 0 (h depends on the committed state only).
//
// K*(w; P) = l G(P) [k_s(u0) + sum_i k_i0 i w tau_i(P) / (1 + i w tau_i(P)) + F_fmax/x2 + k_iwan]
//   (e^{+iwt}; written as k_i0 i w c_i / (k_i0 + i w c_i), c_i = c_i0 h(P)), G = g(P) (incremental)
//   or g(P)/(1 - x P/(P0+P)) (total), P = m F0/l from the static force F0: the small-amplitude
//   limit. k_s(u0) = k1_0 (1 + (kappa_u u0+)^2) at the static deflection u0, which solves
//   k1_0 (u0 + kappa_u^2 u0+^3/3) + F_f,virgin(u0) + F_I,virgin(u0) = p_ref0 = Psi^-1(F0/l)
//   (incremental) or F0/(l g(P)) (total): the state a monotonic preload and a hold leave (the
//   Maxwell branches relaxed, the friction elements on their virgin curves; at an amplitude a the
//   Iwan element's steady mean force instead, IwanElement::steady_mean).
// First harmonic of the steady loop under u = u0 + a sin(w t): the same with Berg's describing
// function K_Berg(a) for F_fmax/x2, the Iwan element's K_I(a) for k_iwan, and the stiffened spring's
// first harmonic k1_0 (1 + kappa_u^2 a^2 I(u0/a)/3) for k_s, u0 now the mean deflection of the
// cycle whose mean force is F0 (see reference_spring()).
//
// State per point: {u_n (m), f2_n (N/m), p_n (N/m)} [+ f3_n (N/m) if k3_0 > 0]
// [+ x_s (m), F_s (N/m), s, F_f,n (N/m) if F_fmax > 0] [+ z_1..z_16 (m) if k_iwan > 0] -- 3 to 24.
#include <trackdyn/sdk/berg_friction.hpp>
#include <trackdyn/sdk/iwan_element.hpp>
#include <trackdyn/sdk/law.hpp>
#include <trackdyn/sdk/preload.hpp>
#include <trackdyn/sdk/simd.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace {

using namespace trackdyn::sdk;

constexpr std::array<td_param_spec, 12> own_schema{
    required_real("k1_0", "N/m^2", "parallel spring per unit length at P = 0", 0.0, unbounded),
    required_real("k2_0", "N/m^2", "Maxwell-branch spring per unit length at P = 0", 1e-3, unbounded),
    required_real("c2_0", "N s/m^2", "Maxwell-branch dashpot per unit length at P = 0", 1e-9, unbounded),
    real_param("k3_0", "N/m^2", "second Maxwell-branch spring per unit length at P = 0 (0: no second branch)",
               0.0, 0.0, unbounded),
    real_param("c3_0", "N s/m^2", "second Maxwell-branch dashpot per unit length at P = 0 (used if k3_0 > 0)",
               1e6, 1e-9, unbounded),
    real_param("F_fmax", "N/m", "maximum force of Berg's friction element per unit length (0: no friction)",
               0.0, 0.0, unbounded),
    real_param("x2", "m", "friction: displacement from a virgin state to F_fmax/2", 1e-4, 1e-12, unbounded),
    real_param("dx_c", "-",
               "dashpots scale with (1 + P/P0)^(x + dx_c), springs with (1 + P/P0)^x: tau_i(P) = "
               "tau_i0 (1 + P/P0)^dx_c (0: preload-independent relaxation times)",
               0.0, -1.0, 1.0),
    real_param("k_iwan", "N/m^2",
               "Iwan element (16 parallel Jenkins elements, spring + Coulomb slider): its initial stiffness "
               "per unit length (0: no element)",
               0.0, 0.0, unbounded),
    real_param("delta_iwan", "m",
               "Iwan element: median slip displacement (half of k_iwan slips below it; the storage halves "
               "at an amplitude of ~2.3 delta_iwan)",
               1e-4, 1e-12, unbounded),
    real_param("m_iwan", "-",
               "Iwan element: sharpness; slip displacements log-logistic of shape 2 m_iwan (~ the Kraus "
               "exponent m for m_iwan <= 0.7)",
               0.5, 0.2, 5.0),
    real_param("kappa_u", "1/m",
               "deflection stiffening of the parallel spring: k1_0 (1 + (kappa_u u)^2) for u > 0, "
               "1/kappa_u the deflection at which it doubles (0: linear spring)",
               0.0, 0.0, unbounded)};

struct ZenerExtended {
  static constexpr const char* name = "zener_extended";
  static constexpr const char* summary =
      "zener_preload + optional second Maxwell branch, Berg friction element, preload-dependent "
      "relaxation times, Iwan element and deflection-stiffening spring (all off by default: then it is "
      "zener_preload)";
  static constexpr const char* equations =
      "p_ref = k1_0 (u + kappa_u^2 u+^3/3) + F_f(u) + F_I(u) + f2 + f3 (N/m, per unit length), u+ = "
      "max(u,0)\n"
      "  f_i' = [(1-a_i) f_i + k_i0 (u - u_n)]/(1+a_i), a_i = k_i0 dt/(2 c_i0 h), i = 2, 3 (k3_0 = 0: no "
      "f3)\n"
      "  h = (1 + max(P_n,0)/P0)^dx_c, P_n = m p_n of the committed force (tau_i = c_i0 h/k_i0, lagged)\n"
      "  F_f: Berg's friction element (F_fmax, x2; F_fmax = 0: off), from the last reversal (x_s, F_s):\n"
      "    F_f = F_s + (u-x_s)/(x2(1 -+ F_s/F_fmax) +- (u-x_s)) (F_fmax -+ F_s), loading/unloading\n"
      "  F_I: Iwan element (k_iwan = 0: off), 16 Jenkins elements k_j = k_iwan w_j/2, slip delta_j =\n"
      "    delta_iwan ((1+x_j)/(1-x_j))^(1/(2 m_iwan)) (x_j, w_j: Gauss-Legendre), F_I = sum k_j z_j,\n"
      "    z_j' = clamp(z_j + u - u_n, -delta_j, delta_j)\n"
      "preload: p = Psi(p_ref) (incremental, dp = g(P) dp_ref) or p = g(m p) p_ref (total),\n"
      "  g(P) = (1 + max(P,0)/P0)^x, P = m p: m = 1, l or reference_length\n"
      "  => springs scale with (1+P/P0)^x, dashpots with (1+P/P0)^(x+dx_c)\n"
      "support force F = l p (N); u: deflection (m, + = compression), l: support length (m)\n"
      "K*(w;P) = l G(P) [k1_0 (1 + (kappa_u u0+)^2) + sum_i k_i0 i w c_i/(k_i0 + i w c_i) + F_fmax/x2 + "
      "k_iwan],\n"
      "  c_i = c_i0 h(P), G = g(P) (incremental), g(P)/(1 - x P/(P0+P)) (total); e^{+iwt}; u0 the static\n"
      "  deflection under P (friction elements on their virgin curves)\n"
      "first harmonic at amplitude a: the same with Berg's steady-loop K_Berg(a) for F_fmax/x2, the\n"
      "  Iwan element's sum_j k_j K_Jenkins(a/delta_j) for k_iwan and the stiffened spring's first harmonic";
  static constexpr auto schema = concat(own_schema, PreloadDependence::schema);
  // The nested extensions `trackdyn diagnose` frees (abi.h td_extension); every one off is
  // zener_preload, operation for operation.
  static constexpr std::array<td_extension, 6> extensions{
      {{"baseline", "preload_exponent", "x", "x=0", "preload",
        "the exponent of g(P) = (1 + P/P0)^x is fitted whenever the preload varies"},
       {"frequency_dependence", "maxwell2", "k3_0,c3_0", "k3_0=0", "",
        "a second Maxwell branch: a second relaxation time"},
       {"amplitude_dependence", "berg_friction", "F_fmax,x2", "F_fmax=0", "",
        "Berg's smooth friction: stiffness falling with amplitude, a rate-independent loop"},
       {"preload_dependence", "damping_exponent", "dx_c", "dx_c=0", "",
        "dashpots scale with (1 + P/P0)^(x + dx_c): damping moving against stiffness with the preload"},
       {"amplitude_dependence", "iwan", "k_iwan,delta_iwan,m_iwan", "k_iwan=0", "",
        "Iwan element (parallel Jenkins elements, log-logistic slips): Payne/Kraus softening, loss peak at "
        "the knee"},
       {"preload_dependence", "deflection_stiffening", "kappa_u", "kappa_u=0", "",
        "parallel spring k1_0 (1 + (kappa_u u)^2): the stiffness follows the static deflection a preload "
        "produces"}}};
  static constexpr std::array<td_nesting, 1> nestings{
      {{"zener_preload",
        "k3_0 = 0, F_fmax = 0, dx_c = 0, k_iwan = 0, kappa_u = 0: zener_preload's update, operation for "
        "operation"}}};

  double k1, k2, c2, k3, c3, dx_c;
  double kappa;    ///< kappa_u, 1/m
  double stiff_c;  ///< k1_0 kappa_u^2 / 3, N/m^4: the stiffening force k1_0 kappa_u^2 u+^3 / 3
  BergFriction friction;
  IwanElement iwan;
  PreloadDependence preload;
  PowerSeries tau_power;    ///< (1 + z)^dx_c = h
  PowerSeries tau_inverse;  ///< (1 + z)^-dx_c = 1/h
  int i_f3;                 ///< state index of f3_n, or -1
  int i_friction;           ///< state index of the friction block, or -1
  int i_iwan;               ///< state index of the Iwan element's block, or -1
  int size;                 ///< doubles of state per point

  explicit ZenerExtended(const Values& v)
      : k1(v[0]),
        k2(v[1]),
        c2(v[2]),
        k3(v[3]),
        c3(v[4]),
        dx_c(v[7]),
        kappa(v[11]),
        stiff_c(v[0] * v[11] * v[11] / 3.0),
        friction(v[5], v[6]),
        iwan(v[8], v[9], v[10]),
        preload(v, 12),
        tau_power(v[7]),
        tau_inverse(-v[7]),
        i_f3(v[3] > 0.0 ? 3 : -1),
        i_friction(v[5] > 0.0 ? (v[3] > 0.0 ? 4 : 3) : -1),
        i_iwan(v[8] > 0.0 ? 3 + (v[3] > 0.0 ? 1 : 0) + (v[5] > 0.0 ? BergFriction::state_size : 0) : -1),
        size(3 + (v[3] > 0.0 ? 1 : 0) + (v[5] > 0.0 ? BergFriction::state_size : 0) +
             (v[8] > 0.0 ? IwanElement::state_size : 0)) {
    const auto refuse = [](const char* what, double value, const char* rule) {
      char text[200];
      std::snprintf(text, sizeof text, "zener_extended: %s = %g %s", what, value, rule);
      throw InvalidParameter(text);
    };
    if (!(c2 > 0.0)) refuse("c2_0", c2, "N s/m^2 must be > 0");
    if (!(k3 >= 0.0)) refuse("k3_0", k3, "N/m^2 must be >= 0 (0: no second branch)");
    if (k3 > 0.0 && !(c3 > 0.0)) refuse("c3_0", c3, "N s/m^2 must be > 0 when k3_0 > 0");
    if (!(v[5] >= 0.0)) refuse("F_fmax", v[5], "N/m must be >= 0 (0: no friction element)");
    if (friction.active() && !(v[6] > 0.0)) refuse("x2", v[6], "m must be > 0 when F_fmax > 0");
    if (!(dx_c >= -1.0 && dx_c <= 1.0)) refuse("dx_c", dx_c, "must be in [-1, 1]");
    if (!(v[8] >= 0.0)) refuse("k_iwan", v[8], "N/m^2 must be >= 0 (0: no Iwan element)");
    if (iwan.active() && !(v[9] > 0.0)) refuse("delta_iwan", v[9], "m must be > 0 when k_iwan > 0");
    if (iwan.active() && !(v[10] >= 0.2 && v[10] <= 5.0)) refuse("m_iwan", v[10], "must be in [0.2, 5]");
    if (!(kappa >= 0.0 && std::isfinite(kappa)))
      refuse("kappa_u", kappa, "1/m must be finite and >= 0 (0: off)");
  }

  [[nodiscard]] int state_size() const { return size; }
  void init_state(double /*length*/, double* state) const {
    for (int i = 0; i < size; ++i) state[i] = 0.0;
  }

  /// h(P) = (1 + max(P,0)/P0)^dx_c: the relaxation times' preload factor (1 when dx_c = 0). For
  /// max(P,0)/P0 <= 0.05 (most supports) by the binomial series of trackdyn/sdk/preload.hpp
  /// (PowerSeries: equal to std::pow to rounding, <= 2 ulp), above by std::pow.
  [[nodiscard]] double tau_factor(double P) const {
    return dx_c == 0.0 ? 1.0 : tau_power(std::max(P, 0.0) / preload.P0);
  }

  /// The Maxwell branches' coefficients of the lagged update (dx_c != 0) from 1/h =
  /// (1 + max(P_n,0)/P0)^-dx_c, for one point (T = double) or four (T = simd::v4), the same
  /// operations for both: a_i = a_i0 / h with a_i0 = k_i0 dt / (2 c_i0); inv_i = 1/(1 + a_i), with
  /// both branches by one division, 1/((1 + a_2)(1 + a_3)). Against a_i0 / h and 1/(1 + a_i)
  /// written out this moves a_i and inv_i by an ulp or two (tests: <= 1e-14 on the update).
  template <class T>
  struct Lagged {
    T a, inv, a3, inv3;
  };
  template <class T>
  [[nodiscard, gnu::always_inline]] inline Lagged<T> lagged(T h_inv, double a2_0, double a3_0) const {
    Lagged<T> r;
    r.a = simd::no_contract(a2_0 * h_inv);
    if (i_f3 >= 0) {
      r.a3 = simd::no_contract(a3_0 * h_inv);
      const T d = 1.0 / ((1.0 + r.a) * (1.0 + r.a3));
      r.inv = (1.0 + r.a3) * d;
      r.inv3 = (1.0 + r.a) * d;
    } else {
      r.a3 = r.inv3 = T{};
      r.inv = 1.0 / (1.0 + r.a);
    }
    return r;
  }
  /// z = max(P_n, 0)/P0 of the lagged update (P_n = m p_n) by a multiplication with 1/P0.
  template <class T>
  [[nodiscard, gnu::always_inline]] inline T lagged_z(T P) const {
    return (P < 0.0 ? T{} : P) * preload.inv_P0;
  }

  [[nodiscard]] bool evaluate(Point& p) const {
    const double* c = p.committed;
    double* t = p.trial;
    const double u_n = c[0];
    const double du = p.u - u_n;
    // zener_preload's operations, in its order, when every extension is off.
    double a, inv, a3 = 0.0, inv3 = 0.0;
    if (dx_c == 0.0) {
      a = 0.5 * k2 * p.dt / c2;
      inv = 1.0 / (1.0 + a);
      if (i_f3 >= 0) {
        a3 = 0.5 * k3 * p.dt / c3;
        inv3 = 1.0 / (1.0 + a3);
      }
    } else {
      const double z = lagged_z(preload.measure_factor(p.length) * c[2]);
      const auto r = lagged(tau_inverse(z), 0.5 * k2 * p.dt / c2, i_f3 >= 0 ? 0.5 * k3 * p.dt / c3 : 0.0);
      a = r.a;
      inv = r.inv;
      a3 = r.a3;
      inv3 = r.inv3;
    }
    const double f2 = ((1.0 - a) * inv) * c[1] + (k2 * inv) * du;
    // p_ref and its slope as zener_preload (friction off: k1 u + f2, k1 + k2/(1+a)) and
    // friction_zener (on: k1 u + F_f + f2, k1 + dF_f/du + k2/(1+a)) write them, one expression
    // each, so that the compiler treats them alike (the same multiply-add contractions): the
    // laws then agree to the bit (adding +0.0 changes no value).
    BergFriction::Result fr{0.0, 0.0};
    if (i_friction >= 0) fr = friction.update(c + i_friction, u_n, p.u, t + i_friction);
    const double first = i_friction >= 0 ? fr.force : f2, second = i_friction >= 0 ? f2 : 0.0;
    double p_ref = k1 * p.u + first + second;
    // lagged: k2/(1 + a) not fused into the sum (the batch path's rounding, whatever the aliasing)
    double kt = dx_c == 0.0 ? k1 + fr.slope + k2 * inv : k1 + fr.slope + simd::no_contract(k2 * inv);
    if (i_f3 >= 0) {
      const double kb3 = k3 * inv3;  // one product for both uses (the batch path's contraction)
      const double f3 = ((1.0 - a3) * inv3) * c[i_f3] + kb3 * du;
      t[i_f3] = f3;
      p_ref += f3;
      kt += kb3;
    }
    // The two elements of 1.2.0, added after everything else (off: not a single operation more).
    if (kappa > 0.0) {
      const double up = std::max(p.u, 0.0), sc_up2 = stiff_c * up * up;
      p_ref += simd::no_contract(sc_up2 * up);  // k1_0 kappa_u^2 u+^3 / 3 (no multiply-add: as batch())
      kt += simd::no_contract(3.0 * sc_up2);    // k1_0 kappa_u^2 u+^2
    }
    if (i_iwan >= 0) {
      const IwanElement::Result r = iwan.update(c + i_iwan, du, t + i_iwan);
      p_ref += r.force;
      kt += r.slope;
    }
    const auto mapped = preload.map(p_ref, p.length, c[2]);
    t[0] = p.u;
    t[1] = f2;
    t[2] = mapped.p;
    p.force = p.length * mapped.p;
    p.dfdu = p.length * mapped.dp_dref * kt;
    p.dfdv = 0.0;
    return mapped.ok;
  }

  /// The same update, four points at a time (trackdyn/sdk/simd.hpp), one loop per combination of
  /// the first three extensions (the Iwan element and the stiffening spring by runtime branches):
  /// 1/h by its series, the friction element by BergFriction::update4, the Iwan element point by
  /// point (its 16 Jenkins elements four at a time), the preload map's series by
  /// PreloadDependence::map4. A point whose 1/h needs std::pow
  /// (max(P_n,0)/P0 > 0.05) or whose map needs map_general (a large load, the total form) goes
  /// through evaluate(). Every lane performs evaluate()'s operations in its order, so the results
  /// are identical bit for bit (a test checks it).
  template <bool kLagged, bool kFriction, bool kBranch3, bool kElements>
  [[nodiscard]] int64_t batch(const td_batch& b) const {
    using namespace trackdyn::sdk::simd;
    const int64_t ss = size;
    const double a2_0 = 0.5 * k2 * b.dt / c2, a3_0 = kBranch3 ? 0.5 * k3 * b.dt / c3 : 0.0;
    // the coefficients without the lag (dx_c = 0), as evaluate()
    const double a_fix = a2_0, inv_fix = 1.0 / (1.0 + a_fix), a3_fix = a3_0, inv3_fix = 1.0 / (1.0 + a3_fix);
    // with both extensions the state {u_n, f2_n, p_n, f3_n | x_s, F_s, s, F_f,n} is two 4 x 4 blocks
    constexpr bool kBlocks = kFriction && kBranch3;
    const auto lanes = [&](int64_t i) {
      const double* c = b.committed + ss * i;
      double* t = b.trial + ss * i;
      v4 head[4], fric[4];  // head: u_n, f2_n, p_n, f3_n; fric: the friction element's state
      if constexpr (kBlocks) {
        load4x4(c, ss, head);
        load4x4(c + 4, ss, fric);
      } else {
        for (int k = 0; k < 3; ++k) head[k] = gather4(c + k, ss);
        if constexpr (kBranch3) head[3] = gather4(c + i_f3, ss);
        if constexpr (kFriction)
          for (int k = 0; k < 4; ++k) fric[k] = gather4(c + i_friction + k, ss);
      }
      const v4 u = load4(b.u + i), l = load4(b.length + i);
      const v4 u_n = head[0];
      const v4 du = u - u_n;
      v4 a = splat4(a_fix), inv = splat4(inv_fix), a3 = splat4(a3_fix), inv3 = splat4(inv3_fix);
      m4 slow{};
      if constexpr (kLagged) {
        const v4 z = lagged_z(preload.measure_factor4(l) * head[2]);
        slow = !(z <= PowerSeries::limit);
        const auto r = lagged(1.0 + tau_inverse.series_m1(z), a2_0, a3_0);
        a = r.a;
        inv = r.inv;
        a3 = r.a3;
        inv3 = r.inv3;
      }
      const v4 f2 = ((1.0 - a) * inv) * head[1] + (k2 * inv) * du;
      BergFriction::Result4 fr{splat4(0.0), splat4(0.0)};
      if constexpr (kFriction) fr = friction.update4(fric, u_n, u);
      const v4 first = kFriction ? fr.force : f2, second = kFriction ? f2 : splat4(0.0);
      v4 p_ref = k1 * u + first + second;
      v4 kt = kLagged ? k1 + fr.slope + no_contract(k2 * inv) : k1 + fr.slope + k2 * inv;
      if constexpr (kBranch3) {
        const v4 kb3 = k3 * inv3;
        head[3] = ((1.0 - a3) * inv3) * head[3] + kb3 * du;  // f3
        p_ref += head[3];
        kt += kb3;
      }
      // The elements of 1.2.0 (kElements: one of them on; then a runtime test per four points for
      // each), evaluate()'s operations. Without them the loop is 1.1.0's.
      if (kElements && kappa > 0.0) {
        const v4 up = u < 0.0 ? splat4(0.0) : u;  // std::max(u, 0.0)
        const v4 sc_up2 = stiff_c * up * up;
        p_ref += no_contract(sc_up2 * up);
        kt += no_contract(3.0 * sc_up2);
      }
      if (kElements && i_iwan >= 0) {
        // per point: the 16 Jenkins elements of one point are four vectors; the four points'
        // partial sums reduced at once, in IwanElement::update()'s order
        IwanElement::Partial r[4];
        for (int q = 0; q < 4; ++q)
          r[q] = iwan.update_partial(c + ss * q + i_iwan, du[q], t + ss * q + i_iwan);
        p_ref += IwanElement::sum4(r[0].force, r[1].force, r[2].force, r[3].force);
        kt += IwanElement::sum4(r[0].slope, r[1].slope, r[2].slope, r[3].slope);
      }
      const auto mapped = preload.map4(p_ref, l);
      mapped.store(b, i, l, kt);
      head[0] = u;
      head[1] = f2;
      head[2] = mapped.p;
      if constexpr (kBlocks) {
        store4x4(t, ss, head);
        store4x4(t + 4, ss, fric);
      } else {
        for (int k = 0; k < 3; ++k) scatter4(t + k, ss, head[k]);
        if constexpr (kBranch3) scatter4(t + i_f3, ss, head[3]);
        if constexpr (kFriction)
          for (int k = 0; k < 4; ++k) scatter4(t + i_friction + k, ss, fric[k]);
      }
      return slow | mapped.slow;
    };
    return batch4(b, lanes, [&](Point& p) { return evaluate(p); });
  }
  [[nodiscard]] int64_t evaluate_batch(const td_batch& b) const {
    const int key = (dx_c != 0.0 ? 4 : 0) + (i_friction >= 0 ? 2 : 0) + (i_f3 >= 0 ? 1 : 0);
    return i_iwan >= 0 || kappa > 0.0 ? dispatch<true>(key, b) : dispatch<false>(key, b);
  }
  template <bool kElements>
  [[nodiscard]] int64_t dispatch(int key, const td_batch& b) const {
    switch (key) {
      case 0:
        return batch<false, false, false, kElements>(b);
      case 1:
        return batch<false, false, true, kElements>(b);
      case 2:
        return batch<false, true, false, kElements>(b);
      case 3:
        return batch<false, true, true, kElements>(b);
      case 4:
        return batch<true, false, false, kElements>(b);
      case 5:
        return batch<true, false, true, kElements>(b);
      case 6:
        return batch<true, true, false, kElements>(b);
      default:
        return batch<true, true, true, kElements>(b);
    }
  }

  /// Reference K*_ref per unit length (N/m^2) about the preload measure P, with `spring` the
  /// parallel spring's stiffness (k1_0, or the stiffened spring's), `friction_k` the friction
  /// element's (F_fmax/x2 or its describing function) and `iwan_k` the Iwan element's (k_iwan or
  /// its describing function).
  [[nodiscard]] std::complex<double> reference(double omega, double P, double spring,
                                               std::complex<double> friction_k,
                                               std::complex<double> iwan_k) const {
    const double h = tau_factor(P);
    const std::complex<double> iwc(0.0, omega * c2 * h);
    std::complex<double> ref = spring + k2 * iwc / (k2 + iwc);
    if (i_f3 >= 0) {
      const std::complex<double> iwc3(0.0, omega * c3 * h);
      ref += k3 * iwc3 / (k3 + iwc3);
    }
    if (friction.active()) ref += friction_k;
    if (iwan.active()) ref += iwan_k;
    return ref;
  }

  /// The reference force per unit length p_ref0 (N/m) of the static state with force per unit
  /// length p_static: the inverse of the preload map. Incremental: p = Psi(p_ref) gives
  /// p_ref = (P0/m) ((1 + P/P0)^(1-x) - 1)/(1 - x) (x = 1: (P0/m) ln(1 + P/P0)), P = m p; total:
  /// p_ref = p / g(m p). Tension (and x = 0): p_ref = p.
  [[nodiscard]] double static_reference_force(double p_static, double length) const {
    const double m = preload.measure_factor(length), P = m * p_static;
    if (preload.x == 0.0 || !(P > 0.0)) return p_static;
    if (preload.form == PreloadForm::total) return p_static / preload.g(P);
    const double e = 1.0 - preload.x, l1 = std::log1p(P / preload.P0);
    return e == 0.0 ? preload.P0 / m * l1 : preload.P0 / m * std::expm1(e * l1) / e;
  }

  /// Moments of (b + cos psi)+^n over a period for the stiffened spring's harmonic balance, with
  /// b = u0/a: mean3 = <(b + cos)+^3>, mean2 = <(b + cos)+^2>, first = 2 <(b + cos)+^3 cos> (the
  /// first-harmonic coefficient). With Psi = acos(-b) and J_n = int_0^Psi cos^n:
  ///   mean3 = (b^3 Psi + 3 b^2 J1 + 3 b J2 + J3)/pi, mean2 = (b^2 Psi + 2 b J1 + J2)/pi,
  ///   first = 2 (b^3 J1 + 3 b^2 J2 + 3 b J3 + J4)/pi;
  /// b >= 1 (the cycle stays in compression): b^3 + 3b/2, b^2 + 1/2, 3 b^2 + 3/4; b <= -1: 0.
  struct SpringMoments {
    double mean3, mean2, first;
  };
  [[nodiscard]] static SpringMoments spring_moments(double b) {
    if (b >= 1.0) return {b * b * b + 1.5 * b, b * b + 0.5, 3.0 * b * b + 0.75};
    if (b <= -1.0) return {0.0, 0.0, 0.0};
    const double Psi = std::acos(-b), s = std::sin(Psi), s2 = std::sin(2.0 * Psi), s4 = std::sin(4.0 * Psi);
    const double J1 = s, J2 = 0.5 * Psi + 0.25 * s2, J3 = s - s * s * s / 3.0,
                 J4 = 0.375 * Psi + 0.25 * s2 + s4 / 32.0;
    const double pi = std::numbers::pi;
    return {(b * b * b * Psi + 3.0 * b * b * J1 + 3.0 * b * J2 + J3) / pi,
            (b * b * Psi + 2.0 * b * J1 + J2) / pi,
            2.0 * (b * b * b * J1 + 3.0 * b * b * J2 + 3.0 * b * J3 + J4) / pi};
  }

  /// The stiffened spring's (first-harmonic) stiffness k_s (N/m^2) about the static state with
  /// reference force p_ref0 (N/m), for loops of amplitude a (m; 0: the small-amplitude tangent).
  /// The mean deflection u0 solves the mean force balance over the cycle u0 + a sin(w t),
  ///   k1_0 (u0 + kappa_u^2 a^3 mean3(u0/a) / 3) + F_f,virgin(u0) + F_I,mean(u0, a) = p_ref0
  /// (a = 0: k1_0 (u0 + kappa_u^2 u0+^3 / 3) + ...; the Maxwell branches relaxed; the Iwan element's
  /// steady mean force after a monotonic preload, IwanElement::steady_mean, its virgin curve at
  /// a = 0; Berg's element on its virgin curve -- exact for a monotonic preload and a hold, while
  /// its shakedown in a long test moves the mean deflection, README), by Newton's method safeguarded by
  /// bisection on the bracket [min(p_ref0/k1_0, -a), max(p_ref0/k1_0, 0)] (the residual increases
  /// with u0, with slope >= k1_0). Then k_s = k1_0 (1 + kappa_u^2 a^2 first(u0/a) / 3)
  /// (= k1_0 (1 + kappa_u^2 (u0^2 + a^2/4)) while u0 >= a; a = 0: k1_0 (1 + (kappa_u u0+)^2)).
  /// kappa_u = 0: k1_0 exactly.
  [[nodiscard]] double reference_spring(double p_ref0, double a) const {
    if (!(kappa > 0.0) || !(k1 > 0.0)) return k1;
    const double kk = kappa * kappa;
    const auto residual = [&](double u, double& slope) {
      double r, dr;
      if (a > 0.0) {
        const SpringMoments mo = spring_moments(u / a);
        r = k1 * (u + kk * a * a * a * mo.mean3 / 3.0);
        dr = k1 * (1.0 + kk * a * a * mo.mean2);
      } else {
        const double up = std::max(u, 0.0);
        r = k1 * (u + kk * up * up * up / 3.0);
        dr = k1 * (1.0 + kk * up * up);
      }
      if (friction.active()) {
        const double d = friction.x2() + std::abs(u);
        r += friction.F_fmax() * u / d;
        dr += friction.F_fmax() * friction.x2() / (d * d);
      }
      if (iwan.active()) {
        const IwanElement::Result v = iwan.steady_mean(u, a);
        r += v.force;
        dr += v.slope;
      }
      slope = dr;
      return r - p_ref0;
    };
    double lo = std::min(p_ref0 / k1, -a), hi = std::max(p_ref0 / k1, 0.0);
    double u = p_ref0 > 0.0 ? 0.5 * (lo + hi) : lo;
    for (int it = 0; it < 200; ++it) {
      double slope = 0.0;
      const double r = residual(u, slope);
      if (r == 0.0) break;
      (r < 0.0 ? lo : hi) = u;
      double next = u - r / slope;
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // Newton left the bracket: bisect
      const double step = std::abs(next - u);
      u = next;
      if (step <= 1e-15 * std::max(std::abs(u), a) || hi - lo <= 1e-15 * std::max(std::abs(u), a)) break;
    }
    if (a > 0.0) return k1 * (1.0 + kk * a * a * spring_moments(u / a).first / 3.0);
    const double up = std::max(u, 0.0);
    return k1 * (1.0 + kk * up * up);
  }

  [[nodiscard]] std::complex<double> complex_stiffness(double omega, double static_force,
                                                       double length) const {
    const double p_static = static_force / length;
    const double P = preload.measure_factor(length) * p_static;
    const double spring = reference_spring(static_reference_force(p_static, length), 0.0);
    return length * preload.small_signal_factor(p_static, length) *
           reference(omega, P, spring, friction.k0(), iwan.k());
  }

  [[nodiscard]] std::complex<double> harmonic_stiffness(double omega, double static_force, double amplitude,
                                                        double length) const {
    if (!std::isfinite(amplitude)) throw InvalidParameter("zener_extended: amplitude must be finite");
    const double p_static = static_force / length;
    const double P = preload.measure_factor(length) * p_static;
    const double a = std::abs(amplitude);
    const double spring = reference_spring(static_reference_force(p_static, length), a);
    return length * preload.small_signal_factor(p_static, length) *
           reference(omega, P, spring, friction.describing_function(amplitude), iwan.describing_function(a));
  }
};

}  // namespace

TRACKDYN_PLUGIN(
    "trackdyn.zener_extended", "1.2.0",
    "Preload-dependent Zener law with optional second Maxwell branch, Berg friction element, "
    "preload-dependent relaxation times, Iwan element and deflection-stiffening spring (defaults: "
    "zener_preload)",
    ZenerExtended)
