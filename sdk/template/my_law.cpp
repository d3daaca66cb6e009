// my_law: a Kelvin-Voigt support (spring k and dashpot c in parallel, per unit length) — the
// starting point of your own law. Replace the physics in evaluate() and complex_stiffness(),
// keep the promises (trackdyn/abi.h, checked by `trackdyn plugins check my_law`):
//   F = l (k u + c v)           u: deflection (m, + = compression), v = du/dt (m/s)
//   dF/du = l k, dF/dv = l c    consistent with the update (here it is exact)
//   K*(w) = l (k + i w c)       small-signal complex stiffness, e^{+i w t}
// l is the support's length (m): tributary length on a track, sample length on the lab bench.
#include <trackdyn/sdk/law.hpp>

namespace {

using namespace trackdyn::sdk;

struct MyLaw {
  // What `trackdyn plugins` shows; `name` is what scenarios write in `law = "..."`.
  static constexpr const char* name = "my_law";
  static constexpr const char* summary = "Kelvin-Voigt support per unit length (template)";
  static constexpr const char* equations =
      "F = l (k u + c v), K*(w) = l (k + i w c)\n"
      "u: deflection (m, + = compression), v = du/dt, l: support length (m)";
  // The schema: names, SI units, docs, defaults and bounds. It drives scenario validation, error
  // messages, `plugins describe`, fitting bounds and the contract suite.
  static constexpr std::array<td_param_spec, 2> schema{
      real_param("k", "N/m^2", "stiffness per unit length", 80e6, 0.0, unbounded),
      real_param("c", "N s/m^2", "viscous damping per unit length", 1e3, 0.0, unbounded)};

  double k, c;
  // Parameters by name: p.get<"k">() is checked against `schema` when this file compiles (a name
  // the schema lacks is an error naming it), and trackdyn refuses a law that never reads a
  // parameter it declares.
  explicit MyLaw(const Parameters<MyLaw>& p) : k(p.get<"k">()), c(p.get<"c">()) {}

  // Doubles of state per support (committed at t_n, trial at t_n+1; the host owns them). The law
  // is not given the previous deflection u_n: a law that needs it keeps it here (state[0] = u_n).
  [[nodiscard]] int state_size() const { return 0; }
  void init_state(double /*length*/, double* /*state*/) const {}

  // The pure update: from p.committed, p.u, p.v, p.length, p.dt to p.trial, force and tangents.
  // Return false on a numerical failure (the host reports it with the point and time), or throw
  // sdk::NumericalError / sdk::NotConverged with your own message.
  [[nodiscard]] bool evaluate(Point& p) const {
    p.force = p.length * (k * p.u + c * p.v);
    p.dfdu = p.length * k;
    p.dfdv = p.length * c;
    return true;
  }

  // Optional: the small-signal K* about a static force on the support (used by `trackdyn fit`
  // and checked against a harmonic time-domain run by the contract suite).
  [[nodiscard]] std::complex<double> complex_stiffness(double omega, double /*static_force*/,
                                                       double length) const {
    return {length * k, length * omega * c};
  }
};

}  // namespace

// Plugin id (reverse-DNS of your group), semantic version, one-line description, the law(s).
TRACKDYN_PLUGIN("example.my_law", "0.1.0", "my_law: a template foundation law", MyLaw)
