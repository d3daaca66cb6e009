#include "commands/diagnose_command.hpp"

#include "diagnose/diagnose.hpp"
#include "diagnose/kramers_kronig.hpp"
#include "figures/diagnose_figures.hpp"
#include "figures/gnuplot.hpp"
#include "fit/law_fit.hpp"
#include "input/csv_reader.hpp"
#include "input/input_error.hpp"
#include "input/reader.hpp"
#include "io/atomic_dir.hpp"
#include "io/csv_writer.hpp"
#include "io/json_file.hpp"
#include "io/text.hpp"
#include "lab/harmonic_test.hpp"
#include "lab/measured_histories.hpp"
#include "lab/measured_table.hpp"
#include "lab/periodic_fit.hpp"
#include "plugin/provenance.hpp"
#include "runner/run_study.hpp"
#include "scenario/scenario.hpp"

#include <spdlog/spdlog.h>
#include <toml++/toml.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#ifndef TRACKDYN_VERSION
#define TRACKDYN_VERSION "0.0.0"
#endif

namespace trackdyn::diagnose {

namespace fs = std::filesystem;

namespace {

std::string exact(double v) { return io::round_trip_text(v); }
std::string pct(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.2f %%", 100.0 * v);
  return b;
}
std::string sci(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

DiagnoseOptions read_options(const DiagnoseRequest& rq, const plugin::Registry& registry,
                             nlohmann::json& resolved) {
  DiagnoseOptions o;
  o.baseline_law = rq.law;
  const auto command_line_noise = [&] {
    if (!rq.stated_noise) return;
    if (!(*rq.stated_noise >= 1e-6 && *rq.stated_noise <= 1.0))
      throw input::InputError("--noise " + io::number_text(*rq.stated_noise) +
                              ": the instrument's relative precision must lie in [1e-06, 1] (0.01 is 1 %)");
    o.noise.stated_k = o.noise.stated_c = *rq.stated_noise;
  };
  if (!rq.config) {
    command_line_noise();
    return o;
  }
  const toml::table doc = input::parse_toml_file(*rq.config, "diagnose configuration");
  const std::string file = rq.config->string();
  input::Reader root({&doc}, "", file);
  root.expect({"description", "diagnose", "baseline"});
  root.text("description", "free text", "", false);
  static const toml::table empty;
  auto dt = root.table("diagnose", false, "decision thresholds");
  input::Reader d = dt ? *dt : input::Reader({&empty}, "diagnose", file);
  o.alpha = d.real("alpha", "1", "significance of a residual test", 1e-2, 1e-12, 0.5);
  o.min_gain = d.real("min_gain", "1", "held-out error reduction needed to name a cause", 0.10, 0.0, 0.99);
  o.min_delta_bic = d.real("min_delta_bic", "1", "BIC reduction needed to name a cause", 10.0, 0.0, 1e6);
  o.max_causes = static_cast<int>(d.integer("max_causes", "causes named at most", 2, 1, 3));
  o.min_effect = d.real("min_effect", "1", "effect (noise units) needed to name a cause without an extension",
                        2.0, 0.0, 1e6);
  o.starts = static_cast<int>(d.integer("starts", "random starts per full-data fit", 4, 0, 100));
  o.seed = static_cast<unsigned long long>(d.integer("seed", "seed of the random starts", 1, 0, 1LL << 62));
  if (d.has("noise"))
    o.noise.stated_k = o.noise.stated_c = d.real(
        "noise", "1", "the instrument's precision, relative (both quantities)", std::nullopt, 1e-6, 1.0);
  if (d.has("noise_k"))
    o.noise.stated_k =
        d.real("noise_k", "1", "the instrument's precision of k_eq, relative", std::nullopt, 1e-6, 1.0);
  if (d.has("noise_c"))
    o.noise.stated_c =
        d.real("noise_c", "1", "the instrument's precision of c_eq, relative", std::nullopt, 1e-6, 1.0);
  command_line_noise();
  o.noise.force_stated =
      d.flag("use_stated_noise", "use the stated precision even where the data give one", false);
  if (o.noise.force_stated && !o.noise.stated_k)
    throw input::InputError(
        file + ": [diagnose] use_stated_noise = true needs noise (or noise_k, or --noise) to be given");
  if (auto gt = d.table("grouping", false, "tolerances that group measured conditions into levels")) {
    o.grouping.frequency =
        gt->real("frequency", "1", "relative tolerance of a frequency level", 0.02, 0.0, 0.5);
    o.grouping.preload = gt->real("preload", "1", "relative tolerance of a preload level", 0.05, 0.0, 0.5);
    o.grouping.amplitude =
        gt->real("amplitude", "1", "relative tolerance of an amplitude level", 0.10, 0.0, 0.5);
    o.grouping.temperature = gt->real("temperature", "K", "tolerance of a temperature level", 1.0, 0.0, 50.0);
    gt->finish({"frequency", "preload", "amplitude", "temperature"});
    resolved["diagnose"]["grouping"] = gt->resolved;
  }
  d.finish({"alpha", "min_gain", "min_delta_bic", "min_effect", "max_causes", "starts", "seed", "noise",
            "noise_k", "noise_c", "use_stated_noise", "grouping"});
  if (!resolved["diagnose"].is_object()) resolved["diagnose"] = nlohmann::json::object();
  for (auto& [k, v] : d.resolved.items()) resolved["diagnose"][k] = v;
  if (auto bt = root.table("baseline", false, "the baseline law's fixed and free parameters")) {
    bt->expect({"parameters", "free"});
    if (bt->has("free")) {
      const plugin::Law& law = registry.find(rq.law);
      std::vector<std::string> names;
      for (const auto& spec : law.schema())
        if (spec.kind == TD_PARAM_REAL) names.emplace_back(spec.name);
      const toml::array* list = bt->node("free") ? bt->node("free")->as_array() : nullptr;
      if (!list || list->empty())
        throw input::InputError(bt->where("free") + "key '" + bt->path("free") +
                                "': a non-empty list of parameter names of '" + rq.law +
                                "' (real parameters)");
      for (const auto& item : *list) {
        const auto* w = item.as_string();
        const std::string name = w ? w->get() : "";
        if (std::find(names.begin(), names.end(), name) == names.end()) {
          const std::string guess = input::closest(name, names);
          throw input::InputError(bt->where("free") + "key '" + bt->path("free") + "': '" + name +
                                  "' is not a real parameter of '" + rq.law + "'" +
                                  (guess.empty() ? "" : " (did you mean '" + guess + "'?)"));
        }
        o.baseline_free.push_back(name);
      }
      bt->consume("free");
      resolved["baseline"]["free"] = o.baseline_free;
    }
    if (auto pt = bt->table("parameters", false, "fixed parameter values")) {
      const plugin::Law& law = registry.find(rq.law);
      std::vector<std::string> names;
      for (const auto& spec : law.schema()) names.emplace_back(spec.name);
      pt->expect(names);
      for (const auto& spec : law.schema()) {
        if (!pt->has(spec.name)) continue;
        if (spec.kind == TD_PARAM_CHOICE) {
          o.baseline_fixed.push_back(
              {spec.name, pt->word(spec.name, spec.doc, io::split(spec.choices, '|'), std::nullopt)});
        } else {
          o.baseline_fixed.push_back({spec.name, exact(pt->real(spec.name, spec.unit, spec.doc, std::nullopt,
                                                                spec.lower, spec.upper))});
        }
      }
      pt->finish(names);
      resolved["baseline"]["parameters"] = pt->resolved;
    }
    bt->finish({"parameters", "free"});
  }
  root.finish({"description", "diagnose", "baseline"});
  return o;
}

const ResidualTest* find_test(const ModelFit& m, Variable v, char q) {
  for (const auto& t : m.tests)
    if (t.variable == v && t.quantity == q) return &t;
  return nullptr;
}

std::string quantity_name(char q) { return q == 'k' ? "k_eq" : q == 'c' ? "c_eq" : "c_eq/k_eq"; }

// The model whose residuals named cause `k` was read from: the baseline, or the extension adopted
// in the round before.
const ModelFit& model_before(const Diagnosis& d, std::size_t k) {
  for (std::size_t j = k; j-- > 0;)
    if (d.named[j].candidate) return d.candidates[*d.named[j].candidate].fit;
  return d.baseline;
}

// The evidence for a named cause in words: the residual tests of its variable, then the extension.
std::string evidence(const Diagnosis& d, std::size_t k) {
  const NamedCause& nc = d.named[k];
  const ModelFit& current = model_before(d, k);
  std::ostringstream o;
  const Variable v = variable_of(nc.cause);
  o << "the " << (&current == &d.baseline ? "baseline's" : "extended model's") << " residuals depend on "
    << to_string(v) << " with the other variables held fixed:";
  for (char q : {'k', 'c', 'l'})
    if (const auto* t = find_test(current, v, q); t && t->testable)
      o << " " << quantity_name(q) << " F = " << sci(t->F) << ", p = " << sci(t->p) << ", effect RMS "
        << pct(t->effect_rms) << (t->marginal ? " (tested alone: confounded with another variable)" : "")
        << ";";
  o << " (noise k_eq " << pct(d.noise.sigma_k) << ", c_eq " << pct(d.noise.sigma_c) << ", " << d.noise.method
    << "; effect " << sci(nc.evidence.effect) << " noise units); " << nc.residual_shape;
  if (nc.candidate) {
    const auto& cs = d.candidates[*nc.candidate];
    o << "; " << cs.fit.spec.id << " (+" << cs.fit.spec.added << " parameters vs the baseline) lowers "
      << "the held-out error on " << to_string(v) << " folds from " << sci(cs.before.error) << " to "
      << sci(cs.after.error) << " noise units (gain " << pct(cs.gain) << "), dBIC " << sci(cs.delta_bic);
  } else {
    o << "; no library extension generalises across its levels ("
      << (nc.best_candidate.empty() ? std::string("none offered for this baseline")
                                    : "best " + nc.best_candidate + ", held-out gain " + pct(nc.best_gain))
      << "): what would capture it: " << nc.suggestion;
  }
  return o.str();
}

// The fitted model as it runs in the time domain: its spec's scenario_overrides applied.
ModelFit for_time_domain(const plugin::Registry& reg, ModelFit m) {
  const auto schema = reg.find(m.spec.law).schema();
  for (const auto& [name, text] : m.spec.scenario_overrides)
    for (std::size_t k = 0; k < schema.size(); ++k)
      if (name == schema[k].name) {
        if (schema[k].kind == TD_PARAM_CHOICE) {
          const auto words = io::split(schema[k].choices, '|');
          m.outcome.values[k] =
              static_cast<double>(std::find(words.begin(), words.end(), text) - words.begin());
        } else {
          const auto v = input::parse_number(text);
          if (!v)
            throw std::runtime_error("model " + m.spec.id + ": scenario override " + name + " = '" + text +
                                     "' is neither a number nor one of the choices");
          m.outcome.values[k] = *v;
        }
      }
  return m;
}

nlohmann::json parameters_json(const plugin::Law& law, const ModelFit& m) {
  nlohmann::json j = nlohmann::json::object();
  const auto schema = law.schema();
  for (std::size_t k = 0; k < schema.size(); ++k) {
    if (schema[k].kind == TD_PARAM_CHOICE)
      j[schema[k].name] = io::split(schema[k].choices, '|')[static_cast<std::size_t>(m.outcome.values[k])];
    else
      j[schema[k].name] = m.outcome.values[k];
  }
  return j;
}

nlohmann::json tests_json(const ModelFit& m) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& t : m.tests)
    a.push_back({{"variable", to_string(t.variable)},
                 {"quantity", quantity_name(t.quantity)},
                 {"F", t.F},
                 {"p", t.p},
                 {"dof_effect", t.dof_effect},
                 {"dof_error", t.dof_error},
                 {"effect_rms_relative", t.effect_rms}});
  return a;
}

nlohmann::json model_json(const plugin::Registry& reg, const ModelFit& m) {
  const plugin::Law& law = reg.find(m.spec.law);
  nlohmann::json free = nlohmann::json::array();
  for (const auto& f : m.spec.free) free.push_back(f);
  return {{"id", m.spec.id},
          {"law", m.spec.law},
          {"parameters", parameters_json(law, m)},
          {"free", free},
          {"chi2", m.chi2},
          {"bic", m.bic},
          {"rms_relative_k", m.outcome.rms_rel_k},
          {"rms_relative_c", m.outcome.rms_rel_c},
          {"identifiable", m.outcome.identifiable},
          {"residual_tests", tests_json(m)},
          {"plugin", plugin::provenance(law)}};
}

nlohmann::json heldout_json(const HeldOut& h) {
  return {{"folds_by", to_string(h.variable)},
          {"error_noise_units", h.error},
          {"relative_rms_k", h.rel_k},
          {"relative_rms_c", h.rel_c},
          {"fold_errors", h.fold_error}};
}

std::string law_snippet(const plugin::Registry& reg, const ModelFit& fitted, const std::string& header) {
  const ModelFit m = for_time_domain(reg, fitted);
  const plugin::Law& law = reg.find(m.spec.law);
  const auto schema = law.schema();
  std::ostringstream o;
  o << header << "[foundation]\ntype = \"nodal\"\nlaw = \"" << law.name() << "\"\n[foundation.parameters]\n";
  for (std::size_t k = 0; k < schema.size(); ++k) {
    const bool free = std::find(m.spec.free.begin(), m.spec.free.end(), schema[k].name) != m.spec.free.end();
    o << schema[k].name << " = " << plugin::value_text(schema[k], m.outcome.values[k]) << "  # "
      << schema[k].unit << (free ? ", fitted" : "") << '\n';
  }
  return o.str();
}

std::vector<double> distinct(const lab::MeasuredTable& t, std::optional<double> lab::MeasuredPoint::*field) {
  std::vector<double> v;
  for (const auto& p : t.points)
    if ((p.*field) && std::none_of(v.begin(), v.end(),
                                   [&](double x) { return std::abs(x - *(p.*field)) <= 1e-9 * std::abs(x); }))
      v.push_back(*(p.*field));
  std::sort(v.begin(), v.end());
  return v;
}

void write_residuals(const fs::path& dir, const Diagnosis& d, const lab::MeasuredTable& t) {
  io::CsvWriter csv(
      dir / "residuals.csv",
      {"row", "frequency_Hz", "preload_N", "amplitude", "temperature_C", "k_eq_measured_N_per_m2",
       "k_eq_baseline_N_per_m2", "k_eq_extended_N_per_m2", "c_eq_measured_Ns_per_m2",
       "c_eq_baseline_Ns_per_m2", "c_eq_extended_Ns_per_m2", "log_residual_k_baseline",
       "log_residual_c_baseline", "log_residual_k_extended", "log_residual_c_extended", "z_k_baseline",
       "z_c_baseline", "z_k_extended", "z_c_extended"},
      {"log residual = ln(measured/model); z = log residual / noise level (sigma_k = " +
           io::number_text(d.noise.sigma_k) + ", sigma_c = " + io::number_text(d.noise.sigma_c) + ", " +
           d.noise.method + ")",
       "amplitude: N (force control) or m (displacement control), as in the data"});
  const double nan = std::nan("");
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    const auto& p = t.points[i];
    const double bk = d.baseline.rk[i], bc = d.baseline.rc[i];
    const double ek = d.extended ? d.extended->rk[i] : nan, ec = d.extended ? d.extended->rc[i] : nan;
    csv.row({static_cast<double>(p.row), p.frequency, p.preload.value_or(nan), p.amplitude.value_or(nan),
             p.temperature.value_or(nan), p.k_eq, p.k_eq * std::exp(-bk), p.k_eq * std::exp(-ek), p.c_eq,
             p.c_eq * std::exp(-bc), p.c_eq * std::exp(-ec), bk, bc, ek, ec, bk / d.noise.sigma_k,
             bc / d.noise.sigma_c, ek / d.noise.sigma_k, ec / d.noise.sigma_c});
  }
  csv.close();
}

