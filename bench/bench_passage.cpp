// Benchmark: the seed passage's time loop (engine only, summary recorder in memory), repeated;
// prints min / median / max wall time and peak resident memory. Not a test.
//   bench_passage [SCENARIO] [VARIANT] [REPEATS]
// defaults: scenarios/seed/study.toml nonlinear 5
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
  const std::string file = argc > 1 ? argv[1] : TRACKDYN_SOURCE_DIR "/scenarios/seed/study.toml";
  const std::string variant = argc > 2 ? argv[2] : "nonlinear";
  const int repeats = argc > 3 ? std::max(1, std::atoi(argv[3])) : 5;
  try {
    const plugin::Registry registry(plugin::Registry::default_folders());
    const auto study = scenario::load_study(file, registry);
    const scenario::Scenario* s = nullptr;
    for (const auto& r : study.runs)
      if (r.name == variant || (!study.has_variants && variant == "-")) s = &r;
    if (s == nullptr && !study.has_variants) s = &study.runs.front();
    if (s == nullptr) {
      std::fprintf(stderr, "no variant '%s' in %s\n", variant.c_str(), file.c_str());
      return 2;
    }
    std::vector<double> seconds;
    engine::RunStatistics stats;
    for (int k = 0; k < repeats; ++k) {
      engine::Simulation sim(model::build_setup(*s));
      recorder::SummaryRecorder summary(s->length, s->duration, s->dt);
      recorder::Recorder* recs[] = {&summary};
      stats = sim.run(recs);
      seconds.push_back(stats.seconds);
      std::printf("run %d: %.3f s\n", k + 1, stats.seconds);
    }
    std::sort(seconds.begin(), seconds.end());
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    const auto& mesh = model::build_setup(*s).track.mesh;
    std::printf(
        "%s [%s]: %zu DOFs, %zu steps, %.2f iterations/step, %.2f law evaluations/step, %.2f solves/step\n",
        file.c_str(), variant.c_str(), mesh.dofs(), stats.steps,
        static_cast<double>(stats.iterations) / static_cast<double>(stats.steps),
        static_cast<double>(stats.law_evaluations) / static_cast<double>(stats.steps),
        static_cast<double>(stats.linear_solves) / static_cast<double>(stats.steps));
    std::printf(
        "time loop: min %.3f s, median %.3f s, max %.3f s over %d runs (%.2f us/step); peak RSS %.1f MB\n",
        seconds.front(), seconds[seconds.size() / 2], seconds.back(), repeats,
        seconds[seconds.size() / 2] / static_cast<double>(stats.steps) * 1e6,
        static_cast<double>(ru.ru_maxrss) / 1024.0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
