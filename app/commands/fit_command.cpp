#include "commands/fit_command.hpp"

#include "figures/gnuplot.hpp"
#include "fit/law_fit.hpp"
#include "input/reader.hpp"
#include "io/atomic_dir.hpp"
#include "io/csv_writer.hpp"
#include "io/interrupt.hpp"
#include "io/json_file.hpp"
#include "io/text.hpp"
#include "lab/measured_histories.hpp"
#include "lab/measured_table.hpp"
#include "plugin/provenance.hpp"
#include "random/rng.hpp"

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#ifndef TRACKDYN_VERSION
#define TRACKDYN_VERSION "0.0.0"
#endif

namespace trackdyn::fit {

namespace fs = std::filesystem;

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 1.0 : v[v.size() / 2];
}

struct Setup {
  FitSetup fit;
  double noise = 0.0;
  int draws = 200;
  unsigned long long noise_seed = 7;
  nlohmann::json resolved;
  std::string source;     // where the setup came from (config file or "command line")
  std::string law_where;  // where the law is named: prefix of the plugin errors it raises later
};

Setup make_setup(const FitRequest& rq, const plugin::Registry& registry, const lab::MeasuredTable& table) {
  Setup s;
  static const toml::table empty;
  toml::table doc;
  std::string file = "command line";
  if (rq.config) {
    doc = input::parse_toml_file(*rq.config, "fit configuration");
    file = rq.config->string();
  }
  s.source = file;
  input::Reader root({&doc}, "", file);
  root.expect({"description", "fit", "bench", "noise"});
  root.text("description", "free text", "", false);
  auto fit_t = root.table("fit", false, "the identification");
  input::Reader fr = fit_t ? *fit_t : input::Reader({&empty}, "fit", file);
  fr.expect({"law", "objective", "damping_weight", "model", "starts", "seed", "confidence", "max_iterations",
             "parameters", "free"});

  // The law: --law or [fit] law (they must agree when both are given).
  std::string law_name = rq.law;
  if (fr.has("law")) {
    const std::string cfg = fr.text("law", "law plugin name", std::nullopt, true);
    if (!law_name.empty() && cfg != law_name)
      throw input::InputError(fr.where("law") + "key 'fit.law': the configuration names law '" + cfg +
                              "' but --law gives '" + law_name + "'; drop one of them");
    law_name = cfg;
  }
  if (law_name.empty())
    throw input::InputError(file + ": no law to fit: give --law NAME or [fit] law = \"NAME\"");
  const plugin::Law* law = nullptr;
  try {
    law = &registry.find(law_name);
  } catch (const plugin::PluginError& e) {
    throw input::InputError((fr.has("law") ? fr.where("law") : file + ": ") + e.what());
  }
  s.fit.law = law;
  s.law_where =
      fr.has("law") ? fr.where("law") + "key 'fit.law': " : "command line: --law " + law_name + ": ";

  const std::string objective = rq.objective.value_or(fr.word(
      "objective", "eq2: the paper's eq. (2) in MN units; relative: relative errors; log: ln(model/measured)",
      {"eq2", "relative", "log"}, "eq2"));
  if (objective != "eq2" && objective != "relative" && objective != "log")
    throw input::InputError("--objective: '" + objective + "' is not one of eq2, relative, log");
  s.fit.objective = objective == "eq2"        ? Objective::eq2
                    : objective == "relative" ? Objective::relative
                                              : Objective::log;
  s.fit.damping_weight = rq.damping_weight.value_or(fr.real(
      "damping_weight", "1", "weight on the c_eq errors", objective == "eq2" ? 10.0 : 1.0, 0.0, 1e12));
  const std::string model =
      rq.model.value_or(fr.word("model", "analytic K* of the law, the virtual lab bench, or auto",
                                {"auto", "analytic", "bench"}, "auto"));
  if (model != "auto" && model != "analytic" && model != "bench")
    throw input::InputError("--model: '" + model + "' is not one of auto, analytic, bench");
  if (model == "analytic" && !law->has_complex_stiffness())
    throw input::InputError(fr.where("model") + "key 'fit.model': law '" + law_name +
                            "' has no analytic complex stiffness; use \"bench\" or \"auto\"");
  s.fit.model = model == "bench" || (model == "auto" && !law->has_complex_stiffness()) ? ModelKind::bench
                                                                                       : ModelKind::analytic;
  s.fit.starts = rq.starts.value_or(static_cast<int>(fr.integer("starts", "optimiser starts", 6, 1, 1000)));
  if (s.fit.starts < 1) throw input::InputError("--starts: must be at least 1");
  s.fit.seed =
      static_cast<unsigned long long>(fr.integer("seed", "random seed of the starts", 1, 0, 1LL << 62));
  s.fit.confidence = fr.real("confidence", "1", "confidence level of the intervals", 0.95, 0.5, 0.9999);
  s.fit.max_iterations =
      static_cast<int>(fr.integer("max_iterations", "optimiser iterations per start", 200, 1, 100000));

  // Parameters: fixed ([fit.parameters]) and free ([fit.free]).
  const auto schema = law->schema();
  std::vector<std::string> names;
  for (const auto& spec : schema) names.emplace_back(spec.name);
  auto fixed_t = fr.table("parameters", false, "fixed parameter values");
  input::Reader fixed = fixed_t ? *fixed_t : input::Reader({&empty}, "fit.parameters", file);
  fixed.expect(names);
  auto free_t = fr.table("free", false, "free parameters and their initial values");
  input::Reader freer = free_t ? *free_t : input::Reader({&empty}, "fit.free", file);
  freer.expect(names);
  std::vector<double> ks, cs;
  for (const auto& p : table.points) ks.push_back(p.k_eq), cs.push_back(p.c_eq);
  // Conflicts first, so the message names the line the user got wrong.
  for (const auto& spec : schema) {
    const std::string name = spec.name;
    if (fixed.has(name) && freer.has(name))
      throw input::InputError(freer.where(name) + "key 'fit.free." + name +
                              "': the parameter is also fixed in [fit.parameters]; keep one");
    if (spec.kind == TD_PARAM_CHOICE && freer.has(name))
      throw input::InputError(freer.where(name) + "key 'fit.free." + name + "': '" + name +
                              "' is a choice (" + spec.choices +
                              "), it cannot be fitted; set it in [fit.parameters]");
  }
  s.fit.values.resize(schema.size());
  for (std::size_t k = 0; k < schema.size(); ++k) {
    const auto& spec = schema[k];
    const std::string name = spec.name;
    if (fixed.has(name) && freer.has(name))
      throw input::InputError(freer.where(name) + "key 'fit.free." + name +
                              "': the parameter is also fixed in [fit.parameters]; keep one");
    if (spec.kind == TD_PARAM_CHOICE) {
      if (freer.has(name))
        throw input::InputError(freer.where(name) + "key 'fit.free." + name + "': '" + name +
                                "' is a choice (" + spec.choices +
                                "), it cannot be fitted; set it in [fit.parameters]");
      const auto words = io::split(spec.choices ? spec.choices : "", '|');
      const std::string w =
          fixed.word(name, spec.doc, words, words[static_cast<std::size_t>(spec.default_value)]);
      s.fit.values[k] = static_cast<double>(std::find(words.begin(), words.end(), w) - words.begin());
      continue;
    }
    if (fixed.has(name)) {
      s.fit.values[k] = fixed.real(name, spec.unit, spec.doc, std::nullopt, spec.lower, spec.upper);
      continue;
    }
    const bool is_free = free_t ? freer.has(name) : true;
    // A typical magnitude from the data and the unit (stiffness-like, damping-like, else 1).
    const std::string unit = spec.unit;
    const double typical = unit.find("N s/m") != std::string::npos ? median(cs)
                           : unit.find("N/m") != std::string::npos ? median(ks)
                                                                   : 1.0;
    double guess = spec.default_value;
    if (spec.required || (guess == 0.0 && typical != 1.0))
      guess = std::clamp(typical, spec.lower, spec.upper);
    if (!is_free) {
      if (spec.required)
        freer.report_missing(name, std::string(spec.doc) + ", " + spec.unit, "law parameter",
                             " (give it in [fit.free] or fix it in [fit.parameters])");
      s.fit.values[k] = spec.default_value;
      continue;
    }
    FreeParameter fp;
    fp.index = k;
    fp.initial = guess;
    fp.lower = spec.lower;
    fp.upper = spec.upper;
    fp.scale = std::abs(guess) > 0.0 ? std::abs(guess) : typical;
    if (freer.has(name)) {
      if (const toml::node* n = freer.node(name); n && n->is_table()) {
        auto sub = freer.table(name, true, "initial value and bounds");
        fp.initial = sub->real("initial", spec.unit, "initial value", guess, spec.lower, spec.upper);
        fp.lower = sub->real("lower", spec.unit, "lower bound", spec.lower, spec.lower, spec.upper);
        fp.upper = sub->real("upper", spec.unit, "upper bound", spec.upper, spec.lower, spec.upper);
        sub->finish({"initial", "lower", "upper"});
        if (!(fp.lower < fp.upper) || fp.initial < fp.lower || fp.initial > fp.upper)
          throw input::InputError(freer.where(name) + "key 'fit.free." + name + "': need lower < upper and " +
                                  "lower <= initial <= upper (got " + io::number_text(fp.lower) + ", " +
                                  io::number_text(fp.initial) + ", " + io::number_text(fp.upper) + ")");
      } else {
        fp.initial = freer.real(name, spec.unit, spec.doc, std::nullopt, spec.lower, spec.upper);
      }
    }
    s.fit.values[k] = fp.initial;
    s.fit.free.push_back(fp);
  }
  fixed.finish(names);
  freer.finish(names);
  if (s.fit.free.empty())
    throw input::InputError(
        file + ": every parameter of law '" + law_name +
        "' is fixed: leave at least one out of [fit.parameters] (or list it in [fit.free])");
  fr.resolved["law"] = law_name;
  fr.resolved["parameters"] = fixed.resolved;
  fr.resolved["free"] = freer.resolved;
  fr.finish();
  root.resolved["fit"] = fr.resolved;

  auto bench_t = root.table("bench", false, "numerics of the bench model");
  input::Reader br = bench_t ? *bench_t : input::Reader({&empty}, "bench", file);
  auto& b = s.fit.bench;
  b.cycles = static_cast<int>(br.integer("cycles", "measured cycles", 4, 1, 1000));
  b.settle_cycles = static_cast<int>(br.integer("settle_cycles", "cycles before measuring", 6, 0, 10000));
  b.steps_per_cycle =
      static_cast<int>(br.integer("steps_per_cycle", "time steps per cycle", 400, 16, 100000));
  b.preload_ramp = br.real("preload_ramp", "s", "linear ramp of the preload", 1.0, 1e-6, 1e4);
  b.preload_hold = br.real("preload_hold", "s", "hold of the preload", 2.0, 0.0, 1e5);
  br.finish({"cycles", "settle_cycles", "steps_per_cycle", "preload_ramp", "preload_hold"});
  root.resolved["bench"] = br.resolved;

  auto noise_t = root.table("noise", false, "noise study");
  input::Reader nr = noise_t ? *noise_t : input::Reader({&empty}, "noise", file);
  s.noise =
      nr.real("relative", "1", "relative noise (standard deviation) added to k_eq and c_eq", 0.0, 0.0, 0.5);
  s.draws = static_cast<int>(nr.integer("draws", "noisy copies refitted", 200, 2, 100000));
  s.noise_seed =
      static_cast<unsigned long long>(nr.integer("seed", "random seed of the noise", 7, 0, 1LL << 62));
  nr.finish({"relative", "draws", "seed"});
  if (rq.noise) {
    if (!(*rq.noise >= 0.0 && *rq.noise <= 0.5)) throw input::InputError("--noise: must be in [0, 0.5]");
    s.noise = *rq.noise;
  }
  if (rq.draws) {
    if (*rq.draws < 2) throw input::InputError("--draws: must be at least 2");
    s.draws = *rq.draws;
  }
  nr.resolved["relative"] = s.noise;
  nr.resolved["draws"] = s.draws;
  root.resolved["noise"] = nr.resolved;
  root.finish();
  s.resolved = root.resolved;
  return s;
}

