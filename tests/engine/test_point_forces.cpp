// Massless point forces (SimulationSetup::forces), the vehicle's load ramp and foundations that
// vary along the track (continuous zones, nodal segments) in both engines.
#include "engine/rail_system.hpp"
#include "engine/simulation.hpp"
#include "support/closed_forms.hpp"
#include "support/compare.hpp"
#include "support/setups.hpp"
#include "vehicle/force_signal.hpp"

#include <doctest/doctest.h>

#include <cmath>

using namespace trackdyn;
using namespace trackdyn::testing;

namespace {

class RailTrace final : public recorder::Recorder {
 public:
  explicit RailTrace(double x) : x_(x) {}
  void record(const recorder::StepView& v) override {
    w.push_back(v.rail_field(v.u, x_));
    if (!v.load_position.empty()) w_load.push_back(v.rail_field(v.u, v.load_position[0]));
    if (!v.support_force.empty()) support.assign(v.support_force.begin(), v.support_force.end());
  }
  std::vector<double> w, w_load, support;

 private:
  double x_;
};

RailTrace run(const engine::SimulationSetup& s, double x) {
  engine::Simulation sim(s);
  RailTrace t(x);
  recorder::Recorder* recs[] = {&t};
  sim.run(recs);
  return t;
}

/// 40 m of UIC60 on the seed's linear or non-linear track, no vehicle, point forces.
engine::SimulationSetup forces_only(bool nonlinear, double duration) {
  auto s = seed_setup(40.0, 0.1, 2e-5, nonlinear, duration);
  s.vehicle = std::make_shared<vehicle::NoVehicle>();
  return s;
}

engine::PointForce force(double x0, double v, const vehicle::ForceSignal& sig, double ramp, double dt,
                         std::size_t steps) {
  return {"force", x0, v, vehicle::sample_force(sig, ramp, dt, steps)};
}

vehicle::ForceSignal constant(double P) {
  vehicle::ForceSignal s;
  s.magnitude = P;
  return s;
}

vehicle::ForceSignal harmonic(double P, double dP, double f) {
  vehicle::ForceSignal s;
  s.kind = vehicle::ForceSignal::Kind::harmonic;
  s.magnitude = P;
  s.amplitude = dP;
  s.frequency = f;
  return s;
}

}  // namespace

TEST_CASE("point forces: two moving forces on a linear track superpose") {
  // Linear track: the response to two forces (a constant one and a harmonic one, 3 m apart) is
  // the sum of the responses to each, to rounding. Rounding here is that of a banded solve per step
  // (about cond(A) eps relative) carried through the recursion: measured 0.96e-12 of the peak with
  // GCC -O3 and 1.01e-12 with clang -O1 (the sanitizer build); 4e-12 bounds both, far below the
  // response to either force alone (each is a sizeable part of the peak).
  auto s = forces_only(false, 0.1);
  const auto f1 = force(10.0, 55.0, constant(50e3), 0.0, s.dt, s.steps);
  const auto f2 = force(7.0, 55.0, harmonic(20e3, 5e3, 80.0), 0.0, s.dt, s.steps);
  s.forces = {f1};
  const auto a = run(s, 14.0);
  s.forces = {f2};
  const auto b = run(s, 14.0);
  s.forces = {f1, f2};
  const auto ab = run(s, 14.0);
  double d = 0.0, m = 0.0;
  for (std::size_t i = 0; i < ab.w.size(); ++i) {
    d = std::max(d, std::abs(ab.w[i] - a.w[i] - b.w[i]));
    m = std::max(m, std::abs(ab.w[i]));
  }
  CHECK(d < 4e-12 * m);
}

TEST_CASE("point forces: a standing force on a long ramp settles at the static deflection") {
  // 50 kN at 20 m, raised over 20 ms ((1 - cos)/2, four cut-on periods), on the undamped seed
  // track: at the end of the ramp and 10 ms later the deflection under it is Hetényi's
  // Q beta / 2k within 1 % (what remains of the switching on is small).
  auto s = forces_only(false, 0.03);
  s.track.winkler_damping = 0.0;
  s.track.rayleigh_beta = 0.0;
  s.forces = {force(20.0, 0.0, constant(50e3), 0.02, s.dt, s.steps)};
  const auto t = run(s, 20.0);
  const double ws = reference::hetenyi_deflection(0.0, 50e3, kEI, 80e6);
  CHECK(t.w.back() == doctest::Approx(ws).epsilon(0.01));
  CHECK(t.w[1000] == doctest::Approx(ws).epsilon(0.01));
}

TEST_CASE("point forces: the general engine reproduces the fast one") {
  // A moving harmonic force (and a standing one) on the non-linear ERS track, static start:
  // Newmark on the general engine equals the fast engine to the iteration tolerance.
  auto s = forces_only(true, 0.05);
  s.forces = {force(10.0, 55.0, harmonic(50e3, 10e3, 60.0), 0.0, s.dt, s.steps),
              force(30.0, 0.0, constant(20e3), 0.0, s.dt, s.steps)};
  s.initial.kind = engine::InitialKind::static_equilibrium;
  const auto fast = run(s, 14.0);
  s.solver.general_engine = true;
  const auto general = run(s, 14.0);
  CHECK(max_rel_diff(fast.w, general.w) < 1e-7);
}

