// The engine side of a foundation law: owns every support point's state (committed at t_n,
// trial at t_n+1) and calls the law once per batch. Commit swaps the buffers; the law never
// sees anything but the committed state, so Newton iterations may evaluate it many times.
//
// Units: u m (+ = compression), v m/s, force N, tangents N/m and N s/m (see trackdyn/abi.h).
// Not thread safe; one host per law group.
//
// Unilateral supports (set_unilateral): a support carries no tension, it lifts off. When the law
// gives F(u) < 0 at the rail's deflection u, the support separates from the rail and recovers
// freely: the host finds its own deformation u_s > u with F(u_s, v_s) = 0, v_s = (u_s - u_s,n)/dt
// (backward difference from its committed deformation), by a bracketed Newton iteration on the
// lifted points as one sub-batch, and reports force 0 and tangents 0 there; the law's state
// follows u_s. In contact (F >= 0) nothing changes and u_s = u. Works with any law whose force
// rises with u; the scratch space is allocated by set_unilateral(), none in evaluate().
#pragma once

#include "plugin/registry.hpp"

#include <algorithm>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace trackdyn::foundation {

class LawHost {
 public:
  LawHost(std::shared_ptr<const plugin::LawInstance> law, std::vector<double> lengths);

  [[nodiscard]] std::size_t size() const { return lengths_.size(); }
  [[nodiscard]] const plugin::LawInstance& law() const { return *law_; }
  [[nodiscard]] std::span<const double> lengths() const { return lengths_; }

  /// Inputs of the next evaluate(): trial deflection and velocity per point.
  [[nodiscard]] std::span<double> u() { return u_; }
  [[nodiscard]] std::span<double> v() { return v_; }

  /// Evaluate the law for all points from the committed state. Returns TD_OK or the plugin's
  /// status; on failure failed_index() and message() say where and why.
  int32_t evaluate(double dt);
  [[nodiscard]] std::span<const double> force() const { return force_; }
  [[nodiscard]] std::span<const double> dfdu() const { return dfdu_; }
  [[nodiscard]] std::span<const double> dfdv() const { return dfdv_; }
  [[nodiscard]] long long failed_index() const { return failed_index_; }
  [[nodiscard]] const std::string& message() const { return message_; }

  /// Time–temperature shift (temperature/shift.hpp) at the support's temperature: the law runs at
  /// reduced time t / a_T (it sees the step dt / a_T and the velocity a_T v) and its force and
  /// tangents are scaled by b_T (dF/dv by b_T a_T). a_T = b_T = 1: none. Call before the time loop
  /// (allocates the scaled-velocity buffer).
  void set_temperature_shift(double a_t, double b_t);
  [[nodiscard]] double shift_a() const { return a_t_; }
  [[nodiscard]] double shift_b() const { return b_t_; }

  /// Supports carry no tension (see the header comment). Call before the time loop.
  void set_unilateral(bool on);
  [[nodiscard]] bool unilateral() const { return unilateral_; }
  /// Unilateral: 1 where the support is lifted off in the last evaluate(), else 0.
  [[nodiscard]] std::span<const unsigned char> lifted() const { return lifted_; }
  /// Unilateral: the support's own deformation u_s of the last evaluate() (m).
  [[nodiscard]] std::span<const double> support_deformation() const { return su_trial_; }

  /// Accept the trial state as committed (after a converged step).
  void commit() {
    committed_.swap(trial_);
    if (unilateral_) std::copy(su_trial_.begin(), su_trial_.end(), su_committed_.begin());
  }
  /// Back to the virgin state.
  void reset();

 private:
  std::shared_ptr<const plugin::LawInstance> law_;
  std::vector<double> lengths_;
  int state_size_ = 0;
  std::vector<double> committed_, trial_;
  std::vector<double> u_, v_, force_, dfdu_, dfdv_;
  long long failed_index_ = -1;
  std::string message_;

  int32_t lift_off(double dt);
  int32_t call_law(td_batch& b, td_message& m);  // the law, under the temperature shift
  double a_t_ = 1.0, b_t_ = 1.0;
  bool shifted_ = false;
  std::vector<double> shifted_v_;
  bool unilateral_ = false;
  std::vector<double> su_committed_, su_trial_;  // support deformation u_s (unilateral)
  std::vector<unsigned char> lifted_;
  // Sub-batch scratch of the lifted points (preallocated to the full size).
  std::vector<std::size_t> idx_;
  std::vector<double> sub_committed_, sub_trial_, sub_u_, sub_v_, sub_len_, sub_f_, sub_du_, sub_dv_;
  std::vector<double> lo_, hi_, tol_;
  std::vector<unsigned char> done_;
};

}  // namespace trackdyn::foundation