void write_parameters(const fs::path& dir, const FitOutcome& r, double confidence) {
  std::ostringstream o;
  const std::string c = io::number_text(confidence);
  o << "parameter,unit,status,value,std_error,ci_lower,ci_upper,confidence,initial,lower_bound,upper_bound\n";
  for (const auto& p : r.parameters) {
    const std::string status = !p.free ? "fixed" : p.at_bound ? "free_at_bound" : "free";
    o << p.name << ',' << p.unit << ',' << status << ',' << io::number_text(p.value) << ','
      << io::number_text(p.std_error) << ',' << io::number_text(p.ci_lower) << ','
      << io::number_text(p.ci_upper) << ',' << c << ',' << io::number_text(p.initial) << ','
      << io::number_text(p.lower) << ',' << io::number_text(p.upper) << '\n';
  }
  io::write_text_file(dir / "parameters.csv", o.str());
}

void write_residuals(const fs::path& dir, const lab::MeasuredTable& t, const FitOutcome& r) {
  io::CsvWriter csv(
      dir / "residuals.csv",
      {"row", "preload_N", "frequency_Hz", "amplitude", "temperature_C", "k_eq_measured_N_per_m2",
       "k_eq_model_N_per_m2", "k_eq_relative_error", "c_eq_measured_Ns_per_m2", "c_eq_model_Ns_per_m2",
       "c_eq_relative_error", "objective_residual_k", "objective_residual_c"});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < t.points.size(); ++k) {
    const auto& p = t.points[k];
    const auto& m = r.residuals[k];
    csv.row({static_cast<double>(p.row), p.preload.value_or(0.0), p.frequency, p.amplitude.value_or(nan),
             p.temperature.value_or(nan), p.k_eq, m.model.k_eq, (m.model.k_eq - p.k_eq) / p.k_eq, p.c_eq,
             m.model.c_eq, (m.model.c_eq - p.c_eq) / p.c_eq, m.r_k, m.r_c});
  }
  csv.close();
}

