#include "engine/general_simulation.hpp"

#include "engine/contact_coupling.hpp"
#include "engine/flush_denormals.hpp"
#include "engine/rail_system.hpp"
#include "engine/static_equilibrium.hpp"
#include "engine/step_failure.hpp"
#include "foundation/law_host.hpp"
#include "integrator/schemes.hpp"
#include "integrator/stability.hpp"
#include "solver/band_eigen.hpp"
#include "vehicle/static_state.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace trackdyn::engine {

namespace {
constexpr std::size_t ground = ground_dof;
}  // namespace

// (a named namespace, not an anonymous one: Impl, declared in the header, holds these)
namespace general_detail {

/// A group of law elements between DOF pairs (p above q, or q the ground).
struct LinkGroup {
  foundation::LawHost host;
  std::vector<std::size_t> p, q;
  std::vector<double> gap, kref;
  std::vector<std::size_t> index;  // sleeper (discrete) or node (nodal foundation) of each element
  int layer = -1;                  // SupportLayerKind, or -1: a nodal foundation
  std::string where;
  LinkGroup(std::shared_ptr<const plugin::LawInstance> law, std::vector<double> lengths)
      : host(std::move(law), std::move(lengths)) {}
};

}  // namespace general_detail
using general_detail::LinkGroup;

std::string needs_general_engine(const SimulationSetup& setup) {
  if (setup.track.discrete) return "a discretely supported track";
  if (setup.scheme.kind != integrator::SchemeKind::newmark) return "a scheme other than Newmark";
  return "";
}

double zhai_stability_limit(double psi, double phi, double xi) {
  integrator::SchemeChoice zhai;
  zhai.kind = integrator::SchemeKind::zhai;
  zhai.zhai_psi = psi;
  zhai.zhai_phi = phi;
  // q'' = -omega^2 q - 2 xi omega q': the spectral radius of one step (integrator/stability.hpp).
  auto radius = [&](double om) { return integrator::spectral_properties(zhai, om, xi).spectral_radius; };
  // Stable from 0 up to the limit; find the first Omega where the radius exceeds 1 (+ rounding).
  double lo = 0.0, hi = 1e-4;
  while (radius(hi) <= 1.0 + 1e-9 && hi < 10.0) {
    lo = hi;
    hi *= 1.25;
  }
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (radius(mid) <= 1.0 + 1e-9 ? lo : hi) = mid;
  }
  return lo;
}

struct GeneralSimulation::Impl {
  std::size_t n = 0, nr = 0, nodes = 0, nv = 0, nc = 0, kd = 0;
  std::vector<std::size_t> gdof;  // global DOF of rail DOF k
  std::vector<std::size_t> sleeper_dof, ballast_dof;
  solver::SymmetricBandMatrix K, M, C, A;
  solver::BandOperator Kop, Mop, Cop;
  std::vector<char> constrained;
  std::vector<std::size_t> constrained_list;
  std::unique_ptr<solver::SpdSolver> solver;  // A (implicit) or M (explicit)
  std::vector<LinkGroup> groups;
  // scheme
  bool explicit_scheme = false;
  // The scheme's coefficients, from the tested source (integrator/schemes.hpp): the implicit
  // family's, or Zhai's for the first step (no a_{n-1}) and the later ones.
  integrator::ImplicitCoefficients ic;
  integrator::ZhaiCoefficients zhai_first, zhai_later;
  double psi = 0.5, phi = 0.5, dt_critical = 0.0;
  // state
  std::vector<double> u, v, a, a_prev, uk, d0, hm, hc, w, rhs, fn, vbase;
  std::vector<double> ur, vr, ar;  // rail DOFs gathered for the recorders
  // vehicle
  Eigen::MatrixXd Mv, Cv, Kv, Avv_inv, Mv_inv;
  Eigen::VectorXd Q, z, zd, zdd, zdd_prev, zk, z_new, zfree, rv, tmp_v, hmv, hcv;
  Eigen::VectorXd lambda_n;  // the contact forces of t_n (the weighted schemes' old forces)
  ContactCoupling coupling;  // the lambda solve (engine/contact_coupling.hpp)
  // contacts
  std::vector<vehicle::ContactPoint> points;
  std::vector<std::size_t> contact_dof;
  std::vector<std::array<std::size_t, 4>> bidx, bidx_n;
  std::vector<std::array<double, 4>> shape, shape_n;
  std::vector<char> on_rail, on_rail_n;
  std::vector<std::vector<double>> Y;
  std::vector<double> contact_force, contact_position, contact_rail_w, irr;
  // point forces: position and magnitude now, and the rail points of t_n and t_{n+1}
  std::vector<double> force_position, force_value, force_value_n;
  std::vector<RailPoint> force_point, force_point_n;
  std::vector<double> winkler_k, winkler_c;  // a varying continuous foundation at the nodes (recorders)
  // recorder extras
  std::vector<double> node_force, sleeper_position, sleeper_w, ballast_w, pad_force, ballast_force,
      subgrade_force;