void write_tests(const fs::path& dir, const Diagnosis& d) {
  std::ostringstream o;
  o << "model,variable,quantity,F,p,dof_effect,dof_error,effect_rms_relative\n";
  const auto rows = [&](const std::string& name, const ModelFit& m) {
    for (const auto& t : m.tests)
      o << name << ',' << to_string(t.variable) << ',' << quantity_name(t.quantity) << ','
        << io::number_text(t.F) << ',' << io::number_text(t.p) << ',' << t.dof_effect << ',' << t.dof_error
        << ',' << io::number_text(t.effect_rms) << '\n';
  };
  rows("baseline", d.baseline);
  if (d.extended) rows("extended", *d.extended);
  io::write_text_file(dir / "residual_tests.csv", o.str());
}

void write_candidates(const fs::path& dir, const Diagnosis& d) {
  std::ostringstream o;
  o << "round,cause,model,law,added_parameters,variable_systematic,heldout_before,heldout_after,gain,"
       "heldout_relative_k_before,heldout_relative_k_after,heldout_relative_c_before,heldout_relative_c_"
       "after,"
       "bic,delta_bic,named,verdict\n";
  for (const auto& c : d.candidates) {
    std::string verdict = c.verdict;
    std::replace(verdict.begin(), verdict.end(), ',', ';');
    o << c.round << ',' << to_string(c.cause) << ',' << c.fit.spec.id << ',' << c.fit.spec.law << ','
      << c.fit.n_free - d.baseline.n_free << ',' << (c.variable_systematic ? 1 : 0) << ','
      << io::number_text(c.before.error) << ',' << io::number_text(c.after.error) << ','
      << io::number_text(c.gain) << ',' << io::number_text(c.before.rel_k) << ','
      << io::number_text(c.after.rel_k) << ',' << io::number_text(c.before.rel_c) << ','
      << io::number_text(c.after.rel_c) << ',' << io::number_text(c.fit.bic) << ','
      << io::number_text(c.delta_bic) << ',' << (c.named ? 1 : 0) << ",\"" << verdict << "\"\n";
  }
  io::write_text_file(dir / "candidates.csv", o.str());
}

