#include "recorder/standard.hpp"

#include "analysis/signal.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

namespace trackdyn::recorder {

namespace fs = std::filesystem;

ProbeRecorder::ProbeRecorder(const fs::path& dir, std::string name, double position,
                             const TableOutput& output)
    : position_(position),
      every_(output.every),
      table_(open_table(
          dir, "probe_" + name,
          {"time_s", "deflection_m", "velocity_m_per_s", "acceleration_m_per_s2", "foundation_force_N"},
          output)) {}

void ProbeRecorder::record(const StepView& v) {
  if (v.step % every_ != 0) return;
  const auto node = static_cast<std::size_t>(std::llround(position_ / v.mesh->h));
  table_->row({v.time, v.rail_field(v.u, position_), v.rail_field(v.v, position_),
               v.rail_field(v.a, position_), v.foundation_force(node)});
}

namespace {
std::vector<std::string> wheelset_columns(bool irregularity) {
  std::vector<std::string> c{"time_s", "position_m", "displacement_m", "velocity_m_per_s", "contact_force_N"};
  if (irregularity) c.emplace_back("irregularity_m");
  return c;
}
}  // namespace

WheelsetRecorder::WheelsetRecorder(const fs::path& dir, std::size_t contact, const TableOutput& output,
                                   bool irregularity)
    : contact_(contact),
      every_(output.every),
      irregularity_(irregularity),
      table_(open_table(dir, "wheelset_" + std::to_string(contact), wheelset_columns(irregularity), output)) {
}

void WheelsetRecorder::record(const StepView& v) {
  if (v.step % every_ != 0) return;
  const std::size_t dof = v.contact_dof[contact_];
  if (!irregularity_) {
    table_->row({v.time, v.contact_position[contact_], v.z[dof], v.zd[dof], v.contact_force[contact_]});
    return;
  }
  const double r = v.contact_irregularity.empty() ? 0.0 : v.contact_irregularity[contact_];
  table_->row({v.time, v.contact_position[contact_], v.z[dof], v.zd[dof], v.contact_force[contact_], r});
}

ForceRecorder::ForceRecorder(const fs::path& dir, std::size_t force, const TableOutput& output)
    : force_(force),
      every_(output.every),
      table_(open_table(
          dir, "force_" + std::to_string(force),
          {"time_s", "position_m", "force_N", "deflection_m", "velocity_m_per_s", "acceleration_m_per_s2"},
          output)) {}

void ForceRecorder::record(const StepView& v) {
  if (v.step % every_ != 0) return;
  const double x = v.load_position[force_];
  const bool on_rail = x >= 0.0 && x <= v.mesh->length;
  table_->row({v.time, x, v.load_force[force_], on_rail ? v.rail_field(v.u, x) : 0.0,
               on_rail ? v.rail_field(v.v, x) : 0.0, on_rail ? v.rail_field(v.a, x) : 0.0});
}

namespace {
std::vector<std::string> dof_columns(const std::vector<std::string>& names) {
  std::vector<std::string> cols{"time_s"};
  for (const auto& n : names) {
    const bool rotation = n.size() >= 6 && n.compare(n.size() - 6, 6, "_pitch") == 0;
    const std::string u = rotation ? "rad" : "m";
    cols.push_back(n + "_" + u);
    cols.push_back(n + "_velocity_" + u + "_per_s");
    cols.push_back(n + "_acceleration_" + u + "_per_s2");
  }
  return cols;
}
}  // namespace

VehicleRecorder::VehicleRecorder(const fs::path& dir, const std::vector<std::string>& dof_names,
                                 const TableOutput& output)
    : every_(output.every),
      table_(open_table(dir, "vehicle", dof_columns(dof_names), output)),
      row_(1 + 3 * dof_names.size()) {}

void VehicleRecorder::record(const StepView& v) {
  if (v.step % every_ != 0) return;
  row_[0] = v.time;
  const std::size_t n = (row_.size() - 1) / 3;
  for (std::size_t i = 0; i < n && i < v.z.size(); ++i) {
    row_[1 + 3 * i] = v.z[i];
    row_[2 + 3 * i] = v.zd[i];
    row_[3 + 3 * i] = v.zdd[i];
  }
  table_->row(row_);
}

namespace {
std::vector<std::string> node_columns(const track::Mesh& mesh) {
  std::vector<std::string> cols{"time_s"};
  for (std::size_t i = 0; i < mesh.nodes(); ++i) {
    char b[48];
    std::snprintf(b, sizeof b, "x_%.4f_m_N", mesh.node_position(i));
    cols.emplace_back(b);
  }
  return cols;
}
}  // namespace

FoundationRecorder::FoundationRecorder(const fs::path& dir, const track::Mesh& mesh,
                                       const TableOutput& output)
    : every_(output.every),
      table_(open_table(dir, "foundation_forces", node_columns(mesh), output)),
      row_(mesh.nodes() + 1) {}

void FoundationRecorder::record(const StepView& v) {
  if (v.step % every_ != 0) return;
  row_[0] = v.time;
  for (std::size_t i = 0; i < v.mesh->nodes(); ++i) row_[i + 1] = v.foundation_force(i);
  table_->row(row_);
}

SummaryRecorder::SummaryRecorder(double rail_length, double duration, double dt,
                                 const SummaryWindows& windows)
    : xm_(0.5 * rail_length), duration_(duration), dt_(dt), windows_(windows) {
  entry_a_.reserve(static_cast<std::size_t>(windows.entry_fraction * duration / dt) + 2);
}

void SummaryRecorder::record(const StepView& v) {
  const double w = v.rail_field(v.u, xm_);
  const double acc = v.rail_field(v.a, xm_);
  max_w_ = std::max(max_w_, w);
  if (arrival_ < 0.0 && std::abs(acc) > 1e-3) arrival_ = v.time;
  const double t_entry = windows_.entry_fraction * duration_;
  if (v.time <= t_entry + 0.5 * dt_) {
    entry_a_.push_back(acc);
    max_a_entry_ = std::max(max_a_entry_, std::abs(acc));
  }
  if (v.time >= windows_.exit_fraction * duration_ - 0.5 * dt_) {
    sum_a2_exit_ += acc * acc;
    ++n_exit_;
  }
  const bool wheel = !v.contact_position.empty();
  if (wheel || !v.load_position.empty()) {
    // Wheel 0, or force 0 (a massless force rides on the rail: its "wheel" is the rail under it).
    const double xw = wheel ? v.contact_position[0] : v.load_position[0];
    const bool on_rail = xw >= 0.0 && xw <= v.mesh->length;
    const double w_under = wheel ? v.contact_rail_deflection[0] : (on_rail ? v.rail_field(v.u, xw) : 0.0);
    if (std::abs(xw - xm_) <= windows_.contact_half_width) {
      sum_contact_w_ += w_under;
      ++n_contact_;
    }
    if (std::abs(xw - xm_) <= windows_.passage_half_width)
      max_a_passage_ = std::max(max_a_passage_, std::abs(acc));
    const double z = wheel ? v.z[v.contact_dof[0]] : w_under;
    if (v.time >= 0.05 - 0.5 * dt_ && v.time <= t_entry - 0.01 + 0.5 * dt_) {
      if (wheel_t0_ < 0.0) wheel_t0_ = v.time;
      wheel_z_.push_back(z);
    }
    const double force = wheel ? v.contact_force[0] : v.load_force[0];
    if (v.step > 0 && on_rail) {
      max_fc_ = std::max(max_fc_, force);
      min_fc_ = std::min(min_fc_, force);
    }
    max_z_ = std::max(max_z_, z);
  }
}

nlohmann::json SummaryRecorder::metrics() const {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto finite_or_null = [](double x) {
    return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
  };
  nlohmann::json j;
  j["max_midspan_deflection_m"] = finite_or_null(max_w_);
  j["mean_contact_deflection_m"] =
      n_contact_ ? finite_or_null(sum_contact_w_ / static_cast<double>(n_contact_)) : nullptr;
  j["max_midspan_acceleration_passage_m_per_s2"] = finite_or_null(max_a_passage_);
  j["entry_arrival_time_s"] = arrival_ >= 0.0 ? nlohmann::json(arrival_) : nlohmann::json(nullptr);
  const double fmax = 0.25 / dt_;
  j["entry_frequency_Hz"] = finite_or_null(
      entry_a_.size() > 16 ? analysis::dominant_frequency(entry_a_, dt_, 2.0, std::min(fmax, 2000.0), false)
                           : nan);
  j["wheelset_frequency_Hz"] = finite_or_null(
      wheel_z_.size() > 16 ? analysis::dominant_frequency(wheel_z_, dt_, 2.0, std::min(fmax, 2000.0), true)
                           : nan);
  j["max_midspan_acceleration_entry_m_per_s2"] = finite_or_null(max_a_entry_);
  j["rms_midspan_acceleration_exit_m_per_s2"] =
      n_exit_ ? finite_or_null(std::sqrt(sum_a2_exit_ / static_cast<double>(n_exit_))) : nullptr;
  // (null when there is no wheel and no force: a free vibration)
  j["max_contact_force_N"] = finite_or_null(min_fc_ < 1e299 ? max_fc_ : nan);
  j["min_contact_force_N"] = finite_or_null(min_fc_ < 1e299 ? min_fc_ : nan);
  j["max_wheelset_displacement_m"] = finite_or_null(max_z_ > -1e299 ? max_z_ : nan);
  return j;
}

}  // namespace trackdyn::recorder
