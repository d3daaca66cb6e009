// The engine side of a foundation law: owns every support point's state (committed at t_n,
// trial at t_n+1) and calls the law once per batch. Commit swaps the buffers; the law never
// sees anything but the committed state, so Newton iterations may evaluate it many times.
//
// Units: u m (+ = compression), v m/s, force N, tangents N/m and N s/m (see trackdyn/abi.h).
// Not thread safe; one host per law group.
#pragma once

#include "plugin/registry.hpp"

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

  /// Accept the trial state as committed (after a converged step).
  void commit() { committed_.swap(trial_); }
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
};

}  // namespace trackdyn::foundation
