// prony: a generalised Maxwell law (Prony series) with N = `branches` Maxwell branches in parallel
// with a spring k_inf, per unit length of support, optionally preload dependent like zener_preload.
//
// Reference (unit-length) law, N = 1..8 branches (spring k_i in series with a dashpot k_i tau_i):
//     p_ref = k_inf u + sum_i f_i,   df_i/dt = k_i du/dt - f_i / tau_i        (N/m)
// relaxation modulus E(t) = k_inf + sum_i k_i exp(-t/tau_i), storage/loss from
//     K*_ref(w) = k_inf + sum_i k_i i w tau_i / (1 + i w tau_i)                 (e^{+iwt})
// Update over a step (one of two, `integrator`):
//   trapezoidal (default; zener_preload's rule, second order, A-stable):
//     f_i' = e_i f_i + k_i b_i (u' - u),  a_i = dt/(2 tau_i), e_i = (1 - a_i)/(1 + a_i), b_i = 1/(1 + a_i)
//   exponential (exact for u linear over the step, L-stable: a branch with tau_i << dt relaxes in
//   one step instead of ringing with e_i -> -1):
//     e_i = exp(-dt/tau_i),  b_i = tau_i (1 - e_i)/dt
// Tangent of the discrete update: dp_ref/du = k_inf + sum_i k_i b_i (consistent with either rule).
// Preload dependence (trackdyn/sdk/preload.hpp): every modulus scales with g(P) = (1 + P/P0)^x,
// p = Psi(p_ref) (incremental) or p = g(m p) p_ref (total); F = l p,
// dF/du = l (dp/dp_ref)(k_inf + sum k_i b_i), dF/dv = 0.
//     K*(w; P) = l G(P) K*_ref(w),  G = g(P) (incremental) or g(P)/(1 - x P/(P0+P)) (total).
// With branches = 1, k_inf = k1_0, k_1 = k2_0, tau_1 = c2_0/k2_0 and the trapezoidal rule this is
// zener_preload operation for operation (the only difference is a = dt/(2 tau) rounded from tau).
//
// Schema: the ABI schema is a fixed list, so there are 8 branch slots (k_1, tau_1, ..., k_8,
// tau_8); slots above `branches` must stay 0. State per point: { u_n, f_1..f_N, p_n } (N + 2).
#include <trackdyn/sdk/law.hpp>
#include <trackdyn/sdk/preload.hpp>
#include <trackdyn/sdk/simd.hpp>

#include <string>

namespace {

using namespace trackdyn::sdk;

constexpr int kMaxBranches = 8;

std::string number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", x);
  return text;
}

// Names and docs of the branch slots (the ABI wants static strings).
#define TRACKDYN_PRONY_K_DOC(i) \
  "spring of Maxwell branch " #i " per unit length at P = 0 (> 0 when branches >= " #i ", else 0)"
#define TRACKDYN_PRONY_TAU_DOC(i) \
  "relaxation time tau_" #i " = c_" #i "/k_" #i " of branch " #i " (> 0 when branches >= " #i ", else 0)"
constexpr std::array<const char*, kMaxBranches> kNames{"k_1", "k_2", "k_3", "k_4",
                                                       "k_5", "k_6", "k_7", "k_8"};
constexpr std::array<const char*, kMaxBranches> kTauNames{"tau_1", "tau_2", "tau_3", "tau_4",
                                                          "tau_5", "tau_6", "tau_7", "tau_8"};
constexpr std::array<const char*, kMaxBranches> kDocs{
    TRACKDYN_PRONY_K_DOC(1), TRACKDYN_PRONY_K_DOC(2), TRACKDYN_PRONY_K_DOC(3), TRACKDYN_PRONY_K_DOC(4),
    TRACKDYN_PRONY_K_DOC(5), TRACKDYN_PRONY_K_DOC(6), TRACKDYN_PRONY_K_DOC(7), TRACKDYN_PRONY_K_DOC(8)};
constexpr std::array<const char*, kMaxBranches> kTauDocs{
    TRACKDYN_PRONY_TAU_DOC(1), TRACKDYN_PRONY_TAU_DOC(2), TRACKDYN_PRONY_TAU_DOC(3),
    TRACKDYN_PRONY_TAU_DOC(4), TRACKDYN_PRONY_TAU_DOC(5), TRACKDYN_PRONY_TAU_DOC(6),
    TRACKDYN_PRONY_TAU_DOC(7), TRACKDYN_PRONY_TAU_DOC(8)};
#undef TRACKDYN_PRONY_K_DOC
#undef TRACKDYN_PRONY_TAU_DOC

constexpr std::array<td_param_spec, 2 * kMaxBranches> branch_schema() {
  std::array<td_param_spec, 2 * kMaxBranches> out{};
  for (std::size_t i = 0; i < kMaxBranches; ++i) {
    out[2 * i] = real_param(kNames[i], "N/m^2", kDocs[i], 0.0, 0.0, unbounded);
    out[2 * i + 1] = real_param(kTauNames[i], "s", kTauDocs[i], 0.0, 0.0, unbounded);
  }
  return out;
}

