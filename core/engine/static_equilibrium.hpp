// The static equilibrium of the whole system under the loads at t = 0 (shared by both engines:
// each describes its DOFs, matrices and law groups in a StaticProblem).
//
// Unknowns: every track DOF q (rail w, theta; sleepers, ballast blocks) and every vehicle DOF z
// (m, rad; positive downward). Equations, with the contact compression d_j = z_j - B_j^T q - r_j:
//   K q + sum_links f_l(q) = sum_j B_j lambda_j + sum_k B_k P_k      (track)
//   Kv z                   = s Q - sum_j e_j lambda_j                (vehicle, s the load factor)
//   lambda_j               = F_c(d_j)                                (contact law)
// The wheel loads lambda_j are those of the vehicle on rigid wheels (vehicle/static_state.hpp:
// the reactions; exact for statically determinate vehicles, which every built-in type is); the
// track is then solved for the wheel loads and forces (Newton with the laws' tangents), each wheel
// DOF follows as z_j = B_j^T q + r_j + F_c^-1(lambda_j), the suspension settles on the wheels, and
// the wheel loads are recomputed from the vehicle's own equilibrium until they stop changing (one
// pass for a determinate vehicle).
//
// Laws with internal state (viscoelastic branches, friction, memory) are brought to their static
// equilibrium by the host: the load is applied in `increments` equal steps, each solved with the
// laws evaluated over the long time step `relax_dt` (so every viscous branch relaxes) and
// committed, then held at full load and re-solved until the displacements stop changing. The law
// states are left committed at the static state; the velocities are zero.
#pragma once

#include "contact/contact_law.hpp"
#include "foundation/law_host.hpp"
#include "solver/band_matrix.hpp"
#include "vehicle/vehicle.hpp"

#include <Eigen/Dense>

#include <array>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace trackdyn::engine {

/// The lower end of a link that is attached to the ground.
inline constexpr std::size_t ground_dof = std::numeric_limits<std::size_t>::max();

/// A law group between DOF pairs: element k deforms by q[p_k] - q[q_k] - gap_k (> 0 compression;
/// q_k = ground_dof: the ground), its force acts upward on p_k and downward on q_k.
struct StaticLinks {
  foundation::LawHost* host = nullptr;
  std::vector<std::size_t> p, q;
  std::vector<double> gap;  ///< m, per element (empty: none)
  std::string where;        ///< prefix of error messages (which layer, which law)
};

/// A point on the rail (a wheel's contact, a point force): the DOFs of the rail element under it
/// and the element's interpolation there (zero on constrained DOFs and off the rail).
struct RailPoint {
  std::array<std::size_t, 4> dof{};
  std::array<double, 4> shape{};
};

struct StaticProblem {
  const solver::SymmetricBandMatrix* stiffness = nullptr;  ///< K of every track DOF (linear part), N/m
  std::span<const std::size_t> constrained;                ///< DOFs held at zero
  std::vector<StaticLinks> links;
  const vehicle::Vehicle* vehicle = nullptr;  ///< may have no DOFs
  double load_factor = 1.0;                   ///< s on the vehicle's loads Q at t = 0
  std::vector<RailPoint> contacts;            ///< one per vehicle contact point (its position at t = 0)
  std::vector<double> irregularity;           ///< r_j at t = 0, m (empty: 0)
  std::vector<RailPoint> forces;              ///< point forces at t = 0
  std::vector<double> force;                  ///< their magnitudes, N (downward)
  contact::ContactLaw contact;
  double relax_dt = 1e4;     ///< s: the laws' time step of the static solve (viscous branches relax)
  int increments = 10;       ///< load steps when a law has internal state or supports lift off (else 1)
  double tolerance = 1e-12;  ///< relative, on the displacement correction
  int max_iterations = 100;  ///< Newton iterations per load step
};

struct StaticSolution {
  std::vector<double> q;              ///< every track DOF, m (rad)
  Eigen::VectorXd z;                  ///< vehicle DOFs
  std::vector<double> contact_force;  ///< lambda_j, N
  int iterations = 0;                 ///< Newton iterations in all
};

/// Solves the problem; the hosts' states end committed at the static solution. Throws
/// NumericalFailure (engine/simulation.hpp) when a law fails or no equilibrium is found (a track
/// without support), naming the cause.
[[nodiscard]] StaticSolution solve_static(const StaticProblem& problem);

/// F += force * shape at the rail point (a point load on the track DOFs).
void add_point_force(std::span<double> F, const RailPoint& point, double force);
/// The rail deflection at the point, sum_k shape_k q[dof_k], m.
[[nodiscard]] double rail_deflection(std::span<const double> q, const RailPoint& point);

/// The initial acceleration of given fields u, v (m, m/s per DOF): M a = sum_k B_k P_k - K u - C v -
/// f_links, with the DOFs `constrained` held (a = 0 there). f_links: the links' forces on every DOF
/// at (u, v) (empty: none); points, forces: the point loads at t = 0. With u = v = 0 it is the
/// acceleration of a start at rest under loads already on at t = 0.
[[nodiscard]] std::vector<double> initial_acceleration(
    const solver::SymmetricBandMatrix& M, const solver::SymmetricBandMatrix& K,
    const solver::SymmetricBandMatrix& C, std::span<const std::size_t> constrained,
    std::span<const RailPoint> points, std::span<const double> forces, std::span<const double> u,
    std::span<const double> v, std::span<const double> f_links);

/// Given track displacements q (initial fields): brings every link's state to the static
/// equilibrium of its deformation at q along a straight path from rest (`increments` steps over
/// `relax_dt` each, committed). Throws NumericalFailure when a law fails.
void relax_links(std::span<const StaticLinks> links, std::span<const double> q, double relax_dt,
                 int increments);

}  // namespace trackdyn::engine
