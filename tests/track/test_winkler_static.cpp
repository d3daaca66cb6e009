// Static point load on a long Euler-Bernoulli beam on a Winkler foundation vs Hetényi's closed
// form: the FE model (Hermite beam + consistent foundation matrix) must reproduce the deflection
// line and the bending moment under the load within 0.5 %.
#include "solver/spd_solver.hpp"
#include "support/closed_forms.hpp"
#include "track/beam.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

using namespace trackdyn;

namespace {
struct StaticSolution {
  track::Mesh mesh;
  std::vector<double> u;
};

StaticSolution solve_point_load(double length, double h, double k, double Q) {
  StaticSolution out{track::Mesh::uniform(length, h), {}};
  auto rail = track::assemble_rail(out.mesh, {6.4155e6, 60.21}, track::EndCondition::pinned,
                                   track::EndCondition::pinned);
  solver::SymmetricBandMatrix damping(out.mesh.dofs(), 3);
  track::add_winkler_foundation(out.mesh, k, 0.0, rail.stiffness, damping);
  for (auto d : rail.constrained) rail.stiffness.set_identity_row(d);
  out.u.assign(out.mesh.dofs(), 0.0);
  out.u[2 * (out.mesh.elements / 2)] = Q;  // load at the middle node, downward
  auto s = solver::make_spd_solver(solver::SolverKind::banded);
  s->factor(rail.stiffness);
  s->solve_in_place(out.u);
  return out;
}
}  // namespace

TEST_CASE("track: static point load on a Winkler beam matches Hetényi (deflection, moment)") {
  const double EI = 6.4155e6, k = 80e6, Q = 55e3;
  // 60 m is ~80 characteristic lengths 1/beta: the pinned ends are far enough to be invisible.
  const auto sol = solve_point_load(60.0, 0.05, k, Q);
  const std::size_t mid = sol.mesh.elements / 2;
  const double x0 = sol.mesh.node_position(mid);
  const double wmax = reference::hetenyi_deflection(0.0, Q, EI, k);

  // Deflection line within 0.5 % of the maximum, over +-6 m (beyond 3 wavelengths).
  double worst = 0.0;
  for (std::size_t i = 0; i < sol.mesh.nodes(); ++i) {
    const double x = sol.mesh.node_position(i) - x0;
    if (std::abs(x) > 6.0) continue;
    worst = std::max(worst, std::abs(sol.u[2 * i] - reference::hetenyi_deflection(x, Q, EI, k)));
  }
  CHECK(worst / wmax < 5e-3);
  CHECK(sol.u[2 * mid] == doctest::Approx(wmax).epsilon(5e-3));

  // Moment under the load: M = -EI w'' (sagging positive), from the two adjacent elements.
  auto moment_at_end = [&](std::size_t e, double xi) {
    const auto sh = track::hermite_shape(xi, sol.mesh.h);
    double w2 = 0.0;
    for (std::size_t q = 0; q < 4; ++q) w2 += sh.d2n[q] * sol.u[2 * e + q];
    return -EI * w2;
  };
  const double m_fe = 0.5 * (moment_at_end(mid - 1, 1.0) + moment_at_end(mid, 0.0));
  const double m_ref = reference::hetenyi_moment(0.0, Q, EI, k);
  CHECK(m_fe == doctest::Approx(m_ref).epsilon(5e-3));
  // And 1 m away, where the moment changes sign region is near pi/(4 beta) ~ 0.59 m.
  const std::size_t e1 = mid + static_cast<std::size_t>(std::llround(1.0 / sol.mesh.h));
  CHECK(moment_at_end(e1, 0.0) == doctest::Approx(reference::hetenyi_moment(1.0, Q, EI, k)).epsilon(0.01));
}

TEST_CASE("track: end conditions hold and do not disturb a load far from the ends") {
  // Pinned: w = 0 at the ends; clamped: w = 0 and theta = 0; free: neither. 30 m from the ends
  // the Hetényi solution is unaffected by the choice (beta * 30 m ~ 40).
  const double EI = 6.4155e6, k = 80e6, Q = 55e3;
  for (auto end : {track::EndCondition::pinned, track::EndCondition::clamped, track::EndCondition::free}) {
    const auto mesh = track::Mesh::uniform(60.0, 0.1);
    auto rail = track::assemble_rail(mesh, {EI, 60.21}, end, end);
    solver::SymmetricBandMatrix damping(mesh.dofs(), 3);
    track::add_winkler_foundation(mesh, k, 0.0, rail.stiffness, damping);
    for (auto d : rail.constrained) rail.stiffness.set_identity_row(d);
    std::vector<double> u(mesh.dofs(), 0.0);
    u[2 * (mesh.elements / 2)] = Q;
    u[2] = 0.3 * Q;  // a load next to the left end, so the end condition matters there
    auto s = solver::make_spd_solver(solver::SolverKind::banded);
    s->factor(rail.stiffness);
    s->solve_in_place(u);
    const std::size_t last = mesh.elements;
    if (end == track::EndCondition::free) {
      CHECK(rail.constrained.empty());
      CHECK(std::abs(u[0]) > 1e-6);
    } else {
      CHECK(u[0] == 0.0);
      CHECK(u[2 * last] == 0.0);
    }
    if (end == track::EndCondition::clamped) {
      CHECK(u[1] == 0.0);
      CHECK(u[2 * last + 1] == 0.0);
    } else {
      CHECK(std::abs(u[1]) > 1e-9);
    }
    CHECK(u[2 * (mesh.elements / 2)] ==
          doctest::Approx(reference::hetenyi_deflection(0.0, Q, EI, k)).epsilon(5e-3));
  }
}
