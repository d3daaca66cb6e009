// The general engine (engine/general_simulation.hpp) against the fast engine, closed forms and
// its own convergence:
//   - on the seed's linear and non-linear tracks it reproduces the fast engine (same equations,
//     other DOF numbering and solver path) to the iteration tolerance;
//   - HHT-alpha and generalised-alpha converge to the Newmark solution at second order in dt;
//   - Zhai's explicit scheme: its stability limit from the estimated omega_max brackets the one of
//     the exact highest eigenfrequency, a step above it is refused, and below it the passage
//     agrees with Newmark's;
//   - discrete supports with a pad at every node, rigid below, are the nodal foundation.
#include "engine/general_simulation.hpp"
#include "support/compare.hpp"
#include "support/setups.hpp"
#include "vehicle/half_car.hpp"

#include <doctest/doctest.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

using namespace trackdyn;
using namespace trackdyn::testing;

namespace {

TraceRecorder run_general(engine::SimulationSetup s, double probe) {
  s.solver.general_engine = true;
  return run_trace(s, probe);
}
std::shared_ptr<const plugin::LawInstance> kelvin_voigt(double k, double c) {
  return builtin_registry().find("kelvin_voigt").create(std::vector<double>{k, c});
}

}  // namespace

TEST_CASE("general engine: reproduces the fast engine on the seed's linear track") {
  // Same linear equations: the two must agree to rounding (relative 1e-9 of the response).
  const auto s = seed_setup(30.0, 0.1, 5e-5, false, 0.3);
  const auto fast = run_trace(s, 15.0);
  const auto gen = run_general(s, 15.0);
  const double df = max_rel_diff(fast.contact_force, gen.contact_force);
  const double dw = max_rel_diff(fast.w_probe, gen.w_probe);
  MESSAGE("linear: contact force " << df << ", mid-span deflection " << dw << " (relative)");
  CHECK(df < 1e-9);
  CHECK(dw < 1e-9);
}

TEST_CASE("general engine: reproduces the fast engine on the seed's non-linear track") {
  // Both iterate the same modified Newton to rtol = 1e-9; the committed states differ by the
  // iteration error only.
  const auto s = seed_setup(30.0, 0.1, 5e-5, true, 0.3);
  const auto fast = run_trace(s, 15.0);
  const auto gen = run_general(s, 15.0);
  const double df = max_rel_diff(fast.contact_force, gen.contact_force);
  const double dw = max_rel_diff(fast.w_probe, gen.w_probe);
  MESSAGE("non-linear: contact force " << df << ", mid-span deflection " << dw << " (relative)");
  CHECK(df < 1e-6);
  CHECK(dw < 1e-6);
}

TEST_CASE("general engine: HHT-alpha and generalised-alpha converge at second order to Newmark") {
  // The schemes are second-order accurate: their difference from a fine-step reference shrinks
  // by ~4 per halving of dt. Reference: Newmark at dt / 8. Short track, the wheel's entry.
  const double T = 0.1;
  auto setup = [&](double dt, integrator::SchemeChoice sc) {
    auto s = seed_setup(12.0, 0.1, dt, false, T);
    s.scheme = sc;
    return s;
  };
  const double dt = 1e-4;
  const auto ref = run_general(setup(dt / 8.0, {}), 6.0);
  integrator::SchemeChoice hht;
  hht.kind = integrator::SchemeKind::hht;
  hht.alpha_f = 0.1;  // Hilber's alpha = -0.1
  hht.gamma = 0.6;
  hht.beta = 0.3025;
  integrator::SchemeChoice ga;
  ga.kind = integrator::SchemeKind::generalized_alpha;  // rho_inf = 0.8
  ga.alpha_m = (2 * 0.8 - 1) / 1.8;
  ga.alpha_f = 0.8 / 1.8;
  ga.gamma = 0.5 - ga.alpha_m + ga.alpha_f;
  ga.beta = 0.25 * std::pow(1.0 - ga.alpha_m + ga.alpha_f, 2);
  for (const auto& sc : {hht, ga}) {
    std::vector<double> err;
    for (const double h : {dt, dt / 2.0}) {
      const auto tr = run_general(setup(h, sc), 6.0);
      const auto stride = static_cast<std::size_t>(std::llround(h / (dt / 8.0)));
      double e = 0.0;
      for (std::size_t i = 0; i < tr.w_probe.size(); ++i)
        e = std::max(e, std::abs(tr.w_probe[i] - ref.w_probe[i * stride]));
      err.push_back(e / max_abs(ref.w_probe));
    }
    const double order = std::log2(err[0] / err[1]);
    MESSAGE((sc.kind == integrator::SchemeKind::hht ? "HHT" : "generalised-alpha")
            << ": error " << err[0] << " -> " << err[1] << ", order " << order);
    CHECK(order > 1.8);
    CHECK(err[0] < 0.05);
  }
}