std::vector<double> distinct_preloads(const lab::MeasuredTable& t) {
  std::set<double> s;
  for (const auto& p : t.points) s.insert(p.preload.value_or(0.0));
  return {s.begin(), s.end()};
}

// Analytic model on a log grid between the lowest and highest measured frequency, per preload.
bool write_curves(const fs::path& dir, const FitSetup& setup, const FitOutcome& r,
                  const lab::MeasuredTable& t) {
  if (setup.model != ModelKind::analytic) return false;
  double fmin = inf, fmax = 0;
  for (const auto& p : t.points) fmin = std::min(fmin, p.frequency), fmax = std::max(fmax, p.frequency);
  io::CsvWriter csv(dir / "model_curves.csv",
                    {"preload_N", "frequency_Hz", "k_eq_N_per_m2", "c_eq_Ns_per_m2"});
  const int n = 120;
  for (double P : distinct_preloads(t)) {
    for (int i = 0; i <= n; ++i) {
      lab::MeasuredPoint q;
      q.preload = P;
      q.frequency = fmin == fmax ? fmin : fmin * std::pow(fmax / fmin, static_cast<double>(i) / n);
      const auto m = model_point(setup, r.values, q, t.sample_length.value_or(1.0));
      csv.row({P, q.frequency, m.k_eq, m.c_eq});
    }
  }
  csv.close();
  return true;
}