  double dot_B(std::size_t j, std::span<const double> x) const {
    const auto& s = shape[j];
    const auto& b = bidx[j];
    return s[0] * x[b[0]] + s[1] * x[b[1]] + s[2] * x[b[2]] + s[3] * x[b[3]];
  }
  /// B_j . x for every contact into `out` (0 off the rail: B_j is zero there).
  void rail_at_contacts(std::span<const double> x, std::span<double> out) const {
    for (std::size_t j = 0; j < nc; ++j) out[j] = on_rail[j] ? dot_B(j, x) : 0.0;
  }
  double rel(const std::vector<double>& x, std::size_t p, std::size_t q) const {
    return q == ground ? x[p] : x[p] - x[q];
  }
  /// Laws at the trial point x (velocities from the scheme: a1 x + vbase, or `vel` if given).
  int32_t evaluate(const std::vector<double>& x, const std::vector<double>* vel, double dt,
                   LinkGroup*& failed) {
    for (auto& g : groups) {
      auto hu = g.host.u();
      auto hv = g.host.v();
      for (std::size_t k = 0; k < g.p.size(); ++k) {
        hu[k] = rel(x, g.p[k], g.q[k]) - g.gap[k];
        hv[k] = vel ? rel(*vel, g.p[k], g.q[k])
                    : ic.damping * rel(x, g.p[k], g.q[k]) + rel(vbase, g.p[k], g.q[k]);
      }
      const int32_t st = g.host.evaluate(dt);
      if (st != TD_OK) {
        failed = &g;
        return st;
      }
    }
    return TD_OK;
  }
  /// out (+)= -f (and, with kref, + k_ref (x_p - x_q)) on the link DOFs.
  void add_link_forces(const std::vector<double>* x, std::vector<double>& out) const {
    for (const auto& g : groups) {
      const auto f = g.host.force();
      for (std::size_t k = 0; k < g.p.size(); ++k) {
        const double r = (x ? g.kref[k] * rel(*x, g.p[k], g.q[k]) : 0.0) - f[k];
        out[g.p[k]] += r;
        if (g.q[k] != ground) out[g.q[k]] -= r;
      }
    }
  }
  void locate_contacts(const track::Mesh& mesh, const track::RailProperties& rail, double speed, double t) {
    for (std::size_t j = 0; j < nc; ++j) {
      const double x = points[j].start_position + speed * t;
      contact_position[j] = x;
      on_rail[j] = (x >= 0.0 && x <= mesh.length) ? 1 : 0;
      std::size_t e = 0;
      double xi = 0.0;
      mesh.locate(x, e, xi);
      const auto sh = track::rail_shape(rail, xi, mesh.h);
      for (std::size_t q = 0; q < 4; ++q) {
        bidx[j][q] = gdof[2 * e + q];
        shape[j][q] = (on_rail[j] && !constrained[bidx[j][q]]) ? sh.n[q] : 0.0;
      }
    }
  }
  /// The state at t = 0 other than rest (engine/static_equilibrium.hpp); the links' reference
  /// tangent then belongs to that state. s0: the vehicle's load factor at t = 0.
  void initial_state(const SimulationSetup& su, double s0) {
    const auto kind = su.initial.kind;
    if (kind == InitialKind::rest) {
      // At rest; point forces already on at t = 0 accelerate the rail: M a(0) = F(0).
      bool loaded = false;
      for (const double f : force_value) loaded = loaded || f != 0.0;
      if (!loaded) return;
      const std::vector<double> rest(n, 0.0);
      a = initial_acceleration(M, K, C, constrained_list, force_point, force_value, rest, rest, {});
      a_prev = a;
      return;
    }
    const auto& tm = su.track;
    std::vector<StaticLinks> links;
    for (auto& g : groups) {
      StaticLinks l;
      l.host = &g.host;
      l.p = g.p;
      l.q = g.q;
      l.gap = g.gap;
      l.where = g.where;
      links.push_back(std::move(l));
    }
    std::vector<RailPoint> wheels;
    for (std::size_t j = 0; j < nc; ++j)
      wheels.push_back(rail_point(tm, points[j].start_position, constrained, gdof));
    std::vector<double> r0(nc, 0.0);
    for (std::size_t j = 0; j < nc; ++j)
      r0[j] = su.contact_irregularity.empty() ? 0.0 : su.contact_irregularity[j][0];
    if (kind == InitialKind::static_equilibrium) {
      StaticProblem p;
      p.stiffness = &K;
      p.constrained = constrained_list;
      p.links = links;
      p.vehicle = su.vehicle.get();
      p.load_factor = s0;
      p.contacts = wheels;
      p.irregularity = r0;
      p.forces = force_point;
      p.force = force_value;
      p.contact = su.contact;
      p.relax_dt = su.initial.relax_dt;
      const StaticSolution sol = solve_static(p);
      u = sol.q;
      z = sol.z;
      contact_force = sol.contact_force;
    } else {
      if (su.initial.u.size() != nr || su.initial.v.size() != nr)
        throw std::invalid_argument("simulation: the given initial fields need one value per rail DOF");
      if (!sleeper_dof.empty())
        throw std::invalid_argument("simulation: given initial fields on a discretely supported track");
      for (std::size_t k = 0; k < nr; ++k) {
        const std::size_t g = gdof[k];
        u[g] = constrained[g] ? 0.0 : su.initial.u[k];
        v[g] = constrained[g] ? 0.0 : su.initial.v[k];
      }
      relax_links(links, u, su.initial.relax_dt, 10);
      std::vector<double> zw(nc);
      for (std::size_t j = 0; j < nc; ++j) zw[j] = rail_deflection(u, wheels[j]) + r0[j];
      if (nv) z = vehicle::suspension_equilibrium(Kv, s0 * Q, contact_dof, zw);
    }
    const auto nvi = static_cast<Eigen::Index>(nv);
    zd = Eigen::VectorXd::Zero(nvi);
    if (nv) {
      Eigen::VectorXd r = s0 * Q - Kv * z;
      for (std::size_t j = 0; j < nc; ++j) r[static_cast<Eigen::Index>(contact_dof[j])] -= contact_force[j];
      zdd = Mv_inv * r;
    }
    zdd_prev = zdd;
    for (std::size_t j = 0; j < nc; ++j) {
      contact_rail_w[j] = rail_deflection(u, wheels[j]);
      lambda_n[static_cast<Eigen::Index>(j)] = contact_force[j];
    }
    // The links at the initial state: their forces (f_n, the step-0 view) and tangents.
    LinkGroup* failed = nullptr;
    if (evaluate(u, &v, su.dt, failed) != TD_OK)
      throw failure::law_failed_at_start(failed->host, failed->where, "at the initial state");
    for (auto& g : groups)
      for (std::size_t k = 0; k < g.p.size(); ++k)
        g.kref[k] = std::max(0.0, g.host.dfdu()[k] + (explicit_scheme ? 0.0 : ic.damping) * g.host.dfdv()[k]);
    std::fill(fn.begin(), fn.end(), 0.0);
    add_link_forces(nullptr, fn);
    for (auto& x : fn) x = -x;
    std::fill(a.begin(), a.end(), 0.0);
    if (kind == InitialKind::given) {
      // Consistent initial acceleration: M a(0) = F(0) - K u - C v - f(u, v).
      a = initial_acceleration(M, K, C, constrained_list, force_point, force_value, u, v, fn);
    }
    a_prev = a;
  }
  void gather_rail() {
    for (std::size_t k = 0; k < nr; ++k) {
      ur[k] = u[gdof[k]];
      vr[k] = v[gdof[k]];
      ar[k] = a[gdof[k]];
    }
    std::fill(node_force.begin(), node_force.end(), 0.0);
    for (const auto& g : groups) {
      const auto f = g.host.force();
      for (std::size_t k = 0; k < g.p.size(); ++k) {
        const std::size_t i = g.index[k];
        if (g.layer < 0) {
          node_force[i] = f[k];
          continue;
        }
        switch (static_cast<SupportLayerKind>(g.layer)) {
          case SupportLayerKind::pad:
            pad_force[i] = f[k];
            break;
          case SupportLayerKind::ballast:
            ballast_force[i] = f[k];
            break;
          case SupportLayerKind::subgrade:
            subgrade_force[i] = f[k];
            break;
        }
      }
    }
    for (std::size_t i = 0; i < sleeper_dof.size(); ++i) {
      sleeper_w[i] = u[sleeper_dof[i]];
      ballast_w[i] = ballast_dof.empty() ? 0.0 : u[ballast_dof[i]];
    }
  }
};