TEST_CASE("general engine: Zhai's stability limit from the estimated omega_max") {
  // A 6 m rail on the seed's Winkler foundation, h = 0.2 m: the exact omega_max from the dense
  // generalised eigenproblem. The engine's estimate (power iteration, +5 %) must give a limit
  // between 0.9 and 1.0 of the exact one.
  // (undamped: no Rayleigh or foundation damping, so the limit is Omega_crit / omega_max)
  auto s = seed_setup(6.0, 0.2, 1e-7, false, 1e-6);
  s.track.rayleigh_beta = 0.0;
  s.track.winkler_damping = 0.0;
  s.scheme.kind = integrator::SchemeKind::zhai;
  const engine::GeneralSimulation sim(s);
  const auto sys = track::assemble_rail(s.track.mesh, s.track.rail, s.track.left, s.track.right);
  const auto n = static_cast<Eigen::Index>(s.track.mesh.dofs());
  Eigen::MatrixXd K(n, n), M(n, n), Kw(n, n), Cw(n, n);
  solver::SymmetricBandMatrix kf(s.track.mesh.dofs(), 3), cf(s.track.mesh.dofs(), 3);
  track::add_winkler_foundation(s.track.mesh, 80e6, 0.0, kf, cf);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      const auto a = static_cast<std::size_t>(i), b = static_cast<std::size_t>(j);
      K(i, j) = sys.stiffness(a, b) + kf(a, b);
      M(i, j) = sys.mass(a, b);
    }
  for (const auto d : sys.constrained) {
    const auto i = static_cast<Eigen::Index>(d);
    K.row(i).setZero();
    K.col(i).setZero();
    M.row(i).setZero();
    M.col(i).setZero();
    K(i, i) = 1.0;
    M(i, i) = 1.0;
  }
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(K, M);
  const double omega_max = std::sqrt(eig.eigenvalues().maxCoeff());
  const double exact = engine::zhai_stability_limit(0.5, 0.5) / omega_max;
  MESSAGE("Zhai: Omega_crit = " << engine::zhai_stability_limit(0.5, 0.5) << ", omega_max = " << omega_max
                                << " rad/s, dt_crit exact " << exact << " s, engine "
                                << sim.critical_time_step());
  CHECK(sim.critical_time_step() <= exact);
  CHECK(sim.critical_time_step() >= 0.9 * exact);
}

TEST_CASE("general engine: Zhai's scheme refuses a step above its limit and matches Newmark below it") {
  // With the seed's Rayleigh damping (beta = 2e-5 s) the rail's highest modes are overdamped,
  // which lowers the limit well below the undamped 2 / omega_max: running at 0.9 of the limit
  // the engine states must stay bounded.
  auto s = seed_setup(12.0, 0.2, 1e-7, false, 0.02);
  s.scheme.kind = integrator::SchemeKind::zhai;
  const double dt_crit = engine::GeneralSimulation(s).critical_time_step();
  s.dt = 1.2 * dt_crit;
  CHECK_THROWS_AS(engine::GeneralSimulation{s}, engine::UnstableTimeStep);
  // Below the limit: bounded and close to the implicit solution (Zhai is second order for
  // displacements; at dt ~ 1e-6 s both are converged to well under 1e-3).
  s.dt = 0.9 * dt_crit;
  s.steps = static_cast<std::size_t>(std::llround(0.02 / s.dt));
  const auto zhai = run_general(s, 6.0);
  auto n = s;
  n.scheme = {};
  n.dt = 1e-6;
  n.steps = 20000;
  const auto newmark = run_general(n, 6.0);
  // Compare the contact force at the common end time (wheel at x = 1.1 m).
  const double fz = zhai.contact_force.back(), fn = newmark.contact_force.back();
  MESSAGE("Zhai dt = " << s.dt << " s: F(t_end) = " << fz << " N, Newmark " << fn << " N");
  CHECK(std::abs(fz - fn) < 2e-3 * 55e3);
  CHECK(max_abs(zhai.contact_force) < 3.0 * 55e3);
}

