// Recorders observe the simulation once per step through a read-only StepView; they never
// change it. Streaming recorders write as they go (bounded memory).
#pragma once

#include "track/beam.hpp"

#include <cstddef>
#include <span>
#include <string>

namespace trackdyn::recorder {

/// The state at the end of a step (or the initial state, step 0). Spans are valid during the call.
struct StepView {
  std::size_t step = 0;
  double time = 0.0;  ///< s
  const track::Mesh* mesh = nullptr;
  const track::RailProperties* rail = nullptr;      ///< the rail element's theory (null: Euler-Bernoulli)
  std::span<const double> u, v, a;                  ///< rail DOFs (w m positive down, theta rad), rates
  std::span<const double> z, zd, zdd;               ///< vehicle DOFs and rates
  std::span<const double> contact_force;            ///< N per contact point (>= 0)
  std::span<const double> contact_position;         ///< m
  std::span<const double> contact_rail_deflection;  ///< rail w under each wheel, m
  std::span<const std::size_t> contact_dof;         ///< vehicle DOF of each contact
  std::span<const double> support_force;            ///< nodal foundation force per node, N (empty: none)
  double winkler_stiffness = 0.0;                   ///< continuous foundation k, N/m^2 (0: none)
  double winkler_damping = 0.0;                     ///< continuous foundation c, N s/m^2
  int iterations = 0;                               ///< nonlinear iterations of this step
  /// Discretely supported track (empty otherwise), per sleeper: its position (m), the sleeper's
  /// and its ballast block's displacement (m, down), the pad, ballast and subgrade forces (N,
  /// compression positive).
  std::span<const double> sleeper_position, sleeper_displacement, ballast_displacement;
  std::span<const double> pad_force, ballast_force, subgrade_force;

  /// Irregularity r_j at each contact, m; > 0 opens the wheel-rail gap (empty: smooth).
  std::span<const double> contact_irregularity;

  /// Massless point forces (engine::PointForce): position (m) and magnitude (N, downward) now.
  std::span<const double> load_position, load_force;
  /// A continuous foundation that varies along the track: k and c at every node (N/m^2,
  /// N s/m^2; empty: uniform winkler_stiffness, winkler_damping).
  std::span<const double> winkler_node_stiffness, winkler_node_damping;

  /// Rail deflection, velocity and acceleration at x (the rail element's interpolation, track::rail_shape).
  [[nodiscard]] double rail_field(std::span<const double> dofs, double x) const;
  /// Foundation force on the tributary length of node i, N (nodal or continuous).
  [[nodiscard]] double foundation_force(std::size_t node) const;
};

class Recorder {
 public:
  virtual ~Recorder() = default;
  virtual void record(const StepView& view) = 0;
  /// Called once after the last step (flush, close files). Not called if the run fails.
  virtual void finish() {}
};

}  // namespace trackdyn::recorder
