// The benchmark suite of the speed issue (bench/RESULTS.md): runs each benchmark as its own
// process (so its peak memory is its own), repeats it, and prints medians, the cost exponents
// in elements and in steps, each library law's cost against the seed Zener law, and the targets.
//   bench_suite [--repeats R] [--quick] [--markdown FILE]
// Cases (one core each; time loop = bench_passage's in-process timing of Simulation::run):
//   seed passage, non-linear and linear (h = 0.1 m, 144 000 steps);
//   the seed passage on every library law (bench/scenarios/seed_laws.toml);
//   the non-linear seed passage on the general path against the fast path, same model
//   (bench/scenarios/engine_paths.toml, 25 000 steps), and the Zhai three-layer discrete track's
//   cost per DOF-step (sleepers and ballast blocks count as DOFs) against the seed's;
//   mesh scaling h = 0.4 ... 0.025 m (20 000 steps) and step scaling 18 000 ... 144 000 steps;
//   the full CLI run of the non-linear passage with full-rate recording (wall time, peak RSS);
//   a virtual lab campaign and the fit of its table (trackdyn lab / trackdyn fit, wall time).
// --quick: 1 repeat, fewer steps (a smoke run of the suite itself, not for RESULTS.md).
#include <spawn.h>
#include <sys/resource.h>
#include <sys/utsname.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#ifndef TRACKDYN_SOURCE_DIR
#define TRACKDYN_SOURCE_DIR "."
#endif
#ifndef TRACKDYN_CLI
#define TRACKDYN_CLI "trackdyn"
#endif

extern char** environ;

namespace {

namespace fs = std::filesystem;

struct ProcessResult {
  std::string output;
  double wall_s = 0.0;
  double peak_rss_mb = 0.0;
};

/// Runs argv as a child process, capturing stdout; throws on a non-zero exit.
ProcessResult run_process(const std::vector<std::string>& argv) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const auto start = std::chrono::steady_clock::now();
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  if (rc != 0) {
    close(fds[0]);
    throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc));
  }
  ProcessResult result;
  char buffer[4096];
  for (ssize_t got; (got = read(fds[0], buffer, sizeof buffer)) > 0;)
    result.output.append(buffer, static_cast<std::size_t>(got));
  close(fds[0]);
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.peak_rss_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string cmd;
    for (const auto& a : argv) cmd += a + " ";
    throw std::runtime_error("benchmark command failed: " + cmd);
  }
  return result;
}

/// The key=value fields of bench_passage's "RESULT" line.
std::map<std::string, double> result_fields(const std::string& output) {
  std::map<std::string, double> fields;
  const auto at = output.rfind("RESULT ");
  if (at == std::string::npos) throw std::runtime_error("no RESULT line in:\n" + output);
  std::istringstream line(output.substr(at + 7, output.find('\n', at) - at - 7));
  for (std::string item; line >> item;)
    if (const auto eq = item.find('='); eq != std::string::npos)
      fields[item.substr(0, eq)] = std::strtod(item.c_str() + eq + 1, nullptr);
  return fields;
}

double median(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  return x[x.size() / 2];
}

/// Least-squares slope of log(y) against log(x).
double log_slope(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

std::string first_line_of(const char* file, const char* key) {
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key, 0) == 0) {
      const auto colon = line.find(':');
      return colon == std::string::npos ? line : line.substr(line.find_first_not_of(" \t", colon + 1));
    }
  return "unknown";
}

struct Row {
  std::string name, command, value, target, verdict;
};

class Suite {
 public:
  Suite(fs::path bench_dir, int repeats, bool quick)
      : bench_(std::move(bench_dir)), repeats_(repeats), quick_(quick) {}