constexpr std::array<td_param_spec, 2> head_schema{
    required_real("k_inf", "N/m^2", "long-term (relaxed) spring per unit length at P = 0", 0.0, unbounded),
    real_param("branches", "-", "number N of Maxwell branches used (an integer, 1..8)", 1.0, 1.0, 8.0)};
constexpr std::array<td_param_spec, 1> integrator_schema{
    choice_param("integrator",
                 "branch update: trapezoidal rule (as zener_preload) or exponential (exact for u linear "
                 "over a step; for tau_i < dt)",
                 "trapezoidal|exponential", 0)};

/// Names of the state doubles: u_n, f_1..f_8, p_n (the first `branches` forces are used).
constexpr std::array<const char*, kMaxBranches> kForceNames{"f_1", "f_2", "f_3", "f_4",
                                                            "f_5", "f_6", "f_7", "f_8"};

struct Prony {
  static constexpr const char* name = "prony";
  static constexpr const char* summary =
      "generalised Maxwell law (Prony series, 1..8 branches) with optional preload-dependent moduli";
  static constexpr const char* equations =
      "reference law (per unit length): p_ref = k_inf u + sum_{i<=N} f_i,\n"
      "  df_i/dt = k_i du/dt - f_i/tau_i   (N = branches, 1..8; slots above N must be 0)\n"
      "relaxation modulus E(t) = k_inf + sum k_i exp(-t/tau_i)\n"
      "update: f_i' = e_i f_i + k_i b_i du;  trapezoidal: a = dt/(2 tau_i), e_i = (1-a)/(1+a),\n"
      "  b_i = 1/(1+a);  exponential: e_i = exp(-dt/tau_i), b_i = tau_i (1-e_i)/dt\n"
      "preload: every modulus scales with g(P) = (1 + max(P,0)/P0)^x (x = 0: none);\n"
      "  incremental: dp = g(P) dp_ref (exact); total: p = g(m p) p_ref;\n"
      "  P = m p, m = 1 (per_unit_length), l (per_support), reference_length\n"
      "support force F = l p (N); u: deflection (m, + = compression), l: support length (m)\n"
      "K*(w;P) = l G(P) [k_inf + sum k_i i w tau_i/(1 + i w tau_i)], G = g(P) (incremental),\n"
      "  G = g(P)/(1 - x P/(P0+P)) (total); e^{+iwt}";
  static constexpr auto schema =
      concat(concat(concat(head_schema, branch_schema()), integrator_schema), PreloadDependence::schema);
  // What a fit frees besides k_inf (abi.h td_extension): the first branch always, the exponent of
  // g(P) when the preload varies.
  static constexpr std::array<td_extension, 2> extensions{
      {{"baseline", "branch1", "k_1,tau_1", "k_1=0", "", "the first Maxwell branch is fitted with k_inf"},
       {"baseline", "preload_exponent", "x", "x=0", "preload",
        "the exponent of g(P) = (1 + P/P0)^x is fitted whenever the preload varies"}}};

  double k_inf;
  int n;
  bool exponential;
  std::array<double, kMaxBranches> k{}, tau{};
  PreloadDependence preload;

  explicit Prony(const Parameters<Prony>& p)
      : k_inf(p.get<"k_inf">()), n(0), exponential(p.is<"integrator", "exponential">()), preload(p) {
    const double branches = p.get<"branches">();
    if (!(branches >= 1.0 && branches <= kMaxBranches) || branches != std::floor(branches))
      throw InvalidParameter("prony: branches = " + number(branches) +
                             " must be an integer from 1 to 8 (the number of Maxwell branches)");
    n = static_cast<int>(branches);
    for (int i = 0; i < kMaxBranches; ++i) {
      const auto s = static_cast<std::size_t>(i);
      k[s] = p.get(kNames[s]);
      tau[s] = p.get(kTauNames[s]);
      const std::string slot = std::to_string(i + 1);
      if (i < n) {
        if (!(k[s] > 0.0) || !std::isfinite(k[s]))
          throw InvalidParameter("prony: branch " + slot + " is used (branches = " + std::to_string(n) +
                                 ") but k_" + slot + " = " + number(k[s]) + " N/m^2; give k_" + slot +
                                 " > 0, or lower branches");
        if (!(tau[s] > 0.0) || !std::isfinite(tau[s]))
          throw InvalidParameter("prony: branch " + slot + " is used (branches = " + std::to_string(n) +
                                 ") but tau_" + slot + " = " + number(tau[s]) + " s; give tau_" + slot +
                                 " > 0 (tau = c/k), or lower branches");
      } else if (k[s] != 0.0 || tau[s] != 0.0) {
        throw InvalidParameter("prony: k_" + slot + " = " + number(k[s]) + " N/m^2, tau_" + slot + " = " +
                               number(tau[s]) + " s given, but branches = " + std::to_string(n) +
                               ": slots above `branches` must be 0 (raise branches to " + slot +
                               " to use them)");
      }
    }
  }

