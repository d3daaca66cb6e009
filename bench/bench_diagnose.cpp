// Success rate of `trackdyn diagnose` on synthetic campaigns with hidden effects.
//
//   build/bench/bench_diagnose [--draws N] [--noise 0.01,0.02,0.03] [--replicates R] [--jobs J]
//                              [--master SEED] [--designs factorial,...] [--out FILE.csv]
//                              [--stated-noise] [--oracle] [--effects none,payne_softening,...]
//
// For every case — a design of the tests (diagnose/campaign.hpp design_protocol) and a hidden-effect
// set — and noise level, N truths are drawn (seeds from a generator seeded with --master),
// measured on the virtual bench and diagnosed against the Zener baseline. The cases: on the
// factorial grid (4 preloads x 6 frequencies x 3 amplitudes) none, each single effect (Payne
// softening and preload stiffening included) and each pair; on each one-factor design (amplitude
// sweep, master curve, preload series) none and its variable's effects (both amplitude and both
// preload effects); on the isotherm grid none and temperature; with measured (jittered)
// conditions none and each single effect. A trial succeeds when the named causes are exactly the
// hidden ones (`none` for none).
// Prints one line per (effects, noise) with the success rate, its 95 % Wilson interval, the median
// gain and the median time per trial; --out writes every trial as it completes. --stated-noise gives the
// diagnosis the true noise level as the instrument's stated precision (instead of estimating it from the
// data): the power the design would have if the noise were known. --oracle measures noise-free
// campaigns and tells the diagnosis the noise level: the baseline's chi^2 (CSV column
// baseline_chi2) is then the non-centrality the hidden effect gives the design at that noise.
// --effects keeps only the cases whose hidden-effect label (as printed: "none", "payne_softening",
// "frequency_dependence+amplitude_dependence", ...) is listed; the seeds are drawn as without it.
#include "diagnose/hidden_effect.hpp"
#include "input/csv_reader.hpp"
#include "io/text.hpp"
#include "parallel/parallel_for.hpp"
#include "plugin/registry.hpp"
#include "random/rng.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

using namespace trackdyn;
using diagnose::Effect;

