#include "runner/run_study.hpp"

#include "analysis/signal.hpp"
#include "engine/general_simulation.hpp"
#include "engine/simulation.hpp"
#include "input/csv_reader.hpp"
#include "io/atomic_dir.hpp"
#include "io/fnv1a.hpp"
#include "io/interrupt.hpp"
#include "io/json_file.hpp"
#include "io/text.hpp"
#include "model/build.hpp"
#include "parallel/parallel_for.hpp"
#include "plugin/provenance.hpp"
#include "recorder/sleeper.hpp"
#include "recorder/standard.hpp"

#include <spdlog/spdlog.h>

#include <unistd.h>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <fstream>
#include <iomanip>
#include <mutex>
#include <set>
#include <sstream>

#ifndef TRACKDYN_VERSION
#define TRACKDYN_VERSION "0.0.0"
#endif

namespace trackdyn::runner {

namespace fs = std::filesystem;

namespace {

/// Another variant of the study failed: this one stops early (not an error of its own).
class StoppedByOtherVariant : public std::runtime_error {
 public:
  StoppedByOtherVariant() : std::runtime_error("stopped: another variant of the study failed") {}
};

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return b;
}

std::string host_name() {
  char b[256] = {0};
  if (::gethostname(b, sizeof b - 1) != 0) return "unknown";
  return b;
}

/// Spectrogram of the mid-span acceleration (0.1 s Hann windows, 50 % overlap), when a probe
/// named "midspan" exists: the seed study's Fig. 9 input.
void write_midspan_spectrogram(const fs::path& dir, const scenario::Scenario& s) {
  const fs::path probe = dir / "probe_midspan.csv";
  if (!fs::exists(probe)) return;
  input::CsvReader csv(probe, "cannot read the probe's file");
  input::CsvLine line;
  if (!csv.header(line)) return;
  const auto col = input::column_index(line.cells, "acceleration_m_per_s2");
  if (!col) return;
  std::vector<double> acc;
  acc.reserve(s.steps / (s.record_every * s.sample_decimation) + 2);
  while (csv.next(line))
    acc.push_back(*col < line.cells.size() ? input::parse_number(line.cells[*col]).value_or(0.0) : 0.0);
  const double dt = s.dt * static_cast<double>(s.record_every * s.sample_decimation);
  if (acc.size() < static_cast<std::size_t>(0.2 / dt)) return;
  const auto spec = analysis::spectrogram(acc, dt, 0.0, 0.1, 0.5);
  analysis::write_spectrogram_csv(spec, (dir / "spectrogram_midspan.csv").string(), 1000.0);
}

nlohmann::json run_one(const scenario::Scenario& s, const fs::path& dir, const RunOptions& options,
                       std::mutex& log_mutex, const std::atomic<bool>& study_failed) {
  const auto wall0 = std::chrono::steady_clock::now();
  engine::SimulationSetup setup = model::build_setup(s);
  engine::Simulation sim(setup);
  const auto& mesh = setup.track.mesh;

  std::vector<std::unique_ptr<recorder::Recorder>> owned;
  for (const auto& p : s.probes)
    owned.push_back(std::make_unique<recorder::ProbeRecorder>(dir, p.name, p.position, s.table_output()));
  // One wheelset_<i>.csv per wheel; vehicle.csv (every DOF by name) for the vehicles beyond the seed's.
  const std::size_t wheels = setup.vehicle->contact_points().size();
  for (std::size_t j = 0; j < wheels; ++j)
    owned.push_back(
        std::make_unique<recorder::WheelsetRecorder>(dir, j, s.table_output(), s.irregularity != nullptr));
  if (s.vehicle_type != vehicle::VehicleType::wheelset && setup.vehicle->dofs() > 0)
    owned.push_back(
        std::make_unique<recorder::VehicleRecorder>(dir, setup.vehicle->dof_names(), s.table_output()));
  for (std::size_t k = 0; k < setup.forces.size(); ++k)  // force_<k>.csv per massless point force
    owned.push_back(std::make_unique<recorder::ForceRecorder>(dir, k, s.table_output()));
  if (s.foundation_forces)
    owned.push_back(std::make_unique<recorder::FoundationRecorder>(
        dir, mesh, recorder::TableOutput(s.output_format, s.foundation_every, 1)));
  std::vector<recorder::SleeperRecorder*> sleepers;  // discrete track: per probe, and the extremes
  if (s.discrete) {
    for (const auto& p : s.probes)
      sleepers.push_back(static_cast<recorder::SleeperRecorder*>(
          owned
              .emplace_back(
                  std::make_unique<recorder::SleeperRecorder>(dir, p.name, p.position, s.table_output()))
              .get()));
    if (s.probes.empty())
      sleepers.push_back(static_cast<recorder::SleeperRecorder*>(
          owned.emplace_back(std::make_unique<recorder::SleeperRecorder>(dir, "", 0.0, s.table_output()))
              .get()));
  }
  auto summary_owned =
      std::make_unique<recorder::SummaryRecorder>(s.length, s.duration, s.dt, s.summary_windows);
  recorder::SummaryRecorder* summary = summary_owned.get();
  owned.push_back(std::move(summary_owned));
  std::vector<recorder::Recorder*> recorders;
  for (auto& r : owned) recorders.push_back(r.get());

  const std::string label = s.name.empty() ? s.file.filename().string() : s.name;
  int last_decile = -1;
  auto progress = [&](double fraction) {
    io::throw_if_interrupted();
    if (study_failed.load()) throw StoppedByOtherVariant();
    const int decile = static_cast<int>(fraction * 10.0 + 1e-9);
    if (!options.quiet && decile != last_decile) {
      last_decile = decile;
      std::lock_guard<std::mutex> lock(log_mutex);
      spdlog::info("{}: {:3.0f} % ({:.3f} of {:.3f} s simulated)", label, 100.0 * fraction,
                   fraction * s.duration, s.duration);
    }
  };
  const engine::RunStatistics stats = sim.run(recorders, progress);
  nlohmann::json metrics = summary->metrics();
  if (!sleepers.empty()) metrics.update(sleepers.front()->metrics());
  io::write_json(dir / "summary.json", metrics);
  write_midspan_spectrogram(dir, s);

  nlohmann::json run;
  run["trackdyn_version"] = TRACKDYN_VERSION;
  run["scenario_file"] = fs::absolute(s.file).string();
  run["variant"] = s.name;
  run["scenario"] = s.resolved;
  run["scenario_hash"] = s.hash();
  // The scenario file as it was read, copied into the results: rerunning the copy reproduces them.
  run["scenario_copy"] = s.name.empty() ? "scenario.toml" : "../scenario.toml";
  run["scenario_file_hash"] = io::fnv1a64_file_hex(s.file);
  run["plugins"] = nlohmann::json::array();
  if (s.law_instance) run["plugins"].push_back(plugin::provenance(s.law_instance->law()));
  if (s.discrete) {
    // Every law of the discrete layers and zones, once per plugin law.
    std::set<std::string> seen;
    auto add = [&](const scenario::SupportLayerChoice& c) {
      if (c.instance && seen.insert(c.name).second)
        run["plugins"].push_back(plugin::provenance(c.instance->law()));
    };
    add(s.discrete->pad);
    add(s.discrete->ballast);
    if (s.discrete->subgrade) add(*s.discrete->subgrade);
    for (const auto& z : s.discrete->zones)
      for (const auto* c : {z.pad ? &*z.pad : nullptr, z.ballast ? &*z.ballast : nullptr,
                            z.subgrade ? &*z.subgrade : nullptr})
        if (c) add(*c);
  }
  if (s.discrete) run["sleepers"] = s.discrete->sleepers(s.length);
  run["mesh"] = {{"elements", mesh.elements}, {"element_length_m", mesh.h}, {"dofs", mesh.dofs()}};
  run["steps"] = stats.steps;
  run["statistics"] = {
      {"nonlinear_iterations", stats.iterations}, {"max_iterations_in_a_step", stats.max_iterations},
      {"law_evaluations", stats.law_evaluations}, {"factorisations", stats.factorisations},
      {"linear_solves", stats.linear_solves},     {"steps_accepted_by_residual_bound", stats.bound_accepts}};
  run["timings_s"] = {
      {"time_loop", stats.seconds},
      {"total", std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count()}};
  run["command_line"] = options.command_line;
  run["host"] = host_name();
  run["finished_utc"] = utc_now();
  run["conventions"] = "deflections and displacements positive downward; forces in N; SI units throughout";
  if (options.provenance.is_object())
    for (const auto& [key, value] : options.provenance.items()) run[key] = value;
  io::write_json(dir / "run.json", run);
  if (!options.quiet) {
    std::lock_guard<std::mutex> lock(log_mutex);
    spdlog::info(
        "{}: done in {:.2f} s ({} steps, {:.2f} iterations/step)", label, stats.seconds, stats.steps,
        static_cast<double>(stats.iterations) / static_cast<double>(std::max<std::size_t>(1, stats.steps)));
  }
  return metrics;
}

/// A numerical failure names the foundation law (the engine's message does for a law's own
/// failure, not for a solve that does not converge or a diverging response) and the variant.
engine::NumericalFailure name_law_and_variant(const engine::NumericalFailure& e,
                                              const scenario::Scenario& s) {
  std::string what = e.what();
  if (s.law_instance && what.find("(plugin ") == std::string::npos) {
    const auto& info = s.law_instance->law().plugin();
    what += "; foundation law '" + s.law + "' (plugin " + info.id + " " + info.version + ")";
  }
  if (!s.name.empty()) what = "variant '" + s.name + "': " + what;
  return engine::NumericalFailure(what, e.time(), e.step());
}

}  // namespace

