#include "engine/static_equilibrium.hpp"

#include "engine/simulation.hpp"
#include "engine/step_failure.hpp"
#include "solver/spd_solver.hpp"
#include "vehicle/static_state.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace trackdyn::engine {

namespace {

double relative(std::span<const double> x, std::size_t p, std::size_t q) {
  return q == ground_dof ? x[p] : x[p] - x[q];
}

double max_abs(std::span<const double> x) {
  double m = 0.0;
  for (const double v : x) m = std::max(m, std::abs(v));
  return m;
}

/// Every link evaluated at q (scale * deformation along a path when scale < 1), v = 0, over dt.
void evaluate(std::span<const StaticLinks> links, std::span<const double> q, double scale, double dt) {
  for (const auto& g : links) {
    auto hu = g.host->u();
    auto hv = g.host->v();
    for (std::size_t k = 0; k < g.p.size(); ++k) {
      hu[k] = scale * relative(q, g.p[k], g.q[k]) - (g.gap.empty() ? 0.0 : g.gap[k]);
      hv[k] = 0.0;
    }
    if (g.host->evaluate(dt) != TD_OK) {
      const long long i = g.host->failed_index();
      throw NumericalFailure("static initial state: " + g.where + "law '" + g.host->law().law().name() +
                                 "' failed" + (i >= 0 ? " at element " + std::to_string(i) : std::string()) +
                                 ": " + g.host->message(),
                             0.0, 0);
    }
  }
}

void commit(std::span<const StaticLinks> links) {
  for (const auto& g : links) g.host->commit();
}

bool stateful(std::span<const StaticLinks> links) {
  for (const auto& g : links)
    if (g.host->law().state_size() > 0 || g.host->unilateral()) return true;
  return false;
}

/// Newton on the track for the load vector F (links evaluated from their committed states over
/// dt); commits the links at the solution. Returns the iterations.
int solve_track(const StaticProblem& p, std::span<const double> F, std::vector<double>& q) {
  const auto& K = *p.stiffness;
  const std::size_t n = K.size();
  std::vector<double> r(n), Kq(n);
  auto solver = solver::make_spd_solver(solver::SolverKind::banded);
  double last = HUGE_VAL;
  for (int it = 1; it <= p.max_iterations; ++it) {
    evaluate(p.links, q, 1.0, p.relax_dt);
    if (it > 1 && last <= p.tolerance * std::max(max_abs(q), 1e-30)) {
      commit(p.links);
      return it;
    }
    K.multiply(q, Kq);
    for (std::size_t i = 0; i < n; ++i) r[i] = F[i] - Kq[i];
    solver::SymmetricBandMatrix T = K;
    for (const auto& g : p.links) {
      const auto f = g.host->force();
      const auto k = g.host->dfdu();
      for (std::size_t e = 0; e < g.p.size(); ++e) {
        const double kk = std::max(0.0, k[e]);
        r[g.p[e]] -= f[e];
        T.add(g.p[e], g.p[e], kk);
        if (g.q[e] != ground_dof) {
          r[g.q[e]] += f[e];
          T.add(g.q[e], g.q[e], kk);
          T.add(std::max(g.p[e], g.q[e]), std::min(g.p[e], g.q[e]), -kk);
        }
      }
    }
    for (const auto d : p.constrained) {
      T.set_identity_row(d);
      r[d] = 0.0;
    }
    try {
      solver->factor(T);
    } catch (const std::runtime_error& e) {
      throw NumericalFailure(
          std::string("static initial state: the track has no static equilibrium (its stiffness matrix is "
                      "singular: a rail without supports or ends that hold it?): ") +
              e.what(),
          0.0, 0);
    }
    solver->solve_in_place(r);
    for (std::size_t i = 0; i < n; ++i) q[i] += r[i];
    last = max_abs(r);
    if (!std::isfinite(last))
      throw NumericalFailure("static initial state: non-finite displacement in the Newton iteration", 0.0, 0);
  }
  throw NumericalFailure("static initial state: Newton's iteration did not converge in " +
                             std::to_string(p.max_iterations) + " iterations (last correction " +
                             failure::number("%.3g", last) + " m)",
                         0.0, 0);
}

}  // namespace

void add_point_force(std::span<double> F, const RailPoint& pt, double force) {
  for (std::size_t k = 0; k < 4; ++k) F[pt.dof[k]] += pt.shape[k] * force;
}

double rail_deflection(std::span<const double> q, const RailPoint& pt) {
  double w = 0.0;
  for (std::size_t k = 0; k < 4; ++k) w += pt.shape[k] * q[pt.dof[k]];
  return w;
}