void write_figure(const fs::path& dir, const lab::MeasuredTable& t, bool curves, const std::string& law,
                  bool run_gnuplot, bool quiet) {
  const auto preloads = distinct_preloads(t);
  std::ostringstream g;
  g << "# Measured vs fitted k_eq and c_eq against frequency, one column per preload (cf. the seed\n"
       "# paper's Fig. 4). Written by `trackdyn fit`; run in this folder: gnuplot fit.gp\n"
       "set terminal pngcairo size "
    << std::max(500, 380 * static_cast<int>(preloads.size())) << ",720 font 'Sans,10'\n"
    << "set output 'fit.png'\nset datafile separator ','\nset key font ',8'\nset grid\n"
    << "set multiplot layout 2," << preloads.size() << " title 'trackdyn fit: " << law
    << " (points: data, lines: model)' noenhanced\n";
  for (int row = 0; row < 2; ++row) {
    for (double P : preloads) {
      const std::string sel = "($2==" + io::number_text(P) + "?$3:1/0)";
      g << "set title 'preload " << io::number_text(P / 1e3) << " kN'\nset xlabel 'frequency (Hz)'\n";
      if (row == 0) {
        g << "set key bottom right\nset ylabel 'k_{eq} (MN/m^2)'\n";
        g << "plot 'residuals.csv' skip 1 using " << sel << ":($6/1e6) with points pt 7 title 'data', "
          << (curves ? "'model_curves.csv' skip 1 using ($1==" + io::number_text(P) +
                           "?$2:1/0):($3/1e6) with lines lw 2"
                     : "'residuals.csv' skip 1 using " + sel + ":($7/1e6) with linespoints lw 2")
          << " title 'model'\n";
      } else {
        g << "set key top right\nset ylabel 'c_{eq} (MN s/m^2)'\n";
        g << "plot 'residuals.csv' skip 1 using " << sel << ":($9/1e6) with points pt 7 title 'data', "
          << (curves ? "'model_curves.csv' skip 1 using ($1==" + io::number_text(P) +
                           "?$2:1/0):($4/1e6) with lines lw 2"
                     : "'residuals.csv' skip 1 using " + sel + ":($10/1e6) with linespoints lw 2")
          << " title 'model'\n";
      }
    }
  }
  g << "unset multiplot\n";
  figures::render_gnuplot(dir, "fit", g.str(), run_gnuplot, quiet);
}