  /// bench_passage's time loop: median over repeats (in one process), fields of its RESULT line.
  std::map<std::string, double> passage(const std::string& scenario, const std::string& variant,
                                        const std::vector<std::string>& extra) {
    std::vector<std::string> argv = {(bench_ / "bench_passage").string(), scenario, variant,
                                     std::to_string(repeats_), "--machine"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    if (quick_ && std::find(extra.begin(), extra.end(), "--steps") == extra.end()) {
      argv.push_back("--steps");
      argv.push_back("10000");
    }
    std::fprintf(stderr, "  bench_passage %s %s", fs::path(scenario).filename().c_str(), variant.c_str());
    for (const auto& e : extra) std::fprintf(stderr, " %s", e.c_str());
    const auto result = run_process(argv);
    auto fields = result_fields(result.output);
    fields["process_peak_rss_mb"] = result.peak_rss_mb;
    std::fprintf(stderr, ": %.3f s (median of %d)\n", fields["median_s"], repeats_);
    return fields;
  }

  /// A whole command's wall time (median over repeats) and its largest peak RSS.
  std::pair<double, double> command(const std::vector<std::string>& argv, const fs::path& out) {
    std::vector<double> walls;
    double rss = 0.0;
    for (int k = 0; k < repeats_; ++k) {
      fs::remove_all(out);
      const auto r = run_process(argv);
      walls.push_back(r.wall_s);
      rss = std::max(rss, r.peak_rss_mb);
    }
    std::fprintf(stderr, "  %s %s: %.3f s, %.1f MB\n", fs::path(argv[0]).filename().c_str(), argv[1].c_str(),
                 median(walls), rss);
    return {median(walls), rss};
  }

 private:
  fs::path bench_;
  int repeats_;
  bool quick_;
};

std::string fixed(double x, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, x);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 3;
  bool quick = false;
  std::string markdown;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeats" && i + 1 < argc) {
      repeats = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--quick") {
      quick = true;
    } else if (a == "--markdown" && i + 1 < argc) {
      markdown = argv[++i];
    } else {
      std::fprintf(stderr, "usage: bench_suite [--repeats R] [--quick] [--markdown FILE]\n");
      return 2;
    }
  }
  if (quick) repeats = 1;
  const fs::path src = TRACKDYN_SOURCE_DIR;
  const fs::path bench_dir = fs::canonical("/proc/self/exe").parent_path();
  const std::string seed = (src / "scenarios/seed/study.toml").string();
  const std::string laws = (src / "bench/scenarios/seed_laws.toml").string();
  const fs::path scratch = fs::temp_directory_path() / ("trackdyn_bench_suite_" + std::to_string(getpid()));
  fs::create_directories(scratch);
  Suite suite(bench_dir, repeats, quick);
  std::vector<Row> rows;
  const std::string bp = "build/bench/bench_passage";
  try {
    std::fprintf(stderr, "bench_suite: %d repeat(s) per case%s\n", repeats, quick ? " (quick)" : "");
    const auto nl = suite.passage(seed, "nonlinear", {});
    const auto lin = suite.passage(seed, "linear", {});
    const std::string steps_note = quick ? " (quick: 10 000 steps)" : "";
    rows.push_back({"non-linear seed passage, time loop", bp + " scenarios/seed/study.toml nonlinear",
                    fixed(nl.at("median_s"), 3) + " s" + steps_note, "<= 1.5 s (stretch 1.0 s)",
                    nl.at("median_s") <= 1.5 ? "met" : "not met"});
    rows.push_back({"linear seed passage, time loop", bp + " scenarios/seed/study.toml linear",
                    fixed(lin.at("median_s"), 3) + " s" + steps_note, "<= 1.0 s",
                    lin.at("median_s") <= 1.0 ? "met" : "not met"});

    // Every library law against zener_preload in the same model.
    const std::vector<std::string> law_names = {"zener_preload",  "kelvin_voigt",   "fractional_zener",
                                                "cubic",          "friction_zener", "prony",
                                                "zener_extended", "bouc_wen"};
    std::map<std::string, double> law_time;
    for (const auto& name : law_names) law_time[name] = suite.passage(laws, name, {}).at("median_s");
    for (const auto& name : law_names) {
      if (name == "zener_preload") continue;
      const double ratio = law_time[name] / law_time["zener_preload"];
      rows.push_back({"law " + name + " / zener_preload", bp + " bench/scenarios/seed_laws.toml " + name,
                      fixed(ratio, 2) + "x (" + fixed(law_time[name], 3) + " s vs " +
                          fixed(law_time["zener_preload"], 3) + " s)",
                      "<= 1.5x", ratio <= 1.5 ? "met" : "not met"});
    }

    // Both rail paths on the same model, and a discretely supported track (the general path).
    const std::string paths = (src / "bench/scenarios/engine_paths.toml").string();
    const std::string path_steps = quick ? "4000" : "25000";
    const auto fast = suite.passage(paths, "fast", {"--steps", path_steps});
    const auto general = suite.passage(paths, "general", {"--steps", path_steps});
    const double path_ratio = general.at("median_s") / fast.at("median_s");
    rows.push_back({"general path / fast path, seed non-linear passage, " + path_steps + " steps",
                    bp + " bench/scenarios/engine_paths.toml general|fast R --steps " + path_steps,
                    fixed(path_ratio, 2) + "x (" + fixed(general.at("median_s"), 3) + " s vs " +
                        fixed(fast.at("median_s"), 3) + " s; solves/step " +
                        fixed(general.at("solves_per_step"), 2) + " vs " +
                        fixed(fast.at("solves_per_step"), 2) + ")",
                    "<= 1.3x", path_ratio <= 1.3 ? "met" : "not met"});
    const std::string zhai = (src / "scenarios/discrete_track/zhai_track.toml").string();
    const auto discrete = suite.passage(zhai, "intact", {"--steps", path_steps});
    const auto per_dof_step = [](const std::map<std::string, double>& r) {
      return r.at("median_s") / (r.at("dofs") * r.at("steps"));
    };
    const double dof_ratio = per_dof_step(discrete) / per_dof_step(fast);
    rows.push_back({"Zhai three-layer discrete track / seed, cost per DOF-step",
                    bp + " scenarios/discrete_track/zhai_track.toml intact R --steps " + path_steps,
                    fixed(dof_ratio, 2) + "x (" + fixed(per_dof_step(discrete) * 1e9, 1) + " ns vs " +
                        fixed(per_dof_step(fast) * 1e9, 1) + " ns per DOF-step; " +
                        fixed(discrete.at("dofs"), 0) + " DOFs)",
                    "<= 1.3x", dof_ratio <= 1.3 ? "met" : "not met"});

    // Mesh scaling (cost per step against DOFs) and step scaling.
    const std::string scaling_steps = quick ? "4000" : "20000";
    std::vector<double> dofs, mesh_time;
    for (const char* h : {"0.4", "0.2", "0.1", "0.05", "0.025"}) {
      const auto r = suite.passage(seed, "nonlinear", {"--element-size", h, "--steps", scaling_steps});
      dofs.push_back(r.at("dofs"));
      mesh_time.push_back(r.at("median_s"));
    }
    const double element_exponent = log_slope(dofs, mesh_time);
    std::string mesh_value;
    for (std::size_t i = 0; i < dofs.size(); ++i)
      mesh_value += (i ? ", " : "") + fixed(dofs[i], 0) + ": " + fixed(mesh_time[i], 3) + " s";
    rows.push_back({"cost exponent in elements (h = 0.4 ... 0.025 m, " + scaling_steps + " steps)",
                    bp + " ... nonlinear R --element-size H --steps " + scaling_steps,
                    fixed(element_exponent, 3) + " (DOFs: " + mesh_value + ")", "<= 1.1",
                    element_exponent <= 1.1 ? "met" : "not met"});
    std::vector<double> nsteps, step_time;
    for (const char* n : quick ? std::vector<const char*>{"2000", "4000", "8000"}
                               : std::vector<const char*>{"18000", "36000", "72000", "144000"}) {
      const auto r = suite.passage(seed, "nonlinear", {"--steps", n});
      nsteps.push_back(r.at("steps"));
      step_time.push_back(r.at("median_s"));
    }
    const double step_exponent = log_slope(nsteps, step_time);
    rows.push_back({"cost exponent in steps (18 000 ... 144 000 steps)", bp + " ... nonlinear R --steps N",
                    fixed(step_exponent, 3), "1 (linear)",
                    std::abs(step_exponent - 1.0) <= 0.1 ? "met" : "not met"});

    // The full CLI run: recorders stream every step of the seed probes to disk.
    const fs::path run_out = scratch / "run";
    const auto [run_wall, run_rss] =
        suite.command({TRACKDYN_CLI, "run", (src / "scenarios/seed/nonlinear.toml").string(), "--out",
                       run_out.string(), "--quiet"},
                      run_out);
    rows.push_back({"CLI run, non-linear passage, full-rate recording",
                    "trackdyn run scenarios/seed/nonlinear.toml",
                    fixed(run_wall, 2) + " s wall, peak " + fixed(run_rss, 1) + " MB", "peak <= 64 MB",
                    run_rss <= 64.0 ? "met" : "not met"});
    const fs::path lab_out = scratch / "lab", fit_out = scratch / "fit";
    const auto [lab_wall, lab_rss] =
        suite.command({TRACKDYN_CLI, "lab", (src / "scenarios/seed/ers_lab.toml").string(), "--out",
                       lab_out.string(), "--quiet"},
                      lab_out);
    rows.push_back({"virtual lab campaign (seed test matrix)", "trackdyn lab scenarios/seed/ers_lab.toml",
                    fixed(lab_wall, 2) + " s wall, peak " + fixed(lab_rss, 1) + " MB", "-", "-"});
    const auto [fit_wall, fit_rss] =
        suite.command({TRACKDYN_CLI, "fit", (lab_out / "table.csv").string(), "--config",
                       (src / "scenarios/seed/ers_fit.toml").string(), "--out", fit_out.string(), "--quiet"},
                      fit_out);
    rows.push_back({"fit of the lab table (eq. 2, multi-start)",
                    "trackdyn fit table.csv --config scenarios/seed/ers_fit.toml",
                    fixed(fit_wall, 2) + " s wall, peak " + fixed(fit_rss, 1) + " MB", "-", "-"});
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_suite: %s\n", e.what());
    fs::remove_all(scratch);
    return 1;
  }
  fs::remove_all(scratch);

  utsname u{};
  uname(&u);
  char date[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%d", std::gmtime(&now));
  const std::string machine = first_line_of("/proc/cpuinfo", "model name") + ", " +
                              std::to_string(sysconf(_SC_NPROCESSORS_ONLN)) + " cores, " + u.sysname + " " +
                              u.release + ", compiler " + __VERSION__ + ", " + date;
  std::ostringstream md;
  md << "Machine: " << machine << "; medians of " << repeats << " run(s) per case.\n\n"
     << "| benchmark | command | measured | target | |\n|---|---|---|---|---|\n";
  for (auto& r : rows) {
    if (quick && r.verdict != "-") r.verdict = "(quick run: no verdict)";
    md << "| " << r.name << " | `" << r.command << "` | " << r.value << " | " << r.target << " | "
       << r.verdict << " |\n";
  }
  std::printf("%s", md.str().c_str());
  if (!markdown.empty()) {
    std::ofstream out(markdown);
    out << md.str();
    if (!out) {
      std::fprintf(stderr, "bench_suite: cannot write %s\n", markdown.c_str());
      return 1;
    }
  }
  return 0;
}
