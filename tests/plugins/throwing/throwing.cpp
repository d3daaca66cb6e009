// throwing: a valid plugin whose law misbehaves on purpose, one ABI entry point at a time.
//   test_throwing: F = l k u (K* = l k), but
//     - the constructor throws sdk::InvalidParameter when refuse = 1 (a legal schema value the
//       law itself refuses),
//     - evaluate() returns false (numerical failure) as soon as |u| > u_fail,
//     - evaluate() returns a NaN force once the time it has integrated (its one state variable,
//       t_n+1 = t_n + dt) exceeds nan_after,
//     - fail_in = "<entry point>" makes that entry point throw (exception = "std": a
//       std::runtime_error, "unknown": an int), so each entry of the td_law table can be shown to
//       become a clear error naming plugin and law: create, state_size, init_state, evaluate,
//       complex_stiffness, harmonic_stiffness, destroy.
// Used by the loader tests, the scenario tests, the CLI test and the bad-input catalogue
// (tests/bad_inputs/).
#include <trackdyn/sdk/law.hpp>

#include <limits>
#include <stdexcept>

namespace {

using namespace trackdyn::sdk;

enum Entry { none, create, state_size, init_state, evaluate, complex_stiffness, harmonic_stiffness, destroy };

struct TestThrowing {
  static constexpr const char* name = "test_throwing";
  static constexpr const char* summary = "linear spring that fails on demand (test plugin)";
  static constexpr const char* equations =
      "F = l * k * u; failure when |u| > u_fail; NaN force after t > nan_after; fail_in throws";
  static constexpr std::array<td_param_spec, 6> schema{
      real_param("k", "N/m^2", "stiffness per unit length", 1e7, 0.0, unbounded),
      real_param("u_fail", "m", "deflection beyond which evaluate() fails", 1.0, 0.0, unbounded),
      real_param("refuse", "-", "1: the constructor throws InvalidParameter", 0.0, 0.0, 1.0),
      real_param("nan_after", "s", "time after which evaluate() returns a NaN force", 1e30, 0.0, unbounded),
      choice_param("fail_in", "entry point that throws",
                   "none|create|state_size|init_state|evaluate|complex_stiffness|harmonic_stiffness|destroy",
                   0),
      choice_param("exception", "what fail_in throws: a std::exception or something else", "std|unknown", 0)};

  double k, u_fail, nan_after;
  int fail_in, exception;
  explicit TestThrowing(const Parameters<TestThrowing>& p)
      : k(p.get<"k">()),
        u_fail(p.get<"u_fail">()),
        nan_after(p.get<"nan_after">()),
        fail_in(p.choice<"fail_in">()),
        exception(p.choice<"exception">()) {
    if (p.get<"refuse">() > 0.5) throw InvalidParameter("refuse = 1: test_throwing refuses to be created");
    fail_if(create);
  }
  ~TestThrowing() noexcept(false) { fail_if(destroy); }

  void fail_if(Entry e) const {
    if (fail_in != e) return;
    if (exception == 1) throw 42;
    static constexpr const char* names[] = {
        "none",   "create", "state_size", "init_state", "evaluate", "complex_stiffness", "harmonic_stiffness",
        "destroy"};
    throw std::runtime_error(std::string("test_throwing: ") + names[e] + " throws on purpose");
  }
  [[nodiscard]] int state_size() const {
    fail_if(Entry::state_size);
    return 1;
  }
  void init_state(double /*length*/, double* state) const {
    fail_if(Entry::init_state);
    state[0] = 0.0;
  }
  [[nodiscard]] bool evaluate(Point& p) const {
    fail_if(Entry::evaluate);
    p.trial[0] = p.committed[0] + p.dt;
    p.force = p.trial[0] > nan_after ? std::numeric_limits<double>::quiet_NaN() : p.length * k * p.u;
    p.dfdu = p.length * k;
    p.dfdv = 0.0;
    return std::abs(p.u) <= u_fail;
  }
  [[nodiscard]] std::complex<double> complex_stiffness(double /*omega*/, double /*static_force*/,
                                                       double length) const {
    fail_if(Entry::complex_stiffness);
    return {length * k, 0.0};
  }
  [[nodiscard]] std::complex<double> harmonic_stiffness(double /*omega*/, double /*static_force*/,
                                                        double /*amplitude*/, double length) const {
    fail_if(Entry::harmonic_stiffness);
    return {length * k, 0.0};
  }
};

}  // namespace

TRACKDYN_PLUGIN("trackdyn.test.throwing", "1.2.0", "Test plugin that throws and fails on purpose",
                TestThrowing)