void write_fitted_law(const fs::path& dir, const FitSetup& setup, const FitOutcome& r, const FitRequest& rq) {
  std::ostringstream o;
  const auto schema = setup.law->schema();
  o << "# Law fitted by `trackdyn fit` to " << rq.data.filename().string() << " (objective "
    << to_string(setup.objective) << ", damping weight " << io::number_text(setup.damping_weight)
    << ", model " << to_string(setup.model) << ").\n"
    << "# RMS relative error: k_eq " << io::number_text(100 * r.rms_rel_k) << " %, c_eq "
    << io::number_text(100 * r.rms_rel_c)
    << " %.\n# Paste into a scenario ([foundation] or [variants.foundation]); for a lab protocol rename the\n"
    << "# tables to [law] and [law.parameters].\n"
    << "[foundation]\ntype = \"nodal\"\nlaw = \"" << setup.law->name() << "\"\n[foundation.parameters]\n";
  for (std::size_t k = 0; k < schema.size(); ++k) {
    const auto& e = r.parameters[k];
    o << schema[k].name << " = " << plugin::value_text(schema[k], r.values[k]);
    if (e.free && std::isfinite(e.std_error))
      o << "  # " << schema[k].unit << ", fitted, +- " << io::number_text(e.std_error) << " (1 sigma)";
    else if (e.free)
      o << "  # " << schema[k].unit << ", fitted" << (e.at_bound ? " (at a bound)" : "");
    else
      o << "  # fixed";
    o << '\n';
  }
  io::write_text_file(dir / "fitted_law.toml", o.str());
}

