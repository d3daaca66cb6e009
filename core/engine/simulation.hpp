// The time loop: rail (Euler-Bernoulli beam on a foundation) + vehicle + contact, integrated
// with an implicit scheme and a nonlinear iteration.
//
// Equations (rail DOFs d, vehicle DOFs z; w and z positive downward):
//   M d'' + C d' + K d + f_s(d, d') = sum_j B_j lambda_j + sum_k B_k P_k(t)
//   Mv z'' + Cv z' + Kv z            = s(t) Q - sum_j e_j lambda_j
//   lambda_j = F_c(z_{dof j} - B_j^T d)                      (contact law, >= 0)
// with C = alpha M + beta K_rail (+ Winkler damping), f_s the nodal supports' law forces, B_j the
// Hermite shape vector at the wheel's position, P_k(t) the massless point forces (PointForce,
// each at its own moving or standing position) and s(t) the vehicle's load factor (a ramp).
// The state at t = 0 is SimulationSetup::initial (at rest, the static equilibrium, or given
// fields; engine/static_equilibrium.hpp).
//
// Nonlinear solve at each step (modified Newton):
//   A = K_hat + diag(k_ref), with k_ref the supports' tangent at rest, factorised once;
//   iterate  A d0 = r_hat - f_s(d^k) + k_ref d^k,  d^{k+1} = d0 + Y lambda,  Y = A^{-1} B,
//   lambda from the small (contacts x contacts) system of the contact law linearised at d^k
//   (a rank-one update per wheel: exact for a linear contact in one iteration).
// Convergence test: ||d^{k+1} - d^k||_inf <= rtol * max(||d^k||_inf, 1e-6 m) and the same for z,
// and the contact set unchanged; the step then commits d^k, at which every law was evaluated,
// so the committed law state matches the committed displacement. `full_newton` refactorises A
// with the current tangents every iteration (reference solution for tests).
#pragma once

#include "contact/contact_law.hpp"
#include "engine/discrete_supports.hpp"
#include "integrator/scheme.hpp"
#include "integrator/schemes.hpp"
#include "plugin/registry.hpp"
#include "recorder/recorder.hpp"
#include "solver/spd_solver.hpp"
#include "track/beam.hpp"
#include "vehicle/vehicle.hpp"

#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace trackdyn::engine {

struct TrackModel {
  track::Mesh mesh;
  track::RailProperties rail;
  track::EndCondition left = track::EndCondition::pinned;
  track::EndCondition right = track::EndCondition::pinned;
  double rayleigh_alpha = 0.0;     ///< 1/s, on the rail mass
  double rayleigh_beta = 0.0;      ///< s, on the rail stiffness
  double winkler_stiffness = 0.0;  ///< continuous Kelvin-Voigt foundation, N/m^2
  double winkler_damping = 0.0;    ///< N s/m^2
  /// Nodal supports: one law point per node, length = tributary length (null: none).
  std::shared_ptr<const plugin::LawInstance> nodal_law;
  /// Where the nodal law differs along the track (zones, tapers): node stretches with their own
  /// law instance, increasing and disjoint; the other nodes use nodal_law.
  struct NodalSegment {
    std::size_t first = 0, count = 0;  ///< nodes [first, first + count)
    std::shared_ptr<const plugin::LawInstance> law;
    double shift_a = 1.0, shift_b = 1.0;  ///< the segment's time-temperature shift (a_T, b_T)
  };
  std::vector<NodalSegment> nodal_segments;
  /// Nodal supports carry no tension (lift off); see foundation/law_host.hpp.
  bool unilateral_supports = false;
  /// Time-temperature shift of nodal_law (a_T, b_T) on the nodes no segment covers; a segment
  /// carries its own (a zone of another material, or at another temperature).
  double nodal_shift_a = 1.0, nodal_shift_b = 1.0;
  /// Where the continuous foundation differs along the track (zones, tapers; empty: uniform
  /// winkler_stiffness / winkler_damping); see track::FoundationProfile.
  std::vector<track::FoundationZone> winkler_zones;
  /// Non-reflecting ends: viscous layers at the rail ends (length 0: none); see track/beam.hpp.
  track::AbsorbingLayer left_absorber, right_absorber;
  /// Sleepers, pads, ballast (instead of a continuous or nodal foundation); run by the general
  /// engine (engine/general_simulation.hpp).
  std::optional<DiscreteSupports> discrete;
};