StudyResult run_study(const scenario::Study& study, const RunOptions& options) {
  io::AtomicDirectory out(options.out);
  std::error_code copy_error;
  fs::copy_file(study.file, out.path() / "scenario.toml", copy_error);
  if (copy_error)
    throw std::runtime_error("cannot copy " + study.file.string() +
                             " into the results: " + copy_error.message());
  StudyResult result;
  const std::size_t n = study.runs.size();
  result.names.resize(n);
  result.metrics.resize(n);
  std::vector<std::exception_ptr> errors(n);
  std::mutex log_mutex;
  std::atomic<bool> study_failed{false};  // one variant failed: stop the others (not a signal)
  // Every variant runs (a failed one stops the others through study_failed, not by an exception),
  // so each error is kept with its variant and the first real one is reported below.
  parallel::parallel_for(n, options.jobs, [&](std::size_t i) {
    const auto& s = study.runs[i];
    result.names[i] = s.name.empty() ? "run" : s.name;
    try {
      const fs::path dir = study.has_variants ? out.path() / s.name : out.path();
      fs::create_directories(dir);
      result.metrics[i] = run_one(s, dir, options, log_mutex, study_failed);
    } catch (const engine::UnstableTimeStep& e) {  // an input error found when the track is assembled
      errors[i] = std::make_exception_ptr(input::InputError(s.time_step_where + e.what()));
      study_failed.store(true);
    } catch (const engine::NumericalFailure& e) {
      errors[i] = std::make_exception_ptr(name_law_and_variant(e, s));
      study_failed.store(true);
    } catch (const plugin::PluginError& e) {  // a plugin fault during the run: where the law is named
      errors[i] = std::make_exception_ptr(plugin::PluginError(s.law_where + e.what()));
      study_failed.store(true);
    } catch (...) {
      errors[i] = std::current_exception();
      study_failed.store(true);  // stop the other variants early: the study failed
    }
  });
  // Report the first real error (a failure or a signal), not the stops it caused in the others.
  for (std::size_t i = 0; i < n; ++i) {
    if (!errors[i]) continue;
    try {
      std::rethrow_exception(errors[i]);
    } catch (const StoppedByOtherVariant&) {
    } catch (const std::exception& e) {
      if (options.keep_partial) {
        const fs::path p = out.keep_as_partial(e.what());
        spdlog::warn("partial results kept in {}", p.string());
      }
      throw;
    }
  }

  if (study.has_variants) {
    nlohmann::json sj;
    sj["scenario_file"] = fs::absolute(study.file).string();
    sj["variants"] = result.names;
    sj["trackdyn_version"] = TRACKDYN_VERSION;
    sj["finished_utc"] = utc_now();
    io::write_json(out.path() / "study.json", sj);
    // summary_table.csv: metric, then one column per variant.
    std::ofstream csv(out.path() / "summary_table.csv");
    csv << "metric";
    for (const auto& name : result.names) csv << "," << name;
    csv << "\n";
    for (const auto& [key, value] : result.metrics.front().items()) {
      csv << key;
      for (const auto& m : result.metrics) {
        csv << ",";
        if (m.contains(key) && m[key].is_number()) csv << std::setprecision(10) << m[key].get<double>();
      }
      csv << "\n";
    }
    csv.close();
    if (!csv) throw io::write_failed(out.path() / "summary_table.csv");
  }
  out.commit();
  return result;
}

