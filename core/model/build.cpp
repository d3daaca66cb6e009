#include "model/build.hpp"

#include "vehicle/half_car.hpp"
#include "vehicle/sprung_mass.hpp"
#include "vehicle/wheelsets.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace trackdyn::model {

namespace {

/// The scenario's sleepers, masses and law groups (zones override the base layers; a later zone
/// wins where zones overlap).
engine::DiscreteSupports discrete_supports(const scenario::Scenario& s, const track::Mesh& mesh) {
  const auto& d = *s.discrete;
  engine::DiscreteSupports out;
  const std::size_t count = d.sleepers(s.length);
  // Law group of each layer per zone index (-1: the base layer).
  std::map<std::pair<int, long>, std::size_t> group_of;
  auto assign = [&](std::vector<engine::SupportGroup>& groups, int layer, long zone,
                    const scenario::SupportLayerChoice& c, std::size_t sleeper) {
    auto [it, fresh] = group_of.try_emplace({layer, zone}, groups.size());
    if (fresh)
      groups.push_back({c.instance,
                        {},
                        c.unilateral,
                        c.gap,
                        c.length,
                        c.where,
                        c.temperature ? c.temperature->a() : 1.0,
                        c.temperature ? c.temperature->b() : 1.0});
    groups[it->second].sleepers.push_back(sleeper);
  };
  for (std::size_t k = 0; k < count; ++k) {
    const double x = d.first_sleeper + static_cast<double>(k) * d.spacing;
    out.node.push_back(static_cast<std::size_t>(std::llround(x / mesh.h)));
    double ms = d.sleeper_mass, mb = d.ballast_mass;
    const scenario::SupportLayerChoice *pad = &d.pad, *ballast = &d.ballast;
    const scenario::SupportLayerChoice* sub = d.subgrade ? &*d.subgrade : nullptr;
    long zpad = -1, zbal = -1, zsub = -1;
    for (std::size_t z = 0; z < d.zones.size(); ++z) {
      const auto& zone = d.zones[z];
      if (x < zone.from - 1e-9 || x > zone.to + 1e-9) continue;
      if (zone.sleeper_mass) ms = *zone.sleeper_mass;
      if (zone.ballast_mass) mb = *zone.ballast_mass;
      if (zone.pad) pad = &*zone.pad, zpad = static_cast<long>(z);
      if (zone.ballast) ballast = &*zone.ballast, zbal = static_cast<long>(z);
      if (zone.subgrade) sub = &*zone.subgrade, zsub = static_cast<long>(z);
    }
    out.sleeper_mass.push_back(ms);
    if (d.ballast_mass > 0.0) out.ballast_mass.push_back(mb);
    assign(out.pads, 0, zpad, *pad, k);
    assign(out.ballast, 1, zbal, *ballast, k);
    if (sub) assign(out.subgrade, 2, zsub, *sub, k);
  }
  out.shear_stiffness = d.shear_stiffness;
  out.shear_damping = d.shear_damping;
  return out;
}

/// The given initial rail fields at the mesh DOFs (w, theta per node and their rates).
void given_fields(const scenario::Scenario& s, const track::Mesh& mesh, engine::InitialState& out) {
  const auto& g = s.initial;
  out.u.assign(mesh.dofs(), 0.0);
  out.v.assign(mesh.dofs(), 0.0);
  if (g.sine) {
    const double k = static_cast<double>(g.half_waves) * M_PI / s.length;
    for (std::size_t i = 0; i < mesh.nodes(); ++i) {
      const double x = mesh.node_position(i);
      out.u[2 * i] = g.amplitude * std::sin(k * x);
      out.u[2 * i + 1] = g.amplitude * k * std::cos(k * x);
      out.v[2 * i] = g.velocity_amplitude * std::sin(k * x);
      out.v[2 * i + 1] = g.velocity_amplitude * k * std::cos(k * x);
    }
    return;
  }
  // A field's derivative at the data points (second-order three-point formula on the possibly
  // uneven grid, one-sided at the ends), then everything interpolated linearly to the nodes.
  const auto& x = g.x;
  const std::size_t m = x.size();
  auto derivative = [&](const std::vector<double>& f) {
    std::vector<double> d(m);
    for (std::size_t i = 0; i < m; ++i) {
      const std::size_t a = i == 0 ? 0 : (i == m - 1 ? m - 3 : i - 1), b = a + 1, c = a + 2;
      const double h1 = x[b] - x[a], h2 = x[c] - x[b], xi = x[i];
      // derivative of the parabola through (a, b, c) at xi
      const double la = (2 * xi - x[b] - x[c]) / (h1 * (h1 + h2)), lb = -(2 * xi - x[a] - x[c]) / (h1 * h2),
                   lc = (2 * xi - x[a] - x[b]) / (h2 * (h1 + h2));
      d[i] = la * f[a] + lb * f[b] + lc * f[c];
    }
    return d;
  };
  auto interpolate = [&](const std::vector<double>& f, double at) {
    if (f.empty()) return 0.0;
    const auto hi = std::upper_bound(x.begin(), x.end(), at);
    if (hi == x.begin()) return f.front();
    if (hi == x.end()) return f.back();
    const auto i = static_cast<std::size_t>(hi - x.begin());
    const double w = (at - x[i - 1]) / (x[i] - x[i - 1]);
    return (1.0 - w) * f[i - 1] + w * f[i];
  };
  const std::vector<double> slope = g.slope.empty() ? derivative(g.deflection) : g.slope;
  const std::vector<double> rate_slope = g.velocity.empty() ? std::vector<double>{} : derivative(g.velocity);
  for (std::size_t i = 0; i < mesh.nodes(); ++i) {
    const double xn = mesh.node_position(i);
    out.u[2 * i] = interpolate(g.deflection, xn);
    out.u[2 * i + 1] = interpolate(slope, xn);
    out.v[2 * i] = interpolate(g.velocity, xn);
    out.v[2 * i + 1] = interpolate(rate_slope, xn);
  }
}

}  // namespace

