#include "engine/rail_system.hpp"

#include <cmath>
#include <stdexcept>

namespace trackdyn::engine {

RailSystem assemble_rail_system(const TrackModel& tm) {
  auto rail = track::assemble_rail(tm.mesh, tm.rail, tm.left, tm.right);
  RailSystem out;
  out.K = std::move(rail.stiffness);
  out.M = std::move(rail.mass);
  out.C = solver::SymmetricBandMatrix(out.K.size(), 3);
  out.C.add_scaled(tm.rayleigh_alpha, out.M);
  out.C.add_scaled(tm.rayleigh_beta, out.K);
  track::add_winkler_foundation(tm.mesh, tm.rail, foundation_profile(tm), out.K, out.C);
  track::add_absorbing_layers(tm.mesh, tm.rail, tm.left_absorber, tm.right_absorber, out.C);
  out.constrained = std::move(rail.constrained);
  return out;
}

track::FoundationProfile foundation_profile(const TrackModel& tm) {
  return {tm.winkler_stiffness, tm.winkler_damping, tm.winkler_zones, tm.mesh.length};
}

void foundation_at_nodes(const TrackModel& tm, std::vector<double>& k, std::vector<double>& c) {
  k.clear();
  c.clear();
  if (tm.winkler_zones.empty()) return;
  const auto profile = foundation_profile(tm);
  k.resize(tm.mesh.nodes());
  c.resize(tm.mesh.nodes());
  for (std::size_t i = 0; i < tm.mesh.nodes(); ++i) profile.at(tm.mesh.node_position(i), k[i], c[i]);
}

std::vector<TrackModel::NodalSegment> nodal_partition(const TrackModel& tm) {
  std::vector<TrackModel::NodalSegment> out;
  if (!tm.nodal_law && tm.nodal_segments.empty()) return out;
  const std::size_t nodes = tm.mesh.nodes();
  std::size_t next = 0;
  auto fill_to = [&](std::size_t end) {
    if (end <= next) return;
    if (!tm.nodal_law) throw std::invalid_argument("nodal supports: nodes without a law");
    out.push_back({next, end - next, tm.nodal_law, tm.nodal_shift_a, tm.nodal_shift_b});
    next = end;
  };
  for (const auto& g : tm.nodal_segments) {
    if (g.count == 0 || !g.law || g.first < next || g.first + g.count > nodes)
      throw std::invalid_argument(
          "nodal supports: segments must be non-empty, ordered, disjoint, on the mesh");
    fill_to(g.first);
    out.push_back(g);
    next = g.first + g.count;
  }
  fill_to(nodes);
  return out;
}

RailPoint rail_point(const TrackModel& tm, double x, std::span<const char> constrained,
                     std::span<const std::size_t> dof_map) {
  RailPoint pt;
  std::size_t e = 0;
  double xi = 0.0;
  tm.mesh.locate(x, e, xi);
  const bool on_rail = x >= 0.0 && x <= tm.mesh.length;
  const auto sh = track::rail_shape(tm.rail, xi, tm.mesh.h);
  for (std::size_t q = 0; q < 4; ++q) {
    const std::size_t r = 2 * e + q, g = dof_map.empty() ? r : dof_map[r];
    pt.dof[q] = g;
    pt.shape[q] = (on_rail && !constrained[g]) ? sh.n[q] : 0.0;
  }
  return pt;
}

void check_contact_irregularity(const SimulationSetup& setup, std::size_t contacts) {
  if (setup.contact_irregularity.empty()) return;
  if (setup.contact_irregularity.size() != contacts)
    throw std::invalid_argument("simulation: contact_irregularity has " +
                                std::to_string(setup.contact_irregularity.size()) +
                                " contacts, the vehicle " + std::to_string(contacts));
  for (const auto& r : setup.contact_irregularity)
    if (r.size() != setup.steps + 1)
      throw std::invalid_argument(
          "simulation: contact_irregularity needs steps + 1 = " + std::to_string(setup.steps + 1) +
          " samples per contact, one has " + std::to_string(r.size()));
}

void check_forces(const SimulationSetup& setup) {
  for (const auto& f : setup.forces) {
    if (f.force.size() != setup.steps + 1)
      throw std::invalid_argument("simulation: point force '" + f.name + "' needs steps + 1 samples");
    for (const double x : f.force)
      if (!std::isfinite(x))
        throw std::invalid_argument("simulation: point force '" + f.name + "' is not finite");
    if (!std::isfinite(f.start_position) || !std::isfinite(f.speed))
      throw std::invalid_argument("simulation: point force '" + f.name + "' has no finite position or speed");
  }
}

}  // namespace trackdyn::engine
