#include "figures/diagnose_figures.hpp"

#include "diagnose/temperature_analysis.hpp"
#include "figures/gnuplot.hpp"
#include "io/csv_writer.hpp"
#include "io/text.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace trackdyn::diagnose {

namespace fs = std::filesystem;

namespace {

double value_of(const lab::MeasuredPoint& p, Variable v) {
  switch (v) {
    case Variable::frequency:
      return p.frequency;
    case Variable::preload:
      return p.preload.value_or(std::nan(""));
    case Variable::amplitude:
      return p.amplitude.value_or(std::nan(""));
    case Variable::temperature:
      return p.temperature.value_or(std::nan(""));
  }
  return std::nan("");
}

std::string axis_label(Variable v, bool force_amplitude) {
  switch (v) {
    case Variable::frequency:
      return "frequency (Hz)";
    case Variable::preload:
      return "preload (N)";
    case Variable::amplitude:
      return force_amplitude ? "force amplitude (N)" : "displacement amplitude (m)";
    case Variable::temperature:
      return "temperature (C)";
  }
  return "";
}

std::string unit_of(Variable v, bool force_amplitude) {
  switch (v) {
    case Variable::frequency:
      return "Hz";
    case Variable::preload:
      return "N";
    case Variable::amplitude:
      return force_amplitude ? "N" : "m";
    case Variable::temperature:
      return "C";
  }
  return "";
}

// Model k_eq, c_eq at every point (per unit length).
std::vector<fit::PointModel> model_at(const ModelFit& m, const lab::MeasuredTable& t,
                                      const plugin::Registry& reg) {
  const auto law = reg.find(m.spec.law).create(m.outcome.values);
  std::vector<fit::PointModel> out;
  for (const auto& p : t.points)
    out.push_back(fit::analytic_point(*law, p, t.sample_length.value_or(1.0), m.outcome.shift));
  return out;
}

const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b",
                          "#e377c2", "#7f7f7f", "#bcbd22", "#393b79", "#637939", "#843c39", "#7b4173"};
constexpr std::size_t kColourCount = sizeof(kColours) / sizeof(kColours[0]);

}  // namespace

std::string log_axis(const VariableLevels& v, char axis) {
  const double lo = v.values.front(), hi = v.values.back();
  const bool log = v.variable != Variable::temperature && lo > 0.0 && hi >= 10.0 * lo;
  return std::string(log ? "set logscale " : "unset logscale ") + axis + "\n";
}

