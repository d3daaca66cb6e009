// zener_preload: the preload-dependent three-parameter Zener law of the seed paper, eq. (1).
//
// Reference (unit-length) Zener: a spring k1_0 in parallel with a Maxwell branch (spring k2_0 in
// series with a dashpot c2_0). Branch force f2 obeys  df2/dt = k2_0 du/dt - (k2_0/c2_0) f2,
// integrated with the trapezoidal rule (second order, unconditionally stable):
//     f2_{n+1} = [ (1 - a) f2_n + k2_0 (u_{n+1} - u_n) ] / (1 + a),   a = k2_0 dt / (2 c2_0)
//     p_ref    = k1_0 u + f2                                  (N/m, per unit length)
// Preload dependence: all three parameters scale with g(P) = (1 + P/P0)^x; see
// trackdyn/sdk/preload.hpp for the measure of P and the incremental/total forms. The support
// force is F = l * p with p = Psi(p_ref) (incremental) or p = g(m p) p_ref (total).
//
// K*(w; P) = l * G(P) * [ k1_0 + k2_0 i w c2_0 / (k2_0 + i w c2_0) ]   (e^{+iwt}),
// G = g(P) (incremental) or g(P) / (1 - x P/(P0+P)) (total).
//
// State per point: { u_n (m), f2_n (N/m), p_n (N/m) }.
#include <trackdyn/sdk/law.hpp>
#include <trackdyn/sdk/preload.hpp>
#include <trackdyn/sdk/simd.hpp>

namespace {

using namespace trackdyn::sdk;

constexpr std::array<td_param_spec, 3> own_schema{
    required_real("k1_0", "N/m^2", "parallel spring per unit length at P = 0", 0.0, unbounded),
    required_real("k2_0", "N/m^2", "Maxwell-branch spring per unit length at P = 0", 1e-3, unbounded),
    required_real("c2_0", "N s/m^2", "Maxwell-branch dashpot per unit length at P = 0", 1e-9, unbounded)};

struct ZenerPreload {
  static constexpr const char* name = "zener_preload";
  static constexpr const char* summary =
      "three-parameter Zener law with preload-dependent parameters, eq. (1) of the seed paper";
  static constexpr const char* equations =
      "k1 = k1_0 g(P), k2 = k2_0 g(P), c2 = c2_0 g(P),  g(P) = (1 + max(P,0)/P0)^x\n"
      "reference Zener (per unit length): p_ref = k1_0 u + f2,  df2/dt = k2_0 du/dt - (k2_0/c2_0) f2\n"
      "  (trapezoidal rule: f2' = [(1-a) f2 + k2_0 du]/(1+a), a = k2_0 dt/(2 c2_0))\n"
      "form = incremental: dp = g(P) dp_ref, integrated exactly:\n"
      "  p = (P0/m) [(1 + (1-x) m p_ref/P0)^(1/(1-x)) - 1] for p_ref > 0, p = p_ref otherwise\n"
      "form = total: p = g(m p) p_ref (local Newton)\n"
      "P = m p: m = 1 (per_unit_length), l (per_support), reference_length (per_reference_length)\n"
      "support force F = l p (N); u: deflection (m, + = compression), l: support length (m)\n"
      "K*(w;P) = l G(P) [k1_0 + k2_0 i w c2_0/(k2_0 + i w c2_0)], G = g(P) (incremental),\n"
      "  G = g(P)/(1 - x P/(P0+P)) (total); e^{+iwt}";
  static constexpr auto schema = concat(own_schema, PreloadDependence::schema);
  // What a fit frees (abi.h td_extension): the exponent of g(P) whenever the preload varies, and
  // P0 when the residuals say g(P) has the wrong shape.
  static constexpr std::array<td_extension, 2> extensions{
      {{"baseline", "preload_exponent", "x", "x=0", "preload",
        "the exponent of g(P) = (1 + P/P0)^x is fitted whenever the preload varies"},
       {"preload_dependence", "preload_shape", "P0", "", "",
        "P0 free: the curvature of the power law g(P) (a stiffening that starts earlier or later)"}}};

  static constexpr std::array<const char*, 3> state_names{"u_n", "f2", "p_n"};

  double k1, k2, c2;
  PreloadDependence preload;

  explicit ZenerPreload(const Parameters<ZenerPreload>& p)
      : k1(p.get<"k1_0">()), k2(p.get<"k2_0">()), c2(p.get<"c2_0">()), preload(p) {}

  [[nodiscard]] int state_size() const { return 3; }
  void init_state(double /*length*/, double* state) const {
    state[0] = 0.0;
    state[1] = 0.0;
    state[2] = 0.0;
  }
  [[nodiscard]] bool evaluate(Point& p) const {
    const double u_n = p.committed[0];
    const double f2_n = p.committed[1];
    const double a = 0.5 * k2 * p.dt / c2;
    const double inv = 1.0 / (1.0 + a);
    const double f2 = ((1.0 - a) * inv) * f2_n + (k2 * inv) * (p.u - u_n);  // as in evaluate_batch
    const double p_ref = k1 * p.u + f2;
    const auto mapped = preload.map(p_ref, p.length, p.committed[2]);
    p.trial[0] = p.u;
    p.trial[1] = f2;
    p.trial[2] = mapped.p;
    p.force = p.length * mapped.p;
    p.dfdu = p.length * mapped.dp_dref * (k1 + k2 * inv);
    p.dfdv = 0.0;
    return mapped.ok;
  }
  /// The same update, four points at a time (GCC/clang vector extensions, trackdyn/sdk/simd.hpp:
  /// AVX2 where available), the preload map's series by PreloadDependence::map4; any point that
  /// needs the general map (large load) or the total form goes through evaluate(). Every operation
  /// is the one evaluate() performs, in the same order and without contraction, so the results are
  /// identical bit for bit.
  [[nodiscard]] int64_t evaluate_batch(const td_batch& b) const {
    using namespace trackdyn::sdk::simd;
    const double a = 0.5 * k2 * b.dt / c2;
    const double inv = 1.0 / (1.0 + a);
    const double c_f2 = (1.0 - a) * inv, c_du = k2 * inv, kt = k1 + k2 * inv;
    const auto lanes = [&](int64_t i) {
      const double* c = b.committed + 3 * i;
      const v4 u = load4(b.u + i), l = load4(b.length + i);
      const v4 f2 = c_f2 * gather4(c + 1, 3) + c_du * (u - gather4(c, 3));
      const v4 p_ref = k1 * u + f2;
      const auto mapped = preload.map4(p_ref, l);
      mapped.store(b, i, l, splat4(kt));
      double* t = b.trial + 3 * i;
      scatter4(t, 3, u);
      scatter4(t + 1, 3, f2);
      scatter4(t + 2, 3, mapped.p);
      return mapped.slow;
    };
    return batch4(b, lanes, [&](Point& p) { return evaluate(p); });
  }

  [[nodiscard]] std::complex<double> complex_stiffness(double omega, double static_force,
                                                       double length) const {
    const std::complex<double> iwc(0.0, omega * c2);
    const std::complex<double> ref = k1 + k2 * iwc / (k2 + iwc);
    return length * preload.small_signal_factor(static_force / length, length) * ref;
  }
};

}  // namespace

TRACKDYN_PLUGIN("trackdyn.zener_preload", "1.1.0",
                "Preload-dependent Zener law (Zener with k1, k2, c2 scaled by (1+P/P0)^x)", ZenerPreload)
