#include "engine/contact_coupling.hpp"

#include "engine/rail_system.hpp"

namespace trackdyn::engine {

void ContactCoupling::setup(const SimulationSetup& setup, std::span<const std::size_t> contact_dof,
                            const Eigen::MatrixXd& avv_inverse) {
  dof_.assign(contact_dof.begin(), contact_dof.end());
  const std::size_t nc = dof_.size();
  check_contact_irregularity(setup, nc);
  const auto nci = static_cast<Eigen::Index>(nc);
  H_ = Eigen::MatrixXd::Zero(nci, nci);
  for (std::size_t i = 0; i < nc; ++i)
    for (std::size_t j = 0; j < nc; ++j)
      H_(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          avv_inverse(static_cast<Eigen::Index>(dof_[i]), static_cast<Eigen::Index>(dof_[j]));
  G_ = Eigen::MatrixXd::Zero(nci, nci);
  S_ = G_;
  lu_ = Eigen::PartialPivLU<Eigen::MatrixXd>(nci);  // sized once: compute() then allocates nothing
  for (auto* vec : {&lambda_, &cvec_, &bvec_, &delta_, &kt_, &fc_}) *vec = Eigen::VectorXd::Zero(nci);
  bu_.assign(nc, 0.0);
  bd0_.assign(nc, 0.0);
}

void ContactCoupling::solve(const contact::ContactLaw& law, const Eigen::VectorXd& zk,
                            const Eigen::VectorXd& zfree, std::span<const double> rough,
                            std::span<const char> on_rail) {
  const std::size_t nc = dof_.size();
  const auto nci = static_cast<Eigen::Index>(nc);
  for (std::size_t j = 0; j < nc; ++j) {
    const auto jj = static_cast<Eigen::Index>(j);
    if (!on_rail[j]) {
      delta_[jj] = fc_[jj] = kt_[jj] = cvec_[jj] = 0.0;
      continue;
    }
    delta_[jj] = zk[static_cast<Eigen::Index>(dof_[j])] - bu_[j] - rough[j];
    const auto r = law.evaluate(delta_[jj]);
    fc_[jj] = r.force;
    kt_[jj] = r.tangent;
    cvec_[jj] = r.force - r.tangent * delta_[jj];
  }
  for (Eigen::Index i = 0; i < nci; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    // Off the rail kt = cvec = 0 (and B_j = 0): b_j = 0, row j of S is e_j, lambda_j = 0.
    const double w0 = on_rail[ui] ? bd0_[ui] : 0.0;
    bvec_[i] = cvec_[i] + kt_[i] * (zfree[static_cast<Eigen::Index>(dof_[ui])] - w0 - rough[ui]);
    for (Eigen::Index j = 0; j < nci; ++j) S_(i, j) = (i == j ? 1.0 : 0.0) + kt_[i] * (H_(i, j) + G_(i, j));
  }
  if (nc == 1) {
    lambda_[0] = bvec_[0] / S_(0, 0);
  } else if (nc > 1) {
    lu_.compute(S_);
    lambda_.noalias() = lu_.solve(bvec_);
  }
}

void ContactCoupling::vehicle_response(const Eigen::VectorXd& zfree, const Eigen::MatrixXd& avv_inverse,
                                       Eigen::VectorXd& z_new) const {
  z_new = zfree;
  for (std::size_t j = 0; j < dof_.size(); ++j)
    z_new -= lambda_[static_cast<Eigen::Index>(j)] * avv_inverse.col(static_cast<Eigen::Index>(dof_[j]));
}

bool ContactCoupling::same_set(const Eigen::VectorXd& z_new, std::span<const double> rail_new,
                               std::span<const double> rough, std::span<const char> on_rail) const {
  bool same = true;
  for (std::size_t j = 0; j < dof_.size(); ++j) {
    if (!on_rail[j]) continue;
    const double dn = z_new[static_cast<Eigen::Index>(dof_[j])] - rail_new[j] - rough[j];
    if ((dn > 0.0) != (delta_[static_cast<Eigen::Index>(j)] > 0.0)) same = false;
  }
  return same;
}

void ContactCoupling::forces_at(const contact::ContactLaw& law, const Eigen::VectorXd& z,
                                std::span<const double> rail, std::span<const double> rough,
                                std::span<const char> on_rail, std::span<double> force) const {
  for (std::size_t j = 0; j < dof_.size(); ++j)
    force[j] =
        on_rail[j] ? law.evaluate(z[static_cast<Eigen::Index>(dof_[j])] - rail[j] - rough[j]).force : 0.0;
}

}  // namespace trackdyn::engine