// Curves on a frequency grid for every preload and the extreme amplitudes.
void write_curves(const fs::path& dir, const Diagnosis& d, const lab::MeasuredTable& t,
                  const plugin::Registry& reg) {
  const double L = t.sample_length.value_or(1.0);
  double fmin = HUGE_VAL, fmax = 0.0;
  for (const auto& p : t.points) fmin = std::min(fmin, p.frequency), fmax = std::max(fmax, p.frequency);
  std::vector<double> preloads = distinct(t, &lab::MeasuredPoint::preload);
  std::vector<double> amps = distinct(t, &lab::MeasuredPoint::amplitude);
  if (preloads.empty()) preloads.push_back(std::nan(""));
  if (amps.size() > 2) amps = {amps.front(), amps.back()};
  if (amps.empty()) amps.push_back(std::nan(""));
  const bool force = t.points.front().force_amplitude;
  io::CsvWriter csv(dir / "curves.csv",
                    {"preload_N", "amplitude", "frequency_Hz", "k_eq_baseline_N_per_m2",
                     "c_eq_baseline_Ns_per_m2", "k_eq_extended_N_per_m2", "c_eq_extended_Ns_per_m2"});
  const auto b = reg.find(d.baseline.spec.law).create(d.baseline.outcome.values);
  std::shared_ptr<plugin::LawInstance> e;
  if (d.extended) e = reg.find(d.extended->spec.law).create(d.extended->outcome.values);
  for (double P : preloads)
    for (double A : amps)
      for (int i = 0; i <= 60; ++i) {
        lab::MeasuredPoint p;
        p.frequency = fmin * std::pow(fmax / fmin, i / 60.0);
        if (std::isfinite(P)) p.preload = P;
        if (std::isfinite(A)) p.amplitude = A;
        p.force_amplitude = force;
        // A model with a temperature shift is drawn at its reference temperature (the master
        // curve's; data.png and master_curve.png show the isotherms).
        if (d.extended && d.extended->outcome.shift.active())
          p.temperature = d.extended->outcome.shift.reference;
        if (d.baseline.outcome.shift.active()) p.temperature = d.baseline.outcome.shift.reference;
        const auto mb = fit::analytic_point(*b, p, L, d.baseline.outcome.shift);
        const auto me = e ? fit::analytic_point(*e, p, L, d.extended->outcome.shift)
                          : fit::PointModel{std::nan(""), std::nan("")};
        csv.row({P, A, p.frequency, mb.k_eq, mb.c_eq, me.k_eq, me.c_eq});
      }
  csv.close();
}

std::string residual_map_script(const Diagnosis& d) {
  std::ostringstream g;
  const std::size_t nv = d.variables.size();
  g << "# Residual map: log residual / noise of k_eq (top) and c_eq (bottom) against every test variable;\n"
       "# baseline (red) and extended (blue). Written by `trackdyn diagnose`; redraw: gnuplot "
       "residual_map.gp\n"
    << "set terminal pngcairo size " << 360 * nv << ",640 font 'Sans,9'\nset output 'residual_map.png'\n"
    << "set datafile separator ','\nset grid\nset key font ',8' top right\n"
    << "set multiplot layout 2," << nv << " title 'trackdyn diagnose: residuals in noise units ("
    << d.noise.method << " noise: k " << pct(d.noise.sigma_k) << ", c " << pct(d.noise.sigma_c)
    << ")' noenhanced\n";
  const std::map<Variable, std::pair<int, std::string>> col{
      {Variable::frequency, {2, "frequency (Hz)"}},
      {Variable::preload, {3, "preload (kN)"}},
      {Variable::amplitude, {4, d.force_amplitude ? "amplitude (N)" : "amplitude (m)"}},
      {Variable::temperature, {5, "temperature (C)"}}};
  for (int row = 0; row < 2; ++row)
    for (const auto& v : d.variables) {
      const auto& [c, label] = col.at(v.variable);
      const std::string x = v.variable == Variable::preload ? "($3/1e3)" : "" + std::to_string(c);
      g << log_axis(v) << "set xlabel '" << label << "'\nset ylabel '" << (row == 0 ? "k_{eq}" : "c_{eq}")
        << " log residual / noise'\n"
        << "plot 'residuals.csv' skip 3 using " << x << ":" << (row == 0 ? 16 : 17)
        << " with points pt 7 ps 0.6 lc rgb '#c0392b' title 'baseline'";
      if (d.extended)
        g << ", '' skip 3 using " << x << ":" << (row == 0 ? 18 : 19)
          << " with points pt 6 ps 0.6 lc rgb '#2e86c1' title 'extended'";
      g << ", 0 with lines lc rgb 'black' notitle\n";
    }
  g << "unset multiplot\n";
  return g.str();
}

