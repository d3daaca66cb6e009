// The benchmark rows' shared machinery: run a scenario of scenarios/benchmarks/ (or any example)
// as a plain scenario — loaded, built and run exactly as `trackdyn run` does — with optional key
// overrides for the convergence runs, keep what a row compares, and write the row's measured
// result (JSON) and traces (CSV) for tests/benchmarks/report.py, which turns them into
// docs/benchmarks.md and its figures.
//
// Every row runs in one of two modes (two test cases): Mode::check, the stated run against its
// reference and tolerances ("validation_ci: benchmark: ...", in CI), writing ROW.json and ROW.csv;
// Mode::convergence, the same plus the runs with twice the element length and twice the time step
// ("validation: benchmark: ..., convergence", on demand), writing ROW.convergence.json.
//
// Measures (every row states which it uses):
//   peak error  = |max|x| - max|ref|| / max|ref|  over the compared window;
//   NRMS        = sqrt(mean((x - ref)^2)) / sqrt(mean(ref^2))  over the same samples.
// Results go to $TRACKDYN_BENCHMARK_RESULTS (ctest sets it to build/tests/benchmarks/results).
#pragma once

#include "engine/simulation.hpp"
#include "input/reader.hpp"
#include "io/json_file.hpp"
#include "model/build.hpp"
#include "plugin/registry.hpp"
#include "recorder/recorder.hpp"
#include "scenario/scenario.hpp"
#include "support/compare.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace trackdyn::benchmarks {

namespace fs = std::filesystem;

inline const plugin::Registry& registry() {
  static const plugin::Registry r({TRACKDYN_BUILTIN_PLUGIN_DIR});
  return r;
}

inline fs::path source(const std::string& relative) { return fs::path(TRACKDYN_SOURCE_DIR) / relative; }

/// What a row keeps of every step.
struct Trace {
  std::vector<double> t;
  std::vector<std::vector<double>> probe;               ///< [probe][step] rail deflection, m
  std::vector<std::vector<double>> force_w;             ///< [force][step] rail deflection under force k, m
  std::vector<std::vector<double>> force_x;             ///< [force][step] its position, m
  std::vector<std::vector<double>> force_value;         ///< [force][step] its magnitude, N
  std::vector<std::vector<double>> contact_force;       ///< [wheel][step], N
  std::vector<std::vector<double>> contact_w;           ///< [wheel][step] rail deflection under the wheel, m
  std::vector<std::vector<double>> z;                   ///< [dof][step] vehicle DOFs
  std::vector<std::vector<double>> zdd;                 ///< [dof][step]
  std::vector<double> rail_a0;                          ///< |a| max over the rail at each step, m/s^2
  std::vector<double> final_u;                          ///< every rail DOF at the last step
  std::vector<double> pad_force_first, pad_force_last;  ///< discrete track: per sleeper, N
  double seconds = 0.0;                                 ///< time loop, s
  std::size_t elements = 0;
  double element_length = 0.0, dt = 0.0;
};

class TraceRecorder final : public recorder::Recorder {
 public:
  TraceRecorder(Trace& out, std::vector<double> probes) : out_(out), probes_(std::move(probes)) {
    out_.probe.resize(probes_.size());
  }
  void record(const recorder::StepView& v) override {
    out_.t.push_back(v.time);
    for (std::size_t i = 0; i < probes_.size(); ++i) out_.probe[i].push_back(v.rail_field(v.u, probes_[i]));
    out_.force_w.resize(v.load_position.size());
    out_.force_x.resize(v.load_position.size());
    out_.force_value.resize(v.load_position.size());
    for (std::size_t k = 0; k < v.load_position.size(); ++k) {
      const double x = v.load_position[k];
      out_.force_x[k].push_back(x);
      out_.force_value[k].push_back(v.load_force[k]);
      out_.force_w[k].push_back(x >= 0.0 && x <= v.mesh->length ? v.rail_field(v.u, x) : 0.0);
    }
    out_.contact_force.resize(v.contact_force.size());
    out_.contact_w.resize(v.contact_force.size());
    for (std::size_t j = 0; j < v.contact_force.size(); ++j) {
      out_.contact_force[j].push_back(v.contact_force[j]);
      out_.contact_w[j].push_back(v.contact_rail_deflection[j]);
    }
    out_.z.resize(v.z.size());
    out_.zdd.resize(v.z.size());
    for (std::size_t i = 0; i < v.z.size(); ++i) {
      out_.z[i].push_back(v.z[i]);
      out_.zdd[i].push_back(v.zdd[i]);
    }
    double amax = 0.0;
    for (std::size_t i = 0; i < v.a.size(); i += 2) amax = std::max(amax, std::abs(v.a[i]));
    out_.rail_a0.push_back(amax);
    final_.assign(v.u.begin(), v.u.end());
    if (v.step == 0) out_.pad_force_first.assign(v.pad_force.begin(), v.pad_force.end());
    pads_.assign(v.pad_force.begin(), v.pad_force.end());
  }
  void finish() override {
    out_.final_u = final_;
    out_.pad_force_last = pads_;
  }

