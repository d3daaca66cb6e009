#include "vehicle/static_state.hpp"

#include <stdexcept>

namespace trackdyn::vehicle {

Eigen::VectorXd suspension_equilibrium(const Eigen::MatrixXd& K, const Eigen::VectorXd& Q,
                                       const std::vector<std::size_t>& wheel_dofs) {
  return suspension_equilibrium(K, Q, wheel_dofs, std::vector<double>(wheel_dofs.size(), 0.0));
}

Eigen::VectorXd suspension_equilibrium(const Eigen::MatrixXd& K, const Eigen::VectorXd& Q,
                                       const std::vector<std::size_t>& wheel_dofs,
                                       const std::vector<double>& wheel_z) {
  if (wheel_z.size() != wheel_dofs.size())
    throw std::invalid_argument("vehicle: one displacement per wheel DOF needed");
  const auto n = K.rows();
  std::vector<char> is_wheel(static_cast<std::size_t>(n), 0);
  for (auto d : wheel_dofs) is_wheel[d] = 1;
  std::vector<Eigen::Index> other;
  for (Eigen::Index i = 0; i < n; ++i)
    if (!is_wheel[static_cast<std::size_t>(i)]) other.push_back(i);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
  for (std::size_t j = 0; j < wheel_dofs.size(); ++j)
    z[static_cast<Eigen::Index>(wheel_dofs[j])] = wheel_z[j];
  if (other.empty()) return z;
  const auto m = static_cast<Eigen::Index>(other.size());
  Eigen::MatrixXd koo(m, m);
  Eigen::VectorXd qo(m);
  const Eigen::VectorXd q_net = Q - K * z;  // the wheels' displacements load the other DOFs
  for (Eigen::Index i = 0; i < m; ++i) {
    qo[i] = q_net[other[static_cast<std::size_t>(i)]];
    for (Eigen::Index j = 0; j < m; ++j)
      koo(i, j) = K(other[static_cast<std::size_t>(i)], other[static_cast<std::size_t>(j)]);
  }
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(koo);
  if (!lu.isInvertible())
    throw std::invalid_argument("vehicle: a suspended body has no spring to the wheels (singular stiffness)");
  const Eigen::VectorXd zo = lu.solve(qo);
  for (Eigen::Index i = 0; i < m; ++i) z[other[static_cast<std::size_t>(i)]] = zo[i];
  return z;
}

std::vector<double> static_wheel_loads(const Vehicle& v) {
  const auto points = v.contact_points();
  std::vector<std::size_t> dofs;
  for (const auto& p : points) dofs.push_back(p.dof);
  const Eigen::MatrixXd K = v.stiffness();
  const Eigen::VectorXd Q = v.external_force();
  const Eigen::VectorXd z = suspension_equilibrium(K, Q, dofs);
  const Eigen::VectorXd r = Q - K * z;
  std::vector<double> loads;
  for (auto d : dofs) loads.push_back(r[static_cast<Eigen::Index>(d)]);
  return loads;
}

void add_link(Eigen::MatrixXd& m, double k, std::initializer_list<std::pair<std::size_t, double>> terms) {
  for (const auto& [i, gi] : terms)
    for (const auto& [j, gj] : terms)
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) += k * gi * gj;
}

}  // namespace trackdyn::vehicle