std::string curves_script(const Diagnosis& d, const lab::MeasuredTable& t) {
  std::vector<double> preloads = distinct(t, &lab::MeasuredPoint::preload);
  std::vector<double> amps = distinct(t, &lab::MeasuredPoint::amplitude);
  if (preloads.empty()) preloads.push_back(std::nan(""));
  if (amps.size() > 2) amps = {amps.front(), amps.back()};
  double fmin = HUGE_VAL, fmax = 0.0;
  for (const auto& p : t.points) fmin = std::min(fmin, p.frequency), fmax = std::max(fmax, p.frequency);
  std::ostringstream g;
  g << "# Measured (points) vs baseline (red) and extended (blue) k_eq and c_eq against frequency, one "
       "column\n"
       "# per preload; smallest amplitude solid, largest dashed. Redraw: gnuplot curves.gp\n"
    << "set terminal pngcairo size " << std::max<std::size_t>(500, 360 * preloads.size())
    << ",700 font 'Sans,9'\nset output 'curves.png'\nset datafile separator ','\nset grid\nset logscale x\n"
    << "set xrange [" << exact(fmin / 1.15) << ":" << exact(fmax * 1.15) << "]\n"
    << "set key font ',7'\nset multiplot layout 2," << preloads.size()
    << " title 'trackdyn diagnose: measured vs baseline vs extended' noenhanced\n";
  const auto sel = [](double v, int col) {
    return std::isfinite(v)
               ? "(abs($" + std::to_string(col) + "-" + exact(v) + ")<=1e-6*abs(" + exact(v) + ")"
               : "(1";
  };
  for (int row = 0; row < 2; ++row)
    for (double P : preloads) {
      g << "set title '"
        << (std::isfinite(P) ? "preload " + io::number_text(P / 1e3) + " kN" : std::string("")) << "'\n"
        << "set xlabel 'frequency (Hz)'\nset ylabel '" << (row == 0 ? "k_{eq} (MN/m^2)" : "c_{eq} (MN s/m^2)")
        << "'\nplot 'residuals.csv' skip 3 using (" << sel(P, 3) << ")?$2:1/0):($" << (row == 0 ? 6 : 9)
        << "/1e6) with points pt 7 ps 0.5 lc rgb 'black' title 'measured'";
      for (std::size_t a = 0; a < std::max<std::size_t>(1, amps.size()); ++a) {
        const double A = amps.empty() ? std::nan("") : amps[a];
        const std::string cond = sel(P, 1) + "&&" + (std::isfinite(A) ? sel(A, 2).substr(1) : "1");
        const std::string dash = a == 0 ? "" : " dt 2";
        const std::string lab = std::isfinite(A) ? " A=" + io::number_text(A) : "";
        g << ", 'curves.csv' skip 1 using (" << cond << ")?$3:1/0):($" << (row == 0 ? 4 : 5)
          << "/1e6) with lines lw 2 lc rgb '#c0392b'" << dash << " title 'baseline" << lab << "'";
        if (d.extended)
          g << ", 'curves.csv' skip 1 using (" << cond << ")?$3:1/0):($" << (row == 0 ? 6 : 7)
            << "/1e6) with lines lw 2 lc rgb '#2e86c1'" << dash << " title 'extended" << lab << "'";
      }
      g << "\n";
    }
  g << "unset multiplot\n";
  return g.str();
}

// ---- time histories: loops ---------------------------------------------------------------------

struct LoopShape {
  std::size_t test = 0;
  double frequency = 0, preload = 0, amplitude = 0;
  double distortion[3] = {0, 0, 0};  // measured, baseline, extended: higher-harmonic share of the response
  double energy[3] = {0, 0, 0};      // J per cycle
};

// Higher-harmonic content of the response signal (the one not controlled): sqrt(res_1^2 - res_H^2)
// / rms of the first harmonic, so measurement noise (left by both fits) does not count.
double distortion(std::span<const double> t, std::span<const double> u, std::span<const double> f,
                  double freq, bool force_control) {
  lab::PeriodicFitOptions one, many;
  one.harmonics = 1;
  one.peak_to_peak = many.peak_to_peak = false;
  const auto q1 = lab::fit_periodic(t, u, f, freq, one);
  const auto qh = lab::fit_periodic(t, u, f, freq, many);
  const double r1 = force_control ? q1.displacement_rms_residual : q1.force_rms_residual;
  const double rh = force_control ? qh.displacement_rms_residual : qh.force_rms_residual;
  const double a1 = std::abs(force_control ? q1.U1 : q1.F1) / std::sqrt(2.0);
  return std::sqrt(std::max(0.0, r1 * r1 - rh * rh)) / a1;
}

// One test per condition (the first replicate), the most distorted measured loops first.
std::vector<LoopShape> distinct_conditions(const std::vector<LoopShape>& shapes) {
  std::vector<LoopShape> out;
  for (const auto& s : shapes)
    if (std::none_of(out.begin(), out.end(), [&](const LoopShape& o) {
          return o.frequency == s.frequency && o.preload == s.preload && o.amplitude == s.amplitude;
        }))
      out.push_back(s);
  std::sort(out.begin(), out.end(),
            [](const auto& a, const auto& b) { return a.distortion[0] > b.distortion[0]; });
  return out;
}

std::vector<LoopShape> write_loops(const fs::path& dir, const Diagnosis& d, const lab::ExtractedHistories& h,
                                   const plugin::Registry& reg, bool render, bool quiet) {
  std::vector<LoopShape> shapes;
  const double L = h.index.sample_length.value_or(1.0);
  const ModelFit* models[2] = {&d.baseline, d.extended ? &*d.extended : nullptr};
  // Replicates share their condition: each model's loop is run once per condition.
  using Key = std::tuple<int, double, double, double>;
  std::map<Key, lab::HarmonicResult> runs;
  const auto window = [](const lab::ExtractedTest& et, const std::vector<double>& x) {
    return std::span<const double>(x.data() + et.window.first, et.window.count);
  };
  for (const auto& et : h.tests) {
    const lab::History hist = lab::read_history(et.test.file);
    const auto t = window(et, hist.t), u = window(et, hist.u), f = window(et, hist.f);
    LoopShape s;
    s.test = et.test.index;
    s.frequency = et.test.frequency;
    s.preload = et.test.preload.value_or(0.0);
    s.amplitude = et.test.amplitude.value_or(0.0);
    const bool force = et.test.force_amplitude;
    s.distortion[0] = distortion(t, u, f, s.frequency, force);
    s.energy[0] = et.q.loop_energy;
    for (int m = 0; m < 2; ++m) {
      if (!models[m] || !et.test.amplitude) {
        s.distortion[m + 1] = s.energy[m + 1] = std::nan("");
        continue;
      }
      const Key key{m, s.frequency, s.preload, s.amplitude};
      auto hit = runs.find(key);
      if (hit == runs.end()) {
        const auto inst = reg.find(models[m]->spec.law).create(models[m]->outcome.values);
        lab::HarmonicTest ht;
        ht.sample_length = L;
        ht.preload = s.preload;
        ht.amplitude = s.amplitude;
        ht.control = force ? lab::Control::force : lab::Control::displacement;
        ht.frequency = s.frequency;
        ht.shift = models[m]->outcome.shift;
        ht.temperature = et.test.temperature.value_or(20.0);
        ht.steady_tolerance = 1e-6;
        ht.preload_hold = std::max(2.0, 10.0 / s.frequency);
        hit = runs.emplace(key, lab::run_harmonic_test(*inst, ht)).first;
      }
      const auto& r = hit->second;
      s.distortion[m + 1] = distortion(r.t, r.u, r.f, s.frequency, force);
      s.energy[m + 1] = r.loop_energy;
    }
    shapes.push_back(s);
  }
  io::CsvWriter shape(
      dir / "loop_shape.csv",
      {"test", "frequency_Hz", "preload_N", "amplitude", "distortion_measured", "distortion_baseline",
       "distortion_extended", "loop_energy_measured_J", "loop_energy_baseline_J", "loop_energy_extended_J"},
      {"distortion: higher-harmonic RMS of the response signal / its first-harmonic RMS (noise "
       "excluded: what 9 harmonics explain beyond 1)"});
  for (const auto& s : shapes)
    shape.row({static_cast<double>(s.test), s.frequency, s.preload, s.amplitude, s.distortion[0],
               s.distortion[1], s.distortion[2], s.energy[0], s.energy[1], s.energy[2]});
  shape.close();
  // loops.csv: one whole cycle of each shown test (up to 6 conditions, the most distorted first).
  std::vector<LoopShape> order = distinct_conditions(shapes);
  if (order.size() > 6) order.resize(6);
  io::CsvWriter loops(
      dir / "loops.csv", {"test", "source", "displacement_m", "force_N"},
      {"source: 0 measured, 1 baseline, 2 extended; per sample, mean removed, the last cycle"});
  const auto last_cycle = [&loops](double test, double source, std::span<const double> t,
                                   std::span<const double> u, std::span<const double> f, double frequency) {
    double mu = 0, mf = 0;
    const double n = static_cast<double>(t.size());
    for (std::size_t k = 0; k < t.size(); ++k) mu += u[k] / n, mf += f[k] / n;
    for (std::size_t k = 0; k < t.size(); ++k)
      if (t[k] >= t.back() - 1.0 / frequency) loops.row({test, source, u[k] - mu, f[k] - mf});
  };
  for (const auto& s : order) {
    const auto& et =
        *std::find_if(h.tests.begin(), h.tests.end(), [&](const auto& e) { return e.test.index == s.test; });
    const lab::History hist = lab::read_history(et.test.file);
    last_cycle(static_cast<double>(s.test), 0.0, window(et, hist.t), window(et, hist.u), window(et, hist.f),
               s.frequency);
    for (int m = 0; m < 2; ++m)
      if (const auto hit = runs.find(Key{m, s.frequency, s.preload, s.amplitude}); hit != runs.end())
        last_cycle(static_cast<double>(s.test), m + 1.0, hit->second.t, hit->second.u, hit->second.f,
                   s.frequency);
  }
  loops.close();
  const std::size_t cols = std::min<std::size_t>(3, order.size());
  const std::size_t rows = (order.size() + cols - 1) / cols;
  std::ostringstream g;
  g << "# Measured (black) vs baseline (red) and extended (blue) force-displacement loops (mean removed),\n"
       "# the tests with the most distorted measured loops. Redraw: gnuplot loops.gp\n"
    << "set terminal pngcairo size " << 380 * cols << "," << 330 * rows
    << " font 'Sans,9'\nset output 'loops.png'\nset datafile separator ','\nset grid\nset key font ',7' top "
       "left\n"
    << "set multiplot layout " << rows << "," << cols << " title 'trackdyn diagnose: loops' noenhanced\n";
  for (const auto& s : order) {
    g << "set title 'test " << s.test << ": " << io::number_text(s.frequency) << " Hz, "
      << io::number_text(s.preload / 1e3) << " kN, A " << io::number_text(s.amplitude)
      << "' noenhanced\nset xlabel 'displacement (mm)'\nset ylabel 'force (kN)'\n"
      << "plot 'loops.csv' skip 2 using ($1==" << s.test
      << "&&$2==0?$3*1e3:1/0):($4/1e3) with points pt 7 ps 0.2 "
      << "lc rgb 'black' title 'measured', '' skip 2 using ($1==" << s.test
      << "&&$2==1?$3*1e3:1/0):($4/1e3) with lines lw 2 lc rgb '#c0392b' title 'baseline'";
    if (d.extended)
      g << ", '' skip 2 using ($1==" << s.test
        << "&&$2==2?$3*1e3:1/0):($4/1e3) with lines lw 2 lc rgb '#2e86c1' title 'extended'";
    g << "\n";
  }
  g << "unset multiplot\n";
  if (!order.empty()) figures::render_gnuplot(dir, "loops", g.str(), render, quiet);
  return shapes;
}

