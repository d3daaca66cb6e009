// friction_zener: Berg's smooth friction element in parallel with a spring and a Maxwell branch
// (a Zener law whose parallel spring is k_e), per unit length of support.
//
// Reference: M. Berg, "A non-linear rubber spring model for rail vehicle dynamics analysis",
// Vehicle System Dynamics 30 (1998) 197-212 (friction force, eqs. for loading/unloading from the
// last reversal point).
//
// Friction element (the shared SDK code, trackdyn/sdk/berg_friction.hpp, where every formula is):
// from the last reversal point (x_s, F_s), beta = F_s / F_fmax,
//   loading   (u > x_s): F_f = F_s + (u - x_s) / (x2 (1 - beta) + (u - x_s)) (F_fmax - F_s)
//   unloading (u < x_s): F_f = F_s + (u - x_s) / (x2 (1 + beta) - (u - x_s)) (F_fmax + F_s)
// virgin state (0, 0): F_f = F_fmax u / (x2 + |u|); every branch starts with the slope F_fmax/x2.
// Exact discrete update (no time step in it); at a hold (u = u_n) the tangent is the mean of the
// two one-sided slopes.
// Maxwell branch (spring k2 in series with dashpot c2), trapezoidal rule as in zener_preload:
//   f2 = [(1 - a) f2_n + k2 (u - u_n)] / (1 + a),   a = k2 dt / (2 c2)   (k2 = 0: no branch)
// Reference force: p_ref = k_e u + F_f + f2 (N/m). Optional preload dependence (shared SDK
// mechanism, trackdyn/sdk/preload.hpp): the whole reference force is mapped, p = Psi(p_ref)
// (incremental: dp = g(P) dp_ref, i.e. every incremental stiffness scales with g(P)) or
// p = g(m p) p_ref (total). x = 0 (default): p = p_ref, Berg's law as published.
// Support force F = l p (N); dF/du = l (dp/dp_ref) (k_e + dF_f/du + k2/(1+a)); dF/dv = 0.
//
// Small-amplitude linearisation (the limit of a vanishing amplitude, about any state that is not
// saturated): K*(w) = l G(P) [k_e + F_fmax/x2 + k2 i w c2 / (k2 + i w c2)], e^{+iwt}. The friction
// element is then a spring F_fmax/x2 without loss; its loss and its softening grow with the
// amplitude.
// First-harmonic (describing-function) stiffness of the steady loop under u = u0 + a sin(w t):
//   K(w, a; P) = l G(P) [k_e + K_Berg(a) + k2 i w c2 / (k2 + i w c2)],
// K_Berg(a) = k'(a) + i k''(a) of Berg's steady symmetric loop (berg_friction.hpp, closed form):
// rate independent and, because the element shakes down to that loop about any offset, the same
// about a preload. G(P) as for K*: exact when the mean force of the test is the static force
// (force control, or x = 0); see README.md for a displacement-controlled test about a preload.
//
// State per point: {u_n (m), x_s (m), F_s (N/m), s (-1, 0 virgin, +1), F_f,n (N/m), f2_n (N/m),
// p_n (N/m)}.
#include <trackdyn/sdk/berg_friction.hpp>
#include <trackdyn/sdk/law.hpp>
#include <trackdyn/sdk/preload.hpp>
#include <trackdyn/sdk/simd.hpp>

#include <algorithm>

namespace {

using namespace trackdyn::sdk;

// Defaults: the ERS-like support of scenarios/laws/friction_zener (the seed Zener's Maxwell branch,
// F_fmax/x2 = 40 MN/m^2 of friction stiffness at small amplitude).
constexpr std::array<td_param_spec, 5> own_schema{
    real_param("k_e", "N/m^2", "elastic spring per unit length (parallel to friction and Maxwell)", 40e6, 0.0,
               unbounded),
    real_param("k2", "N/m^2", "Maxwell-branch spring per unit length (0: no viscous branch)", 9.6e6, 0.0,
               unbounded),
    real_param("c2", "N s/m^2", "Maxwell-branch dashpot per unit length", 0.7e6, 1e-9, unbounded),
    real_param("F_fmax", "N/m", "maximum friction force per unit length (0: no friction element)", 8e3, 0.0,
               unbounded),
    real_param("x2", "m", "displacement from a virgin state to half the maximum friction force", 0.2e-3,
               1e-12, unbounded)};

struct FrictionZener {
  static constexpr const char* name = "friction_zener";
  static constexpr const char* summary =
      "Berg's smooth friction element + spring k_e + Maxwell branch (k2, c2), per unit length; optional "
      "g(P)";
  static constexpr const char* equations =
      "Berg (VSD 30, 1998) friction from the last reversal (x_s, F_s), beta = F_s/F_fmax:\n"
      "  loading   u > x_s: F_f = F_s + (u-x_s)/(x2(1-beta) + (u-x_s)) (F_fmax - F_s)\n"
      "  unloading u < x_s: F_f = F_s + (u-x_s)/(x2(1+beta) - (u-x_s)) (F_fmax + F_s)\n"
      "  virgin (x_s, F_s) = (0, 0): F_f = F_fmax u/(x2 + |u|); new reversal when sign(u - u_n) flips;\n"
      "  hold (u = u_n): F_f unchanged, tangent = mean of the two one-sided slopes\n"
      "Maxwell: f2' = [(1-a) f2 + k2 (u - u_n)]/(1+a), a = k2 dt/(2 c2) (trapezoidal)\n"
      "p_ref = k_e u + F_f + f2 (N/m); preload: p = Psi(p_ref) (incremental, dp = g(P) dp_ref) or\n"
      "  p = g(m p) p_ref (total), g(P) = (1 + max(P,0)/P0)^x, P = m p (x = 0: p = p_ref)\n"
      "support force F = l p (N); u: deflection (m, + = compression), l: support length (m)\n"
      "K*(w;P) = l G(P) [k_e + F_fmax/x2 + k2 i w c2/(k2 + i w c2)]: the vanishing-amplitude limit\n"
      "  (G = g(P) incremental, g(P)/(1 - x P/(P0+P)) total); the friction loss grows with amplitude\n"
      "first harmonic at amplitude a (steady loop): K = l G(P) [k_e + K_Berg(a) + Maxwell],\n"
      "  K_Berg = k' + i k'': x2 f^2 + (x2 + a) f - a = 0, b = x2 (1+f), s = sqrt(b (b + 2a)),\n"
      "  k' = 2 (F_fmax/x2) b^2/(s (a + b + s)), k'' = W/(pi a^2),\n"
      "  W = 2 [2 a F_fmax - F_fmax (1+f) b ln(1 + 2a/b)]";
  static constexpr auto schema = concat(own_schema, PreloadDependence::schema);