  [[nodiscard]] const char* state_name(int i) const {
    if (i == 0) return "u_n";
    if (i == n + 1) return "p_n";
    return i > 0 && i <= n ? kForceNames[static_cast<std::size_t>(i - 1)] : nullptr;
  }

  /// Per-step update coefficients (depend on dt only): f_i' = e_i f_i + kb_i du; kt = dp_ref/du.
  struct Step {
    std::array<double, kMaxBranches> e{}, kb{};
    double kt = 0.0;
  };
  [[nodiscard]] Step step(double dt) const {
    Step c;
    c.kt = k_inf;
    for (int i = 0; i < n; ++i) {
      const auto s = static_cast<std::size_t>(i);
      if (exponential) {
        const double r = dt / tau[s];
        const double em1 = std::expm1(-r);  // e - 1, accurate for r << 1
        c.e[s] = 1.0 + em1;
        c.kb[s] = k[s] * (-em1 / r);
      } else {
        const double a = 0.5 * dt / tau[s];
        const double inv = 1.0 / (1.0 + a);
        c.e[s] = (1.0 - a) * inv;
        c.kb[s] = k[s] * inv;
      }
      c.kt += c.kb[s];
    }
    return c;
  }

  [[nodiscard]] int state_size() const { return n + 2; }
  void init_state(double /*length*/, double* state) const {
    for (int i = 0; i < n + 2; ++i) state[i] = 0.0;
  }

  [[nodiscard, gnu::always_inline]] inline bool update(const Step& c, Point& p) const {
    const double u_n = p.committed[0];
    const double du = p.u - u_n;
    double p_ref = k_inf * p.u;
    for (int i = 0; i < n; ++i) {
      const auto s = static_cast<std::size_t>(i);
      const double f = c.e[s] * p.committed[1 + i] + c.kb[s] * du;
      p.trial[1 + i] = f;
      p_ref += f;
    }
    const auto mapped = preload.map(p_ref, p.length, p.committed[n + 1]);
    p.trial[0] = p.u;
    p.trial[n + 1] = mapped.p;
    p.force = p.length * mapped.p;
    p.dfdu = p.length * mapped.dp_dref * c.kt;
    p.dfdv = 0.0;
    return mapped.ok;
  }
  [[nodiscard]] bool evaluate(Point& p) const { return update(step(p.dt), p); }
  /// The same update with the coefficients computed once per batch (the exponential rule needs
  /// one expm1 per branch), four points at a time (trackdyn/sdk/simd.hpp): the branches in the
  /// lanes, the preload map's series by PreloadDependence::map4; a point whose map needs
  /// map_general (a large load, the total form) goes through update(). Every lane performs
  /// update()'s operations in its order (no contraction): identical to evaluate() bit for bit.
  [[nodiscard]] int64_t evaluate_batch(const td_batch& b) const {
    using namespace trackdyn::sdk::simd;
    const Step c = step(b.dt);
    const int64_t ss = b.state_size;
    const auto lanes = [&](int64_t i) {
      const double* cm = b.committed + ss * i;
      double* t = b.trial + ss * i;
      const v4 u = load4(b.u + i), l = load4(b.length + i);
      const v4 du = u - gather4(cm, ss);
      v4 p_ref = k_inf * u;
      for (int j = 0; j < n; ++j) {
        const auto s = static_cast<std::size_t>(j);
        const v4 f = c.e[s] * gather4(cm + 1 + j, ss) + c.kb[s] * du;
        scatter4(t + 1 + j, ss, f);
        p_ref += f;
      }
      const auto mapped = preload.map4(p_ref, l);
      mapped.store(b, i, l, splat4(c.kt));
      scatter4(t, ss, u);
      scatter4(t + n + 1, ss, mapped.p);
      return mapped.slow;
    };
    return batch4(b, lanes, [&](Point& p) { return update(c, p); });
  }

  [[nodiscard]] std::complex<double> complex_stiffness(double omega, double static_force,
                                                       double length) const {
    std::complex<double> ref = k_inf;
    for (int i = 0; i < n; ++i) {
      const auto s = static_cast<std::size_t>(i);
      const std::complex<double> iwt(0.0, omega * tau[s]);
      ref += k[s] * iwt / (1.0 + iwt);
    }
    return length * preload.small_signal_factor(static_force / length, length) * ref;
  }
};

}  // namespace

TRACKDYN_PLUGIN("trackdyn.prony", "1.1.0",
                "Generalised Maxwell (Prony series) law, 1..8 branches, optional preload-dependent moduli",
                Prony)