// ---- the passage with the baseline and the extended law ---------------------------------------

struct Passage {
  std::vector<std::string> metrics;
  std::vector<double> baseline, extended;
};

toml::table law_table(const plugin::Registry& reg, const ModelFit& fitted, const toml::table& foundation) {
  const ModelFit m = for_time_domain(reg, fitted);
  toml::table f = foundation;
  f.erase("law");
  f.erase("parameters");
  f.erase("stiffness");
  f.erase("damping");
  f.insert_or_assign("type", "nodal");
  f.insert_or_assign("law", m.spec.law);
  toml::table params;
  const auto schema = reg.find(m.spec.law).schema();
  for (std::size_t k = 0; k < schema.size(); ++k) {
    if (schema[k].kind == TD_PARAM_CHOICE)
      params.insert(schema[k].name,
                    io::split(schema[k].choices, '|')[static_cast<std::size_t>(m.outcome.values[k])]);
    else
      params.insert(schema[k].name, m.outcome.values[k]);
  }
  f.insert_or_assign("parameters", std::move(params));
  return f;
}

Passage run_passage(const fs::path& dir, const fs::path& scenario_file, const Diagnosis& d,
                    const plugin::Registry& reg, const DiagnoseRequest& rq) {
  // Validate the user's scenario first, so its errors point at its own lines.
  const scenario::Study user = scenario::load_study(scenario_file, reg);
  if (user.has_variants)
    throw input::InputError(scenario_file.string() +
                            ": --scenario needs a single scenario (this one has [[variants]]); the diagnosis "
                            "runs it with the baseline and with the extended law as two variants");
  toml::table doc = input::parse_toml_file(scenario_file, "scenario");
  const toml::table foundation = doc["foundation"].as_table() ? *doc["foundation"].as_table() : toml::table{};
  const ModelFit& ext = *d.extended;
  {
    toml::table extended = doc;
    extended.insert_or_assign("foundation", law_table(reg, ext, foundation));
    std::ofstream o(dir / "extended_scenario.toml");
    o << "# " << scenario_file.filename().string() << " with the extended law fitted by `trackdyn diagnose` ("
      << ext.spec.law << "). Comments of the original are not kept.\n"
      << extended << '\n';
    o.close();
    if (!o) throw io::write_failed(dir / "extended_scenario.toml");
  }
  toml::table study = doc;
  study.erase("foundation");
  toml::array variants;
  for (int k = 0; k < 2; ++k) {
    toml::table v;
    v.insert("name", k == 0 ? "baseline" : "extended");
    v.insert("foundation", law_table(reg, k == 0 ? d.baseline : ext, foundation));
    variants.push_back(std::move(v));
  }
  study.insert_or_assign("variants", std::move(variants));
  const fs::path study_file = dir / "passage_study.toml";
  {
    std::ofstream o(study_file);
    o << "# " << scenario_file.filename().string() << " run with the baseline and the extended law fitted by "
      << "`trackdyn diagnose` (two variants).\n"
      << study << '\n';
    o.close();
    if (!o) throw io::write_failed(study_file);
  }
  const scenario::Study s = scenario::load_study(study_file, reg);
  runner::RunOptions ro;
  ro.out = dir / "passage";
  ro.quiet = rq.quiet;
  ro.command_line = rq.command_line;
  const runner::StudyResult r = runner::run_study(s, ro);
  Passage p;
  for (const auto& [key, value] : r.metrics[0].items())
    if (value.is_number() && r.metrics[1].contains(key) && r.metrics[1][key].is_number()) {
      p.metrics.push_back(key);
      p.baseline.push_back(value.get<double>());
      p.extended.push_back(r.metrics[1][key].get<double>());
    }
  std::ostringstream o;
  o << "metric,baseline,extended,relative_change\n";
  for (std::size_t i = 0; i < p.metrics.size(); ++i)
    o << p.metrics[i] << ',' << io::number_text(p.baseline[i]) << ',' << io::number_text(p.extended[i]) << ','
      << io::number_text(p.baseline[i] != 0.0 ? p.extended[i] / p.baseline[i] - 1.0 : std::nan("")) << '\n';
  io::write_text_file(dir / "passage_comparison.csv", o.str());
  return p;
}

// ---- report ------------------------------------------------------------------------------------