TEST_CASE("general engine: a pad at every node on rigid sleepers is the nodal foundation") {
  // Sleepers at every node, each pad a Kelvin-Voigt element of the tributary stiffness; the
  // sleepers (1 kg) rest on a ballast layer 1e6 times stiffer, so they barely move: the rail sees
  // the nodal Kelvin-Voigt foundation of the fast engine, to O(k_pad / k_ballast) = 1e-6.
  auto nodal = seed_setup(12.0, 0.1, 5e-5, false, 0.1);
  nodal.track.winkler_stiffness = nodal.track.winkler_damping = 0.0;
  nodal.track.nodal_law = kelvin_voigt(80e6, 1e3);
  const auto ref = run_trace(nodal, 6.0);

  auto disc = nodal;
  disc.track.nodal_law = nullptr;
  engine::DiscreteSupports ds;
  const auto& mesh = disc.track.mesh;
  engine::SupportGroup inner{kelvin_voigt(80e6, 1e3), {}, false, 0.0, mesh.h, ""};
  engine::SupportGroup ends{kelvin_voigt(80e6, 1e3), {}, false, 0.0, 0.5 * mesh.h, ""};
  engine::SupportGroup ballast{kelvin_voigt(80e12, 0.0), {}, false, 0.0, 1.0, ""};
  for (std::size_t i = 0; i < mesh.nodes(); ++i) {
    ds.node.push_back(i);
    ds.sleeper_mass.push_back(1.0);
    (i == 0 || i + 1 == mesh.nodes() ? ends : inner).sleepers.push_back(i);
    ballast.sleepers.push_back(i);
  }
  ds.pads = {inner, ends};
  ds.ballast = {ballast};
  disc.track.discrete = ds;
  const auto gen = run_trace(disc, 6.0);
  const double df = max_rel_diff(ref.contact_force, gen.contact_force);
  const double dw = max_rel_diff(ref.w_probe, gen.w_probe);
  MESSAGE("pads at every node vs nodal foundation: contact force " << df << ", deflection " << dw);
  CHECK(df < 1e-4);
  CHECK(dw < 1e-4);
  // The scenario's linear_solver reaches the general engine: CHOLMOD's sparse Cholesky solves the
  // same SPD systems as the banded LAPACK one, to rounding (the discrete track's DOF numbering
  // leaves the system banded, so both apply).
  auto sparse = disc;
  sparse.solver.linear_solver = solver::SolverKind::sparse;
  const auto gs = run_trace(sparse, 6.0);
  const double ds_f = max_rel_diff(gen.contact_force, gs.contact_force);
  MESSAGE("discrete track, sparse against banded solver: contact force " << ds_f);
  CHECK(ds_f < 1e-9);
  CHECK(ds_f > 0.0);  // a different factorisation (the key is not ignored): not bit-identical
}

TEST_CASE("general engine: reproduces the fast engine with a half car on an irregular non-linear track") {
  // Four contacts (the multi-contact solve), a sprung vehicle in static equilibrium at t = 0
  // (initial_displacement) and an irregularity at every wheel: same equations in both engines.
  auto s = seed_setup(40.0, 0.1, 2e-5, true, 0.05);
  s.vehicle = std::make_shared<vehicle::HalfCar>(vehicle::HalfCarParameters{}, kSpeed, 21.0);
  const auto points = s.vehicle->contact_points();
  s.contact_irregularity.assign(points.size(), std::vector<double>(s.steps + 1));
  for (std::size_t j = 0; j < points.size(); ++j)
    for (std::size_t k = 0; k <= s.steps; ++k) {
      const double x = points[j].start_position + kSpeed * s.dt * static_cast<double>(k);
      s.contact_irregularity[j][k] = 0.3e-3 * std::sin(2.0 * M_PI * x / 1.7);  // 1.7 m wavelength
    }
  const auto fast = run_trace(s, 20.0);
  const auto gen = run_general(s, 20.0);
  const double df = max_rel_diff(fast.contact_force, gen.contact_force);
  const double dw = max_rel_diff(fast.w_probe, gen.w_probe);
  const double dz = max_rel_diff(fast.z_wheel, gen.z_wheel);
  MESSAGE("half car, irregular ERS track: contact force " << df << ", deflection " << dw << ", wheel " << dz);
  CHECK(df < 1e-6);
  CHECK(dw < 1e-6);
  CHECK(dz < 1e-6);
}

TEST_CASE("general engine: both engines accept the same contact irregularity and refuse the same") {
  // One series of steps + 1 samples per contact (the seed's single wheel) runs in both; a series one
  // sample longer is refused by both, with the counts (the general engine used to accept it).
  auto s = seed_setup(40.0, 0.1, 2e-5, false, 0.002);
  s.contact_irregularity.assign(1, std::vector<double>(s.steps + 2, 0.0));
  std::string fast_error, general_error;
  try {
    engine::Simulation sim(s);
  } catch (const std::invalid_argument& e) {
    fast_error = e.what();
  }
  try {
    engine::GeneralSimulation sim(s);
  } catch (const std::invalid_argument& e) {
    general_error = e.what();
  }
  CHECK(fast_error.find("needs steps + 1 = " + std::to_string(s.steps + 1)) != std::string::npos);
  CHECK(general_error == fast_error);
  s.contact_irregularity.assign(1, std::vector<double>(s.steps + 1, 0.0));
  CHECK_NOTHROW(engine::Simulation{s});
  CHECK_NOTHROW(engine::GeneralSimulation{s});
}