nlohmann::json goodness(const FitOutcome& r) {
  return {{"sum_squared_residuals", r.ssr},
          {"residuals", r.n_residuals},
          {"free_parameters", r.n_free},
          {"degrees_of_freedom", r.dof},
          {"rms_k_eq_N_per_m2", r.rms_k},
          {"rms_c_eq_Ns_per_m2", r.rms_c},
          {"rms_relative_k_eq", r.rms_rel_k},
          {"rms_relative_c_eq", r.rms_rel_c},
          {"max_relative_k_eq", r.max_rel_k},
          {"max_relative_c_eq", r.max_rel_c},
          {"r2_k_eq", r.r2_k},
          {"r2_c_eq", r.r2_c},
          {"identifiable", r.identifiable},
          {"identifiability_note", r.identifiability_note}};
}

struct NoiseStudy {
  std::vector<std::vector<double>> values;  // per draw, free values
  std::vector<std::vector<bool>> covered;
  std::vector<std::vector<double>> std_errors;
  int failed = 0;
};

NoiseStudy run_noise(const Setup& s, const lab::MeasuredTable& table, const FitOutcome& clean, bool quiet) {
  NoiseStudy ns;
  random::Rng rng = random::Rng::unmixed(s.noise_seed);
  const auto& fr = s.fit.free;
  for (int d = 0; d < s.draws; ++d) {
    lab::MeasuredTable noisy = table;
    for (auto& p : noisy.points) {
      p.k_eq *= 1.0 + s.noise * rng.normal();
      p.c_eq *= 1.0 + s.noise * rng.normal();
    }
    try {
      const FitOutcome r = fit_law(s.fit, noisy);
      std::vector<double> v;
      std::vector<bool> c;
      std::vector<double> se;
      for (const auto& fp : fr) {
        const auto& e = r.parameters[fp.index];
        v.push_back(e.value);
        se.push_back(e.std_error);
        const double truth = clean.values[fp.index];
        c.push_back(std::isfinite(e.ci_lower) && e.ci_lower <= truth && truth <= e.ci_upper);
      }
      ns.values.push_back(v);
      ns.covered.push_back(c);
      ns.std_errors.push_back(se);
    } catch (const io::Interrupted&) {
      throw;
    } catch (const std::exception&) {
      ++ns.failed;
    }
    if (!quiet && (d + 1) % std::max(1, s.draws / 10) == 0)
      spdlog::info("fit: noise study {}/{} draws", d + 1, s.draws);
  }
  return ns;
}

void write_noise(const fs::path& dir, const Setup& s, const FitOutcome& clean, const NoiseStudy& ns,
                 nlohmann::json& summary) {
  const auto schema = s.fit.law->schema();
  std::ostringstream d;
  d << "draw";
  for (const auto& fp : s.fit.free) d << ',' << schema[fp.index].name;
  for (const auto& fp : s.fit.free) d << ',' << schema[fp.index].name << "_std_error";
  d << '\n';
  for (std::size_t i = 0; i < ns.values.size(); ++i) {
    d << i;
    for (double v : ns.values[i]) d << ',' << io::number_text(v);
    for (double v : ns.std_errors[i]) d << ',' << io::number_text(v);
    d << '\n';
  }
  io::write_text_file(dir / "noise_draws.csv", d.str());
  std::ostringstream o;
  o << "parameter,reference,mean,std,relative_std_percent,mean_bias_percent,mean_stated_std_error,"
       "interval_coverage,confidence,draws\n";
  summary = nlohmann::json::array();
  for (std::size_t j = 0; j < s.fit.free.size(); ++j) {
    const auto& fp = s.fit.free[j];
    const double ref = clean.values[fp.index];
    double m = 0, m2 = 0, se = 0, cov = 0;
    const auto n = static_cast<double>(ns.values.size());
    for (std::size_t i = 0; i < ns.values.size(); ++i) {
      m += ns.values[i][j] / n;
      se += ns.std_errors[i][j] / n;
      cov += ns.covered[i][j] ? 1.0 / n : 0.0;
    }
    for (std::size_t i = 0; i < ns.values.size(); ++i) m2 += (ns.values[i][j] - m) * (ns.values[i][j] - m);
    const double sd = n > 1 ? std::sqrt(m2 / (n - 1)) : 0.0;
    o << schema[fp.index].name << ',' << io::number_text(ref) << ',' << io::number_text(m) << ','
      << io::number_text(sd) << ',' << io::number_text(100 * sd / std::abs(ref)) << ','
      << io::number_text(100 * (m - ref) / std::abs(ref)) << ',' << io::number_text(se) << ','
      << io::number_text(cov) << ',' << io::number_text(s.fit.confidence) << ',' << ns.values.size() << '\n';
    summary.push_back({{"parameter", schema[fp.index].name},
                       {"reference", ref},
                       {"mean", m},
                       {"std", sd},
                       {"relative_std_percent", 100 * sd / std::abs(ref)},
                       {"interval_coverage", cov}});
  }
  io::write_text_file(dir / "noise_summary.csv", o.str());
}

}  // namespace