 private:
  Trace& out_;
  std::vector<double> probes_;
  std::vector<double> final_, pads_;
};

/// Loads `file` (relative to the repository), its `variant` ("" for none), with `overrides` (TOML
/// text, e.g. "[track]\nelement_size = 0.5") as the topmost layer; runs it and keeps the scenario's
/// probes and `extra_probes` (m).
inline Trace run_scenario(const std::string& file, const std::string& variant,
                          const std::string& overrides = "", const std::vector<double>& extra_probes = {}) {
  const fs::path path = source(file);
  const toml::table doc = input::parse_toml_file(path, "scenario");
  const toml::table over = toml::parse(overrides);
  const scenario::Scenario s = scenario::load_case(doc, path, variant, over, registry());
  engine::SimulationSetup setup = model::build_setup(s);
  std::vector<double> probes;
  for (const auto& p : s.probes) probes.push_back(p.position);
  probes.insert(probes.end(), extra_probes.begin(), extra_probes.end());
  Trace trace;
  trace.elements = setup.track.mesh.elements;
  trace.element_length = setup.track.mesh.h;
  trace.dt = setup.dt;
  engine::Simulation sim(setup);
  TraceRecorder rec(trace, probes);
  recorder::Recorder* recs[] = {&rec};
  trace.seconds = sim.run(recs).seconds;
  return trace;
}

using testing::max_abs;
inline double peak_error(const std::vector<double>& x, const std::vector<double>& ref) {
  return std::abs(max_abs(x) - max_abs(ref)) / max_abs(ref);
}
/// The normalised RMS difference of x from ref (support/compare.hpp): a trace of another length
/// than its reference (a run that stopped early) is +infinity, so the row fails.
inline double nrms(const std::vector<double>& x, const std::vector<double>& ref) {
  return testing::nrms_diff(ref, x);
}
/// The samples i with keep(i).
inline std::vector<double> pick(const std::vector<double>& x, const std::function<bool(std::size_t)>& keep) {
  std::vector<double> out;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (keep(i)) out.push_back(x[i]);
  return out;
}

/// The stated run only (CI), or with its convergence runs (on demand).
enum class Mode { check, convergence };