TEST_CASE("point forces: HHT-alpha weights the forces of both ends of the step") {
  // The generalised-alpha family evaluates the loads at t_{n+1-alpha_f}: with alpha_f = 0 (HHT
  // alpha = 0 is Newmark's average acceleration) the general engine's HHT equals Newmark, and a
  // small alpha stays within the scheme's O(dt^2) difference of it.
  auto s = forces_only(false, 0.05);
  s.forces = {force(10.0, 55.0, harmonic(50e3, 10e3, 60.0), 0.0, s.dt, s.steps)};
  s.solver.general_engine = true;
  const auto newmark = run(s, 14.0);
  s.scheme.kind = integrator::SchemeKind::hht;
  s.scheme.alpha_f = 0.05;
  s.scheme.alpha_m = 0.0;
  s.scheme.gamma = 0.55;
  s.scheme.beta = 0.275625;
  const auto hht = run(s, 14.0);
  CHECK(max_rel_diff(newmark.w, hht.w) < 0.02);
  CHECK(max_rel_diff(newmark.w, hht.w) > 0.0);
}

TEST_CASE("point forces: the vehicle's load ramp starts a wheelset unloaded") {
  // With a load factor rising from 0 the wheelset starts at rest on an uncompressed contact with
  // no load: nothing moves at first, and after the ramp the contact carries the full 55 kN.
  auto s = seed_setup(40.0, 0.1, 2e-5, false, 0.08);
  s.vehicle = std::make_shared<vehicle::Wheelset>(750.0, 55e3, 0.0, 20.0);
  s.load_factor.resize(s.steps + 1);
  for (std::size_t n = 0; n <= s.steps; ++n)
    s.load_factor[n] = vehicle::ramp_factor(0.05, static_cast<double>(n) * s.dt);
  engine::Simulation sim(s);
  class Force final : public recorder::Recorder {
   public:
    void record(const recorder::StepView& v) override {
      f.push_back(v.contact_force[0]);
      zdd.push_back(v.zdd[0]);
    }
    std::vector<double> f, zdd;
  } trace;
  recorder::Recorder* recs[] = {&trace};
  sim.run(recs);
  CHECK(trace.zdd[0] == 0.0);
  CHECK(trace.f.back() == doctest::Approx(55e3).epsilon(0.01));
}

TEST_CASE("foundation zones: a nodal zone with the base law changes nothing, another law changes it there") {
  // Nodal segments with the base law instance itself are the uniform foundation bit for bit; a
  // stiffer zone (k1 doubled from 20 m on) lowers the deflection under a standing force there.
  auto s = forces_only(true, 0.02);
  s.forces = {force(25.0, 0.0, constant(50e3), 0.0, s.dt, s.steps)};
  s.initial.kind = engine::InitialKind::static_equilibrium;
  const auto uniform = run(s, 25.0);
  const std::size_t first = 200, count = s.track.mesh.nodes() - first;  // x >= 20 m
  s.track.nodal_segments = {{first, count, s.track.nodal_law}};
  const auto same = run(s, 25.0);
  CHECK(same.w == uniform.w);
  const std::vector<double> stiffer{124e6, 9.6e6, 0.7e6, 64e3, 0.21, 0.0, 1.0, 0.0};
  s.track.nodal_segments = {{first, count, builtin_registry().find("zener_preload").create(stiffer)}};
  const auto zoned = run(s, 25.0);
  CHECK(zoned.w[0] < 0.8 * uniform.w[0]);
  s.solver.general_engine = true;  // the general engine's groups give the same
  const auto general = run(s, 25.0);
  CHECK(max_rel_diff(zoned.w, general.w) < 1e-7);
  CHECK(zoned.support.size() == s.track.mesh.nodes());  // every node's force for the recorders
}

TEST_CASE("foundation zones: a continuous zone over the whole rail is the uniform foundation of its values") {
  // The profile's element integrals (Gauss on the pieces) equal the uniform consistent matrices.
  engine::TrackModel a, b;
  a.mesh = b.mesh = track::Mesh::uniform(10.0, 0.1);
  a.rail = b.rail = {kEI, kRailMass};
  a.winkler_stiffness = 160e6;
  a.winkler_damping = 2e3;
  b.winkler_stiffness = 40e6;
  b.winkler_zones = {{0.0, 10.0, 160e6, 2e3, 0.0}};
  const auto ra = engine::assemble_rail_system(a), rb = engine::assemble_rail_system(b);
  double dk = 0.0, dc = 0.0;
  for (std::size_t i = 0; i < ra.K.size(); ++i)
    for (std::size_t j = (i >= 3 ? i - 3 : 0); j <= i; ++j) {
      dk = std::max(dk, std::abs(ra.K(i, j) - rb.K(i, j)));
      dc = std::max(dc, std::abs(ra.C(i, j) - rb.C(i, j)));
    }
  CHECK(dk < 1e-12 * ra.K(10, 10));
  CHECK(dc < 1e-12 * ra.C(10, 10) + 1e-300);
}

TEST_CASE("foundation zones: a taper integrates the linear stiffness exactly") {
  // A zone k: 40 -> 160 MN/m^2 tapered over 3 m from x = 4.05 m (inside an element): the
  // assembled foundation's total stiffness sum_ij K_f,ij over the w DOFs equals int k dx (the
  // Hermite shapes' w parts sum to 1), i.e. 40e6 * 10 + 120e6 * (10 - 4.05 - 1.5). (A rail
  // without bending stiffness: K is the foundation alone.)
  engine::TrackModel t;
  t.mesh = track::Mesh::uniform(10.0, 0.1);
  t.rail = {0.0, kRailMass};
  t.winkler_stiffness = 40e6;
  t.winkler_zones = {{4.05, 10.0, 160e6, 0.0, 3.0}};
  const auto with = engine::assemble_rail_system(t);
  double total = 0.0;
  for (std::size_t i = 0; i < with.K.size(); i += 2)
    for (std::size_t j = 0; j < with.K.size(); j += 2)
      if (i >= j ? i - j <= 3 : j - i <= 3) total += with.K(i, j);
  CHECK(total == doctest::Approx(40e6 * 10.0 + 120e6 * (10.0 - 4.05 - 1.5)).epsilon(1e-12));
}