// Kramers-Kronig consistency of the storage and loss parts (diagnose/kramers_kronig.hpp).
std::string consistency_section(const TableConsistency& kk, const lab::MeasuredTable& t) {
  std::ostringstream o;
  o << "\n## Consistency of storage and loss (Kramers-Kronig)\n\n";
  if (!kk.applicable) {
    o << "Not checked: " << kk.reason << ".\n";
    return o.str();
  }
  o << "Per frequency sweep, one non-negative relaxation spectrum (a generalised Maxwell body, causal "
       "by construction) is fitted to the "
    << (t.quantity == "modulus" ? "storage and loss moduli" : "storage (k_eq) and loss (w c_eq) parts")
    << " together; where both are the transforms of each other it fits them to their noise. Flagged "
       "**not consistent** when the misfit exceeds "
    << io::number_text(kMaxZ) << " noise units and " << pct(kMinDeviation)
    << " (inertia or a resonance, a phase offset or a wrong phase sign, rate-independent hysteresis). "
       "\"From storage\" is the classic transform, the loss predicted from the storage alone, with the "
       "spread "
       "the storage noise alone gives it; the baseline's and the final model's own K* are compared too. "
    << kk.flagged() << " of " << kk.series.size() << " series flagged.\n\n"
    << "| series | points | w (rad/s) | storage dev. | loss dev. | z | verdict | loss from storage (spread) "
       "| "
       "baseline: storage, loss | final: storage, loss |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : kk.series) {
    const auto& c = s.check;
    o << "| " << s.label << " | " << c.points << " | " << io::number_text(c.omega_min) << "-"
      << io::number_text(c.omega_max) << " | " << pct(c.storage_rms) << " | " << pct(c.loss_rms) << " | "
      << io::number_text(c.z) << " | " << (c.consistent ? "consistent" : "**not consistent**") << " | "
      << pct(c.predicted_rms) << " (" << pct(c.predicted_spread) << ") | " << pct(s.baseline_storage_rms)
      << ", " << pct(s.baseline_loss_rms) << " | " << pct(s.final_storage_rms) << ", "
      << pct(s.final_loss_rms) << " |\n";
  }
  return o.str();
}

nlohmann::json consistency_json(const TableConsistency& kk) {
  nlohmann::json j = {{"applicable", kk.applicable},
                      {"method",
                       "non-negative relaxation spectrum fitted to storage and loss together (Lawson-Hanson "
                       "NNLS); loss also predicted from the storage alone"},
                      {"threshold", {{"z", kMaxZ}, {"min_deviation", kMinDeviation}}},
                      {"flagged", kk.flagged()},
                      {"series", nlohmann::json::array()}};
  if (!kk.applicable) j["reason"] = kk.reason;
  for (const auto& s : kk.series)
    j["series"].push_back({{"series", s.label},
                           {"points", s.check.points},
                           {"omega_min_rad_per_s", s.check.omega_min},
                           {"omega_max_rad_per_s", s.check.omega_max},
                           {"storage_rms_relative", s.check.storage_rms},
                           {"loss_rms_relative", s.check.loss_rms},
                           {"z", s.check.z},
                           {"consistent", s.check.consistent},
                           {"loss_from_storage_rms_relative", s.check.predicted_rms},
                           {"loss_from_storage_spread", s.check.predicted_spread},
                           {"baseline_storage_rms_relative", s.baseline_storage_rms},
                           {"baseline_loss_rms_relative", s.baseline_loss_rms},
                           {"final_storage_rms_relative", s.final_storage_rms},
                           {"final_loss_rms_relative", s.final_loss_rms}});
  return j;
}