/// One row of docs/benchmarks.md: what was compared, measured and allowed.
class Row {
 public:
  Row(std::string id, std::string title, Mode mode) : mode_(mode) {
    j_["id"] = std::move(id);
    j_["title"] = std::move(title);
    j_["metrics"] = nlohmann::json::array();
    j_["convergence"] = nlohmann::json::array();
  }
  Row& set(const std::string& key, const nlohmann::json& value) {
    j_[key] = value;
    return *this;
  }
  /// A compared quantity: measured, reference value (null when the measure is a difference),
  /// error and the tolerance it must meet (error <= tolerance); checks it.
  Row& metric(const std::string& name, double error, double tolerance, const std::string& measure,
              double measured = NAN, double reference = NAN, const std::string& unit = "") {
    nlohmann::json m;
    m["name"] = name;
    m["measure"] = measure;
    m["error"] = error;
    m["tolerance"] = tolerance;
    m["pass"] = error <= tolerance;
    if (std::isfinite(measured)) m["measured"] = measured;
    if (std::isfinite(reference)) m["reference"] = reference;
    m["unit"] = unit;
    j_["metrics"].push_back(m);
    INFO(j_["id"].get<std::string>() << ": " << name << " " << measure << " = " << error << " (tolerance "
                                     << tolerance << ")");
    CHECK(error <= tolerance);
    return *this;
  }
  /// A convergence run: its mesh and step, and the measures it gave.
  Row& convergence(const std::string& label, const Trace& tr, double peak, double nrms_error) {
    j_["convergence"].push_back({{"run", label},
                                 {"element_length_m", tr.element_length},
                                 {"time_step_s", tr.dt},
                                 {"peak_error", peak},
                                 {"nrms", nrms_error}});
    return *this;
  }
  /// A figure: columns (name, values) of equal length, plotted against the first.
  Row& figure(const std::string& x_label, const std::string& y_label,
              const std::vector<std::pair<std::string, std::vector<double>>>& columns,
              std::size_t every = 1) {
    nlohmann::json f;
    f["x_label"] = x_label;
    f["y_label"] = y_label;
    f["columns"] = nlohmann::json::array();
    for (const auto& c : columns) f["columns"].push_back(c.first);
    j_["figure"] = f;
    columns_ = columns;
    every_ = std::max<std::size_t>(1, every);
    return *this;
  }
  [[nodiscard]] Mode mode() const { return mode_; }
  /// Mode::check: writes ROW.json (and ROW.csv with the figure's columns) into the results folder;
  /// Mode::convergence: ROW.convergence.json (the id and the convergence runs).
  void write() const {
    const char* env = std::getenv("TRACKDYN_BENCHMARK_RESULTS");
    const fs::path dir = env && *env ? fs::path(env) : fs::path("benchmark_results");
    fs::create_directories(dir);
    const std::string id = j_["id"];
    if (mode_ == Mode::convergence) {
      io::write_json(dir / (id + ".convergence.json"), {{"id", id}, {"convergence", j_["convergence"]}});
      return;
    }
    nlohmann::json row = j_;
    row.erase("convergence");
    io::write_json(dir / (id + ".json"), row);
    if (columns_.empty()) return;
    std::ofstream csv(dir / (id + ".csv"));
    for (std::size_t c = 0; c < columns_.size(); ++c) csv << (c ? "," : "") << columns_[c].first;
    csv << "\n";
    const std::size_t n = columns_.front().second.size();
    char b[32];
    for (std::size_t i = 0; i < n; i += every_) {
      for (std::size_t c = 0; c < columns_.size(); ++c) {
        std::snprintf(b, sizeof b, "%.9g", i < columns_[c].second.size() ? columns_[c].second[i] : NAN);
        csv << (c ? "," : "") << b;
      }
      csv << "\n";
    }
  }

 private:
  Mode mode_;
  nlohmann::json j_;
  std::vector<std::pair<std::string, std::vector<double>>> columns_;
  std::size_t every_ = 1;
};

/// What a row compares: the engine's samples and the reference's at the same instants.
struct Comparison {
  std::vector<double> x, ref;
};

/// The row's main comparison (peak and NRMS against their tolerances) and, in Mode::convergence,
/// its convergence: the same scenario with twice the element length and with `step_factor` times
/// the time step (2; 0.5 where twice the step would break the scenario's accuracy limit, h/4 per
/// step for a moving load), overrides of [track] element_size and [integrator] time_step, each
/// compared in the same way.
inline void compare_and_converge(Row& row, const std::string& file, const std::string& variant,
                                 const Trace& fine, const std::function<Comparison(const Trace&)>& compare,
                                 double peak_tolerance, double nrms_tolerance, const std::string& what,
                                 double step_factor = 2.0) {
  const Comparison c = compare(fine);
  row.metric("peak of " + what, peak_error(c.x, c.ref), peak_tolerance, "peak error", max_abs(c.x),
             max_abs(c.ref))
      .metric(what, nrms(c.x, c.ref), nrms_tolerance, "NRMS");
  row.convergence("h, dt", fine, peak_error(c.x, c.ref), nrms(c.x, c.ref));
  if (row.mode() != Mode::convergence) return;
  char b[160];
  {
    std::snprintf(b, sizeof b, "[track]\nelement_size = %.17g\n", 2.0 * fine.element_length);
    const Trace coarse = run_scenario(file, variant, b);
    const Comparison cc = compare(coarse);
    row.convergence("2h, dt", coarse, peak_error(cc.x, cc.ref), nrms(cc.x, cc.ref));
  }
  std::snprintf(b, sizeof b, "[integrator]\ntime_step = %.17g\n", step_factor * fine.dt);
  const Trace other = run_scenario(file, variant, b);
  const Comparison cc = compare(other);
  row.convergence(step_factor == 2.0 ? "h, 2dt" : "h, dt/2", other, peak_error(cc.x, cc.ref),
                  nrms(cc.x, cc.ref));
}

}  // namespace trackdyn::benchmarks
