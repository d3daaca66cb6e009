// The smallest useful foundation law: a linear spring per unit length with an optional
// tension cut-off (a unilateral pad). Copy this file to start your own law.
//   F = l k u                   (u > 0 or bilateral)
//   F = 0                       (u <= 0 and unilateral)
#include <trackdyn/sdk/law.hpp>

namespace {

using namespace trackdyn::sdk;

struct LinearSpring {
  static constexpr const char* name = "linear_spring";
  static constexpr const char* summary = "linear spring per unit length, optionally without tension";
  static constexpr const char* equations =
      "F = l k u, or F = 0 for u <= 0 when unilateral = \"yes\"\n"
      "u: deflection (m, + = compression), l: support length (m)";
  static constexpr std::array<td_param_spec, 2> schema{
      required_real("k", "N/m^2", "stiffness per unit length", 0.0, unbounded),
      choice_param("unilateral", "no tension (the pad lifts off)", "no|yes", 0)};

  double k;
  bool unilateral;
  explicit LinearSpring(const Values& v) : k(v[0]), unilateral(v.choice(1) == 1) {}
  [[nodiscard]] int state_size() const { return 0; }
  void init_state(double /*length*/, double* /*state*/) const {}
  [[nodiscard]] bool evaluate(Point& p) const {
    const bool open = unilateral && p.u <= 0.0;
    p.force = open ? 0.0 : p.length * k * p.u;
    p.dfdu = open ? 0.0 : p.length * k;
    p.dfdv = 0.0;
    return true;
  }
  [[nodiscard]] std::complex<double> complex_stiffness(double /*omega*/, double static_force,
                                                       double length) const {
    if (unilateral && static_force <= 0.0) throw InvalidParameter("no small-signal stiffness in lift-off");
    return {length * k, 0.0};
  }
};

}  // namespace

TRACKDYN_PLUGIN("example.linear_spring", "0.1.0", "Example out-of-tree law: linear spring", LinearSpring)
