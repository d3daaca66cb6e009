// The state at t = 0 (SimulationSetup::initial): the static equilibrium of the whole system under
// the loads at t = 0, given fields, and rest; checked against closed forms and against the
// defining property of a static start (nothing moves when nothing changes).
#include "engine/simulation.hpp"
#include "support/closed_forms.hpp"
#include "support/setups.hpp"
#include "vehicle/half_car.hpp"
#include "vehicle/sprung_mass.hpp"
#include "vehicle/static_state.hpp"

#include <doctest/doctest.h>

#include <cmath>

using namespace trackdyn;
using namespace trackdyn::testing;

namespace {

/// Keeps the wheel's contact force, its displacement and acceleration, and the rail under it.
class StartTrace final : public recorder::Recorder {
 public:
  void record(const recorder::StepView& v) override {
    force.emplace_back(v.contact_force.begin(), v.contact_force.end());
    w.push_back(v.contact_rail_deflection.empty() ? 0.0 : v.contact_rail_deflection[0]);
    zdd.emplace_back(v.zdd.begin(), v.zdd.end());
    z.emplace_back(v.z.begin(), v.z.end());
    double amax = 0.0;
    for (double a : v.a) amax = std::max(amax, std::abs(a));
    rail_a.push_back(amax);
  }
  std::vector<std::vector<double>> force, zdd, z;
  std::vector<double> w, rail_a;
};

StartTrace run(const engine::SimulationSetup& s) {
  engine::Simulation sim(s);
  StartTrace t;
  recorder::Recorder* recs[] = {&t};
  sim.run(recs);
  return t;
}

/// A standing seed wheelset (750 kg, 55 kN) on 30 m of UIC60 over an undamped 80 MN/m^2 track.
engine::SimulationSetup standing_wheel(engine::InitialKind kind, bool nonlinear = false,
                                       double duration = 4e-3) {
  auto s = seed_setup(30.0, 0.1, 2e-5, nonlinear, duration);
  s.track.rayleigh_beta = 0.0;
  s.track.winkler_damping = 0.0;
  s.vehicle = std::make_shared<vehicle::Wheelset>(750.0, 55e3, 0.0, 15.0);
  s.initial.kind = kind;
  return s;
}

double max_drift(const std::vector<double>& x) {
  double d = 0.0;
  for (double v : x) d = std::max(d, std::abs(v - x.front()));
  return d;
}

}  // namespace

TEST_CASE("initial state: a standing wheelset starting in equilibrium carries its load and stays") {
  // Static start: the contact is compressed by 55 kN / 1e9 N/m, its force is the load from t = 0,
  // the rail deflects as Hetényi's infinite beam (w(0) = Q beta / 2k, the rail ends are 15 m =
  // 20 / beta away), no acceleration; over 200 steps nothing moves (the start is an equilibrium of
  // the discrete system, not only of the continuous one).
  const auto t = run(standing_wheel(engine::InitialKind::static_equilibrium));
  CHECK(t.force[0][0] == doctest::Approx(55e3).epsilon(1e-12));
  CHECK(t.w[0] == doctest::Approx(reference::hetenyi_deflection(0.0, 55e3, kEI, 80e6)).epsilon(2e-4));
  CHECK(std::abs(t.zdd[0][0]) < 1e-9);
  CHECK(t.rail_a[0] == 0.0);
  CHECK(max_drift(t.w) < 1e-9 * t.w[0]);
  double fdrift = 0.0;
  for (const auto& f : t.force) fdrift = std::max(fdrift, std::abs(f[0] - 55e3));
  CHECK(fdrift < 1e-6 * 55e3);
}

TEST_CASE("initial state: the old start at rest drops the load on the track") {
  // At rest the contact is uncompressed and the full load acts at t = 0: the wheel accelerates at
  // Q / m, and on the undamped track the contact force overshoots the load (the 20 %)
  // within the first half period of the wheel's bounce on the track (about 60 Hz: 12 ms run).
  const auto t = run(standing_wheel(engine::InitialKind::rest, false, 12e-3));
  CHECK(t.force[0][0] == 0.0);
  CHECK(t.zdd[0][0] == doctest::Approx(55e3 / 750.0).epsilon(1e-12));
  double peak = 0.0;
  for (const auto& f : t.force) peak = std::max(peak, f[0]);
  CHECK(peak > 1.2 * 55e3);
}