std::vector<std::string> write_data_figures(const fs::path& dir, const Diagnosis& d,
                                            const lab::MeasuredTable& t, const plugin::Registry& reg,
                                            bool render, bool quiet) {
  std::vector<std::string> figures;
  if (d.variables.empty()) return figures;
  // The x variable: the one with the most levels (frequency first on ties); the series: the levels
  // of the others.
  const VariableLevels* x = &d.variables.front();
  for (const auto& v : d.variables)
    if (v.values.size() > x->values.size()) x = &v;
  std::map<std::vector<int>, int> series_of;
  std::vector<std::string> series_label;
  std::vector<int> series(t.points.size());
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    std::vector<int> key;
    std::string label;
    for (const auto& v : d.variables) {
      if (&v == x) continue;
      key.push_back(v.level[i]);
      label += (label.empty() ? "" : ", ") + std::string(to_string(v.variable)) + " " +
               io::number_text(v.values[static_cast<std::size_t>(v.level[i])]) + " " +
               unit_of(v.variable, d.force_amplitude);
    }
    const auto [it, fresh] = series_of.emplace(key, static_cast<int>(series_of.size()));
    if (fresh) series_label.push_back(label.empty() ? "measured" : label);
    series[i] = it->second;
  }
  const auto base = model_at(d.baseline, t, reg);
  const auto fin = model_at(d.final_model(), t, reg);
  {
    io::CsvWriter csv(
        dir / "series.csv",
        {"series", "x", "k_eq_measured_N_per_m2", "c_eq_measured_Ns_per_m2", "k_eq_baseline_N_per_m2",
         "c_eq_baseline_Ns_per_m2", "k_eq_final_N_per_m2", "c_eq_final_Ns_per_m2"},
        {"x: " + axis_label(x->variable, d.force_amplitude) +
         "; one block per series (the levels of the other variables), sorted by x"});
    for (int s = 0; s < static_cast<int>(series_label.size()); ++s) {
      std::vector<std::size_t> idx;
      for (std::size_t i = 0; i < t.points.size(); ++i)
        if (series[i] == s) idx.push_back(i);
      std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
        return value_of(t.points[a], x->variable) < value_of(t.points[b], x->variable);
      });
      for (std::size_t i : idx)
        csv.row({static_cast<double>(s), value_of(t.points[i], x->variable), t.points[i].k_eq,
                 t.points[i].c_eq, base[i].k_eq, base[i].c_eq, fin[i].k_eq, fin[i].c_eq});
    }
    csv.close();
  }
  const std::size_t ns = series_label.size();
  const bool show_final = d.extended.has_value();
  std::ostringstream g;
  g << "# Measured k_eq, c_eq (points) against " << axis_label(x->variable, d.force_amplitude)
    << ", one colour per series; baseline (dashed) and final model (solid) through the points. Redraw: "
       "gnuplot "
       "data.gp\n"
    << "set terminal pngcairo size 1100,480 font 'Sans,9'\nset output 'data.png'\nset datafile separator "
       "','\n"
    << "set grid\nset key outside right font ',7' noenhanced\n"
    << log_axis(*x) << "set logscale y\n"
    << "set multiplot layout 1,2 title 'trackdyn diagnose: the data as measured' noenhanced\n";
  for (int q = 0; q < 2; ++q) {
    g << "set xlabel '" << axis_label(x->variable, d.force_amplitude) << "'\nset ylabel '"
      << (q == 0 ? "k_eq (N/m^2)" : "c_eq (N s/m^2)") << "'\n"
      << (q == 0 ? "" : "unset key\n") << "plot ";
    for (std::size_t s = 0; s < ns; ++s) {
      const std::string c = kColours[s % kColourCount];
      const std::string sel = "($1==" + std::to_string(s) + "?$2:1/0)";
      if (s) g << ", \\\n     ";
      g << "'series.csv' skip 2 using " << sel << ":" << (q == 0 ? 3 : 4)
        << " with points pt 7 ps 0.6 lc rgb '" << c << "' title '" << series_label[s] << "'";
      g << ", '' skip 2 using " << sel << ":" << (q == 0 ? 5 : 6) << " with lines dt 2 lc rgb '" << c
        << "' notitle";
      if (show_final)
        g << ", '' skip 2 using " << sel << ":" << (q == 0 ? 7 : 8) << " with lines lw 1.5 lc rgb '" << c
          << "' notitle";
    }
    g << "\n";
  }
  g << "unset multiplot\n";
  if (figures::render_gnuplot(dir, "data", g.str(), render, quiet) || !render) figures.push_back("data.png");

  // Isotherms: free shifts, fitted shift, master curve.
  const VariableLevels* T = nullptr;
  for (const auto& v : d.variables)
    if (v.variable == Variable::temperature) T = &v;
  if (!T) return figures;
  const FreeShifts free = free_shifts(t, *T);
  const temperature::Shift& fitted = d.final_model().outcome.shift;
  {
    io::CsvWriter csv(
        dir / "shift_factors.csv", {"temperature_C", "log10_aT_free", "log10_aT_fitted", "bT_fitted"},
        {"free: isotherms shifted onto each other (reference " + io::number_text(free.reference) +
         " C); fitted: " + (fitted.active() ? fitted.describe() : std::string("no shift adopted"))});
    for (const auto& f : free.shifts)
      csv.row(
          {f.temperature, f.placed ? f.log10_a : std::nan(""),
           fitted.active() ? fitted.log10_a(f.temperature) - fitted.log10_a(free.reference) : std::nan(""),
           fitted.active() ? fitted.b(f.temperature) : std::nan("")});
    csv.close();
  }
  std::ostringstream gs;
  gs << "# log10 a_T of the isotherms: free shifts (points) and the fitted shift (line). Redraw: gnuplot "
        "shift_factors.gp\n"
     << "set terminal pngcairo size 600,420 font 'Sans,9'\nset output 'shift_factors.png'\nset datafile "
        "separator ','\n"
     << "set grid\nset xlabel 'temperature (C)'\nset ylabel 'log10 a_T'\nset key top right noenhanced\n"
     << "plot 'shift_factors.csv' skip 2 using 1:2 with points pt 7 lc rgb 'black' title 'free shifts'";
  if (fitted.active())
    gs << ", '' skip 2 using 1:3 with lines lw 2 lc rgb '#2e86c1' title '" << fitted.describe() << "'";
  gs << "\n";
  if (figures::render_gnuplot(dir, "shift_factors", gs.str(), render, quiet) || !render)
    figures.push_back("shift_factors.png");

  // Master curve: with the fitted shift (referred to its T_ref) or the free shifts.
  const bool use_fit = fitted.active();
  std::map<double, double> free_log10;
  for (const auto& f : free.shifts) free_log10[f.temperature] = f.log10_a;
  {
    io::CsvWriter csv(dir / "master_curve.csv",
                      {"isotherm", "temperature_C", "reduced_frequency_Hz", "k_storage_reduced_N_per_m2",
                       "k_loss_reduced_N_per_m2"},
                      {std::string("reduced frequency a_T f and moduli / b_T at T_ref = ") +
                       io::number_text(use_fit ? fitted.reference : free.reference) + " C, shift: " +
                       (use_fit ? fitted.describe() : std::string("free shifts of the isotherms"))});
    for (std::size_t i = 0; i < t.points.size(); ++i) {
      const auto& p = t.points[i];
      const int l = T->level[i];
      const double temp = T->values[static_cast<std::size_t>(l)];
      const double la = use_fit ? fitted.log10_a(*p.temperature) : free_log10[temp];
      const double b = use_fit ? fitted.b(*p.temperature) : 1.0;
      const double w = 2 * M_PI * p.frequency;
      csv.row({static_cast<double>(l), temp, p.frequency * std::pow(10.0, la), p.k_eq / b, w * p.c_eq / b});
    }
    csv.close();
  }
  double fr_lo = HUGE_VAL, fr_hi = 0.0;
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    const auto& p = t.points[i];
    const double temp = T->values[static_cast<std::size_t>(T->level[i])];
    const double la = use_fit ? fitted.log10_a(*p.temperature) : free_log10[temp];
    fr_lo = std::min(fr_lo, p.frequency * std::pow(10.0, la));
    fr_hi = std::max(fr_hi, p.frequency * std::pow(10.0, la));
  }
  if (use_fit) {
    const auto law = reg.find(d.final_model().spec.law).create(d.final_model().outcome.values);
    io::CsvWriter csv(dir / "master_curve_model.csv",
                      {"reduced_frequency_Hz", "k_storage_N_per_m2", "k_loss_N_per_m2"},
                      {"the final model's law at T_ref (no shift), per unit length"});
    const double L = t.sample_length.value_or(1.0);
    for (int k = 0; k <= 200; ++k) {
      const double fr = fr_lo * std::pow(fr_hi / fr_lo, k / 200.0);
      lab::MeasuredPoint p;
      p.frequency = fr;
      const auto m = fit::analytic_point(*law, p, L);
      csv.row({fr, m.k_eq, 2 * M_PI * fr * m.c_eq});
    }
    csv.close();
  }
  std::ostringstream gm;
  gm << "# Master curve: storage (filled) and loss (open) stiffness against the reduced frequency, one "
        "colour per\n"
        "# isotherm; the final model at T_ref (lines) when it has a shift. Redraw: gnuplot master_curve.gp\n"
     << "set terminal pngcairo size 900,520 font 'Sans,9'\nset output 'master_curve.png'\nset datafile "
        "separator ','\n"
     << "set grid\nset logscale xy\nset key outside right font ',7' noenhanced\nset xlabel 'reduced "
        "frequency a_T f (Hz)'\n"
     << "set ylabel \"k' and k'' reduced by b_T (N/m^2)\"\n"
     << "set title 'trackdyn diagnose: master curve at "
     << io::number_text(use_fit ? fitted.reference : free.reference) << " C ("
     << (use_fit ? fitted.describe() : std::string("free shifts")) << ")' noenhanced\nplot ";
  for (std::size_t l = 0; l < T->values.size(); ++l) {
    const std::string c = kColours[l % kColourCount];
    const std::string sel = "($1==" + std::to_string(l) + "?$3:1/0)";
    if (l) gm << ", \\\n     ";
    gm << "'master_curve.csv' skip 2 using " << sel << ":4 with points pt 7 ps 0.6 lc rgb '" << c
       << "' title '" << io::number_text(T->values[l]) << " C', '' skip 2 using " << sel
       << ":5 with points pt 6 ps 0.6 lc rgb '" << c << "' notitle";
  }
  if (use_fit)
    gm << ", \\\n     'master_curve_model.csv' skip 2 using 1:2 with lines lw 2 lc rgb 'black' title \"model "
          "k'\", '' skip "
          "2 using 1:3 with lines lw 2 dt 2 lc rgb 'black' title \"model k''\"";
  gm << "\n";
  if (figures::render_gnuplot(dir, "master_curve", gm.str(), render, quiet) || !render)
    figures.push_back("master_curve.png");
  return figures;
}

}  // namespace trackdyn::diagnose
