// kelvin_voigt: a linear spring and dashpot in parallel, per unit length of support.
//   F = l (k u + c v)          u: deflection (m, + = compression), v = du/dt, l: support length
//   K*(w) = l (k + i w c)      (e^{+i w t})
// No history: state_size = 0.
#include <trackdyn/sdk/law.hpp>

namespace {

using namespace trackdyn::sdk;

struct KelvinVoigt {
  static constexpr const char* name = "kelvin_voigt";
  static constexpr const char* summary = "linear spring k and dashpot c in parallel, per unit length";
  static constexpr const char* equations =
      "F = l * (k * u + c * v)\n"
      "K*(w) = l * (k + i w c)   (e^{+iwt}; independent of preload)\n"
      "u: deflection (m, positive = compression), v = du/dt (m/s), l: support length (m)";
  static constexpr std::array<td_param_spec, 2> schema{
      required_real("k", "N/m^2", "stiffness per unit length", 0.0, unbounded),
      real_param("c", "N s/m^2", "viscous damping per unit length", 0.0, 0.0, unbounded)};
  // What a fit frees besides the required k (abi.h td_extension): the dashpot, always.
  static constexpr std::array<td_extension, 1> extensions{
      {{"baseline", "damping", "c", "c=0", "", "the dashpot is fitted with the spring"}}};

  double k, c;
  explicit KelvinVoigt(const Parameters<KelvinVoigt>& p) : k(p.get<"k">()), c(p.get<"c">()) {}
  [[nodiscard]] int state_size() const { return 0; }
  void init_state(double /*length*/, double* /*state*/) const {}
  [[nodiscard]] bool evaluate(Point& p) const {
    p.force = p.length * (k * p.u + c * p.v);
    p.dfdu = p.length * k;
    p.dfdv = p.length * c;
    return true;
  }
  [[nodiscard]] std::complex<double> complex_stiffness(double omega, double /*static_force*/,
                                                       double length) const {
    return {length * k, length * omega * c};
  }
};

}  // namespace

TRACKDYN_PLUGIN("trackdyn.kelvin_voigt", "1.1.0", "Linear Kelvin-Voigt support (spring + dashpot)",
                KelvinVoigt)
