// The seed passage at reduced size: convergence of the mean rail deflection under the wheel in
// the mesh and in the time step, the fixed-matrix iteration against a fully converged Newton
// solve, and the banded against the general sparse path.
#include "support/compare.hpp"
#include "support/setups.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

using namespace trackdyn;
using namespace trackdyn::testing;

namespace {
// Mean rail deflection under the wheel while it is within +-8 m of the middle of a 40 m track.
double mean_contact_deflection(const TraceRecorder& tr, double middle) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < tr.t.size(); ++i)
    if (std::abs(tr.x_wheel[i] - middle) <= 8.0) {
      sum += tr.w_under_wheel[i];
      ++n;
    }
  return sum / static_cast<double>(n);
}
}  // namespace

TEST_CASE("engine: passage converges in the time step (non-linear ERS track)") {
  std::vector<double> m;
  for (double dt : {8e-5, 4e-5, 2e-5})
    m.push_back(mean_contact_deflection(run_trace(seed_setup(40.0, 0.1, dt, true), 20.0), 20.0));
  const double order = std::log2(std::abs(m[0] - m[1]) / std::abs(m[1] - m[2]));
  MESSAGE("mean contact deflection " << m[0] << " " << m[1] << " " << m[2] << " m; observed dt order "
                                     << order);
  CHECK(std::abs(m[1] - m[2]) < std::abs(m[0] - m[1]));
  CHECK(order > 1.5);
  CHECK(std::abs(m[1] - m[2]) / m[2] < 1e-3);
}

TEST_CASE("engine: passage converges in the mesh (non-linear ERS track)") {
  std::vector<double> m;
  for (double h : {0.4, 0.2, 0.1})
    m.push_back(mean_contact_deflection(run_trace(seed_setup(40.0, h, 2e-5, true), 20.0), 20.0));
  const double order = std::log2(std::abs(m[0] - m[1]) / std::abs(m[1] - m[2]));
  MESSAGE("mean contact deflection " << m[0] << " " << m[1] << " " << m[2] << " m; observed mesh order "
                                     << order);
  CHECK(std::abs(m[1] - m[2]) < std::abs(m[0] - m[1]));
  CHECK(order > 1.0);
  CHECK(std::abs(m[1] - m[2]) / m[2] < 1e-2);
}

TEST_CASE("engine: fixed-matrix iteration matches a fully converged Newton solve to 1e-6") {
  auto fast = seed_setup(20.0, 0.1, 2e-5, true);
  auto full = fast;
  full.solver.full_newton = true;
  full.solver.rtol = 1e-12;
  const auto a = run_trace(fast, 10.0);
  const auto b = run_trace(full, 10.0);
  MESSAGE("contact force rel. diff " << max_rel_diff(b.contact_force, a.contact_force)
                                     << ", mid-span deflection " << max_rel_diff(b.w_probe, a.w_probe));
  CHECK(max_rel_diff(b.contact_force, a.contact_force) < 1e-6);
  CHECK(max_rel_diff(b.w_probe, a.w_probe) < 1e-6);
}

TEST_CASE("engine: banded and general sparse paths give the same passage") {
  for (bool nonlinear : {false, true}) {
    auto banded = seed_setup(20.0, 0.1, 2e-5, nonlinear, 0.1);
    auto sparse = banded;
    sparse.solver.linear_solver = solver::SolverKind::sparse;
    const auto a = run_trace(banded, 10.0);
    const auto b = run_trace(sparse, 10.0);
    CHECK(max_rel_diff(a.contact_force, b.contact_force) < 1e-9);
    CHECK(max_rel_diff(a.w_under_wheel, b.w_under_wheel) < 1e-9);
  }
}

