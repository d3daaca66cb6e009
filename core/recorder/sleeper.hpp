// Recorders of a discretely supported track (StepView::sleeper_*; nothing for other tracks):
//   SleeperRecorder  sleeper_<probe>.csv (or .npy: recorder/table_output.hpp) for the sleeper nearest a
//   probe: time_s,
//                    sleeper_position_m, rail_deflection_m (at the sleeper), sleeper_displacement_m,
//                    ballast_displacement_m, pad_force_N, ballast_force_N, subgrade_force_N
//                    (displacements positive downward, forces positive in compression);
//                    and over the whole run and all sleepers the extremes of summary.json:
//                    max_pad_force_N, max_ballast_force_N, max_subgrade_force_N,
//                    max_sleeper_displacement_m, min_ballast_force_N (< 0 never; 0: a sleeper hangs).
#pragma once

#include "io/table_writer.hpp"
#include "recorder/recorder.hpp"
#include "recorder/table_output.hpp"

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

namespace trackdyn::recorder {

class SleeperRecorder final : public Recorder {
 public:
  /// `probe` empty: no CSV, only the extremes.
  SleeperRecorder(const std::filesystem::path& dir, const std::string& probe, double position,
                  const TableOutput& output);
  void record(const StepView& view) override;
  void finish() override;
  [[nodiscard]] nlohmann::json metrics() const;

 private:
  double position_;
  std::size_t every_, index_ = 0;
  bool located_ = false;
  std::unique_ptr<io::TableWriter> table_;
  double max_pad_ = 0.0, max_ballast_ = 0.0, max_subgrade_ = 0.0, max_w_ = 0.0, min_ballast_ = 1e300;
};

}  // namespace trackdyn::recorder