std::string report(const Diagnosis& d, const lab::MeasuredTable& t, const DiagnoseRequest& rq,
                   const plugin::Registry& reg, const std::vector<LoopShape>& loops,
                   const std::optional<Passage>& passage, bool figures,
                   const std::vector<std::string>& data_figures, const TableConsistency& kk) {
  std::ostringstream o;
  o << "# Diagnosis of `" << d.baseline.spec.law << "` on " << rq.data.filename().string() << "\n\n";
  o << "**Cause: `" << d.cause() << "`**";
  if (d.named.size() > 1) {
    o << " (named causes, strongest first:";
    for (const auto& nc : d.named) o << " `" << to_string(nc.cause) << "`";
    o << ")";
  }
  o << ".\n\n## Data\n\n" << t.points.size() << " tests from `" << rq.data.string() << "`";
  if (t.sample_length)
    o << " (sample length " << io::number_text(*t.sample_length) << " m; values per unit length)";
  o << ". Variables that vary:\n\n";
  for (const auto& v : d.variables) {
    o << "- " << to_string(v.variable) << ": " << v.values.size() << " levels (";
    for (std::size_t i = 0; i < v.values.size(); ++i) o << (i ? ", " : "") << io::number_text(v.values[i]);
    o << ")\n";
  }
  // What the reader did to the data (lab/measured_table.hpp): geometry, conversions, windows, rejections.
  const std::pair<const char*, const std::vector<std::string>*> read_lists[] = {
      {"conversion", &t.conversions},
      {"window", &t.trimmed},
      {"rejected", &t.rejected},
      {"warning", &t.warnings}};
  if (!t.geometry.empty() || !t.conversions.empty() || !t.trimmed.empty() || !t.rejected.empty() ||
      !t.warnings.empty()) {
    o << "\nAs read" << (t.geometry.empty() ? std::string() : ": " + t.geometry) << ".\n\n";
    for (const auto& [what, list] : read_lists)
      for (const auto& s : *list) o << "- " << what << ": " << s << "\n";
  }
  o << "\nNoise (relative, one standard deviation): k_eq " << pct(d.noise.sigma_k) << ", c_eq "
    << pct(d.noise.sigma_c) << ", estimated from " << d.noise.detail
    << ". Every residual below is ln(measured/model) divided by this noise; the fits use the same weighting "
       "(log objective, damping weight "
    << io::number_text(d.damping_weight) << ").\n\n";
  for (const auto& n : d.notes) o << "- Note: " << n << "\n";
  if (figures)
    for (const auto& f : data_figures) o << "\n![" << f.substr(0, f.size() - 4) << "](" << f << ")\n";
  o << "\n## What the baseline gets wrong\n\n`" << d.baseline.spec.law << "` fitted (free:";
  for (const auto& f : d.baseline.spec.free) o << " " << f;
  o << "): RMS relative error k_eq " << pct(d.baseline.outcome.rms_rel_k) << ", c_eq "
    << pct(d.baseline.outcome.rms_rel_c) << ".\n\n";
  o << "Residual tests (does the residual move with one variable while the others are held fixed? F-test of "
       "that variable's level effects in an additive model of the residuals):\n\n"
       "| variable | quantity | F | p | level effects RMS | baseline verdict |";
  if (d.extended) o << " extended: p |";
  o << "\n|---|---|---|---|---|---|" << (d.extended ? "---|" : "") << "\n";
  for (const auto& tt : d.baseline.tests) {
    o << "| " << to_string(tt.variable) << " | " << quantity_name(tt.quantity) << " | " << sci(tt.F) << " | "
      << sci(tt.p) << " | " << pct(tt.effect_rms) << " | "
      << (!tt.testable          ? "untestable"
          : tt.p < d.test_level ? "**systematic**"
                                : "within noise")
      << (tt.marginal ? " (alone: confounded)" : "") << " |";
    if (d.extended)
      if (const auto* e = find_test(*d.extended, tt.variable, tt.quantity)) o << " " << sci(e->p) << " |";
    o << "\n";
  }
  if (figures) o << "\n![residual map](residual_map.png)\n";
  o << consistency_section(kk, t);
  o << "\n## Candidate extensions\n\nEach cause is tried with the library's extensions, fitted to all the "
       "data "
       "and scored on held-out data (cross-validation leaving out one level of the cause's variable at a "
       "time; "
       "error in noise units, 1 = as good as the noise) and by BIC.\n\n"
       "| round | cause | model | added parameters | held-out before | after | gain | dBIC | verdict |\n"
       "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : d.candidates)
    o << "| " << c.round << " | " << to_string(c.cause) << " | `" << c.fit.spec.id << "` | "
      << c.fit.spec.added << " | " << sci(c.before.error) << " | " << sci(c.after.error) << " | "
      << pct(c.gain) << " | " << sci(c.delta_bic) << " | " << (c.named ? "**named**" : c.verdict) << " |\n";
  if (d.extended) {
    const auto& e = *d.extended;
    o << "\n## The extension\n\n`" << e.spec.law << "`, fitted (RMS relative error k_eq "
      << pct(e.outcome.rms_rel_k) << ", c_eq " << pct(e.outcome.rms_rel_c)
      << "). Paste-ready in `extended_law.toml`:\n\n```toml\n"
      << law_snippet(reg, e, "") << "```\n\n## The gain\n\n";
    for (std::size_t k = 0; k < d.named.size(); ++k) {
      if (!d.named[k].candidate) continue;
      const auto& c = d.candidates[*d.named[k].candidate];
      o << "- `" << to_string(c.cause) << "`: held-out error " << sci(c.before.error) << " -> "
        << sci(c.after.error) << " noise units (gain " << pct(c.gain) << "); relative RMS k_eq "
        << pct(c.before.rel_k) << " -> " << pct(c.after.rel_k) << ", c_eq " << pct(c.before.rel_c) << " -> "
        << pct(c.after.rel_c) << ". Evidence: " << evidence(d, k) << ".\n";
    }
    if (figures) o << "\n![curves](curves.png)\n";
  }
  bool unexplained = false;
  for (const auto& nc : d.named) unexplained |= !nc.candidate;
  if (unexplained) {
    o << "\n## Causes the library has no law for\n\n";
    for (std::size_t k = 0; k < d.named.size(); ++k)
      if (!d.named[k].candidate)
        o << "- `" << to_string(d.named[k].cause) << "`: " << evidence(d, k) << ".\n";
  }
  if (d.named.empty()) {
    std::string doubtful;
    for (const auto& ev : d.evidence)
      if (ev.systematic && doubtful.find(to_string(ev.variable)) == std::string::npos)
        doubtful += (doubtful.empty() ? "" : ", ") + std::string(to_string(ev.variable));
    if (doubtful.empty())
      o << "\n## Verdict\n\nNo variable moves the residual beyond the noise: the baseline stands for these "
           "data.\n";
    else
      o << "\n## Verdict\n\nNo cause is named. The residual moves with " << doubtful
        << " beyond the estimated noise, but no extension gains on held-out data and the trend does not "
           "stand "
           "out from the residuals' own scatter (notes above): the noise estimate may be low. Replicates or "
           "the "
           "instrument's precision (`--noise`) would settle it.\n";
  }
  // What each variable's test could see in the last round: a variable within noise is stated with
  // the smallest effect this design detects (80 % power).
  bool any_power = false;
  for (const auto& ev : d.evidence) any_power |= ev.testable && !ev.systematic;
  if (any_power) {
    o << "\nPower of the residual tests (last round in which each variable was tested): an effect "
         "smaller than this is not told from the noise by these data.\n\n";
    std::map<Variable, Evidence> last;
    for (const auto& ev : d.evidence) last[ev.variable] = ev;
    for (const auto& [v, ev] : last)
      if (ev.testable && !ev.systematic)
        o << "- " << to_string(v) << " (round " << ev.round << "): effect " << io::number_text(ev.effect)
          << " noise units RMS, p = " << sci(ev.p) << "; detectable from " << io::number_text(ev.detectable)
          << " noise units RMS (" << pct(ev.detectable * std::hypot(d.noise.sigma_k, d.noise.sigma_c))
          << " on c_eq/k_eq)\n";
  }
  if (!loops.empty()) {
    o << "\n## Loops (time histories)\n\nHigher-harmonic share of the response signal (noise excluded), "
         "measured "
         "vs models, for the most distorted tests (all in `loop_shape.csv`):\n\n"
         "| test | f (Hz) | preload (kN) | amplitude | measured | baseline | extended "
         "|\n|---|---|---|---|---|---|---|\n";
    const std::vector<LoopShape> order = distinct_conditions(loops);
    for (std::size_t i = 0; i < std::min<std::size_t>(6, order.size()); ++i) {
      const auto& s = order[i];
      o << "| " << s.test << " | " << io::number_text(s.frequency) << " | "
        << io::number_text(s.preload / 1e3) << " | " << io::number_text(s.amplitude) << " | "
        << pct(s.distortion[0]) << " | " << pct(s.distortion[1]) << " | "
        << (std::isfinite(s.distortion[2]) ? pct(s.distortion[2]) : std::string("-")) << " |\n";
    }
    o << "\nA linear viscoelastic law makes elliptic loops (no higher harmonics); pointed loop ends and a "
         "rate-independent loop area betray friction.\n";
    if (figures) o << "\n![loops](loops.png)\n";
  }
  if (passage) {
    o << "\n## Effect on the passage (`" << rq.scenario->filename().string()
      << "`)\n\nThe scenario run with the fitted baseline and with the extended law (`passage_study.toml`, "
         "results in "
         "`passage/`):\n\n| metric | baseline | extended | change |\n|---|---|---|---|\n";
    for (std::size_t i = 0; i < passage->metrics.size(); ++i)
      o << "| " << passage->metrics[i] << " | " << sci(passage->baseline[i]) << " | "
        << sci(passage->extended[i]) << " | "
        << (passage->baseline[i] != 0.0 ? pct(passage->extended[i] / passage->baseline[i] - 1.0)
                                        : std::string("-"))
        << " |\n";
  }
  o << "\n## How this was decided\n\nA cause is named when (1) its variable is systematic in the current "
       "model's "
       "residuals (p < alpha/3 for k_eq, c_eq or c_eq/k_eq), (2) its extension lowers the held-out error on "
       "that variable's "
       "folds by at least the required gain and (3) lowers BIC by the required amount; the strongest such "
       "cause "
       "is named, becomes the current model, and the others are tried again on top of it. Details: "
       "`core/diagnose/diagnose.hpp`.\n";
  return o.str();
}

}  // namespace