TEST_CASE("engine: the wheel loses contact over a dip, and the contact force is the law at the compression") {
  // A 1 mm deep, 0.3 m long cosine dip of the rail top (irregularity r > 0 opens the gap) at
  // 55.6 m/s asks the wheel to follow 0.5 mm (2 pi v / 0.3 m)^2 = 680 m/s^2 downward, while the
  // 55 kN load on the 750 kg wheel gives it 73 m/s^2 at most: the wheel leaves the rail. The
  // recorded force must be the linear law k max(0, z_wheel - w_rail - r) (k = 1e9 N/m) of the
  // recorded wheel and rail displacements at every step, so the gap is really open
  // (z_wheel < w_rail + r) where the force is 0, and the spring never pulls. The contact solve is
  // exact for a linear track (one linear system per step): the tolerance 1e-6 N of a 55 kN load is
  // round-off of the displacements (1e-15 m) times k, with margin.
  auto setup = seed_setup(20.0, 0.1, 2e-5, false, 0.05);
  const double x0 = 1.0, length = 0.3, depth = 1e-3;
  std::vector<double> r(setup.steps + 1, 0.0);
  for (std::size_t i = 0; i <= setup.steps; ++i) {
    const double x = kSpeed * setup.dt * static_cast<double>(i) - x0;  // the wheel starts at 0
    if (x > 0.0 && x < length) r[i] = 0.5 * depth * (1.0 - std::cos(2.0 * M_PI * x / length));
  }
  setup.contact_irregularity = {r};
  const auto tr = run_trace(setup, 10.0);
  const double k = 1e9;
  REQUIRE(tr.contact_force.size() == r.size());
  double worst = 0.0;
  std::size_t open = 0, closed = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const double delta = tr.z_wheel[i] - tr.w_under_wheel[i] - r[i];
    worst = std::max(worst, std::abs(tr.contact_force[i] - k * std::max(0.0, delta)));
    ++(delta < 0.0 ? open : closed);
  }
  MESSAGE("steps with the gap open " << open << " of " << r.size() << "; worst |F - k delta+| " << worst
                                     << " N");
  CHECK(worst < 1e-6);
  CHECK(open > 10);  // more than a touch: the wheel flies for a while (0.2 ms = 10 steps)
  CHECK(closed > open);
}

TEST_CASE("engine: a nonlinear solve that cannot converge stops with time, step, position and cause") {
  // One iteration is never enough for the non-linear track (the first correction, from the
  // predictor, is not a converged state): the run must stop with a clear error, not carry on.
  auto setup = seed_setup(20.0, 0.1, 2e-5, true, 0.01);
  setup.solver.max_iterations = 1;
  engine::Simulation sim(setup);
  std::vector<recorder::Recorder*> none;
  try {
    sim.run(none);
    FAIL("the run should have stopped");
  } catch (const engine::NumericalFailure& e) {
    const std::string what = e.what();
    CHECK(what.find("did not converge in 1 iterations") != std::string::npos);
    CHECK(what.find("at t = ") != std::string::npos);
    CHECK(what.find("step 1") != std::string::npos);
    CHECK(what.find("wheel at x = ") != std::string::npos);
    CHECK(e.step() == 1);
  }
}

TEST_CASE("engine: a diverging response is stopped and named") {
  // A tiny max_deflection turns the ordinary passage into a "diverging response" at once.
  auto setup = seed_setup(20.0, 0.1, 2e-5, false, 0.01);
  setup.solver.max_deflection = 1e-9;
  engine::Simulation sim(setup);
  std::vector<recorder::Recorder*> none;
  CHECK_THROWS_WITH_AS(sim.run(none), doctest::Contains("diverging response"), engine::NumericalFailure);
}

TEST_CASE("engine: without the kept columns of A^-1 (memory budget 0) the passage is the same") {
  for (bool nonlinear : {false, true}) {
    auto kept = seed_setup(20.0, 0.1, 2e-5, nonlinear, 0.1);
    auto solved = kept;
    solved.solver.column_budget = 0;
    const auto a = run_trace(kept, 10.0);
    const auto b = run_trace(solved, 10.0);
    CHECK(max_rel_diff(a.contact_force, b.contact_force) < 1e-9);
    CHECK(max_rel_diff(a.w_probe, b.w_probe) < 1e-9);
  }
}
