// good_extra: a minimal, valid, out-of-tree-style foundation law written with the C++ SDK only.
//   test_spring: F = l k u (linear spring per unit length, no damping, no history)
// The loader tests find it through TRACKDYN_PLUGIN_PATH and keep an instance alive past the
// Registry that loaded it.
#include <trackdyn/sdk/law.hpp>

namespace {

using namespace trackdyn::sdk;

struct TestSpring {
  static constexpr const char* name = "test_spring";
  static constexpr const char* summary = "linear spring k per unit length (test plugin)";
  static constexpr const char* equations = "F = l * k * u";
  static constexpr std::array<td_param_spec, 1> schema{
      real_param("k", "N/m^2", "stiffness per unit length", 1e7, 0.0, unbounded)};

  double k;
  explicit TestSpring(const Parameters<TestSpring>& p) : k(p.get<"k">()) {}
  [[nodiscard]] int state_size() const { return 0; }
  void init_state(double /*length*/, double* /*state*/) const {}
  [[nodiscard]] bool evaluate(Point& p) const {
    p.force = p.length * k * p.u;
    p.dfdu = p.length * k;
    p.dfdv = 0.0;
    return true;
  }
};

}  // namespace

TRACKDYN_PLUGIN("trackdyn.test.good_extra", "0.3.1", "Out-of-tree style test plugin", TestSpring)
