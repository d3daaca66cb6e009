// The rail's linear matrices as both engines assemble them from a TrackModel:
//   K = K_rail (+ continuous foundation stiffness, varying along the track with its zones),
//   M = M_rail (consistent),
//   C = alpha M_rail + beta K_rail (+ continuous foundation damping, + absorbing layers
//       (track/beam.hpp)), with the rail theory's element (Euler-Bernoulli or Timoshenko),
// band width 3, DOFs (w, theta) per node (track/beam.hpp), and the DOFs the ends hold at zero.
#pragma once

#include "engine/simulation.hpp"
#include "engine/static_equilibrium.hpp"

namespace trackdyn::engine {

struct RailSystem {
  solver::SymmetricBandMatrix K, M, C;
  std::vector<std::size_t> constrained;
};

[[nodiscard]] RailSystem assemble_rail_system(const TrackModel& track);

/// The continuous foundation of a track as a profile k(x), c(x) (its base values and zones).
[[nodiscard]] track::FoundationProfile foundation_profile(const TrackModel& track);

/// k(x_i), c(x_i) at every node of a continuous foundation with zones (N/m^2, N s/m^2; both
/// empty when it is uniform): what the recorders use for the foundation force of a node.
void foundation_at_nodes(const TrackModel& track, std::vector<double>& k, std::vector<double>& c);

/// The law of every node of a nodal foundation as stretches of consecutive nodes covering
/// [0, nodes) in order: the track's nodal_segments, the nodes between them on nodal_law (empty
/// when the track has no nodal law). Throws std::invalid_argument for segments that overlap, are
/// unordered, leave the mesh or have no law.
[[nodiscard]] std::vector<TrackModel::NodalSegment> nodal_partition(const TrackModel& track);

/// The rail point at x: the DOFs of the element under x (rail DOF r is global DOF dof_map[r], or r
/// when dof_map is empty) and the rail element's interpolation there; zero where the global DOF is
/// constrained and everywhere when x is off the rail [0, L].
[[nodiscard]] RailPoint rail_point(const TrackModel& track, double x, std::span<const char> constrained,
                                   std::span<const std::size_t> dof_map);

/// Checks the setup's point forces (one finite sample per step 0 .. steps each); throws
/// std::invalid_argument otherwise.
void check_forces(const SimulationSetup& setup);

/// Checks the setup's contact irregularity (none, or one series of exactly steps + 1 samples per
/// contact of a vehicle with `contacts` contacts); throws std::invalid_argument otherwise. Both
/// engines call it, so they accept the same series.
void check_contact_irregularity(const SimulationSetup& setup, std::size_t contacts);

}  // namespace trackdyn::engine