FitSummary run_fit(const FitRequest& rq, const plugin::Registry& registry) {
  const auto wall0 = std::chrono::steady_clock::now();
  const lab::MeasuredTable table = lab::read_measured_data(rq.data);
  const Setup s = make_setup(rq, registry, table);
  if (2 * table.points.size() <= s.fit.free.size()) {
    std::string names;
    for (const auto& fp : s.fit.free)
      names += (names.empty() ? "" : ", ") + std::string(s.fit.law->schema()[fp.index].name);
    throw input::InputError(rq.data.string() + ": " + std::to_string(table.points.size()) +
                            " point(s) give " + std::to_string(2 * table.points.size()) +
                            " residuals, too few for the " + std::to_string(s.fit.free.size()) +
                            " free parameters (" + names +
                            "): add data, or fix parameters in [fit.parameters] of a --config file");
  }
  if (s.fit.model == ModelKind::bench)
    for (const auto& p : table.points)
      if (!p.amplitude)
        throw input::InputError(
            rq.data.string() + ":" + std::to_string(p.row) +
            ": the bench model needs the test amplitude (an amplitude_N or amplitude_m column)");
  if (!rq.quiet)
    spdlog::info("fit: law '{}' to {} points of {} ({} free parameters, objective {}, model {}, {} starts)",
                 s.fit.law->name(), table.points.size(), rq.data.string(), s.fit.free.size(),
                 to_string(s.fit.objective), to_string(s.fit.model), s.fit.starts);
  io::AtomicDirectory dir(rq.out);
  const FitOutcome r = [&] {
    try {
      return fit_law(s.fit, table);
    } catch (const plugin::PluginError& e) {
      throw plugin::PluginError(s.law_where + e.what());
    }
  }();
  write_parameters(dir.path(), r, s.fit.confidence);
  write_residuals(dir.path(), table, r);
  {
    io::CsvWriter st(dir.path() / "starts.csv", [&] {
      std::vector<std::string> c{"start", "cost", "iterations", "usable"};
      for (const auto& fp : s.fit.free)
        c.push_back(std::string(s.fit.law->schema()[fp.index].name) + "_start");
      for (const auto& fp : s.fit.free) c.push_back(std::string(s.fit.law->schema()[fp.index].name) + "_end");
      return c;
    }());
    for (std::size_t i = 0; i < r.starts.size(); ++i) {
      std::vector<double> row{static_cast<double>(i), r.starts[i].cost,
                              static_cast<double>(r.starts[i].iterations), r.starts[i].usable ? 1.0 : 0.0};
      row.insert(row.end(), r.starts[i].start.begin(), r.starts[i].start.end());
      row.insert(row.end(), r.starts[i].end.begin(), r.starts[i].end.end());
      st.row(row);
    }
    st.close();
  }
  {
    std::ostringstream c;
    c << "parameter";
    for (const auto& fp : s.fit.free) c << ',' << s.fit.law->schema()[fp.index].name;
    c << '\n';
    for (std::size_t i = 0; i < s.fit.free.size(); ++i) {
      c << s.fit.law->schema()[s.fit.free[i].index].name;
      for (double v : r.correlation[i]) c << ',' << io::number_text(v);
      c << '\n';
    }
    io::write_text_file(dir.path() / "correlation.csv", c.str());
  }
  const bool curves = write_curves(dir.path(), s.fit, r, table);
  write_fitted_law(dir.path(), s.fit, r, rq);

  nlohmann::json run;
  run["trackdyn_version"] = TRACKDYN_VERSION;
  run["data_file"] = fs::absolute(rq.data).string();
  run["configuration"] = rq.config ? fs::absolute(*rq.config).string() : "(none)";
  run["setup"] = s.resolved;
  run["setup"]["fit"]["objective"] = to_string(s.fit.objective);
  run["setup"]["fit"]["model"] = to_string(s.fit.model);
  run["setup"]["fit"]["damping_weight"] = s.fit.damping_weight;
  run["setup"]["fit"]["starts"] = s.fit.starts;
  run["points"] = table.points.size();
  run["sample_length_m"] =
      table.sample_length ? nlohmann::json(*table.sample_length) : nlohmann::json("per unit length (1 m)");
  run["plugins"] = nlohmann::json::array({plugin::provenance(*s.fit.law)});
  run["goodness_of_fit"] = goodness(r);
  nlohmann::json params = nlohmann::json::object();
  for (const auto& p : r.parameters)
    params[p.name] = {
        {"value", p.value},
        {"free", p.free},
        {"std_error", std::isfinite(p.std_error) ? nlohmann::json(p.std_error) : nlohmann::json(nullptr)}};
  run["parameters"] = params;
  if (s.noise > 0.0) {
    if (!rq.quiet) spdlog::info("fit: noise study, {} draws at {} % relative noise", s.draws, 100 * s.noise);
    const NoiseStudy ns = run_noise(s, table, r, rq.quiet);
    nlohmann::json summary;
    write_noise(dir.path(), s, r, ns, summary);
    run["noise_study"] = {{"relative_noise", s.noise},
                          {"draws", s.draws},
                          {"failed_draws", ns.failed},
                          {"seed", s.noise_seed},
                          {"summary", summary}};
  }
  run["command_line"] = rq.command_line;
  run["timings_s"] = {
      {"total", std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count()}};
  io::write_json(dir.path() / "run.json", run);
  write_figure(dir.path(), table, curves, s.fit.law->name(), rq.figure, rq.quiet);
  dir.commit();

  if (!rq.quiet) {
    std::ostringstream o;
    o << "fit: " << s.fit.law->name() << " on " << table.points.size() << " points: SSR "
      << io::number_text(r.ssr) << ", RMS relative error k_eq " << io::number_text(100 * r.rms_rel_k)
      << " %, c_eq " << io::number_text(100 * r.rms_rel_c) << " %\n";
    const auto schema = s.fit.law->schema();
    for (std::size_t k = 0; k < r.parameters.size(); ++k) {
      const auto& p = r.parameters[k];
      o << "  " << p.name << " = " << plugin::value_text(schema[k], p.value);
      if (schema[k].kind == TD_PARAM_REAL) o << " " << p.unit;
      if (!p.free)
        o << " (fixed)";
      else if (std::isfinite(p.std_error))
        o << "  [" << io::number_text(p.ci_lower) << ", " << io::number_text(p.ci_upper) << "] ("
          << io::number_text(100 * s.fit.confidence) << " %)";
      else if (p.at_bound)
        o << " (at a bound)";
      o << '\n';
    }
    if (!r.identifiable) o << "  note: " << r.identifiability_note << '\n';
    std::fputs(o.str().c_str(), stdout);
  }
  return {s.fit.law->name(), r.ssr, table.points.size()};
}

}  // namespace trackdyn::fit