namespace {

std::vector<double> parse_list(const std::string& s) {
  std::vector<double> v;
  for (const auto& item : io::split_csv(s)) {
    const auto x = input::parse_number(item);
    if (!x) throw std::runtime_error("not a number in the list '" + s + "': '" + item + "'");
    v.push_back(*x);
  }
  return v;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

std::vector<std::string> parse_words(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) v.push_back(item);
  return v;
}

std::string label(const std::vector<Effect>& e) {
  if (e.empty()) return "none";
  std::string s;
  for (Effect x : e) s += (s.empty() ? "" : "+") + diagnose::to_string(x);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  int draws = 20, replicates = 1, jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  unsigned long long master = 2026;
  std::vector<double> noises{0.01, 0.02, 0.03};
  std::string out;
  bool stated_noise = false, oracle = false;
  std::vector<std::string> only;
  std::vector<std::string> designs = diagnose::design_names();
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "bench_diagnose: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--draws")
      draws = std::stoi(next());
    else if (a == "--noise")
      noises = parse_list(next());
    else if (a == "--replicates")
      replicates = std::stoi(next());
    else if (a == "--jobs")
      jobs = std::stoi(next());
    else if (a == "--master")
      master = std::stoull(next());
    else if (a == "--out")
      out = next();
    else if (a == "--designs")
      designs = parse_words(next());
    else if (a == "--stated-noise")
      stated_noise = true;
    else if (a == "--oracle")
      oracle = stated_noise = true;
    else if (a == "--effects")
      only = parse_words(next());
    else {
      std::fprintf(stderr, "bench_diagnose: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  const plugin::Registry registry(plugin::Registry::default_folders());
  struct Case {
    std::string design;
    std::vector<Effect> effects;
  };
  std::vector<Case> cases;
  const auto wanted = [&](const std::string& d) {
    return std::find(designs.begin(), designs.end(), d) != designs.end();
  };
  if (wanted("factorial"))
    for (const auto& e : std::vector<std::vector<Effect>>{{},
                                                          {Effect::frequency},
                                                          {Effect::amplitude},
                                                          {Effect::preload},
                                                          {Effect::payne},
                                                          {Effect::stiffening},
                                                          {Effect::frequency, Effect::amplitude},
                                                          {Effect::amplitude, Effect::preload},
                                                          {Effect::frequency, Effect::preload}})
      cases.push_back({"factorial", e});
  if (wanted("amplitude_sweep"))
    cases.insert(cases.end(), {{"amplitude_sweep", {}},
                               {"amplitude_sweep", {Effect::amplitude}},
                               {"amplitude_sweep", {Effect::payne}}});
  if (wanted("master_curve"))
    cases.insert(cases.end(), {{"master_curve", {}}, {"master_curve", {Effect::frequency}}});
  if (wanted("preload_series"))
    cases.insert(cases.end(), {{"preload_series", {}},
                               {"preload_series", {Effect::preload}},
                               {"preload_series", {Effect::stiffening}}});
  if (wanted("isotherms"))
    cases.insert(cases.end(), {{"isotherms", {}}, {"isotherms", {Effect::temperature}}});
  if (wanted("measured"))
    for (const auto& e :
         std::vector<std::vector<Effect>>{{}, {Effect::frequency}, {Effect::amplitude}, {Effect::preload}})
      cases.push_back({"measured", e});
  struct Job {
    std::size_t set;
    double noise;
    unsigned long long seed;
  };
  std::vector<Job> work;
  random::Rng g = random::Rng::unmixed(master);  // the trials' seeds
  for (std::size_t s = 0; s < cases.size(); ++s)
    for (double n : noises)
      for (int d = 0; d < draws; ++d) {
        const unsigned long long seed = g.bits() % 1000000;
        if (only.empty() || std::find(only.begin(), only.end(), label(cases[s].effects)) != only.end())
          work.push_back({s, n, seed});
      }
  std::vector<diagnose::TrialResult> results(work.size());
  std::vector<std::string> errors(work.size());
  // --out: every trial as it completes (flushed: a run stopped early keeps what it finished).
  std::ofstream csv;
  if (!out.empty()) {
    csv.open(out);
    csv << "design,hidden,noise,seed,correct,cause,named,gain,min_gain,seconds,baseline_chi2,baseline_p,"
           "error,"
           "truth"
        << std::endl;
  }
  const auto csv_row = [&](std::size_t k) {
    const auto& r = results[k];
    std::string named;
    for (const auto& c : r.causes) named += (named.empty() ? "" : "+") + c;
    std::string truth = r.truth, err = errors[k];
    std::replace(truth.begin(), truth.end(), ',', ';');
    std::replace(err.begin(), err.end(), ',', ';');
    csv << r.design << ',' << label(r.hidden) << ',' << r.noise << ',' << r.seed << ','
        << (r.correct && errors[k].empty()) << ',' << (r.cause.empty() ? "error" : r.cause) << ',' << named
        << ',' << r.gain << ',' << r.min_gain << ',' << r.seconds << ',' << r.baseline_chi2 << ','
        << r.baseline_p << ",\"" << err << "\",\"" << truth << "\"" << std::endl;
  };
  std::fprintf(stderr, "bench_diagnose: %zu trials (%zu cases x %zu noise levels x %d draws) on %d jobs\n",
               work.size(), cases.size(), noises.size(), draws, jobs);
  parallel::parallel_for(
      work.size(), static_cast<unsigned>(jobs),
      [&](std::size_t k) {
        try {
          const Case& c = cases[work[k].set];
          diagnose::DiagnoseOptions options;
          if (stated_noise) {
            options.noise.stated_k = work[k].noise;
            options.noise.force_stated = true;
          }
          results[k] = diagnose::run_trial(c.effects, oracle ? 0.0 : work[k].noise, replicates, work[k].seed,
                                           registry, options, c.design);
          results[k].noise = work[k].noise;
        } catch (const std::exception& e) {
          errors[k] = e.what();
          results[k].hidden = cases[work[k].set].effects;
          results[k].design = cases[work[k].set].design;
          results[k].noise = work[k].noise;
          results[k].seed = work[k].seed;
        }
      },
      [&](std::size_t k, std::size_t n) {
        if (csv.is_open()) csv_row(k);
        std::fprintf(stderr, "\rbench_diagnose: %zu/%zu trials", n, work.size());
      });
  std::fprintf(stderr, "\n");

  std::printf(
      "| design | hidden effects | noise | success | 95 %% interval | median gain | median s/trial |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (std::size_t s = 0; s < cases.size(); ++s)
    for (double n : noises) {
      if (!only.empty() && std::find(only.begin(), only.end(), label(cases[s].effects)) == only.end())
        continue;
      int ok = 0, count = 0;
      std::vector<double> gains, secs;
      for (std::size_t k = 0; k < work.size(); ++k) {
        if (work[k].set != s || work[k].noise != n) continue;
        ++count;
        ok += results[k].correct && errors[k].empty();
        if (results[k].correct && !cases[s].effects.empty()) gains.push_back(results[k].gain);
        secs.push_back(results[k].seconds);
      }
      // Wilson score interval.
      const double z = 1.96, p = static_cast<double>(ok) / count, c = count;
      const double centre = (p + z * z / (2 * c)) / (1 + z * z / c);
      const double half = z * std::sqrt(p * (1 - p) / c + z * z / (4 * c * c)) / (1 + z * z / c);
      std::printf("| %s | %s | %.0f %% | %d/%d (%.0f %%) | %.0f–%.0f %% | %s | %.2f |\n",
                  cases[s].design.c_str(), label(cases[s].effects).c_str(), 100 * n, ok, count, 100 * p,
                  100 * std::max(0.0, centre - half), 100 * std::min(1.0, centre + half),
                  gains.empty()
                      ? "–"
                      : (std::to_string(static_cast<int>(std::lround(100 * median(gains)))) + " %").c_str(),
                  median(secs));
    }
  return 0;
}
