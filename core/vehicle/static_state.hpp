// Static equilibrium of a vehicle's suspension on rigid, fixed wheels (shared by every Vehicle
// type): the wheel DOFs W are held at 0 and the other DOFs O settle under the loads,
//   K_OO z_O = Q_O,   z_W = 0,
// and the wheels then carry the static loads (the reactions of the fixed wheel DOFs, N, >= 0
// downward on the rail)
//   R_W = Q_W - K_WO z_O.
// Units: z in m (rad for rotations), Q and R in N (N m for moments), K in N/m.
#pragma once

#include "vehicle/vehicle.hpp"

#include <Eigen/Dense>

#include <initializer_list>
#include <utility>
#include <vector>

namespace trackdyn::vehicle {

/// z with z_W = 0 and K_OO z_O = Q_O. Throws std::invalid_argument when K_OO is singular (a
/// suspended body without a spring to the wheels).
[[nodiscard]] Eigen::VectorXd suspension_equilibrium(const Eigen::MatrixXd& K, const Eigen::VectorXd& Q,
                                                     const std::vector<std::size_t>& wheel_dofs);

/// The same with the wheel DOFs at given displacements z_W (wheel_dofs order, m): K_OO z_O =
/// Q_O - K_OW z_W (the suspension settled on wheels at those heights).
[[nodiscard]] Eigen::VectorXd suspension_equilibrium(const Eigen::MatrixXd& K, const Eigen::VectorXd& Q,
                                                     const std::vector<std::size_t>& wheel_dofs,
                                                     const std::vector<double>& wheel_z);

/// The static load on each contact point (contact_points() order), N: the reactions R_W above.
[[nodiscard]] std::vector<double> static_wheel_loads(const Vehicle& v);

/// Standard gravity used for loads from gravity, m/s^2.
inline constexpr double gravity = 9.81;

/// A spring (or damper) of coefficient k between two points of the vehicle: its elongation is
/// g^T z with g[upper] += a_i, g[lower] -= b_i; adds k g g^T to `m`. `terms` lists (dof,
/// coefficient) pairs of g.
void add_link(Eigen::MatrixXd& m, double k, std::initializer_list<std::pair<std::size_t, double>> terms);

}  // namespace trackdyn::vehicle
