// The wheel–rail coupling of one implicit step, written once for both rail paths (the fast
// rail-on-foundation path in engine/simulation.cpp and the general path in general_simulation.cpp).
//
// Each step solves the rail (A d = r, A the rail's effective matrix) and the vehicle
// (Avv z = rv, Avv = Kv + m Mv + c Cv) with the contact forces lambda_j between them. With
// d = d0 + sum_j lambda_j Y_j (Y_j = A^{-1} B_j) and z = zfree - sum_j lambda_j Avv^{-1} e_{c(j)},
// contact j's compression is
//   delta_j = z_{c(j)} - B_j . d - r_j        [m], > 0 compresses the contact spring,
// where c(j) is the wheel's vehicle DOF, B_j the rail's shape functions at the wheel (zero off the
// rail and on constrained DOFs) and r_j the irregularity (> 0 opens the gap). The contact law is
// linearised at the iterate, lambda_j = fc_j + kt_j (delta_j - delta_j^k), and the contact forces
// solve the small system
//   (I + diag(kt) (H + G)) lambda = b,  b_j = fc_j - kt_j delta_j^k + kt_j (zfree_{c(j)} - B_j d0 - r_j),
// with H_ij = (Avv^{-1})_{c(i) c(j)} [m/N] and G_ij = B_i . Y_j [m/N]. Forces in N, + in compression.
//
// The rail path owns the rail vectors and B_j (its own DOF numbering); it hands this class the
// contact-space numbers B_j . u. Everything here works in contact space (nc numbers) and in the
// vehicle's DOFs, preallocated by setup(): nothing allocates in the step loop.
#pragma once

#include "contact/contact_law.hpp"
#include "engine/simulation.hpp"

#include <Eigen/Dense>

#include <span>
#include <vector>

namespace trackdyn::engine {

class ContactCoupling {
 public:
  /// Sizes every buffer for `contact_dof.size()` contacts and sets H from Avv^{-1} (owned by the
  /// caller; copied). Checks the setup's contact irregularity against the number of contacts.
  void setup(const SimulationSetup& setup, std::span<const std::size_t> contact_dof,
             const Eigen::MatrixXd& avv_inverse);

  [[nodiscard]] std::size_t contacts() const { return dof_.size(); }
  /// G_ij = B_i . Y_j for this step's wheel positions (the rail path fills it after its solves).
  Eigen::MatrixXd& coupling_matrix() { return G_; }

  /// B_j . u of the iterate (`rail_at_iterate`) and of the rail's response without contact forces
  /// d0 (`rail_free`): filled by the rail path before solve().
  std::span<double> rail_at_iterate() { return bu_; }
  std::span<double> rail_free() { return bd0_; }

  /// Linearises each contact on the rail at (zk, B u_k) and solves for lambda (see the header).
  /// `zfree`: the vehicle's response without contact forces. `rough`: r_j. Off the rail lambda_j = 0.
  void solve(const contact::ContactLaw& law, const Eigen::VectorXd& zk, const Eigen::VectorXd& zfree,
             std::span<const double> rough, std::span<const char> on_rail);
  /// The contact forces of the last solve() [N].
  [[nodiscard]] const Eigen::VectorXd& lambda() const { return lambda_; }
  /// The contact law's force at the iterate of the last solve() [N] (0 off the rail).
  [[nodiscard]] const Eigen::VectorXd& force_at_iterate() const { return fc_; }

  /// z_new = zfree - sum_j lambda_j Avv^{-1} e_{c(j)} (no allocation).
  void vehicle_response(const Eigen::VectorXd& zfree, const Eigen::MatrixXd& avv_inverse,
                        Eigen::VectorXd& z_new) const;
  /// True when every contact on the rail is open/closed at (z_new, `rail_new` = B_j . d_new) as it
  /// was at the iterate the law was linearised at.
  [[nodiscard]] bool same_set(const Eigen::VectorXd& z_new, std::span<const double> rail_new,
                              std::span<const double> rough, std::span<const char> on_rail) const;
  /// force_j = law(z_{c(j)} - `rail`_j - r_j) on the rail, 0 off it [N].
  void forces_at(const contact::ContactLaw& law, const Eigen::VectorXd& z, std::span<const double> rail,
                 std::span<const double> rough, std::span<const char> on_rail, std::span<double> force) const;

 private:
  std::vector<std::size_t> dof_;
  Eigen::MatrixXd H_, G_, S_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
  Eigen::VectorXd lambda_, cvec_, bvec_, delta_, kt_, fc_;
  std::vector<double> bu_, bd0_;
};

/// What a converged iteration commits (both rail paths).
enum class Acceptance {
  keep_iterating,
  iterate,   ///< the iterate u_k, at which the support laws were evaluated (non-linear supports)
  solution,  ///< the new solution d, z_new (linear supports: it solves the step exactly)
};
/// The acceptance rule of one iteration: non-linear supports accept the iterate once the correction
/// is below tolerance (`small`) and the contact set holds; with linear supports the new solution
/// is exact for this contact set when the contact law is linear, otherwise it needs `small` too.
[[nodiscard]] inline Acceptance accept_iteration(bool nonlinear_supports, bool small, bool same_set,
                                                 bool contact_exact) {
  if (nonlinear_supports) return small && same_set ? Acceptance::iterate : Acceptance::keep_iterating;
  return same_set && (contact_exact || small) ? Acceptance::solution : Acceptance::keep_iterating;
}

}  // namespace trackdyn::engine
