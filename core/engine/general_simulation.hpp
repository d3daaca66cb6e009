// The general engine: any track topology the model builder assembles (rail on a continuous or
// nodal foundation, or on pads, sleepers and ballast blocks: engine/discrete_supports.hpp), any
// vehicle, contact irregularities, and every scheme of integrator/scheme.hpp (Newmark, HHT-alpha,
// generalised-alpha, Zhai's explicit method).
//
// Equations (all DOFs q: rail (w, theta) per node, then at each sleeper's node its sleeper and
// ballast-block displacement; vehicle DOFs z; w, z positive downward):
//   M q'' + C q' + K q + sum_links f_l(q, q') = sum_j B_j lambda_j
//   Mv z'' + Cv z' + Kv z                     = Q - sum_j e_j lambda_j
//   lambda_j = F_c(z_{dof j} - B_j^T q - r_j)   (contact law >= 0, r_j the irregularity)
// A link l joins an upper DOF p and a lower DOF q (or the ground) through a law plugin: its
// deformation is q_p - q_q (- gap), its force acts upward on p and downward on q.
//
// Implicit schemes (generalised-alpha family), the equation divided by (1 - alpha_f):
//   A = K + mu a0 M + a1 C + sum_links k_ref,  mu = (1 - alpha_m)/(1 - alpha_f),
//   rhs = M hm + C hc - c_f (K q_n + f_n - sum_j B_j,n lambda_j,n),  c_f = alpha_f/(1 - alpha_f),
//   hm = mu (a0 q_n + a2 v_n + a3 a_n) - alpha_m/(1 - alpha_f) a_n,  hc = a1 q_n + (a4 - c_f) v_n + a5 a_n,
// (a0..a5 Newmark's; the coefficients are integrator::ImplicitCoefficients, integrator/schemes.hpp,
// and Zhai's integrator::ZhaiCoefficients) and the vehicle likewise. The non-linear solve is the
// fast engine's modified Newton (engine/simulation.hpp): A is factorised once with the links'
// tangents at rest (k_ref = dF/du + a1 dF/dv, as a 2 x 2 element between p and q), the contacts
// are solved exactly per iterate through Y_j = A^{-1} B_j. The matrix is banded in the DOF order
// above (band width 5 for the rail with sleepers, wider with ballast shear links between blocks).
//
// Zhai's explicit two-step method: q_{n+1} = q_n + dt v_n + (1/2 + psi) dt^2 a_n - psi dt^2 a_{n-1},
// v_{n+1} = v_n + (1 + phi) dt a_n - phi dt a_{n-1} (psi = phi = 0 on the first step), then
// M a_{n+1} = -K q_{n+1} - C v_{n+1} - f(q_{n+1}, v_{n+1}) + sum_j B_j lambda_j(q_{n+1}, z_{n+1}); one
// solve with the factorised M per step, laws evaluated once per step. Conditionally stable: the
// constructor estimates the highest frequency omega_max of (K + k_ref + contact, M) and refuses a
// time step above the scheme's limit (critical_time_step()).
//
// Slower than the fast engine on the seed's track (it is general: a band solve per wheel per step,
// a gather of the rail DOFs for the recorders), and tested against it: on the seed passages the
// two agree to the iteration tolerance.
#pragma once

#include "engine/simulation.hpp"

#include <functional>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>

namespace trackdyn::engine {

/// The time step is above an explicit scheme's stability limit (a property of the input: the
/// runner reports it at the scenario's time_step key).
class UnstableTimeStep : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Why the fast engine cannot run `setup` (empty when it can): a scheme other than Newmark, or a
/// discretely supported track.
[[nodiscard]] std::string needs_general_engine(const SimulationSetup& setup);

class GeneralSimulation {
 public:
  /// Assembles and factorises; throws NumericalFailure (a law fails at rest), UnstableTimeStep
  /// (the step is above an explicit scheme's stability limit) or std::invalid_argument
  /// (inconsistent setup).
  explicit GeneralSimulation(SimulationSetup setup);
  ~GeneralSimulation();
  GeneralSimulation(const GeneralSimulation&) = delete;
  GeneralSimulation& operator=(const GeneralSimulation&) = delete;

  RunStatistics run(std::span<recorder::Recorder* const> recorders,
                    const std::function<void(double)>& progress = {});

  [[nodiscard]] std::size_t dofs() const;
  [[nodiscard]] std::size_t bandwidth() const;
  /// Zhai's scheme: the largest stable time step, s (omega_max estimated); 0 for implicit schemes.
  [[nodiscard]] double critical_time_step() const;

 private:
  struct Impl;
  SimulationSetup setup_;
  std::unique_ptr<Impl> impl_;
};

/// Largest Omega = omega dt for which Zhai's method (psi, phi) is stable on an oscillator of
/// damping ratio xi (spectral radius of its amplification matrix <= 1), by bisection. Undamped,
/// psi = phi = 1/2: Omega = 2.
[[nodiscard]] double zhai_stability_limit(double psi, double phi, double xi = 0.0);

}  // namespace trackdyn::engine