std::vector<double> initial_acceleration(const solver::SymmetricBandMatrix& M,
                                         const solver::SymmetricBandMatrix& K,
                                         const solver::SymmetricBandMatrix& C,
                                         std::span<const std::size_t> constrained,
                                         std::span<const RailPoint> points, std::span<const double> forces,
                                         std::span<const double> u, std::span<const double> v,
                                         std::span<const double> f_links) {
  const std::size_t n = M.size();
  std::vector<double> r(n, 0.0), t(n);
  for (std::size_t k = 0; k < points.size(); ++k) add_point_force(r, points[k], forces[k]);
  K.multiply(u, t);
  for (std::size_t i = 0; i < n; ++i) r[i] -= t[i];
  C.multiply(v, t);
  for (std::size_t i = 0; i < n; ++i) r[i] -= t[i];
  for (std::size_t i = 0; i < f_links.size(); ++i) r[i] -= f_links[i];
  auto Mf = M;
  for (const auto d : constrained) {
    Mf.set_identity_row(d);
    r[d] = 0.0;
  }
  auto solver = solver::make_spd_solver(solver::SolverKind::banded);
  solver->factor(Mf);
  solver->solve_in_place(r);
  return r;
}

void relax_links(std::span<const StaticLinks> links, std::span<const double> q, double relax_dt,
                 int increments) {
  const int steps = stateful(links) ? std::max(1, increments) : 1;
  for (int i = 1; i <= steps; ++i) {
    evaluate(links, q, static_cast<double>(i) / steps, relax_dt);
    commit(links);
  }
}

StaticSolution solve_static(const StaticProblem& p) {
  if (!p.stiffness || !p.vehicle) throw std::invalid_argument("solve_static: no stiffness or vehicle");
  const std::size_t n = p.stiffness->size();
  const auto& veh = *p.vehicle;
  const auto points = veh.contact_points();
  if (points.size() != p.contacts.size() || p.forces.size() != p.force.size())
    throw std::invalid_argument("solve_static: one rail point per contact and per force needed");
  std::vector<std::size_t> wheel_dofs;
  for (const auto& c : points) {
    if (std::find(wheel_dofs.begin(), wheel_dofs.end(), c.dof) != wheel_dofs.end())
      throw std::invalid_argument("solve_static: two contact points on one vehicle DOF");
    wheel_dofs.push_back(c.dof);
  }
  const auto nv = static_cast<Eigen::Index>(veh.dofs());
  const Eigen::MatrixXd Kv = veh.stiffness();
  const Eigen::VectorXd Q = p.load_factor * veh.external_force();

  StaticSolution out;
  out.q.assign(n, 0.0);
  out.z = Eigen::VectorXd::Zero(nv);
  // The wheel loads of the vehicle on rigid wheels (linear in the loads).
  std::vector<double> R(points.size(), 0.0);
  if (!points.empty()) {
    R = vehicle::static_wheel_loads(veh);
    for (auto& r : R) r *= p.load_factor;
  }
  const bool path = stateful(p.links);
  std::vector<double> F(n), zw(points.size());
  for (int pass = 0; pass < 50; ++pass) {
    std::fill(F.begin(), F.end(), 0.0);
    for (std::size_t j = 0; j < points.size(); ++j) add_point_force(F, p.contacts[j], R[j]);
    for (std::size_t k = 0; k < p.forces.size(); ++k) add_point_force(F, p.forces[k], p.force[k]);
    if (pass == 0 && path) {
      // Quasi-static loading from rest, then held until the laws have settled.
      const int steps = std::max(1, p.increments);
      std::vector<double> Fi(n);
      for (int i = 1; i <= steps; ++i) {
        for (std::size_t k = 0; k < n; ++k) Fi[k] = F[k] * static_cast<double>(i) / steps;
        out.iterations += solve_track(p, Fi, out.q);
      }
    }
    if (path) {
      for (int hold = 0; hold < 100; ++hold) {
        const std::vector<double> before = out.q;
        out.iterations += solve_track(p, F, out.q);
        double change = 0.0;
        for (std::size_t k = 0; k < n; ++k) change = std::max(change, std::abs(out.q[k] - before[k]));
        if (change <= 1e3 * p.tolerance * std::max(max_abs(out.q), 1e-30)) break;
        if (hold == 99)
          throw NumericalFailure(
              "static initial state: the laws do not settle under the static load (held 100 times)", 0.0, 0);
      }
    } else {
      out.iterations += solve_track(p, F, out.q);
    }
    if (points.empty()) break;
    // The wheels on the deflected rail, the suspension on the wheels, and the wheel loads again.
    for (std::size_t j = 0; j < points.size(); ++j)
      zw[j] = rail_deflection(out.q, p.contacts[j]) + (p.irregularity.empty() ? 0.0 : p.irregularity[j]) +
              p.contact.static_compression(R[j]);
    out.z = vehicle::suspension_equilibrium(Kv, Q, wheel_dofs, zw);
    const Eigen::VectorXd reaction = Q - Kv * out.z;
    double change = 0.0, scale = 1.0;
    for (std::size_t j = 0; j < points.size(); ++j) {
      const double r = reaction[static_cast<Eigen::Index>(wheel_dofs[j])];
      if (r < 0.0)
        throw NumericalFailure("static initial state: wheel " + std::to_string(j) +
                                   " would pull on the rail (a negative static wheel load)",
                               0.0, 0);
      change = std::max(change, std::abs(r - R[j]));
      scale = std::max(scale, std::abs(r));
      R[j] = r;
    }
    if (change <= 1e-10 * scale) break;
    if (pass == 49)
      throw NumericalFailure("static initial state: the vehicle's wheel loads do not settle on the track",
                             0.0, 0);
  }
  out.contact_force = R;
  return out;
}

}  // namespace trackdyn::engine
