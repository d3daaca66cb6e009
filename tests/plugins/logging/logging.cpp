// logging: a valid by-name law that reports through the host, one ABI feature at a time:
//   test_logging: F = l k u (K* = l k), but
//     - its constructor logs a warning through the host's logger (sdk::log_message) when k < k_low,
//     - evaluate() throws sdk::NotConverged when u > u_not_converged and sdk::NumericalError when
//       u < -u_not_converged, each with its own message (TD_ERROR_NOT_CONVERGED, TD_ERROR_NUMERICAL),
//     - complex_stiffness throws sdk::Unsupported above a static force P_max (TD_ERROR_UNSUPPORTED),
//     - harmonic_stiffness throws sdk::InvalidParameter above an amplitude a_max
//       (TD_ERROR_INVALID_PARAMETER, not UNSUPPORTED),
//     - its state double is named "t" (time integrated, state_name).
//   test_conditional: F = l (k u + c v), reading c only when mode = "viscous": a parameter read for
//     one CHOICE value only is read (the plugin loads).
#include <trackdyn/sdk/law.hpp>

#include "../spring_law.hpp"

#include <string>

namespace {

using namespace trackdyn::sdk;

struct TestLogging {
  static constexpr const char* name = "test_logging";
  static constexpr const char* summary =
      "linear spring that logs and fails with its own reasons (test plugin)";
  static constexpr const char* equations = "F = l k u";
  static constexpr std::array<td_param_spec, 5> schema{
      real_param("k", "N/m^2", "stiffness per unit length", 1e7, 0.0, unbounded),
      real_param("k_low", "N/m^2", "below this k the constructor logs a warning", 1e6, 0.0, unbounded),
      real_param("u_not_converged", "m", "|u| beyond which evaluate() throws", 1.0, 0.0, unbounded),
      real_param("P_max", "N", "static force beyond which K* is unsupported", 1e30, 0.0, unbounded),
      real_param("a_max", "m", "amplitude beyond which the harmonic stiffness refuses", 1.0, 0.0, unbounded)};
  static constexpr std::array<const char*, 1> state_names{"t"};

  double k, u_nc, P_max, a_max;
  explicit TestLogging(const Parameters<TestLogging>& p)
      : k(p.get<"k">()), u_nc(p.get<"u_not_converged">()), P_max(p.get<"P_max">()), a_max(p.get<"a_max">()) {
    if (k < p.get<"k_low">())
      log_message(TD_LOG_WARNING, name, "k = %g N/m^2 is below k_low: a soft support", k);
  }
  [[nodiscard]] int state_size() const { return 1; }
  void init_state(double /*length*/, double* state) const { state[0] = 0.0; }
  [[nodiscard]] bool evaluate(Point& p) const {
    if (p.u > u_nc)
      throw NotConverged("test_logging: the local iteration did not converge at u = " + std::to_string(p.u));
    if (p.u < -u_nc) throw NumericalError("test_logging: tension beyond the law's domain");
    p.trial[0] = p.committed[0] + p.dt;
    p.force = p.length * k * p.u;
    p.dfdu = p.length * k;
    p.dfdv = 0.0;
    return true;
  }
  [[nodiscard]] std::complex<double> complex_stiffness(double /*omega*/, double static_force,
                                                       double length) const {
    if (static_force > P_max) throw Unsupported("test_logging: no K* above P_max");
    return {length * k, 0.0};
  }
  [[nodiscard]] std::complex<double> harmonic_stiffness(double omega, double static_force, double amplitude,
                                                        double length) const {
    if (amplitude > a_max) throw InvalidParameter("test_logging: amplitude above a_max");
    return complex_stiffness(omega, static_force, length);
  }
};

struct TestConditional : trackdyn::testing::Spring {
  static constexpr const char* name = "test_conditional";
  static constexpr const char* summary = "spring, and a dashpot when mode = viscous (test plugin)";
  static constexpr const char* equations = "F = l (k u + c v), c only when mode = viscous";
  static constexpr std::array<td_param_spec, 3> schema{
      real_param("k", "N/m^2", "stiffness per unit length", 1e7, 0.0, unbounded),
      real_param("c", "N s/m^2", "damping per unit length (mode = viscous)", 1e3, 0.0, unbounded),
      choice_param("mode", "elastic or viscous", "elastic|viscous", 0)};
  explicit TestConditional(const Parameters<TestConditional>& p) {
    k = p.get<"k">();
    if (p.is<"mode", "viscous">()) c = p.get<"c">();
  }
};

}  // namespace

TRACKDYN_PLUGIN("trackdyn.test.logging", "1.0.0", "Test plugin that logs and reports its own failures",
                TestLogging, TestConditional)