std::string format_table(const StudyResult& result) {
  std::ostringstream s;
  std::vector<int> width;
  for (const auto& n : result.names) width.push_back(std::max(16, static_cast<int>(n.size()) + 2));
  s << std::left << std::setw(44) << "metric";
  for (std::size_t i = 0; i < result.names.size(); ++i)
    s << std::right << std::setw(width[i]) << result.names[i];
  if (result.names.size() == 2) s << std::setw(12) << "ratio";
  s << "\n";
  if (result.metrics.empty()) return s.str();
  for (const auto& [key, value] : result.metrics.front().items()) {
    s << std::left << std::setw(44) << key;
    std::vector<double> vals;
    for (std::size_t i = 0; i < result.metrics.size(); ++i) {
      const auto& m = result.metrics[i];
      if (m.contains(key) && m[key].is_number()) {
        vals.push_back(m[key].get<double>());
        s << std::right << std::setw(width[i]) << std::setprecision(6) << vals.back();
      } else {
        s << std::right << std::setw(width[i]) << "-";
      }
    }
    if (vals.size() == 2 && vals[0] != 0.0)
      s << std::right << std::setw(12) << std::setprecision(4) << vals[1] / vals[0];
    s << "\n";
  }
  return s.str();
}

}  // namespace trackdyn::runner