DiagnoseSummary run_diagnose(const DiagnoseRequest& rq, const plugin::Registry& registry) {
  const auto t0 = std::chrono::steady_clock::now();
  try {
    (void)registry.find(rq.law);  // an unknown baseline law is an input error before any work
  } catch (const plugin::PluginError& e) {
    throw input::InputError(std::string("--law: ") + e.what());
  }
  nlohmann::json resolved;
  DiagnoseOptions options = read_options(rq, registry, resolved);
  if (!rq.quiet) options.progress = [](const std::string& s) { spdlog::info("{}", s); };
  if (rq.scenario && !fs::exists(*rq.scenario))
    throw input::InputError(rq.scenario->string() + ": cannot read scenario: no such file");

  std::optional<lab::ExtractedHistories> histories;
  lab::MeasuredTable table;
  if (lab::is_histories_index(rq.data)) {  // else a table or a tables index ([[table]])
    histories = lab::extract_histories(rq.data);
    table = histories->table;
    table.sample_length = histories->index.sample_length;
  } else {
    table = lab::read_measured_data(rq.data);
  }
  Diagnosis d;
  try {
    d = diagnose(table, registry, options);
  } catch (const std::invalid_argument& e) {
    throw input::InputError(rq.data.string() + ": " + e.what());
  }

  io::AtomicDirectory dir(rq.out);
  const fs::path out = dir.path();
  write_residuals(out, d, table);
  write_tests(out, d);
  write_candidates(out, d);
  write_curves(out, d, table, registry);
  bool figures = false;
  if (rq.figure) {
    figures = figures::render_gnuplot(out, "residual_map", residual_map_script(d), true, rq.quiet);
    figures::render_gnuplot(out, "curves", curves_script(d, table), true, rq.quiet);
  } else {
    figures::render_gnuplot(out, "residual_map", residual_map_script(d), false, true);
    figures::render_gnuplot(out, "curves", curves_script(d, table), false, true);
  }
  const std::vector<std::string> data_figures =
      write_data_figures(out, d, table, registry, rq.figure, rq.quiet || !rq.figure);
  std::vector<LoopShape> loops;
  if (histories) {
    if (!rq.quiet)
      spdlog::info("diagnose: loops of {} time histories (measured vs models)", histories->tests.size());
    loops = write_loops(out, d, *histories, registry, rq.figure, rq.quiet);
  }
  const ModelFit& final_model = d.extended ? *d.extended : d.baseline;
  io::write_text_file(
      out / "extended_law.toml",
      law_snippet(registry, final_model,
                  d.extended ? "# Extended law fitted by `trackdyn diagnose` to " +
                                   rq.data.filename().string() + " (cause: " + d.cause() + ").\n"
                             : "# `trackdyn diagnose` named no cause: this is the baseline fitted to " +
                                   rq.data.filename().string() + ".\n"));
  std::optional<Passage> passage;
  if (rq.scenario) {
    if (!d.extended) {
      if (!rq.quiet) spdlog::info("diagnose: no cause named; the passage is not rerun (the baseline stands)");
    } else {
      if (!rq.quiet)
        spdlog::info("diagnose: the passage {} with the baseline and the extended law",
                     rq.scenario->string());
      passage = run_passage(out, *rq.scenario, d, registry, rq);
    }
  }

  const TableConsistency kk = kramers_kronig_check(table, d);

  // diagnosis.json
  nlohmann::json j;
  j["cause"] = d.cause();
  j["causes"] = nlohmann::json::array();
  for (std::size_t k = 0; k < d.named.size(); ++k) {
    const NamedCause& nc = d.named[k];
    if (!nc.candidate) {
      j["causes"].push_back({{"effect", to_string(nc.cause)},
                             {"evidence", evidence(d, k)},
                             {"extension", nullptr},
                             {"library_lacks_extension", true},
                             {"effect_noise_units", nc.evidence.effect},
                             {"p", nc.evidence.p},
                             {"best_candidate", nc.best_candidate},
                             {"best_gain", nc.best_gain},
                             {"residual_shape", nc.residual_shape},
                             {"suggestion", nc.suggestion},
                             {"round", nc.evidence.round}});
      continue;
    }
    const auto& c = d.candidates[*nc.candidate];
    const plugin::Law& law = registry.find(c.fit.spec.law);
    j["causes"].push_back(
        {{"effect", to_string(c.cause)},
         {"evidence", evidence(d, k)},
         {"library_lacks_extension", false},
         {"effect_noise_units", nc.evidence.effect},
         {"p", nc.evidence.p},
         {"residual_shape", nc.residual_shape},
         {"temperature_shift", c.fit.outcome.shift.active() ? c.fit.outcome.shift.describe() : ""},
         {"extension",
          {{"law", c.fit.spec.law}, {"parameters", parameters_json(law, for_time_domain(registry, c.fit))}}},
         {"model", c.fit.spec.id},
         {"added_parameters", c.fit.spec.added},
         {"heldout_error_before", c.before.error},
         {"heldout_error_after", c.after.error},
         {"heldout_relative_error_before", {{"k_eq", c.before.rel_k}, {"c_eq", c.before.rel_c}}},
         {"heldout_relative_error_after", {{"k_eq", c.after.rel_k}, {"c_eq", c.after.rel_c}}},
         {"gain", c.gain},
         {"delta_bic", c.delta_bic},
         {"round", c.round}});
  }
  j["gain"] =
      d.named.empty() || !d.named.front().candidate ? 0.0 : d.candidates[*d.named.front().candidate].gain;
  j["candidates"] = nlohmann::json::array();
  for (const auto& c : d.candidates)
    j["candidates"].push_back({{"cause", to_string(c.cause)},
                               {"round", c.round},
                               {"model", c.fit.spec.id},
                               {"law", c.fit.spec.law},
                               {"added_parameters", c.fit.spec.added},
                               {"variable_systematic", c.variable_systematic},
                               {"heldout_before", heldout_json(c.before)},
                               {"heldout_after", heldout_json(c.after)},
                               {"gain", c.gain},
                               {"bic", c.fit.bic},
                               {"delta_bic", c.delta_bic},
                               {"named", c.named},
                               {"verdict", c.verdict},
                               {"residual_tests", tests_json(c.fit)}});
  j["noise"] = {{"sigma_k", d.noise.sigma_k},
                {"sigma_c", d.noise.sigma_c},
                {"method", d.noise.method},
                {"dof", d.noise.dof},
                {"replicate_groups", d.noise.replicate_groups}};
  j["damping_weight"] = d.damping_weight;
  j["variables"] = nlohmann::json::array();
  for (const auto& v : d.variables)
    j["variables"].push_back({{"name", to_string(v.variable)}, {"levels", v.values}});
  j["baseline"] = model_json(registry, d.baseline);
  if (d.extended) j["extended"] = model_json(registry, *d.extended);
  j["notes"] = d.notes;
  j["evidence"] = nlohmann::json::array();
  for (const auto& ev : d.evidence)
    j["evidence"].push_back({{"variable", to_string(ev.variable)},
                             {"round", ev.round},
                             {"testable", ev.testable},
                             {"systematic", ev.systematic},
                             {"p", ev.p},
                             {"effect_noise_units", ev.effect},
                             {"detectable_noise_units", std::isfinite(ev.detectable) ? ev.detectable : -1.0},
                             {"verdict", ev.verdict}});
  j["kramers_kronig"] = consistency_json(kk);
  j["thresholds"] = {{"alpha", options.alpha},
                     {"min_gain", options.min_gain},
                     {"min_delta_bic", options.min_delta_bic},
                     {"max_causes", options.max_causes}};
  if (passage) {
    nlohmann::json p = nlohmann::json::object();
    for (std::size_t i = 0; i < passage->metrics.size(); ++i)
      p[passage->metrics[i]] = {{"baseline", passage->baseline[i]}, {"extended", passage->extended[i]}};
    j["passage"] = p;
  }
  io::write_json(out / "diagnosis.json", j);
  io::write_text_file(out / "report.md",
                      report(d, table, rq, registry, loops, passage, figures, data_figures, kk));

  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json run;
  run["trackdyn_version"] = TRACKDYN_VERSION;
  run["command"] = "diagnose";
  run["command_line"] = rq.command_line;
  run["data"] = {{"file", rq.data.string()}, {"points", table.points.size()}};
  if (rq.config) run["config"] = rq.config->string();
  if (rq.scenario) run["scenario"] = rq.scenario->string();
  run["resolved"] = resolved;
  run["baseline_plugin"] = plugin::provenance(registry.find(d.baseline.spec.law));
  if (d.extended) run["extended_plugin"] = plugin::provenance(registry.find(d.extended->spec.law));
  run["kramers_kronig"] = consistency_json(kk);
  run["seconds"] = seconds;
  io::write_json(out / "run.json", run);
  dir.commit();

  DiagnoseSummary s;
  s.cause = d.cause();
  for (const auto& nc : d.named) s.causes.push_back(to_string(nc.cause));
  s.gain = j["gain"].get<double>();
  if (!rq.quiet) {
    std::printf("diagnose: cause %s", s.cause.c_str());
    if (s.causes.size() > 1) {
      std::printf(" (named:");
      for (const auto& c : s.causes) std::printf(" %s", c.c_str());
      std::printf(")");
    }
    if (!d.named.empty() && !d.named.front().candidate)
      std::printf("; no library extension captures it (best gain %.1f %%)",
                  100.0 * d.named.front().best_gain);
    if (!d.named.empty() && d.named.front().candidate) {
      const auto& c = d.candidates[*d.named.front().candidate];
      std::printf("; extension %s; held-out error %.3g -> %.3g noise units (gain %.1f %%)",
                  c.fit.spec.law.c_str(), c.before.error, c.after.error, 100.0 * c.gain);
    }
    std::printf("; noise k %.2f %%, c %.2f %% (%s); %zu candidates in %.1f s -> %s\n", 100 * d.noise.sigma_k,
                100 * d.noise.sigma_c, d.noise.method.c_str(), d.candidates.size(), seconds,
                rq.out.string().c_str());
  }
  return s;
}

}  // namespace trackdyn::diagnose