std::shared_ptr<const vehicle::Vehicle> make_vehicle(const scenario::Scenario& s) {
  switch (s.vehicle_type) {
    case vehicle::VehicleType::moving_force:
    case vehicle::VehicleType::none:
      return std::make_shared<vehicle::NoVehicle>(s.speed);
    case vehicle::VehicleType::wheelsets:
      return std::make_shared<vehicle::Wheelsets>(s.wheel_offsets, s.wheel_masses, s.wheel_loads, s.speed,
                                                  s.start_position);
    case vehicle::VehicleType::half_car:
      return std::make_shared<vehicle::HalfCar>(s.half_car, s.speed, s.start_position);
    case vehicle::VehicleType::sprung_mass:
      return std::make_shared<vehicle::SprungMass>(s.sprung_mass, s.speed, s.start_position);
    case vehicle::VehicleType::wheelset:
      break;
  }
  return std::make_shared<vehicle::Wheelset>(s.vehicle_mass, s.static_load, s.speed, s.start_position);
}

engine::SimulationSetup build_setup(const scenario::Scenario& s) {
  engine::SimulationSetup setup;
  auto& t = setup.track;
  t.mesh = track::Mesh::uniform(s.length, s.element_size);
  t.rail = {s.bending_stiffness, s.mass_per_length, s.beam, s.shear_stiffness, s.rotary_inertia};
  t.left_absorber = s.absorb_left;
  t.right_absorber = s.absorb_right;
  t.left = s.left;
  t.right = s.right;
  t.rayleigh_alpha = s.rayleigh_alpha;
  t.rayleigh_beta = s.rayleigh_beta;
  if (s.foundation == scenario::FoundationType::continuous) {
    t.winkler_stiffness = s.winkler_stiffness;
    t.winkler_damping = s.winkler_damping;
    t.winkler_zones = s.winkler_zones;
  } else if (s.foundation == scenario::FoundationType::discrete) {
    t.discrete = discrete_supports(s, t.mesh);
  } else {
    t.nodal_law = s.law_instance;
    t.unilateral_supports = s.unilateral;
    if (s.law_temperature) {
      t.nodal_shift_a = s.law_temperature->a();
      t.nodal_shift_b = s.law_temperature->b();
    }
    for (const auto& st : s.nodal_stretches) {
      const double a = st.temperature ? st.temperature->a() : 1.0,
                   b = st.temperature ? st.temperature->b() : 1.0;
      if (st.law != s.law_instance || a != t.nodal_shift_a || b != t.nodal_shift_b)
        t.nodal_segments.push_back({st.first, st.count, st.law, a, b});
    }
  }
  setup.vehicle = make_vehicle(s);
  setup.contact = s.contact;
  setup.dt = s.dt;
  setup.steps = s.steps;
  setup.newmark_beta = s.beta;
  setup.newmark_gamma = s.gamma;
  setup.scheme = s.scheme;
  setup.solver.rtol = s.rtol;
  setup.solver.max_iterations = s.max_iterations;
  setup.solver.full_newton = s.full_newton;
  setup.solver.linear_solver = s.sparse_solver ? solver::SolverKind::sparse : solver::SolverKind::banded;
  setup.solver.max_deflection = s.max_deflection;
  if (s.irregularity)  // r_j at every step for each contact (empty: smooth)
    setup.contact_irregularity =
        irregularity::sample_contacts(*s.irregularity, *setup.vehicle, s.dt, s.steps);
  for (std::size_t k = 0; k < s.forces.size(); ++k) {
    const auto& f = s.forces[k];
    setup.forces.push_back({"force_" + std::to_string(k), s.start_position - f.offset, s.speed,
                            vehicle::sample_force(f.signal, s.ramp, s.dt, s.steps)});
  }
  if (s.ramp > 0.0 && setup.vehicle->dofs() > 0) {
    setup.load_factor.resize(s.steps + 1);
    for (std::size_t n = 0; n <= s.steps; ++n)
      setup.load_factor[n] = vehicle::ramp_factor(s.ramp, static_cast<double>(n) * s.dt);
  }
  switch (s.initial.state) {
    case scenario::InitialChoice::State::rest:
      setup.initial.kind = engine::InitialKind::rest;
      break;
    case scenario::InitialChoice::State::static_equilibrium:
      setup.initial.kind = engine::InitialKind::static_equilibrium;
      break;
    case scenario::InitialChoice::State::given:
      setup.initial.kind = engine::InitialKind::given;
      given_fields(s, t.mesh, setup.initial);
      break;
  }
  return setup;
}

}  // namespace trackdyn::model
