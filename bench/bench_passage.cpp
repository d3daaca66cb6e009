// Benchmark: a passage's time loop (engine only, summary recorder in memory), repeated; prints
// min / median / max wall time of the time loop and the process's peak resident memory. Not a test.
//   bench_passage [SCENARIO] [VARIANT] [REPEATS] [--element-size H] [--steps N] [--machine]
// defaults: scenarios/seed/study.toml nonlinear 5. VARIANT "-" takes a scenario without variants.
//   --element-size H  rebuild the mesh with elements of H m (scaling runs)
//   --steps N         run N steps instead of the scenario's (scaling runs)
//   --machine         also print one "RESULT key=value ..." line (read by bench_suite)
#include "engine/simulation.hpp"
#include "model/build.hpp"
#include "plugin/registry.hpp"
#include "recorder/standard.hpp"
#include "scenario/scenario.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#ifndef TRACKDYN_SOURCE_DIR
#define TRACKDYN_SOURCE_DIR "."
#endif

using namespace trackdyn;

int main(int argc, char** argv) {
  std::vector<std::string> positional;
  double element_size = 0.0;
  long long steps = 0;
  bool machine = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--element-size" || a == "--steps") && i + 1 < argc) {
      char* end = nullptr;
      const double value = std::strtod(argv[++i], &end);
      if (*end != '\0' || !(value > 0.0)) {
        std::fprintf(stderr, "bench_passage: %s needs a positive number, got '%s'\n", a.c_str(), argv[i]);
        return 2;
      }
      (a == "--steps" ? void(steps = static_cast<long long>(value)) : void(element_size = value));
    } else if (a == "--machine") {
      machine = true;
    } else if (a.starts_with("--")) {
      std::fprintf(stderr, "bench_passage: unknown option '%s'\n", a.c_str());
      return 2;
    } else {
      positional.push_back(a);
    }
  }
  const std::string file =
      positional.size() > 0 ? positional[0] : TRACKDYN_SOURCE_DIR "/scenarios/seed/study.toml";
  const std::string variant = positional.size() > 1 ? positional[1] : "nonlinear";
  const int repeats = positional.size() > 2 ? std::max(1, std::atoi(positional[2].c_str())) : 5;
  try {
    const plugin::Registry registry(plugin::Registry::default_folders());
    const auto study = scenario::load_study(file, registry);
    const scenario::Scenario* found = nullptr;
    for (const auto& r : study.runs)
      if (r.name == variant || (!study.has_variants && variant == "-")) found = &r;
    if (found == nullptr && !study.has_variants) found = &study.runs.front();
    if (found == nullptr) {
      std::fprintf(stderr, "no variant '%s' in %s\n", variant.c_str(), file.c_str());
      return 2;
    }
    scenario::Scenario s = *found;
    if (element_size > 0.0) s.element_size = element_size;
    if (steps > 0) {
      s.steps = static_cast<std::size_t>(steps);
      s.duration = static_cast<double>(s.steps) * s.dt;
    }
    std::vector<double> seconds;
    engine::RunStatistics stats;
    std::size_t dofs = 0;
    for (int k = 0; k < repeats; ++k) {
      engine::Simulation sim(model::build_setup(s));
      dofs = sim.dofs();  // the track's: rail, and sleepers and ballast blocks where there are
      recorder::SummaryRecorder summary(s.length, s.duration, s.dt);
      recorder::Recorder* recs[] = {&summary};
      stats = sim.run(recs);
      seconds.push_back(stats.seconds);
      std::printf("run %d: %.3f s\n", k + 1, stats.seconds);
      std::fflush(stdout);
    }
    std::sort(seconds.begin(), seconds.end());
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    const double per_step = 1.0 / static_cast<double>(stats.steps);
    const double median = seconds[seconds.size() / 2];
    std::printf(
        "%s [%s]: %zu DOFs, %zu steps, %.2f iterations/step, %.2f law evaluations/step, %.2f solves/step\n",
        file.c_str(), variant.c_str(), dofs, stats.steps, static_cast<double>(stats.iterations) * per_step,
        static_cast<double>(stats.law_evaluations) * per_step,
        static_cast<double>(stats.linear_solves) * per_step);
    std::printf(
        "time loop: min %.3f s, median %.3f s, max %.3f s over %d runs (%.2f us/step); peak RSS %.1f MB\n",
        seconds.front(), median, seconds.back(), repeats, median * per_step * 1e6,
        static_cast<double>(ru.ru_maxrss) / 1024.0);
    if (machine)
      std::printf(
          "RESULT dofs=%zu steps=%zu min_s=%.6f median_s=%.6f max_s=%.6f iterations_per_step=%.4f "
          "law_evaluations_per_step=%.4f solves_per_step=%.4f peak_rss_mb=%.2f\n",
          dofs, stats.steps, seconds.front(), median, seconds.back(),
          static_cast<double>(stats.iterations) * per_step,
          static_cast<double>(stats.law_evaluations) * per_step,
          static_cast<double>(stats.linear_solves) * per_step, static_cast<double>(ru.ru_maxrss) / 1024.0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
