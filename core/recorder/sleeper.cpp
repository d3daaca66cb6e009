#include "recorder/sleeper.hpp"

#include <algorithm>
#include <cmath>

namespace trackdyn::recorder {

SleeperRecorder::SleeperRecorder(const std::filesystem::path& dir, const std::string& probe, double position,
                                 const TableOutput& output)
    : position_(position), every_(output.every) {
  if (!probe.empty())
    table_ = open_table(dir, "sleeper_" + probe,
                        std::vector<std::string>{"time_s", "sleeper_position_m", "rail_deflection_m",
                                                 "sleeper_displacement_m", "ballast_displacement_m",
                                                 "pad_force_N", "ballast_force_N", "subgrade_force_N"},
                        output);
}

void SleeperRecorder::record(const StepView& v) {
  if (v.sleeper_position.empty()) return;
  if (!located_) {
    double best = 1e300;
    for (std::size_t i = 0; i < v.sleeper_position.size(); ++i)
      if (std::abs(v.sleeper_position[i] - position_) < best) {
        best = std::abs(v.sleeper_position[i] - position_);
        index_ = i;
      }
    located_ = true;
  }
  for (std::size_t i = 0; i < v.sleeper_position.size(); ++i) {
    max_pad_ = std::max(max_pad_, v.pad_force[i]);
    max_ballast_ = std::max(max_ballast_, v.ballast_force[i]);
    min_ballast_ = std::min(min_ballast_, v.ballast_force[i]);
    max_subgrade_ = std::max(max_subgrade_, v.subgrade_force[i]);
    max_w_ = std::max(max_w_, v.sleeper_displacement[i]);
  }
  if (!table_ || v.step % every_ != 0) return;
  const std::size_t i = index_;
  table_->row({v.time, v.sleeper_position[i], v.rail_field(v.u, v.sleeper_position[i]),
               v.sleeper_displacement[i], v.ballast_displacement[i], v.pad_force[i], v.ballast_force[i],
               v.subgrade_force[i]});
}

void SleeperRecorder::finish() {
  if (table_) table_->close();
}

nlohmann::json SleeperRecorder::metrics() const {
  if (!located_) return nlohmann::json::object();
  return {{"max_pad_force_N", max_pad_},
          {"max_ballast_force_N", max_ballast_},
          {"min_ballast_force_N", min_ballast_},
          {"max_subgrade_force_N", max_subgrade_},
          {"max_sleeper_displacement_m", max_w_}};
}

}  // namespace trackdyn::recorder
