// The standard recorders of a run:
//   ProbeRecorder      probe_<name>.csv: time_s, deflection_m, velocity_m_per_s,
//                      acceleration_m_per_s2, foundation_force_N (force on the tributary length of
//                      the node nearest the probe)
//   WheelsetRecorder   wheelset_<i>.csv: time_s, position_m, displacement_m, velocity_m_per_s,
//                      contact_force_N (+ irregularity_m, r at the contact, > 0 opens the gap,
//                      when the run has an [irregularity])
//   ForceRecorder      force_<i>.csv: time_s, position_m, force_N, deflection_m, velocity_m_per_s,
//                      acceleration_m_per_s2 (the rail under a massless point force; 0 off the rail)
//   VehicleRecorder    vehicle.csv: time_s, then displacement, velocity, acceleration of every
//                      vehicle DOF by name (see below)
//   FoundationRecorder foundation_forces.csv: time_s, then one column per node x_<position>_N
//   SummaryRecorder    the metrics of summary.json (see metrics())
// All displacements positive downward. The table recorders stream to disk (bounded memory) in the
// format, at the rate and through the anti-alias filter their TableOutput states
// (recorder/table_output.hpp: .csv by default, or .npy).
#pragma once

#include "io/table_writer.hpp"
#include "recorder/recorder.hpp"
#include "recorder/summary_windows.hpp"
#include "recorder/table_output.hpp"

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace trackdyn::recorder {

class ProbeRecorder final : public Recorder {
 public:
  ProbeRecorder(const std::filesystem::path& dir, std::string name, double position,
                const TableOutput& output);
  void record(const StepView& view) override;
  void finish() override { table_->close(); }

 private:
  double position_;
  std::size_t every_;
  std::unique_ptr<io::TableWriter> table_;
};

class WheelsetRecorder final : public Recorder {
 public:
  WheelsetRecorder(const std::filesystem::path& dir, std::size_t contact, const TableOutput& output,
                   bool irregularity = false);
  void record(const StepView& view) override;
  void finish() override { table_->close(); }

 private:
  std::size_t contact_, every_;
  bool irregularity_;
  std::unique_ptr<io::TableWriter> table_;
};

class ForceRecorder final : public Recorder {
 public:
  ForceRecorder(const std::filesystem::path& dir, std::size_t force, const TableOutput& output);
  void record(const StepView& view) override;
  void finish() override { table_->close(); }

 private:
  std::size_t force_, every_;
  std::unique_ptr<io::TableWriter> table_;
};

/// vehicle.csv: time_s, then for every vehicle DOF (Vehicle::dof_names()) its displacement,
/// velocity and acceleration: "<name>_m", "<name>_velocity_m_per_s", "<name>_acceleration_m_per_s2"
/// (a DOF whose name ends in "_pitch" is a rotation: "_rad", "_rad_per_s", "_rad_per_s2").
/// Displacements positive downward, pitch positive nose down.
class VehicleRecorder final : public Recorder {
 public:
  VehicleRecorder(const std::filesystem::path& dir, const std::vector<std::string>& dof_names,
                  const TableOutput& output);
  void record(const StepView& view) override;
  void finish() override { table_->close(); }

 private:
  std::size_t every_;
  std::unique_ptr<io::TableWriter> table_;
  std::vector<double> row_;
};

class FoundationRecorder final : public Recorder {
 public:
  FoundationRecorder(const std::filesystem::path& dir, const track::Mesh& mesh, const TableOutput& output);
  void record(const StepView& view) override;
  void finish() override { table_->close(); }

 private:
  std::size_t every_;
  std::unique_ptr<io::TableWriter> table_;
  std::vector<double> row_;
};

/// Summary metrics about the rail's mid-span (x_m = L/2) and wheel 0, in the windows W
/// (recorder/summary_windows.hpp; the defaults, the seed study's, in brackets):
///   max_midspan_deflection_m                   max w(x_m, t)
///   mean_contact_deflection_m                  mean rail w under the wheel while |x_w - x_m| <=
///                                              W.contact_half_width [14 m]
///   max_midspan_acceleration_passage_m_per_s2  max |a(x_m)| while |x_w - x_m| <= W.passage_half_width
///                                              [5.6 m]
///   entry_arrival_time_s                       first t with |a(x_m)| > 1e-3 m/s^2
///   entry_frequency_Hz                         dominant frequency of a(x_m) in [0, e T]
///   wheelset_frequency_Hz                      dominant frequency of the detrended wheel
///                                              displacement in [0.05 s, e T - 0.01 s]
///   max_midspan_acceleration_entry_m_per_s2    max |a(x_m)| in [0, e T] (entry transient)
///   rms_midspan_acceleration_exit_m_per_s2     rms of a(x_m) in [x T, T] (what is left of it)
/// with e = W.entry_fraction [1/3], x = W.exit_fraction [2/3] and T the duration.
/// plus max/min contact force (over the samples with the wheel on the rail [0, L]: a wheel that has
/// left it carries nothing) and max wheel displacement. Without wheels (point forces only) the
/// wheel metrics are those of force 0: the rail deflection under it (mean_contact_deflection_m,
/// max_wheelset_displacement_m) and its magnitude (max/min contact force).
class SummaryRecorder final : public Recorder {
 public:
  SummaryRecorder(double rail_length, double duration, double dt, const SummaryWindows& windows = {});
  void record(const StepView& view) override;
  [[nodiscard]] nlohmann::json metrics() const;

 private:
  double xm_, duration_, dt_;
  SummaryWindows windows_;
  double max_w_ = -1e300, sum_contact_w_ = 0.0, max_a_passage_ = 0.0, arrival_ = -1.0;
  double max_fc_ = 0.0, min_fc_ = 1e300, max_z_ = -1e300;
  double max_a_entry_ = 0.0, sum_a2_exit_ = 0.0;
  std::size_t n_exit_ = 0;
  std::size_t n_contact_ = 0;
  std::vector<double> entry_a_, wheel_z_;
  double wheel_t0_ = -1.0;
};

}  // namespace trackdyn::recorder