struct SolverOptions {
  double rtol = 1e-9;  ///< relative tolerance of the iteration (see header comment)
  int max_iterations = 30;
  bool full_newton = false;  ///< refactorise every iteration (reference / tests)
  solver::SolverKind linear_solver = solver::SolverKind::banded;
  double max_deflection = 1.0;  ///< m; a larger |w| or |z| is reported as a diverging response
  /// Doubles of memory for the kept columns of A^{-1} (default 4 Mi = 32 MB); beyond it the
  /// engine solves for each wheel's column every step instead (same results, slower).
  std::size_t column_budget = std::size_t{1} << 22;
  /// Run the general engine even where the fast one applies (reference runs and tests).
  bool general_engine = false;
};

/// A massless point force on the rail: at x(t) = start_position + speed t, magnitude force[n] at
/// t = n dt (N, downward positive); it acts while 0 <= x <= L (a force may enter or leave).
struct PointForce {
  std::string name;             ///< e.g. "force_0"
  double start_position = 0.0;  ///< m
  double speed = 0.0;           ///< m/s along +x (0: standing)
  std::vector<double> force;    ///< N at every step 0 .. steps
};

/// The state at t = 0.
enum class InitialKind {
  rest,                ///< everything at rest and undeformed, the vehicle's suspension in equilibrium
                       ///< on wheels at z = 0 (no contact compression): the loads act suddenly
  static_equilibrium,  ///< the static solution of the whole system under the loads at t = 0
  given                ///< given rail fields (u, v); laws relaxed at u, wheels on the rail
};
struct InitialState {
  InitialKind kind = InitialKind::rest;
  /// given: rail DOFs in mesh order (w m, theta rad per node) and their rates (m/s, rad/s).
  std::vector<double> u, v;
  double relax_dt = 1e6;  ///< s: the laws' time step when they are brought to static equilibrium
};

struct SimulationSetup {
  TrackModel track;
  std::shared_ptr<const vehicle::Vehicle> vehicle;
  contact::ContactLaw contact;
  double dt = 2e-5;       ///< s
  std::size_t steps = 0;  ///< number of steps
  double newmark_beta = 0.25;
  double newmark_gamma = 0.5;
  /// The scheme; newmark uses newmark_beta / newmark_gamma above (the fast engine is Newmark only).
  integrator::SchemeChoice scheme;
  /// Irregularity at each contact: [contact j][step 0..steps], m; r > 0 opens the wheel-rail gap
  /// (rail surface lower / wheel radius smaller), so the compression is z_j - w(x_j) - r_j.
  /// Empty: smooth wheels and rail.
  std::vector<std::vector<double>> contact_irregularity;
  /// Massless point forces (a moving_force vehicle, standing and impulsive loads).
  std::vector<PointForce> forces;
  /// s(t) at every step 0 .. steps on the vehicle's loads Q (a load ramp); empty: 1.
  std::vector<double> load_factor;
  InitialState initial;
  SolverOptions solver;
};

/// A step could not be completed. what() names time, step, wheel position and the cause/law.
class NumericalFailure : public std::runtime_error {
 public:
  NumericalFailure(const std::string& what, double time, std::size_t step)
      : std::runtime_error(what), time_(time), step_(step) {}
  [[nodiscard]] double time() const { return time_; }
  [[nodiscard]] std::size_t step() const { return step_; }

 private:
  double time_;
  std::size_t step_;
};

struct RunStatistics {
  std::size_t steps = 0;
  std::size_t iterations = 0;  ///< total nonlinear iterations
  int max_iterations = 0;      ///< worst step
  std::size_t law_evaluations = 0;
  std::size_t factorisations = 0;
  std::size_t linear_solves = 0;  ///< substitutions with the rail matrix in the time loop
  std::size_t bound_accepts = 0;  ///< steps accepted by the a-posteriori bound (no extra solve)
  double seconds = 0.0;           ///< wall time of the time loop
};

class GeneralSimulation;

/// Runs a setup on the fast engine (below) or, where that does not apply (needs_general_engine())
/// or SolverOptions::general_engine asks for it, on the general one (engine/general_simulation.hpp).
class Simulation {
 public:
  explicit Simulation(SimulationSetup setup);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Run all steps; recorders see step 0 (initial state) and every step after. `progress` (may
  /// be empty) is called with the completed fraction about 100 times per run.
  RunStatistics run(std::span<recorder::Recorder* const> recorders,
                    const std::function<void(double)>& progress = {});

  [[nodiscard]] const SimulationSetup& setup() const { return setup_; }

 private:
  struct Impl;
  SimulationSetup setup_;
  std::unique_ptr<Impl> impl_;
  std::unique_ptr<GeneralSimulation> general_;
};

}  // namespace trackdyn::engine