  static constexpr std::array<const char*, 7> state_names{"u_n", "x_s", "F_s", "s", "F_f", "f2", "p_n"};

  double k_e, k2, c2;
  BergFriction friction;  ///< F_fmax (N/m), x2 (m)
  PreloadDependence preload;

  explicit FrictionZener(const Parameters<FrictionZener>& p)
      : k_e(p.get<"k_e">()),
        k2(p.get<"k2">()),
        c2(p.get<"c2">()),
        friction(p.get<"F_fmax">(), p.get<"x2">()),
        preload(p) {
    if (!(p.get<"x2">() > 0.0)) throw InvalidParameter("x2 must be > 0");
    if (!(c2 > 0.0)) throw InvalidParameter("c2 must be > 0");
  }

  [[nodiscard]] int state_size() const { return 7; }
  void init_state(double /*length*/, double* state) const { std::fill(state, state + 7, 0.0); }

  [[nodiscard]] bool evaluate(Point& p) const {
    const double* c = p.committed;
    const double u_n = c[0], f2_n = c[5];
    double* t = p.trial;
    const BergFriction::Result fr = friction.update(c + 1, u_n, p.u, t + 1);  // state[1..4]
    const double a = 0.5 * k2 * p.dt / c2;
    const double inv = 1.0 / (1.0 + a);
    const double f2 = ((1.0 - a) * inv) * f2_n + (k2 * inv) * (p.u - u_n);
    const double p_ref = k_e * p.u + fr.force + f2;
    const auto mapped = preload.map(p_ref, p.length, c[6]);
    t[0] = p.u;
    t[5] = f2;
    t[6] = mapped.p;
    p.force = p.length * mapped.p;
    p.dfdu = p.length * mapped.dp_dref * (k_e + fr.slope + k2 * inv);
    p.dfdv = 0.0;
    return mapped.ok;
  }

  /// The same update, four points at a time (trackdyn/sdk/simd.hpp): the friction element by
  /// BergFriction::update4, the preload map's series by PreloadDependence::map4; a point whose map
  /// needs map_general (a large load, the total form) goes through evaluate(). Every lane performs
  /// evaluate()'s operations in its order (no contraction): identical bit for bit (a test checks it).
  [[nodiscard]] int64_t evaluate_batch(const td_batch& b) const {
    using namespace trackdyn::sdk::simd;
    const double a = 0.5 * k2 * b.dt / c2;
    const double inv = 1.0 / (1.0 + a);
    const double c_f2 = (1.0 - a) * inv, c_du = k2 * inv;
    const auto lanes = [&](int64_t i) {
      const double* c = b.committed + 7 * i;
      double* t = b.trial + 7 * i;
      const v4 u = load4(b.u + i), l = load4(b.length + i), u_n = gather4(c, 7);
      const BergFriction::Result4 fr = friction.update4(c + 1, 7, u_n, u, t + 1);
      const v4 f2 = c_f2 * gather4(c + 5, 7) + c_du * (u - u_n);
      const v4 p_ref = k_e * u + fr.force + f2;
      const auto mapped = preload.map4(p_ref, l);
      mapped.store(b, i, l, k_e + fr.slope + c_du);
      scatter4(t, 7, u);
      scatter4(t + 5, 7, f2);
      scatter4(t + 6, 7, mapped.p);
      return mapped.slow;
    };
    return batch4(b, lanes, [&](Point& p) { return evaluate(p); });
  }

  /// Maxwell branch K* per unit length (N/m^2).
  [[nodiscard]] std::complex<double> maxwell(double omega) const {
    const std::complex<double> iwc(0.0, omega * c2);
    return k2 > 0.0 ? k2 * iwc / (k2 + iwc) : std::complex<double>(0.0, 0.0);
  }

  [[nodiscard]] std::complex<double> complex_stiffness(double omega, double static_force,
                                                       double length) const {
    return length * preload.small_signal_factor(static_force / length, length) *
           (k_e + friction.k0() + maxwell(omega));
  }

  /// First-harmonic stiffness of the steady loop of amplitude a (m) about static_force (N).
  [[nodiscard]] std::complex<double> harmonic_stiffness(double omega, double static_force, double amplitude,
                                                        double length) const {
    if (!std::isfinite(amplitude)) throw InvalidParameter("friction_zener: amplitude must be finite");
    return length * preload.small_signal_factor(static_force / length, length) *
           (k_e + friction.describing_function(amplitude) + maxwell(omega));
  }
};

}  // namespace

TRACKDYN_PLUGIN("trackdyn.friction_zener", "1.1.1",
                "Berg's smooth friction element in parallel with a spring and a Maxwell branch (rubber/ERS "
                "supports with amplitude-dependent stiffness and rate-independent hysteresis)",
                FrictionZener)