TEST_CASE("initial state: a static start relaxes a Zener support law (no creep afterwards)") {
  // The seed's ERS (zener_preload) has a Maxwell branch: started with that branch loaded it would
  // relax and the rail would creep. The host brings it to its static equilibrium (the branch
  // relaxed, the parallel spring carrying the load), so the standing wheel stays put over 200
  // steps to rounding, on both engines, and both find the same static deflection.
  auto s = standing_wheel(engine::InitialKind::static_equilibrium, true);
  const auto fast = run(s);
  CHECK(fast.force[0][0] == doctest::Approx(55e3).epsilon(1e-12));
  CHECK(max_drift(fast.w) < 1e-8 * fast.w[0]);
  s.solver.general_engine = true;
  const auto general = run(s);
  CHECK(general.w[0] == doctest::Approx(fast.w[0]).epsilon(1e-10));
  CHECK(max_drift(general.w) < 1e-8 * general.w[0]);
}

TEST_CASE("initial state: the half car starts in equilibrium on its four wheels") {
  // The default coach (symmetric): each wheel carries a quarter of the weight from t = 0, every
  // DOF's acceleration is zero to rounding, and the contact forces do not move.
  auto s = seed_setup(60.0, 0.1, 2e-5, false, 2e-3);
  s.track.winkler_damping = 0.0;
  s.vehicle = std::make_shared<vehicle::HalfCar>(vehicle::HalfCarParameters{}, 0.0, 40.0);
  s.initial.kind = engine::InitialKind::static_equilibrium;
  const auto t = run(s);
  const double quarter = (17250.0 + 2 * 1750.0 + 4 * 1100.0) * vehicle::gravity / 4.0;
  for (std::size_t j = 0; j < 4; ++j) CHECK(t.force[0][j] == doctest::Approx(quarter).epsilon(1e-10));
  double amax = 0.0;
  for (double a : t.zdd[0]) amax = std::max(amax, std::abs(a));
  CHECK(amax < 1e-8);
  double fdrift = 0.0;
  for (const auto& f : t.force)
    for (std::size_t j = 0; j < 4; ++j) fdrift = std::max(fdrift, std::abs(f[j] - quarter));
  CHECK(fdrift < 1e-6 * quarter);
}

TEST_CASE("initial state: Biggs' sprung mass starts with its spring and contact compressed") {
  // Spring compressed by M g / k, contact by (M + m_w) g / k_c; both accelerations zero.
  auto s = seed_setup(30.0, 0.1, 2e-5, false, 1e-3);
  vehicle::SprungMassParameters p;
  p.mass = 5750.0;
  p.stiffness = 1595e3;
  p.wheel_mass = 57.5;
  s.vehicle = std::make_shared<vehicle::SprungMass>(p, 0.0, 15.0);
  s.initial.kind = engine::InitialKind::static_equilibrium;
  const auto t = run(s);
  const double g = vehicle::gravity;
  CHECK(t.force[0][0] == doctest::Approx((5750.0 + 57.5) * g).epsilon(1e-12));
  CHECK(t.z[0][1] - t.z[0][0] == doctest::Approx(5750.0 * g / 1595e3).epsilon(1e-10));
  CHECK(t.z[0][0] - t.w[0] == doctest::Approx((5750.0 + 57.5) * g / 1e9).epsilon(1e-8));
  CHECK(std::abs(t.zdd[0][0]) < 1e-6);
  CHECK(std::abs(t.zdd[0][1]) < 1e-9);
}

TEST_CASE("initial state: given fields start with the consistent acceleration") {
  // A simply supported beam (no foundation) released from its first mode w0 sin(pi x / L): the
  // consistent acceleration M a(0) = -K u(0) is -omega_1^2 w0 at mid-span (h = 0.25 m on 25 m:
  // the element frequency is within 1e-6 of the exact one).
  engine::SimulationSetup s;
  s.track.mesh = track::Mesh::uniform(25.0, 0.25);
  s.track.rail = {8.323e9, 2303.0};
  s.vehicle = std::make_shared<vehicle::NoVehicle>();
  s.dt = 1e-3;
  s.steps = 10;
  s.initial.kind = engine::InitialKind::given;
  s.initial.u.assign(s.track.mesh.dofs(), 0.0);
  s.initial.v.assign(s.track.mesh.dofs(), 0.0);
  const double k = M_PI / 25.0, w0 = 0.01;
  for (std::size_t i = 0; i < s.track.mesh.nodes(); ++i) {
    const double x = s.track.mesh.node_position(i);
    s.initial.u[2 * i] = w0 * std::sin(k * x);
    s.initial.u[2 * i + 1] = w0 * k * std::cos(k * x);
  }
  const double omega2 = k * k * k * k * 8.323e9 / 2303.0;
  for (bool general : {false, true}) {
    CAPTURE(general);
    s.solver.general_engine = general;
    const auto t = run(s);
    CHECK(t.rail_a[0] == doctest::Approx(omega2 * w0).epsilon(1e-5));
  }
}