GeneralSimulation::GeneralSimulation(SimulationSetup setup)
    : setup_(std::move(setup)), impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  const auto& tm = setup_.track;
  const auto& mesh = tm.mesh;
  if (!setup_.vehicle) throw std::invalid_argument("simulation: no vehicle");
  const auto& sc = setup_.scheme;
  const double dt = setup_.dt;
  s.explicit_scheme = sc.kind == integrator::SchemeKind::zhai;
  s.psi = sc.zhai_psi;
  s.phi = sc.zhai_phi;
  if (s.explicit_scheme) {
    s.zhai_first = integrator::zhai_coefficients(sc, dt, true);
    s.zhai_later = integrator::zhai_coefficients(sc, dt, false);
  } else {
    // A plain Newmark choice takes the setup's beta/gamma.
    integrator::SchemeChoice choice = sc;
    if (sc.kind == integrator::SchemeKind::newmark) {
      choice.beta = setup_.newmark_beta;
      choice.gamma = setup_.newmark_gamma;
      choice.alpha_m = choice.alpha_f = 0.0;
    }
    s.ic = integrator::implicit_coefficients(choice, dt);
  }

  // ---- DOF numbering: per node (w, theta), then the sleeper (and ballast block) at that node ---
  s.nodes = mesh.nodes();
  s.nr = mesh.dofs();
  const DiscreteSupports* ds = tm.discrete ? &*tm.discrete : nullptr;
  if (ds && (tm.nodal_law || !tm.nodal_segments.empty()))
    throw std::invalid_argument("simulation: a nodal law and discrete supports together");
  std::vector<long> sleeper_at(s.nodes, -1);
  if (ds) {
    if (ds->sleeper_mass.size() != ds->sleepers() ||
        (ds->three_layer() && ds->ballast_mass.size() != ds->sleepers()))
      throw std::invalid_argument("simulation: one sleeper (and ballast) mass per sleeper needed");
    for (std::size_t i = 0; i < ds->sleepers(); ++i) {
      if (ds->node[i] >= s.nodes || (i > 0 && ds->node[i] <= ds->node[i - 1]))
        throw std::invalid_argument("simulation: sleeper nodes must increase within the mesh");
      sleeper_at[ds->node[i]] = static_cast<long>(i);
    }
    s.sleeper_dof.resize(ds->sleepers());
    if (ds->three_layer()) s.ballast_dof.resize(ds->sleepers());
  }
  s.gdof.resize(s.nr);
  std::size_t next = 0;
  for (std::size_t i = 0; i < s.nodes; ++i) {
    s.gdof[2 * i] = next++;
    s.gdof[2 * i + 1] = next++;
    if (sleeper_at[i] >= 0) {
      const auto k = static_cast<std::size_t>(sleeper_at[i]);
      s.sleeper_dof[k] = next++;
      if (!s.ballast_dof.empty()) s.ballast_dof[k] = next++;
    }
  }
  s.n = next;

  // ---- links (law groups) ----
  auto add_group = [&](const SupportGroup& grp, int layer) {
    std::vector<double> lengths(grp.sleepers.size(), grp.length);
    auto& g = s.groups.emplace_back(grp.law, lengths);
    g.layer = layer;
    g.where = grp.where;
    g.host.set_unilateral(grp.unilateral);
    if (grp.shift_a != 1.0 || grp.shift_b != 1.0) g.host.set_temperature_shift(grp.shift_a, grp.shift_b);
    for (const auto k : grp.sleepers) {
      if (k >= ds->sleepers())
        throw std::invalid_argument("simulation: support group names a missing sleeper");
      std::size_t p = 0, q = ground;
      switch (static_cast<SupportLayerKind>(layer)) {
        case SupportLayerKind::pad:
          p = s.gdof[2 * ds->node[k]];
          q = s.sleeper_dof[k];
          break;
        case SupportLayerKind::ballast:
          p = s.sleeper_dof[k];
          q = ds->three_layer() ? s.ballast_dof[k] : ground;
          break;
        case SupportLayerKind::subgrade:
          if (!ds->three_layer())
            throw std::invalid_argument("simulation: a subgrade layer needs ballast blocks");
          p = s.ballast_dof[k];
          break;
      }
      g.p.push_back(p);
      g.q.push_back(q);
      g.gap.push_back(grp.gap);
      g.index.push_back(k);
    }
  };
  if (ds) {
    for (const auto& g : ds->pads) add_group(g, static_cast<int>(SupportLayerKind::pad));
    for (const auto& g : ds->ballast) add_group(g, static_cast<int>(SupportLayerKind::ballast));
    for (const auto& g : ds->subgrade) add_group(g, static_cast<int>(SupportLayerKind::subgrade));
  }
  for (const auto& segment : nodal_partition(tm)) {
    std::vector<double> lengths(segment.count);
    for (std::size_t k = 0; k < segment.count; ++k) lengths[k] = mesh.tributary_length(segment.first + k);
    auto& g = s.groups.emplace_back(segment.law, lengths);
    g.host.set_unilateral(tm.unilateral_supports);
    if (segment.shift_a != 1.0 || segment.shift_b != 1.0)
      g.host.set_temperature_shift(segment.shift_a, segment.shift_b);
    for (std::size_t k = 0; k < segment.count; ++k) {
      const std::size_t i = segment.first + k;
      g.p.push_back(s.gdof[2 * i]);
      g.q.push_back(ground);
      g.gap.push_back(0.0);
      g.index.push_back(i);
    }
  }

  // ---- linear matrices in the global numbering ----
  auto rail = assemble_rail_system(tm);
  struct Entry {
    std::size_t i, j;
    double k, m, c;
  };
  std::vector<Entry> entries;
  for (std::size_t i = 0; i < s.nr; ++i)
    for (std::size_t j = (i >= 3 ? i - 3 : 0); j <= i; ++j) {
      const double k = rail.K(i, j), m = rail.M(i, j), c = rail.C(i, j);
      if (k != 0.0 || m != 0.0 || c != 0.0) entries.push_back({s.gdof[i], s.gdof[j], k, m, c});
    }
  if (ds) {
    for (std::size_t k = 0; k < ds->sleepers(); ++k) {
      entries.push_back({s.sleeper_dof[k], s.sleeper_dof[k], 0.0, ds->sleeper_mass[k], 0.0});
      if (ds->three_layer())
        entries.push_back({s.ballast_dof[k], s.ballast_dof[k], 0.0, ds->ballast_mass[k], 0.0});
    }
    if (ds->three_layer() && (ds->shear_stiffness != 0.0 || ds->shear_damping != 0.0))
      for (std::size_t k = 0; k + 1 < ds->sleepers(); ++k) {
        const std::size_t b1 = s.ballast_dof[k], b2 = s.ballast_dof[k + 1];
        entries.push_back({b1, b1, ds->shear_stiffness, 0.0, ds->shear_damping});
        entries.push_back({b2, b2, ds->shear_stiffness, 0.0, ds->shear_damping});
        entries.push_back({b2, b1, -ds->shear_stiffness, 0.0, -ds->shear_damping});
      }
  }
  for (const auto& g : s.groups)
    for (std::size_t k = 0; k < g.p.size(); ++k)
      if (g.q[k] != ground) s.kd = std::max(s.kd, g.p[k] > g.q[k] ? g.p[k] - g.q[k] : g.q[k] - g.p[k]);
  for (const auto& e : entries) s.kd = std::max(s.kd, e.i > e.j ? e.i - e.j : e.j - e.i);
  s.K = solver::SymmetricBandMatrix(s.n, s.kd);
  s.M = s.K;
  s.C = s.K;
  for (const auto& e : entries) {
    if (e.k != 0.0) s.K.add(e.i, e.j, e.k);
    if (e.m != 0.0) s.M.add(e.i, e.j, e.m);
    if (e.c != 0.0) s.C.add(e.i, e.j, e.c);
  }
  s.constrained.assign(s.n, 0);
  for (const auto d : rail.constrained) {
    s.constrained[s.gdof[d]] = 1;
    s.constrained_list.push_back(s.gdof[d]);
  }
  s.Kop = solver::BandOperator(s.K);
  s.Mop = solver::BandOperator(s.M);
  s.Cop = solver::BandOperator(s.C);

  for (auto* vec : {&s.u, &s.v, &s.a, &s.a_prev, &s.uk, &s.d0, &s.hm, &s.hc, &s.w, &s.rhs, &s.fn, &s.vbase})
    vec->assign(s.n, 0.0);
  for (auto* vec : {&s.ur, &s.vr, &s.ar}) vec->assign(s.nr, 0.0);

  // ---- the links' tangents at rest (reference stiffness of the modified Newton matrix) ----
  for (auto& g : s.groups) {
    std::fill(g.host.u().begin(), g.host.u().end(), 0.0);
    std::fill(g.host.v().begin(), g.host.v().end(), 0.0);
    if (g.host.evaluate(dt) != TD_OK) throw failure::law_failed_at_start(g.host, g.where, "at rest");
    g.kref.resize(g.p.size());
    for (std::size_t k = 0; k < g.p.size(); ++k)
      g.kref[k] =
          std::max(0.0, g.host.dfdu()[k] + (s.explicit_scheme ? 0.0 : s.ic.damping) * g.host.dfdv()[k]);
  }
  auto add_links = [&](solver::SymmetricBandMatrix& m, bool stiffness_only) {
    for (const auto& g : s.groups)
      for (std::size_t k = 0; k < g.p.size(); ++k) {
        const double kk = stiffness_only ? std::max(0.0, g.host.dfdu()[k]) : g.kref[k];
        m.add(g.p[k], g.p[k], kk);
        if (g.q[k] != ground) {
          m.add(g.q[k], g.q[k], kk);
          m.add(std::max(g.p[k], g.q[k]), std::min(g.p[k], g.q[k]), -kk);
        }
      }
  };

  // ---- vehicle ----
  const auto& veh = *setup_.vehicle;
  s.nv = veh.dofs();
  const auto nvi = static_cast<Eigen::Index>(s.nv);
  s.Mv = veh.mass();
  s.Cv = veh.damping();
  s.Kv = veh.stiffness();
  s.Q = veh.external_force();
  s.z = veh.initial_displacement();
  s.zd = Eigen::VectorXd::Zero(nvi);
  if (!setup_.load_factor.empty() && setup_.load_factor.size() != setup_.steps + 1)
    throw std::invalid_argument("simulation: load_factor needs steps + 1 samples");
  const double s0 = setup_.load_factor.empty() ? 1.0 : setup_.load_factor[0];
  if (!setup_.load_factor.empty()) s.z *= s0;  // the suspension's equilibrium under s(0) Q
  s.Mv_inv = s.nv ? Eigen::MatrixXd(s.Mv.inverse()) : Eigen::MatrixXd(0, 0);
  s.zdd = s.Mv_inv * (s0 * s.Q - s.Kv * s.z);
  s.zdd_prev = s.zdd;
  for (auto* vec : {&s.zk, &s.z_new, &s.zfree, &s.rv, &s.tmp_v, &s.hmv, &s.hcv})
    *vec = Eigen::VectorXd::Zero(nvi);
  s.Avv_inv = s.nv ? Eigen::MatrixXd((s.Kv + s.ic.mass * s.Mv + s.ic.damping * s.Cv).inverse())
                   : Eigen::MatrixXd(0, 0);

  s.points = veh.contact_points();
  s.nc = s.points.size();
  const auto nci = static_cast<Eigen::Index>(s.nc);
  s.contact_dof.resize(s.nc);
  for (std::size_t j = 0; j < s.nc; ++j) s.contact_dof[j] = s.points[j].dof;
  s.bidx.assign(s.nc, {0, 0, 0, 0});
  s.bidx_n = s.bidx;
  s.shape.assign(s.nc, {0, 0, 0, 0});
  s.shape_n = s.shape;
  s.on_rail.assign(s.nc, 0);
  s.on_rail_n = s.on_rail;
  s.Y.assign(s.nc, std::vector<double>(s.n, 0.0));
  s.coupling.setup(setup_, s.contact_dof, s.Avv_inv);
  s.lambda_n = Eigen::VectorXd::Zero(nci);
  s.contact_force.assign(s.nc, 0.0);
  s.contact_position.assign(s.nc, 0.0);
  s.contact_rail_w.assign(s.nc, 0.0);
  s.irr.assign(s.nc, 0.0);
  for (std::size_t j = 0; j < s.nc; ++j) s.contact_position[j] = s.points[j].start_position;

  s.node_force.assign(s.nodes, 0.0);
  if (ds) {
    for (auto* vec :
         {&s.sleeper_position, &s.sleeper_w, &s.ballast_w, &s.pad_force, &s.ballast_force, &s.subgrade_force})
      vec->assign(ds->sleepers(), 0.0);
    for (std::size_t k = 0; k < ds->sleepers(); ++k) s.sleeper_position[k] = mesh.node_position(ds->node[k]);
  }

  check_forces(setup_);
  for (const auto& f : setup_.forces) {
    s.force_position.push_back(f.start_position);
    s.force_value.push_back(f.force[0]);
    s.force_point.push_back(rail_point(tm, f.start_position, s.constrained, s.gdof));
  }
  s.force_value_n = s.force_value;
  s.force_point_n = s.force_point;
  s.initial_state(setup_, s0);

  s.solver = solver::make_spd_solver(setup_.solver.linear_solver);  // the scenario's linear_solver
  if (s.explicit_scheme) {
    // Stability: omega_max^2, the largest eigenvalue of (K + link stiffness) x = omega^2 M x (LAPACK,
    // solver/band_eigen.hpp); a constrained DOF is an identity row of both (eigenvalue 1).
    auto Kt = s.K;
    add_links(Kt, true);
    auto Mf = s.M;
    for (auto d : s.constrained_list) {
      Kt.set_identity_row(d);
      Mf.set_identity_row(d);
    }
    // (the links' damping and the foundation's are not in this bound; they are light on the seed)
    const double lambda_max = solver::max_generalized_eigenvalue(Kt, Mf);
    double kc = 0.0;  // the contact: the wheel mass on its linearised contact stiffness
    for (std::size_t j = 0; j < s.nc; ++j) {
      const auto d = static_cast<Eigen::Index>(s.contact_dof[j]);
      const double q = std::max(1.0, s.Q[d]);
      const double k =
          setup_.contact.kind == contact::ContactKind::linear
              ? setup_.contact.evaluate(1.0).tangent
              : setup_.contact.evaluate(std::pow(q / setup_.contact.evaluate(1.0).force, 2.0 / 3.0)).tangent;
      kc = std::max(kc, k / s.Mv(d, d));
    }
    // A 5 % margin on omega for what the bound leaves out (the links' and the foundation's damping,
    // the contact stiffness's change with the load). Rayleigh damping
    // (alpha M + beta K on the rail) gives a mode omega the damping ratio (alpha/omega + beta omega)/2,
    // which lowers the limit; the binding mode is found among 200 frequencies up to omega_max.
    const double omega_max = 1.05 * std::sqrt(std::max(lambda_max, kc));
    const double ra = setup_.track.rayleigh_alpha, rb = setup_.track.rayleigh_beta;
    s.dt_critical = std::numeric_limits<double>::infinity();
    for (int i = 1; i <= 200; ++i) {
      const double om = omega_max * i / 200.0;
      const double xi = 0.5 * (ra / om + rb * om);
      s.dt_critical = std::min(s.dt_critical, zhai_stability_limit(s.psi, s.phi, xi) / om);
    }
    if (!(dt <= s.dt_critical))
      throw UnstableTimeStep(
          failure::number("%.4g", dt) + " s is above the stability limit of Zhai's explicit scheme: the " +
          "track's highest frequency omega_max = " + failure::number("%.4g", omega_max) +
          " rad/s (with the rail's Rayleigh damping) allows at most " +
          failure::number("%.4g", s.dt_critical) +
          " s; use time_step <= " + failure::number("%.4g", s.dt_critical) + " or an implicit scheme");
    s.solver->factor(Mf);
  } else {
    s.A = s.K;
    s.A.add_scaled(s.ic.mass, s.M);
    s.A.add_scaled(s.ic.damping, s.C);
    add_links(s.A, false);
    for (auto d : s.constrained_list) s.A.set_identity_row(d);
    s.solver->factor(s.A);
  }
}

