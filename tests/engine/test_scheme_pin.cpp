// The schemes as the engines run them, pinned to the amplification-matrix analysis of
// integrator/stability.hpp (built from the schemes' raw defining equations, independently of the
// coefficients the engines use).
//
// The test problem is one exact mode of the finite-element track: a free-free rail on a uniform
// continuous Winkler foundation. Its foundation matrices are consistent (k int N^T N, c int N^T N),
// like the rail's mass (m int N^T N), and a rigid translation bends nothing, so a uniform
// deflection with zero rotation is an eigenvector with omega^2 = k/m and 2 xi omega = c/m. Released
// from w0, every node then follows the single-degree-of-freedom recurrence y_{n+1} = A y_n exactly
// (to rounding), whatever the mesh.
#include "engine/simulation.hpp"
#include "integrator/schemes.hpp"
#include "integrator/stability.hpp"
#include "vehicle/vehicle.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

using namespace trackdyn;

namespace {

class NodeTrace final : public recorder::Recorder {
 public:
  explicit NodeTrace(std::size_t dof) : dof_(dof) {}
  void record(const recorder::StepView& v) override { w.push_back(v.u[dof_]); }
  std::vector<double> w;

 private:
  std::size_t dof_;
};

constexpr double kMass = 60.0;    // kg/m
constexpr double kOmega = 800.0;  // rad/s
constexpr double kXi = 0.03;
constexpr double kW0 = 1e-3;  // m

/// The released translation mode on a 12 m free-free rail, h = 0.5 m; the rail is soft in bending
/// (EI = 2 kN m^2) so that Zhai's explicit limit, set by the mesh's highest mode, allows the step.
engine::SimulationSetup released_mode(const integrator::SchemeChoice& scheme, double dt, std::size_t steps) {
  engine::SimulationSetup s;
  s.track.mesh = track::Mesh::uniform(12.0, 0.5);
  s.track.rail = {2e3, kMass};
  s.track.left = s.track.right = track::EndCondition::free;
  s.track.winkler_stiffness = kMass * kOmega * kOmega;
  s.track.winkler_damping = 2.0 * kXi * kOmega * kMass;
  s.vehicle = std::make_shared<vehicle::NoVehicle>();
  s.scheme = scheme;
  if (scheme.kind == integrator::SchemeKind::newmark) {  // (plain Newmark reads these)
    s.newmark_beta = scheme.beta;
    s.newmark_gamma = scheme.gamma;
  }
  s.dt = dt;
  s.steps = steps;
  s.initial.kind = engine::InitialKind::given;
  s.initial.u.assign(s.track.mesh.dofs(), 0.0);
  s.initial.v.assign(s.track.mesh.dofs(), 0.0);
  for (std::size_t i = 0; i < s.track.mesh.nodes(); ++i) s.initial.u[2 * i] = kW0;
  return s;
}

/// u_n of the test equation from u_0 = w0, v_0 = 0 with the consistent a_0 = -omega^2 w0, by the
/// amplification matrix (Zhai: its first step has psi = phi = 0, then y = (u_n, dt v_n, dt^2 a_{n-1})).
std::vector<double> recurrence(const integrator::SchemeChoice& scheme, double dt, std::size_t steps) {
  const double Omega = kOmega * dt;
  const Eigen::Matrix3d A = integrator::amplification_matrix(scheme, Omega, kXi);
  std::vector<double> u{kW0};
  const double a0 = -kOmega * kOmega * kW0;
  Eigen::Vector3d y(kW0, 0.0, dt * dt * a0);
  if (scheme.kind == integrator::SchemeKind::zhai) {
    y = Eigen::Vector3d(kW0 + 0.5 * dt * dt * a0, dt * dt * a0, dt * dt * a0);  // (u_1, dt v_1, dt^2 a_0)
    u.push_back(y[0]);
  }
  while (u.size() <= steps) {
    y = A * y;
    u.push_back(y[0]);
  }
  return u;
}

double run_and_compare(const integrator::SchemeChoice& scheme, double dt, std::size_t steps, bool general) {
  auto s = released_mode(scheme, dt, steps);
  s.solver.general_engine = general;
  const std::size_t mid = 2 * (s.track.mesh.nodes() / 2);
  engine::Simulation sim(s);
  NodeTrace trace(mid);
  recorder::Recorder* recs[] = {&trace};
  sim.run(recs);
  const auto ref = recurrence(scheme, dt, steps);
  REQUIRE(trace.w.size() == ref.size());
  double err = 0.0;
  for (std::size_t n = 0; n < ref.size(); ++n) err = std::max(err, std::abs(trace.w[n] - ref[n]));
  return err / kW0;
}

}  // namespace

TEST_CASE("engine: every scheme runs as its amplification matrix on an exact mode of the track") {
  // Omega = omega dt = 0.4 (implicit) and 0.2 (Zhai); 300 steps are ~19 and ~10 periods, over which
  // the schemes' numerical damping and period error separate them by far more than the 1e-9
  // tolerance (checked below against the average-acceleration recurrence).
  struct Case {
    const char* name;
    integrator::SchemeChoice scheme;
    double dt;
    bool general;
  };
  const double dt = 0.4 / kOmega;
  const Case cases[] = {
      {"newmark (fast engine)", integrator::newmark(), dt, false},
      {"newmark (general engine)", integrator::newmark(), dt, true},
      {"newmark beta 0.3025 gamma 0.6", integrator::newmark(0.3025, 0.6), dt, true},
      {"hht alpha -0.3", integrator::hht(-0.3), dt, true},
      {"generalized alpha rho 0.5", integrator::generalized_alpha(0.5), dt, true},
      {"zhai 0.5 0.5", integrator::zhai(0.5, 0.5), 0.2 / kOmega, true},
      {"zhai 0.3 0.6", integrator::zhai(0.3, 0.6), 0.2 / kOmega, true},
  };
  const auto average = recurrence(integrator::newmark(), dt, 300);
  for (std::size_t i = 0; i < std::size(cases); ++i) {
    const auto& c = cases[i];
    CAPTURE(c.name);
    if (i >= 2) {
      // This scheme's recurrence differs from average acceleration's by far more than the
      // tolerance: running the wrong coefficients fails the check.
      const auto own = recurrence(c.scheme, c.dt, 300);
      double d = 0.0;
      for (std::size_t n = 0; n < own.size(); n += c.dt == dt ? 1 : 2)
        d = std::max(d, std::abs(own[n] - average[c.dt == dt ? n : n / 2]));
      CHECK(d / kW0 > 1e-2);
    }
    CHECK(run_and_compare(c.scheme, c.dt, 300, c.general) < 1e-9);
  }
}
