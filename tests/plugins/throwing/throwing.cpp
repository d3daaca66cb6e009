// throwing: a valid plugin whose law misbehaves on purpose.
//   test_throwing: F = l k u, but
//     - the constructor throws sdk::InvalidParameter when refuse = 1 (a legal schema value the
//       law itself refuses), and
//     - evaluate() returns false (numerical failure) as soon as |u| > u_fail.
// Used by the loader tests (constructor error -> PluginError naming law and plugin), the scenario
// tests and the CLI test (numerical failure -> exit code 4, no results left behind).
#include <trackdyn/sdk/law.hpp>

namespace {

using namespace trackdyn::sdk;

struct TestThrowing {
  static constexpr const char* name = "test_throwing";
  static constexpr const char* summary = "linear spring that fails beyond u_fail (test plugin)";
  static constexpr const char* equations = "F = l * k * u; failure when |u| > u_fail";
  static constexpr std::array<td_param_spec, 3> schema{
      real_param("k", "N/m^2", "stiffness per unit length", 1e7, 0.0, unbounded),
      real_param("u_fail", "m", "deflection beyond which evaluate() fails", 1.0, 0.0, unbounded),
      real_param("refuse", "-", "1: the constructor throws InvalidParameter", 0.0, 0.0, 1.0)};

  double k, u_fail;
  explicit TestThrowing(const Values& v) : k(v[0]), u_fail(v[1]) {
    if (v[2] > 0.5) throw InvalidParameter("refuse = 1: test_throwing refuses to be created");
  }
  [[nodiscard]] int state_size() const { return 0; }
  void init_state(double /*length*/, double* /*state*/) const {}
  [[nodiscard]] bool evaluate(Point& p) const {
    p.force = p.length * k * p.u;
    p.dfdu = p.length * k;
    p.dfdv = 0.0;
    return std::abs(p.u) <= u_fail;
  }
};

}  // namespace

TRACKDYN_PLUGIN("trackdyn.test.throwing", "1.2.0", "Test plugin that throws and fails on purpose",
                TestThrowing)