GeneralSimulation::~GeneralSimulation() = default;
std::size_t GeneralSimulation::dofs() const { return impl_->n; }
std::size_t GeneralSimulation::bandwidth() const { return impl_->kd; }
double GeneralSimulation::critical_time_step() const { return impl_->dt_critical; }

RunStatistics GeneralSimulation::run(std::span<recorder::Recorder* const> recorders,
                                     const std::function<void(double)>& progress) {
  Impl& s = *impl_;
  const auto& ic = s.ic;
  const auto& mesh = setup_.track.mesh;
  const auto& rail = setup_.track.rail;
  const double dt = setup_.dt;
  const double speed = setup_.vehicle->speed();
  const auto& opt = setup_.solver;
  const auto nvi = static_cast<Eigen::Index>(s.nv);
  const bool contact_exact = setup_.contact.kind == contact::ContactKind::linear;
  RunStatistics stats;
  const auto t_start = std::chrono::steady_clock::now();
  FlushDenormals flush_denormals;  // engine/flush_denormals.hpp

  auto irregularity = [&](std::size_t j, std::size_t step) {
    return setup_.contact_irregularity.empty() ? 0.0 : setup_.contact_irregularity[j][step];
  };
  recorder::StepView view;
  view.mesh = &mesh;
  view.rail = &setup_.track.rail;
  view.z = {s.z.data(), s.nv};
  view.zd = {s.zd.data(), s.nv};
  view.zdd = {s.zdd.data(), s.nv};
  view.contact_force = s.contact_force;
  view.contact_position = s.contact_position;
  view.contact_rail_deflection = s.contact_rail_w;
  view.contact_dof = s.contact_dof;
  view.u = s.ur;
  view.v = s.vr;
  view.a = s.ar;
  view.winkler_stiffness = setup_.track.winkler_stiffness;
  view.winkler_damping = setup_.track.winkler_damping;
  foundation_at_nodes(setup_.track, s.winkler_k, s.winkler_c);
  view.winkler_node_stiffness = s.winkler_k;
  view.winkler_node_damping = s.winkler_c;
  if (!s.groups.empty()) view.support_force = s.node_force;
  view.sleeper_position = s.sleeper_position;
  view.sleeper_displacement = s.sleeper_w;
  view.ballast_displacement = s.ballast_w;
  view.pad_force = s.pad_force;
  view.ballast_force = s.ballast_force;
  view.subgrade_force = s.subgrade_force;
  view.load_position = s.force_position;
  view.load_force = s.force_value;
  for (std::size_t j = 0; j < s.nc; ++j) s.irr[j] = irregularity(j, 0);
  if (!setup_.contact_irregularity.empty()) view.contact_irregularity = s.irr;
  s.gather_rail();
  for (auto* r : recorders) r->record(view);
  s.locate_contacts(mesh, rail, speed, 0.0);

  const std::size_t progress_every = std::max<std::size_t>(1, setup_.steps / 100);
  auto law_failure = [&](LinkGroup* g, double t1, std::size_t step) {
    const long long idx = g->host.failed_index();
    std::string element;
    if (idx >= 0) {
      const std::size_t i = g->index[static_cast<std::size_t>(idx)];
      element = g->layer < 0 ? failure::support_at("node", i, mesh.node_position(i))
                             : failure::support_at("sleeper", i, s.sleeper_position[i]);
    }
    const double x = s.nc > 0 ? s.points[0].start_position + speed * t1 : 0.0;
    throw failure::law_failed(g->host, failure::where(t1, step, s.nc > 0, x), g->where, element, t1, step);
  };

  for (std::size_t step = 1; step <= setup_.steps; ++step) {
    const double t1 = static_cast<double>(step) * dt;
    auto where = [&]() {
      return failure::where(t1, step, s.nc > 0, s.nc > 0 ? s.points[0].start_position + speed * t1 : 0.0);
    };
    // The contact geometry of t_n (for the weighted old contact forces), then of t_{n+1}.
    s.bidx_n = s.bidx;
    s.shape_n = s.shape;
    s.on_rail_n = s.on_rail;
    s.locate_contacts(mesh, rail, speed, t1);
    for (std::size_t j = 0; j < s.nc; ++j) s.irr[j] = irregularity(j, step);
    // The point forces of t_n, then of t_{n+1}.
    for (std::size_t k = 0; k < s.force_value.size(); ++k) {
      const auto& f = setup_.forces[k];
      s.force_value_n[k] = s.force_value[k];
      s.force_point_n[k] = s.force_point[k];
      s.force_position[k] = f.start_position + f.speed * t1;
      s.force_value[k] = f.force[step];
      s.force_point[k] = rail_point(setup_.track, s.force_position[k], s.constrained, s.gdof);
    }
    const double factor = setup_.load_factor.empty() ? 1.0 : setup_.load_factor[step];
    const double factor_n = setup_.load_factor.empty() ? 1.0 : setup_.load_factor[step - 1];
    int it = 1;

    if (s.explicit_scheme) {
      const auto& zc = step == 1 ? s.zhai_first : s.zhai_later;
      for (std::size_t i = 0; i < s.n; ++i) {
        if (s.constrained[i]) continue;
        const double un = s.u[i] + zc.u_v * s.v[i] + zc.u_a * s.a[i] + zc.u_aold * s.a_prev[i];
        s.v[i] += zc.v_a * s.a[i] + zc.v_aold * s.a_prev[i];
        s.u[i] = un;
      }
      s.zk = s.z + zc.u_v * s.zd + zc.u_a * s.zdd + zc.u_aold * s.zdd_prev;
      s.zd += zc.v_a * s.zdd + zc.v_aold * s.zdd_prev;
      s.z = s.zk;
      LinkGroup* failed = nullptr;
      ++stats.law_evaluations;
      if (s.evaluate(s.u, &s.v, dt, failed) != TD_OK) law_failure(failed, t1, step);
      for (auto& g : s.groups) g.host.commit();
      // M a = -K u - C v - f + sum B lambda
      solver::BandOperator::multiply2(s.Kop, s.u, s.Cop, s.v, s.rhs);
      for (auto& x : s.rhs) x = -x;
      s.add_link_forces(nullptr, s.rhs);
      s.tmp_v = factor * s.Q;
      s.tmp_v.noalias() -= s.Kv * s.z;
      s.tmp_v.noalias() -= s.Cv * s.zd;
      for (std::size_t j = 0; j < s.nc; ++j) {
        double f = 0.0;
        if (s.on_rail[j])
          f = setup_.contact
                  .evaluate(s.z[static_cast<Eigen::Index>(s.contact_dof[j])] - s.dot_B(j, s.u) - s.irr[j])
                  .force;
        s.contact_force[j] = f;
        for (std::size_t q = 0; q < 4; ++q) s.rhs[s.bidx[j][q]] += s.shape[j][q] * f;
        s.tmp_v[static_cast<Eigen::Index>(s.contact_dof[j])] -= f;
      }
      for (std::size_t k = 0; k < s.force_value.size(); ++k)
        for (std::size_t q = 0; q < 4; ++q)
          s.rhs[s.force_point[k].dof[q]] += s.force_point[k].shape[q] * s.force_value[k];
      for (auto d : s.constrained_list) s.rhs[d] = 0.0;
      s.a_prev.swap(s.a);
      s.solver->solve_in_place(s.rhs);
      std::copy(s.rhs.begin(), s.rhs.end(), s.a.begin());
      ++stats.linear_solves;
      s.zdd_prev = s.zdd;
      s.zdd.noalias() = s.Mv_inv * s.tmp_v;
    } else {
      // History: rhs_hist = M hm + C hc - c_f (K u_n + f_n - sum B_n lambda_n).
      for (std::size_t i = 0; i < s.n; ++i) {
        s.hm[i] = ic.m_u * s.u[i] + ic.m_v * s.v[i] + ic.m_a * s.a[i];
        s.hc[i] = ic.c_u * s.u[i] + ic.c_v * s.v[i] + ic.c_a * s.a[i];
        s.vbase[i] = ic.trial_velocity(0.0, s.u[i], s.v[i], s.a[i]);  // v_trial = damping u_new + vbase
        s.w[i] = -ic.c_f * s.u[i];
        s.uk[i] = s.constrained[i] ? 0.0 : ic.predict(s.u[i], s.v[i], s.a[i]);
      }
      if (ic.c_f != 0.0) {
        solver::BandOperator::multiply3(s.Mop, s.hm, s.Cop, s.hc, s.Kop, s.w, s.rhs);
        for (std::size_t i = 0; i < s.n; ++i) s.rhs[i] -= ic.c_f * s.fn[i];
        for (std::size_t j = 0; j < s.nc; ++j)
          if (s.on_rail_n[j])
            for (std::size_t q = 0; q < 4; ++q)
              s.rhs[s.bidx_n[j][q]] += ic.c_f * s.shape_n[j][q] * s.lambda_n[static_cast<Eigen::Index>(j)];
      } else {
        solver::BandOperator::multiply2(s.Mop, s.hm, s.Cop, s.hc, s.rhs);
      }
      // Point forces: F_{n+1} + c_f F_n (the weighted equilibrium divided by 1 - alpha_f).
      for (std::size_t k = 0; k < s.force_value.size(); ++k)
        for (std::size_t q = 0; q < 4; ++q) {
          s.rhs[s.force_point[k].dof[q]] += s.force_point[k].shape[q] * s.force_value[k];
          s.rhs[s.force_point_n[k].dof[q]] += ic.c_f * s.force_point_n[k].shape[q] * s.force_value_n[k];
        }
      s.hmv = ic.m_u * s.z + ic.m_v * s.zd + ic.m_a * s.zdd;
      s.hcv = ic.c_u * s.z + ic.c_v * s.zd + ic.c_a * s.zdd;
      s.rv = (factor + ic.c_f * factor_n) * s.Q;
      s.rv.noalias() += s.Mv * s.hmv;
      s.rv.noalias() += s.Cv * s.hcv;
      if (ic.c_f != 0.0) {
        s.rv.noalias() -= ic.c_f * (s.Kv * s.z);
        for (std::size_t j = 0; j < s.nc; ++j)
          s.rv[static_cast<Eigen::Index>(s.contact_dof[j])] -=
              ic.c_f * s.lambda_n[static_cast<Eigen::Index>(j)];
      }
      s.zfree.noalias() = s.Avv_inv * s.rv;
      for (Eigen::Index i = 0; i < nvi; ++i) s.zk[i] = ic.predict(s.z[i], s.zd[i], s.zdd[i]);

      // Y_j = A^{-1} B_j for this step's wheel positions, and G_ij = B_i . Y_j.
      for (std::size_t j = 0; j < s.nc; ++j) {
        auto& y = s.Y[j];
        std::fill(y.begin(), y.end(), 0.0);
        if (!s.on_rail[j]) continue;
        for (std::size_t q = 0; q < 4; ++q) y[s.bidx[j][q]] += s.shape[j][q];
        s.solver->solve_in_place(y);
        ++stats.linear_solves;
      }
      auto& G = s.coupling.coupling_matrix();
      for (std::size_t i = 0; i < s.nc; ++i)
        for (std::size_t j = 0; j < s.nc; ++j)
          G(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
              s.on_rail[i] ? s.dot_B(i, s.Y[j]) : 0.0;

      double uscale = 1e-6;
      for (std::size_t i = 0; i < s.n; ++i) uscale = std::max(uscale, std::abs(s.u[i]));
      for (Eigen::Index i = 0; i < nvi; ++i)
        uscale = std::max(uscale, std::max(std::abs(s.zk[i]), std::abs(s.z[i])));
      bool converged = false;
      double last_correction = 0.0;
      for (it = 1; it <= opt.max_iterations; ++it) {
        if (!s.groups.empty()) {
          ++stats.law_evaluations;
          LinkGroup* failed = nullptr;
          if (s.evaluate(s.uk, nullptr, dt, failed) != TD_OK) law_failure(failed, t1, step);
        }
        std::copy(s.rhs.begin(), s.rhs.end(), s.d0.begin());
        s.add_link_forces(&s.uk, s.d0);
        for (auto d : s.constrained_list) s.d0[d] = 0.0;
        s.solver->solve_in_place(s.d0);
        ++stats.linear_solves;
        s.rail_at_contacts(s.uk, s.coupling.rail_at_iterate());
        s.rail_at_contacts(s.d0, s.coupling.rail_free());
        s.coupling.solve(setup_.contact, s.zk, s.zfree, s.irr, s.on_rail);
        for (std::size_t j = 0; j < s.nc; ++j) {
          const double l = s.coupling.lambda()[static_cast<Eigen::Index>(j)];
          if (l == 0.0) continue;
          const auto& y = s.Y[j];
          for (std::size_t i = 0; i < s.n; ++i) s.d0[i] += l * y[i];
        }
        s.coupling.vehicle_response(s.zfree, s.Avv_inv, s.z_new);
        double du = 0.0;
        for (std::size_t i = 0; i < s.n; ++i) du = std::max(du, std::abs(s.d0[i] - s.uk[i]));
        for (Eigen::Index i = 0; i < nvi; ++i) du = std::max(du, std::abs(s.z_new[i] - s.zk[i]));
        if (!std::isfinite(du)) throw NumericalFailure("non-finite displacement " + where(), t1, step);
        s.rail_at_contacts(s.d0, s.coupling.rail_free());
        const bool same_set = s.coupling.same_set(s.z_new, s.coupling.rail_free(), s.irr, s.on_rail);
        last_correction = du;
        const auto accepted =
            accept_iteration(!s.groups.empty(), du <= opt.rtol * uscale, same_set, contact_exact);
        if (accepted == Acceptance::iterate) {
          converged = true;  // commit uk, at which the laws were evaluated
          for (std::size_t j = 0; j < s.nc; ++j)
            s.contact_force[j] = s.coupling.force_at_iterate()[static_cast<Eigen::Index>(j)];
          break;
        }
        if (accepted == Acceptance::solution) {
          s.uk.swap(s.d0);
          s.zk = s.z_new;
          s.rail_at_contacts(s.uk, s.coupling.rail_at_iterate());
          s.coupling.forces_at(setup_.contact, s.zk, s.coupling.rail_at_iterate(), s.irr, s.on_rail,
                               s.contact_force);
          converged = true;
          break;
        }
        s.uk.swap(s.d0);
        s.zk = s.z_new;
      }
      if (!converged)
        throw failure::not_converged(opt.max_iterations, where(), last_correction, opt.rtol, t1, step);
      // Commit: Newmark's updates of every member of the family.
      for (std::size_t i = 0; i < s.n; ++i) {
        const double du = s.uk[i] - s.u[i];
        const double an = ic.acc_du * du + ic.acc_v * s.v[i] + ic.acc_a * s.a[i];
        s.v[i] = ic.vel_du * du + ic.vel_v * s.v[i] + ic.vel_a * s.a[i];
        s.a[i] = an;
        s.u[i] = s.uk[i];
      }
      {
        s.tmp_v = s.zk - s.z;
        const Eigen::VectorXd& dz = s.tmp_v;
        s.hmv = ic.acc_du * dz + ic.acc_v * s.zd + ic.acc_a * s.zdd;  // a_{n+1}
        s.zd = ic.vel_du * dz + ic.vel_v * s.zd + ic.vel_a * s.zdd;
        s.zdd = s.hmv;
        s.z = s.zk;
      }
      for (auto& g : s.groups) g.host.commit();
      if (ic.c_f != 0.0) {
        std::fill(s.fn.begin(), s.fn.end(), 0.0);
        s.add_link_forces(nullptr, s.fn);
        for (auto& x : s.fn) x = -x;
        for (std::size_t j = 0; j < s.nc; ++j) s.lambda_n[static_cast<Eigen::Index>(j)] = s.contact_force[j];
      }
    }
    stats.iterations += static_cast<std::size_t>(it);
    stats.max_iterations = std::max(stats.max_iterations, it);

    double umax = 0.0;
    for (std::size_t i = 0; i < s.n; ++i) umax = std::max(umax, std::abs(s.u[i]));
    for (Eigen::Index i = 0; i < nvi; ++i) umax = std::max(umax, std::abs(s.z[i]));
    for (std::size_t j = 0; j < s.nc; ++j) s.contact_rail_w[j] = s.on_rail[j] ? s.dot_B(j, s.u) : 0.0;
    if (!(umax <= opt.max_deflection)) throw failure::diverging(where(), umax, opt.max_deflection, t1, step);
    s.gather_rail();
    view.step = step;
    view.time = t1;
    view.iterations = it;
    for (auto* r : recorders) r->record(view);
    if (progress && (step % progress_every == 0 || step == setup_.steps))
      progress(static_cast<double>(step) / static_cast<double>(setup_.steps));
  }
  for (auto* r : recorders) r->finish();
  stats.steps = setup_.steps;
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return stats;
}

}  // namespace trackdyn::engine
