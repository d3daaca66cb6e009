// trackdyn command line: run scenarios, list and describe plugins, analyse results.
#include "analysis/signal.hpp"
#include "commands/campaign_command.hpp"
#include "commands/diagnose_command.hpp"
#include "commands/fit_command.hpp"
#include "commands/plugin_commands.hpp"
#include "commands/sweep_command.hpp"
#include "engine/simulation.hpp"
#include "input/csv_reader.hpp"
#include "io/interrupt.hpp"
#include "io/text.hpp"
#include "irregularity/irregularity.hpp"
#include "lab/frf.hpp"
#include "lab/measured_histories.hpp"
#include "lab/protocol.hpp"
#include "plugin/registry.hpp"
#include "runner/run_study.hpp"
#include "scenario/scenario.hpp"

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#ifndef TRACKDYN_VERSION
#define TRACKDYN_VERSION "0.1.0"
#endif

namespace fs = std::filesystem;
using namespace trackdyn;

namespace {

std::string join_args(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) s += (i ? " " : "") + std::string(argv[i]);
  return s;
}

std::string fmt_num(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

int cmd_plugins_list(const plugin::Registry& reg) {
  std::cout << "Foundation laws (search path:";
  for (const auto& f : reg.folders()) std::cout << " " << f.string();
  std::cout << ")\n";
  for (const auto& law : reg.laws())
    std::cout << "  " << law.name() << "  [" << law.plugin().id << " " << law.plugin().version << ", "
              << law.plugin().file.filename().string() << "]\n      " << law.summary() << "\n";
  for (const auto& r : reg.rejected())
    std::cout << "  rejected " << r.file.string() << ": " << r.reason << "\n";
  return 0;
}

int cmd_plugins_describe(const plugin::Registry& reg, const std::string& name) {
  const plugin::Law& law = reg.find(name);
  std::cout << law.name() << " — " << law.summary() << "\n"
            << "plugin: " << law.plugin().id << " " << law.plugin().version << " (ABI "
            << law.plugin().abi_major << "." << law.plugin().abi_minor << ", " << law.plugin().file.string()
            << ")\n"
            << "complex stiffness K*(w; P): " << (law.has_complex_stiffness() ? "yes" : "no") << "\n"
            << "amplitude-dependent harmonic stiffness K(w; P, a): "
            << (law.has_harmonic_stiffness() ? "yes" : "no (K* at every amplitude)") << "\n\n"
            << "Equations:\n";
  std::stringstream eq(law.equations());
  std::string line;
  while (std::getline(eq, line)) std::cout << "  " << line << "\n";
  std::cout << "\nParameters ([foundation.parameters]):\n";
  for (const auto& p : law.schema()) {
    std::cout << "  " << p.name;
    if (p.kind == TD_PARAM_CHOICE) {
      const auto words = io::split(p.choices ? p.choices : "", '|');
      std::cout << "  one of:";
      for (const auto& w : words) std::cout << " \"" << w << "\"";
      std::cout << "  default \"" << words[static_cast<std::size_t>(p.default_value)] << "\"";
    } else {
      std::cout << "  [" << p.unit << "]  "
                << (p.required ? "required" : "default " + fmt_num(p.default_value)) << "  range ["
                << fmt_num(p.lower) << ", " << fmt_num(p.upper) << "]";
    }
    std::cout << "\n      " << p.doc << "\n";
  }
  const auto extensions = law.extensions();
  if (!extensions.empty()) {
    std::cout << "\nExtensions (what `trackdyn fit` and `trackdyn diagnose` may free):\n";
    for (const auto& e : extensions) {
      std::cout << "  " << e.id << "  [" << e.effect;
      if (!e.varies.empty()) std::cout << ", when the " << e.varies << " varies";
      std::cout << "]  frees:";
      for (const auto& p : e.parameters) std::cout << " " << p;
      if (!e.off.empty()) {
        std::cout << "  off at:";
        for (const auto& [n, v] : e.off) std::cout << " " << n << " = " << fmt_num(v);
      }
      std::cout << "\n      " << e.doc << "\n";
    }
  }
  for (const auto& nested : law.nested_laws()) std::cout << "\nContains: " << nested << "\n";
  return 0;
}

int cmd_spectrogram(const std::string& file, const std::string& column, double window, double overlap,
                    double fmax, const std::string& out) {
  input::CsvReader csv(file, "cannot read the signal: the file could not be opened");
  input::CsvLine line;
  if (!csv.header(line)) throw input::InputError(file + ": no header line");
  const auto col = input::column_index(line.cells, column);
  const auto time_col = input::column_index(line.cells, "time_s");
  if (!col)
    throw input::InputError(csv.at(line.number) + "no column '" + column + "' in header '" + line.text + "'");
  if (!time_col) throw input::InputError(csv.at(line.number) + "no column 'time_s'");
  std::vector<double> t, x;
  const std::size_t width = line.cells.size();
  while (csv.next(line)) {
    if (line.cells.size() != width)
      throw input::InputError(
          csv.at(line.number) + "expected " + std::to_string(width) + " values, found " +
          std::to_string(line.cells.size()) +
          (line.cells.size() > width ? " (a decimal comma? use '.' for decimals)" : " (a truncated line?)"));
    for (const std::size_t c : {*time_col, *col}) {
      const std::string& cell = line.cells[c];
      const auto v = input::parse_number(cell);
      if (!v)
        throw input::InputError(csv.at(line.number) + "column '" + (c == *col ? column : "time_s") +
                                "': not a number: '" + cell + "'");
      (c == *col ? x : t).push_back(*v);
    }
  }
  if (t.size() < 3)
    throw input::InputError(file + ": " + std::to_string(t.size()) +
                            " rows; a spectrogram needs at least 3 (and a window's worth)");
  const double dt = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  const auto spec = analysis::spectrogram(x, dt, t.front(), window, overlap);
  analysis::write_spectrogram_csv(spec, out, fmax);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"trackdyn " TRACKDYN_VERSION " — railway wheelset-track dynamics with plugin foundation laws"};
  app.set_version_flag("--version", TRACKDYN_VERSION);
  app.require_subcommand(1);
  std::vector<std::string> plugin_dirs;
  app.add_option("--plugin-dir", plugin_dirs,
                 "extra folder to search for plugins (after TRACKDYN_PLUGIN_PATH)");

  auto* run = app.add_subcommand("run", "run a scenario (or all its [[variants]]) into a results folder");
  std::string scenario_file, out_dir;
  unsigned jobs = 0;
  bool quiet = false, keep_partial = false;
  run->add_option("FILE", scenario_file, "scenario TOML file")->required();
  run->add_option("--out", out_dir, "results folder (written atomically)")->required();
  run->add_option("--jobs", jobs, "variants run in parallel (default: one per core)");
  run->add_flag("--quiet", quiet, "no progress output");
  run->add_flag("--keep-partial", keep_partial, "on failure keep what was written as OUT.partial");
  run->add_option("--plugin-dir", plugin_dirs, "extra folder to search for plugins");

  auto* sweepc = app.add_subcommand(
      "sweep",
      "run every case of a scenario's [sweep] (local pool, mpirun or job-array shards), then summarise");
  sweep::SweepRequest sweep_rq;
  std::string sweep_file, sweep_collect;
  bool sweep_no_figure = false;
  sweepc->add_option("FILE", sweep_file, "scenario TOML file with a [sweep] table");
  sweepc->add_option("--out", sweep_rq.out, "results folder: cases/<id>/, summary.csv, figures/");
  sweepc->add_option("--jobs", sweep_rq.jobs,
                     "cases run in parallel per process (default: one per core; 1 under mpirun)");
  sweepc->add_option("--shard", sweep_rq.shard,
                     "run only slice I of N (I/N; default from SLURM_ARRAY_TASK_ID/COUNT); then --collect");
  sweepc->add_option("--collect", sweep_collect, "build DIR/summary.csv and figures of a sweep run earlier");
  sweepc->add_flag("--no-figure", sweep_no_figure, "do not run gnuplot (the .gp scripts are still written)");
  sweepc->add_flag("--quiet", sweep_rq.quiet, "no progress output");
  sweepc->add_option("--plugin-dir", plugin_dirs, "extra folder to search for plugins");

  auto* plugins = app.add_subcommand("plugins", "list the foundation laws found, or describe one");
  plugins->add_option("--plugin-dir", plugin_dirs, "extra folder to search for plugins");
  auto* describe = plugins->add_subcommand("describe", "print a law's equations and parameter schema");
  std::string law_name;
  describe->add_option("NAME", law_name, "law name")->required();
  auto* check =
      plugins->add_subcommand("check", "run the law contract suite on a law (tangents, purity, schema, K*)");
  std::string check_name;
  app::CheckRequest check_rq;
  check->add_option("NAME", check_name, "law name")->required();
  check->add_option("--set", check_rq.settings, "parameter value KEY=VALUE (repeatable; defaults otherwise)");
  check->add_option("--u-scale", check_rq.u_scale, "typical deflection of the law, m")
      ->check(CLI::PositiveNumber);
  check->add_option("--cycles", check_rq.cycles, "most cycles per harmonic run before 'not steady' (400)")
      ->check(CLI::PositiveNumber);
  check
      ->add_option("--amplitudes", check_rq.amplitudes,
                   "harmonic amplitudes, m, comma-separated: the first is compared with K* (or the harmonic "
                   "stiffness), the others with the harmonic stiffness (default 1e-3 u_scale, and 0.05, 0.3, "
                   "1 u_scale for a law with a harmonic stiffness)")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  check
      ->add_option("--preloads", check_rq.preloads,
                   "static forces on the support, N, comma-separated, reached under force control "
                   "(replace the default static deflections)")
      ->delimiter(',');
  check
      ->add_option("--static-deflections", check_rq.static_deflections,
                   "static deflections, m, comma-separated (default 0, 1, 2.5 u_scale)")
      ->delimiter(',');
  check
      ->add_option("--frequencies", check_rq.frequencies,
                   "harmonic frequencies, Hz, comma-separated (1, 10, 100)")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  check
      ->add_option("--precondition-cycles", check_rq.precondition_cycles,
                   "decaying cycles before each harmonic run (40; 0: none)")
      ->check(CLI::NonNegativeNumber);
  auto* newp = plugins->add_subcommand("new", "write a new plugin project from the SDK template");
  std::string new_name, new_dir, new_from;
  newp->add_option("NAME", new_name, "law name (lower case, digits, '_')")->required();
  newp->add_option("--dir", new_dir, "folder to create (default: ./NAME)");
  newp->add_option("--from", new_from,
                   "start from the source of a built-in law (e.g. bouc_wen) instead of the template");

  auto* keys = app.add_subcommand("scenario-keys", "list every scenario key with its unit and default");
  bool keys_markdown = false;
  keys->add_flag("--markdown", keys_markdown, "the keys of every input kind as markdown (docs/keys.md)");

  auto* lab = app.add_subcommand("lab", "virtual lab bench: harmonic tests of a law from a TOML protocol");
  std::string lab_file, lab_out;
  bool lab_quiet = false;
  lab->add_option("FILE", lab_file, "lab protocol TOML file")->required();
  lab->add_option("--out", lab_out, "results folder (written atomically)")->required();
  lab->add_flag("--quiet", lab_quiet, "no progress output");
  lab->add_option("--plugin-dir", plugin_dirs, "extra folder to search for plugins");

  auto* frfc = app.add_subcommand(
      "frf",
      "frequency response of a unit-length sample with a rigid rail mass (paper Fig. 5) from a TOML file");
  std::string frf_file, frf_out;
  bool frf_quiet = false;
  unsigned frf_jobs = 0;
  frfc->add_option("FILE", frf_file, "frf input TOML file ([sample], [numerics], [[cases]])")->required();
  frfc->add_option("--out", frf_out, "results folder: frf.csv, peaks.csv, run.json (written atomically)")
      ->required();
  frfc->add_option("--jobs", frf_jobs, "threads (default: one per core)");
  frfc->add_flag("--quiet", frf_quiet, "no progress output");
  frfc->add_option("--plugin-dir", plugin_dirs, "extra folder to search for plugins");

  auto* fitc =
      app.add_subcommand("fit", "identify a law's parameters from a measured table (Ceres, multi-start)");
  fit::FitRequest fit_rq;
  std::string fit_data, fit_out, fit_config, fit_objective, fit_model;
  double fit_weight = 0.0, fit_noise = 0.0;
  int fit_starts = 0, fit_draws = 0;
  bool fit_no_figure = false;
  fitc->add_option("DATA", fit_data, "measured table (.csv) or time-history index (.toml)")->required();
  fitc->add_option("--law", fit_rq.law, "law to fit (or [fit] law in --config)");
  fitc->add_option("--out", fit_out, "results folder (written atomically)")->required();
  fitc->add_option("--config", fit_config,
                   "fit configuration TOML (fixed/free parameters, objective, noise study)");
  fitc->add_option("--objective", fit_objective, "eq2 (the paper's eq. 2, MN units), relative or log");
  fitc->add_option("--weight", fit_weight, "weight on the c_eq errors (eq2: 10)")
      ->check(CLI::NonNegativeNumber);
  fitc->add_option("--model", fit_model, "auto, analytic (the law's K*) or bench (virtual lab bench)");
  fitc->add_option("--starts", fit_starts, "optimiser starts")->check(CLI::PositiveNumber);
  fitc->add_option("--noise", fit_noise, "noise study: relative noise added to k_eq, c_eq")
      ->check(CLI::Range(0.0, 0.5));
  fitc->add_option("--draws", fit_draws, "noise study: noisy copies refitted")->check(CLI::Range(2, 100000));
  fitc->add_flag("--no-figure", fit_no_figure, "do not run gnuplot (fit.gp is still written)");
  fitc->add_flag("--quiet", fit_rq.quiet, "no progress output");
  fitc->add_option("--plugin-dir", plugin_dirs, "extra folder to search for plugins");

  auto* extract =
      app.add_subcommand("extract", "reduce measured time histories (TOML index + CSVs) to a measured table");
  std::string extract_index, extract_out;
  bool extract_quiet = false;
  extract->add_option("INDEX", extract_index, "histories index TOML ([measured] and one [[test]] per CSV)")
      ->required();
  extract->add_option("--out", extract_out, "results folder: table.csv, extraction.csv, run.json (atomic)")
      ->required();
  extract->add_flag("--quiet", extract_quiet, "no per-test output");

  auto* campaignc = app.add_subcommand(
      "campaign", "synthetic measured lab campaign: a known truth law on the virtual bench, plus noise");
  diagnose::CampaignRequest campaign_rq;
  campaignc->add_option("FILE", campaign_rq.file, "campaign TOML ([truth] or [draw], [protocol], [noise])")
      ->required();
  campaignc->add_option("--out", campaign_rq.out, "results folder: table.csv, truth.toml, run.json (atomic)")
      ->required();
  campaignc->add_flag("--quiet", campaign_rq.quiet, "no progress output");
  campaignc->add_option("--plugin-dir", plugin_dirs, "extra folder to search for plugins");

  auto* diag = app.add_subcommand(
      "diagnose",
      "what a law gets wrong on measured data: residual tests, the named cause, the extended law, the gain");
  diagnose::DiagnoseRequest diag_rq;
  std::string diag_scenario, diag_config;
  bool diag_no_figure = false;
  diag->add_option("DATA", diag_rq.data, "measured table (.csv) or time-history index (.toml)")->required();
  diag->add_option("--law", diag_rq.law, "baseline law (default zener_preload)");
  diag->add_option(
      "--scenario", diag_scenario,
      "a single scenario (e.g. the seed passage) to rerun with the baseline and the extended law");
  diag->add_option("--config", diag_config,
                   "TOML: [diagnose] thresholds, [baseline.parameters] fixed values");
  diag->add_option("--out", diag_rq.out, "results folder: diagnosis.json, report.md, figures (atomic)")
      ->required();
  diag->add_option("--noise", diag_rq.stated_noise,
                   "the instrument's relative precision (0.01 = 1 %), used where the data have no replicates "
                   "or sweeps to estimate it");
  diag->add_flag("--no-figure", diag_no_figure, "do not run gnuplot (the .gp scripts are still written)");
  diag->add_flag("--quiet", diag_rq.quiet, "no progress output");
  diag->add_option("--plugin-dir", plugin_dirs, "extra folder to search for plugins");

  auto* spec = app.add_subcommand("spectrogram", "short-time spectrum of a CSV column (Hann windows)");
  std::string spec_in, spec_col = "acceleration_m_per_s2", spec_out;
  double spec_window = 0.1, spec_overlap = 0.5, spec_fmax = 1000.0;
  spec->add_option("FILE", spec_in, "CSV with a time_s column")->required();
  spec->add_option("--column", spec_col, "column to analyse");
  spec->add_option("--window", spec_window, "window length, s")->check(CLI::PositiveNumber);
  spec->add_option("--overlap", spec_overlap, "overlap fraction")->check(CLI::Range(0.0, 0.95));
  spec->add_option("--fmax", spec_fmax, "highest frequency written, Hz")->check(CLI::PositiveNumber);
  spec->add_option("--out", spec_out, "output CSV (time_s,frequency_Hz,magnitude)")->required();

  auto* irrc = app.add_subcommand(
      "irregularity",
      "write a seeded random track-irregularity profile as a measured file (x_m,irregularity_m)");
  std::string irr_spectrum, irr_out;
  irregularity::RandomOptions irr_o;
  double irr_dx = 0.025;
  irrc->add_option("--spectrum", irr_spectrum, "fra_class_1 ... fra_class_6, german_low, german_high")
      ->required();
  irrc->add_option("--seed", irr_o.seed, "seed of the random phases (std::mt19937_64)");
  irrc->add_option("--from", irr_o.x_start, "first position, m");
  irrc->add_option("--to", irr_o.x_end, "last position, m")->required();
  irrc->add_option("--wavelength-min", irr_o.lambda_min,
                   "shortest wavelength, m (default: the spectrum's band)");
  irrc->add_option("--wavelength-max", irr_o.lambda_max,
                   "longest wavelength, m (default: the spectrum's band)");
  irrc->add_option("--harmonics", irr_o.harmonics, "number of harmonics")->check(CLI::PositiveNumber);
  irrc->add_option("--scale", irr_o.scale, "factor on the profile")->check(CLI::NonNegativeNumber);
  irrc->add_option("--dx", irr_dx, "spacing of the written rows, m")->check(CLI::PositiveNumber);
  irrc->add_option("--out", irr_out, "CSV file to write")->required();

  CLI11_PARSE(app, argc, argv);
  spdlog::set_pattern("[%H:%M:%S] %v");

  // Every command that writes a results folder stops on SIGINT/SIGTERM without publishing it (the
  // others keep the default action: a signal ends them at once).
  if (*run || *lab || *frfc || *fitc || *extract || *campaignc || *diag) io::install_interrupt_handlers();
  try {
    std::vector<fs::path> extra(plugin_dirs.begin(), plugin_dirs.end());
    if (*keys) {
      std::cout << (keys_markdown ? scenario::keys_page() : scenario::describe_keys());
      return 0;
    }
    if (*newp) {
      const fs::path dir = new_dir.empty() ? fs::path(new_name) : fs::path(new_dir);
      app::new_plugin_project(new_name, dir, new_from);
      std::cout << "plugins new: wrote " << dir.string() << "/ (" << new_name
                << ".cpp, CMakeLists.txt, README.md";
      for (const char* file : {"lab.toml", "scenario.toml"})
        if (fs::exists(dir / file)) std::cout << ", " << file;
      std::cout << (new_from.empty() ? "" : "; from the built-in law " + new_from)
                << "); build it with cmake -S " << dir.string() << " -B " << dir.string()
                << "/build -DCMAKE_PREFIX_PATH=<trackdyn prefix>\n";
      return 0;
    }
    if (*irrc) {
      irregularity::Spectrum sp;
      try {
        sp = irregularity::spectrum(irr_spectrum);
      } catch (const std::invalid_argument& e) {
        throw input::InputError(std::string("irregularity --spectrum: ") + e.what());
      }
      if (!(irr_o.x_end > irr_o.x_start))
        throw input::InputError("irregularity: --to must be larger than --from");
      if (!irrc->count("--wavelength-min")) irr_o.lambda_min = sp.lambda_min;
      if (!irrc->count("--wavelength-max")) irr_o.lambda_max = sp.lambda_max;
      if (!(irr_o.lambda_max > irr_o.lambda_min && irr_o.lambda_min > 0.0))
        throw input::InputError("irregularity: need 0 < --wavelength-min < --wavelength-max");
      const auto p = irregularity::random_profile(sp, irr_o);
      irregularity::Profile rows;
      rows.x0 = irr_o.x_start;
      const auto n = static_cast<std::size_t>(std::llround((irr_o.x_end - irr_o.x_start) / irr_dx));
      rows.dx = (irr_o.x_end - irr_o.x_start) / static_cast<double>(n);
      for (std::size_t i = 0; i <= n; ++i) rows.r.push_back(p.at(rows.x0 + rows.dx * static_cast<double>(i)));
      irregularity::write_measured(irr_out, rows, 9);
      std::cout << "irregularity: " << rows.r.size() << " rows of " << irr_spectrum << " (seed " << irr_o.seed
                << ", " << irr_o.lambda_min << " ... " << irr_o.lambda_max << " m) in " << irr_out << "\n";
      return 0;
    }
    if (*spec) return cmd_spectrogram(spec_in, spec_col, spec_window, spec_overlap, spec_fmax, spec_out);
    if (*extract) {
      const auto x = lab::extract_histories(extract_index);
      lab::write_extraction(x, extract_out, join_args(argc, argv));
      if (!extract_quiet) {
        for (std::size_t k = 0; k < x.tests.size(); ++k) {
          const auto& e = x.tests[k];
          spdlog::info(
              "extract: test {} ({}): f = {} Hz, {} cycles, k_eq = {:.4g} N/m^2, c_eq = {:.4g} N s/m^2",
              e.test.index, e.test.entry, e.test.frequency, e.window.cycles, x.table.points[k].k_eq,
              x.table.points[k].c_eq);
        }
        for (const auto& t : x.table.trimmed) spdlog::info("extract: window: {}", t);
        for (const auto& c : x.table.conversions) spdlog::info("extract: conversion: {}", c);
      }
      for (const auto& w : x.table.warnings) spdlog::warn("extract: {}", w);
      for (const auto& r : x.table.rejected) spdlog::warn("extract: rejected: {}", r);
      std::cout << "extract: " << x.tests.size() << " tests of " << extract_index << " in " << extract_out
                << "/table.csv";
      if (!x.rejected.empty()) std::cout << " (" << x.rejected.size() << " rejected: see run.json)";
      std::cout << "\n";
      return 0;
    }
    if (*sweepc && !sweep_collect.empty()) {
      if (!sweep_file.empty() || sweepc->count("--out") || sweepc->count("--shard") ||
          sweepc->count("--jobs"))
        throw input::InputError(
            "sweep --collect DIR takes no FILE, --out, --shard or --jobs: it summarises the cases found in "
            "DIR");
      return sweep::run_collect(sweep_collect, !sweep_no_figure, sweep_rq.quiet);
    }
    const plugin::Registry registry(plugin::Registry::default_folders(extra));
    if (*sweepc) {
      if (sweep_file.empty() || sweep_rq.out.empty())
        throw input::InputError(
            "sweep: give the scenario FILE and --out DIR (or --collect DIR to summarise)");
      io::install_interrupt_handlers();
      sweep_rq.file = sweep_file;
      sweep_rq.figures = !sweep_no_figure;
      sweep_rq.command_line = join_args(argc, argv);
      return sweep::run_sweep(sweep_rq, registry);
    }
    if (*plugins) {
      if (*describe) return cmd_plugins_describe(registry, law_name);
      if (*check) return app::check_plugin_law(registry, check_name, check_rq);
      return cmd_plugins_list(registry);
    }
    if (*lab) {
      const auto protocol = lab::load_lab_protocol(lab_file, registry);
      const std::size_t n = lab::run_lab(protocol, lab_out, join_args(argc, argv), lab_quiet);
      std::cout << "lab: " << n << " cases of law '" << protocol.law.name << "' in " << lab_out
                << "/table.csv\n";
      return 0;
    }
    if (*diag) {
      diag_rq.command_line = join_args(argc, argv);
      if (!diag_scenario.empty()) diag_rq.scenario = diag_scenario;
      if (!diag_config.empty()) diag_rq.config = diag_config;
      diag_rq.figure = !diag_no_figure;
      const auto d = diagnose::run_diagnose(diag_rq, registry);
      return d.cause.empty() ? 1 : 0;
    }
    if (*campaignc) {
      campaign_rq.command_line = join_args(argc, argv);
      const auto c = diagnose::run_campaign_command(campaign_rq, registry);
      std::cout << "campaign: " << c.rows.size() << " rows (" << c.tests.size() << " tests) of truth '"
                << c.truth.law << "' in " << campaign_rq.out.string() << "/table.csv\n";
      return 0;
    }
    if (*fitc) {
      fit_rq.data = fit_data;
      fit_rq.out = fit_out;
      if (!fit_config.empty()) fit_rq.config = fit_config;
      if (!fit_objective.empty()) fit_rq.objective = fit_objective;
      if (!fit_model.empty()) fit_rq.model = fit_model;
      if (fitc->count("--weight")) fit_rq.damping_weight = fit_weight;
      if (fitc->count("--starts")) fit_rq.starts = fit_starts;
      if (fitc->count("--noise")) fit_rq.noise = fit_noise;
      if (fitc->count("--draws")) fit_rq.draws = fit_draws;
      fit_rq.figure = !fit_no_figure;
      fit_rq.command_line = join_args(argc, argv);
      fit::run_fit(fit_rq, registry);
      return 0;
    }
    if (*frfc) {
      const auto protocol = lab::load_frf(frf_file, registry);
      lab::FrfRunOptions options;
      options.jobs = frf_jobs;
      options.quiet = frf_quiet;
      options.command_line = join_args(argc, argv);
      const auto curves = lab::run_frf(protocol, frf_out, options);
      std::cout << lab::format_peaks(curves) << "frf: " << curves.size() << " curves of "
                << protocol.cases.size() << " cases in " << frf_out << "/frf.csv and peaks.csv\n";
      return 0;
    }
    if (*run) {
      const scenario::Study study = scenario::load_study(scenario_file, registry);
      runner::RunOptions options;
      options.out = out_dir;
      options.jobs = jobs;
      options.quiet = quiet;
      options.keep_partial = keep_partial;
      options.command_line = join_args(argc, argv);
      const auto result = runner::run_study(study, options);
      std::cout << runner::format_table(result);
      if (!quiet) spdlog::info("results in {}", out_dir);
      return 0;
    }
  } catch (const input::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const plugin::PluginError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 3;
  } catch (const engine::NumericalFailure& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 4;
  } catch (const io::Interrupted& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 128 + e.signal();
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
