#include "lab/measured_histories.hpp"

#include "input/csv_reader.hpp"
#include "input/reader.hpp"
#include "io/atomic_dir.hpp"
#include "io/fnv1a.hpp"
#include "io/interrupt.hpp"
#include "io/json_file.hpp"
#include "io/text.hpp"
#include "lab/measured_columns.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <fstream>
#include <limits>
#include <map>
#include <stdexcept>

#ifndef TRACKDYN_VERSION
#define TRACKDYN_VERSION "0.0.0"
#endif

namespace trackdyn::lab {

namespace fs = std::filesystem;
using input::InputError;

namespace {

using io::trim;

constexpr std::size_t kMinSamples = 16;
constexpr double kMinSamplesPerCycle = 8.0;
constexpr double kAmplitudeFloor = 0.1;  // a cycle below 10 % of the largest amplitude is never steady
constexpr double kNoiseFactor = 4.0;     // tolerance >= 4 standard errors of a cycle's amplitude
constexpr int kCycleHarmonics = 5;       // harmonics of the per-cycle fits
constexpr double kNominalTolerance = 0.05;

std::string percent(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.2g %%", 100.0 * v);
  return b;
}

std::string full(double v) { return io::round_trip_text(v); }

std::string at(const std::string& file, std::size_t line) { return file + ":" + std::to_string(line) + ": "; }

// "[[test]] 2 at index.toml:7:1" for messages about a history that point back to its index entry.
std::string entry_ref(const HistoryTest& t) {
  std::string w = t.where;
  while (!w.empty() && (w.back() == ' ' || w.back() == ':')) w.pop_back();
  return "[[test]] " + std::to_string(t.index) + " at " + w;
}

// "[[test]] 2 (f5.csv)" for the records of a report.
std::string test_name(const HistoryTest& t) {
  return "[[test]] " + std::to_string(t.index) + " (" + t.entry + ")";
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

double median_step(const std::vector<double>& t) {
  std::vector<double> d(t.size() - 1);
  for (std::size_t i = 1; i < t.size(); ++i) d[i - 1] = t[i] - t[i - 1];
  return median(std::move(d));
}

void write_or_throw(std::ofstream& out, const fs::path& file) {
  out.close();
  if (!out) throw io::write_failed(file);
}

std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

const char* kAllowed =
    "the header names the time, the force and the displacement with their units, e.g. time_s,force_N,"
    "displacement_m or 'Time (s)', 'Force (kN)', 'Displacement (mm)' (any order, no other columns)";

}  // namespace

// ---- index --------------------------------------------------------------------------------------

HistoryIndex load_history_index(const fs::path& file) {
  const std::string f = file.string();
  toml::table doc = input::parse_toml_file(file, "histories index");
  constexpr double inf = std::numeric_limits<double>::infinity();
  HistoryIndex idx;
  idx.file = file;
  const std::vector<std::string> root_keys{"description", "measured", "test"};
  input::Reader root({&doc}, "", f);
  root.expect(root_keys);
  root.text("description", "free text", "", false);
  if (!root.has("measured"))
    root.report_missing("measured", "sample_length = L (m) or per_unit_length = true", "table", "");
  auto m = root.table("measured", true, "sample_length (m) or per_unit_length = true");
  const std::vector<std::string> measured_keys{"sample_length", "per_unit_length",  "harmonics",
                                               "control",       "steady_tolerance", "fit_warning",
                                               "fit_rejection"};
  m->expect(measured_keys);
  const bool per_unit_length =
      m->flag("per_unit_length", "the histories' force is per metre of sample already", false);
  if (m->has("sample_length") && per_unit_length)
    throw InputError(m->where("per_unit_length") +
                     "key 'measured.per_unit_length': give either sample_length (m; the histories are per "
                     "sample) or per_unit_length = true (the force is per metre already), not both");
  if (!per_unit_length)
    idx.sample_length = index_quantity(*m, "sample_length", Dimension::length, 1,
                                       "sample length, by which the histories' force is divided (or "
                                       "per_unit_length = true when it is per metre already)",
                                       std::nullopt, 1e-6, 1e3);
  idx.fit.harmonics = static_cast<int>(m->integer("harmonics", "harmonics H of the fit model", 9, 1, 50));
  std::optional<std::string> control;
  if (m->has("control"))
    control = m->word("control", "what the machine controlled, for the measured amplitude",
                      {"force", "displacement"}, std::nullopt);
  idx.steady_tolerance =
      m->real("steady_tolerance", "1", "relative amplitude tolerance of the steady window", 0.02, 1e-3, 0.5);
  idx.fit_warning = m->real("fit_warning", "1",
                            "fit quality (rms residual / rms first harmonic) above which a record is kept "
                            "with a warning",
                            0.05, 1e-4, 10.0);
  idx.fit_rejection = m->real(
      "fit_rejection", "1",
      "fit quality (rms residual / rms first harmonic) above which a record is left out", 0.25, 1e-4, 10.0);
  if (idx.fit_rejection < idx.fit_warning)
    throw InputError(m->where("fit_rejection") +
                     "key 'measured.fit_rejection': " + io::number_text(idx.fit_rejection, 6) +
                     " is below fit_warning = " + io::number_text(idx.fit_warning, 6) +
                     ": a record is warned about before it is "
                     "left out (fit_warning <= fit_rejection)");
  m->finish(measured_keys);
  root.resolved["measured"] = m->resolved;

  const std::vector<std::string> test_keys{"file",      "frequency",   "preload",
                                           "amplitude", "amplitude_m", "temperature",
                                           "cycles",    "skip_cycles", "time_window"};
  auto entries = root.tables("test");
  if (entries.empty())
    throw InputError(
        root.where_table() +
        "no [[test]] entries: add one [[test]] table (file = \"...\", frequency = ...) per history");
  root.resolved["test"] = nlohmann::json::array();
  for (std::size_t i = 0; i < entries.size(); ++i) {
    input::Reader& r = entries[i];
    r.expect(test_keys);
    HistoryTest t;
    t.index = i + 1;
    t.entry = r.text("file", "history CSV (time_s, force_N, displacement_m), relative to the index",
                     std::nullopt, false);
    t.where = r.where("file");
    if (t.entry.empty()) throw InputError(t.where + "key '" + r.path("file") + "': the file name is empty");
    const fs::path p(t.entry);
    t.file = (p.is_absolute() ? p : file.parent_path() / p).lexically_normal();
    t.frequency = r.real("frequency", "Hz", "test frequency", std::nullopt, 1e-3, 1e4);
    if (r.has("preload"))
      t.preload = index_quantity(r, "preload", Dimension::force, 1, "nominal static force on the sample",
                                 std::nullopt, 0.0, inf);
    if (r.has("amplitude") && r.has("amplitude_m"))
      throw InputError(r.where("amplitude_m") + "key '" + r.path("amplitude_m") +
                       "': give either amplitude (N, force control) or amplitude_m (m, displacement "
                       "control), not both");
    if (r.has("amplitude")) {
      t.amplitude = index_quantity(r, "amplitude", Dimension::force, 1,
                                   "nominal force amplitude (force control)", std::nullopt, 0.0, inf);
    } else if (r.has("amplitude_m")) {
      t.amplitude =
          index_quantity(r, "amplitude_m", Dimension::length, 1,
                         "nominal displacement amplitude (displacement control)", std::nullopt, 0.0, 1.0);
      t.force_amplitude = false;
    }
    const char* amplitude_key = t.force_amplitude ? "amplitude" : "amplitude_m";
    if (t.amplitude && !(*t.amplitude > 0.0))
      throw InputError(r.where(amplitude_key) + "key '" + r.path(amplitude_key) +
                       "': an amplitude must be > 0");
    if (t.amplitude && control && t.force_amplitude != (*control == "force"))
      throw InputError(r.where(amplitude_key) + "key '" + r.path(amplitude_key) + "': a " +
                       (t.force_amplitude ? "force" : "displacement") +
                       " amplitude, but measured.control = \"" + *control + "\": give " +
                       (*control == "force" ? "amplitude (N)" : "amplitude_m (m)") + " or change control");
    if (!t.amplitude && control) t.force_amplitude = *control == "force";
    if (r.has("temperature"))
      t.temperature = index_quantity(r, "temperature", Dimension::temperature, 1, "test temperature",
                                     std::nullopt, -273.15, 1000.0);
    if (r.has("cycles"))
      t.cycles = static_cast<int>(r.integer(
          "cycles", "whole cycles used, counted back from the end of the record", std::nullopt, 1, 1000000));
    t.skip_cycles = static_cast<int>(r.integer(
        "skip_cycles", "whole cycles dropped at the start of the record (transient)", 0, 0, 1000000));
    if (r.has("time_window")) {
      if (r.has("skip_cycles"))
        throw InputError(r.where("time_window") + "key '" + r.path("time_window") +
                         "': give either skip_cycles or a time_window, not both");
      const auto w = r.reals("time_window", "s", "[start, end] of the window", -inf, inf);
      if (w.size() != 2 || !(w[1] > w[0]))
        throw InputError(r.where("time_window") + "key '" + r.path("time_window") +
                         "': a time window is [start, end] in s with start < end");
      t.time_window = std::make_pair(w[0], w[1]);
    }
    r.finish(test_keys);

    // One table column per condition: given for every test or for none; one control.
    if (i > 0) {
      const HistoryTest& first = idx.tests.front();
      auto same = [&](bool here, bool there, const char* key, const char* what) {
        if (here == there) return;
        throw InputError((here ? r.where(key) : r.where_table()) + "[[test]] " + std::to_string(t.index) +
                         (here ? " gives " : " lacks ") + what + " '" + key + "' but [[test]] 1 " +
                         (here ? "does not" : "gives it") +
                         ": give it for every test or for none (the table has one column per condition)");
      };
      same(t.preload.has_value(), first.preload.has_value(), "preload", "the preload");
      same(t.temperature.has_value(), first.temperature.has_value(), "temperature", "the temperature");
      same(t.amplitude.has_value(), first.amplitude.has_value(), amplitude_key, "the amplitude");
      if (t.amplitude && t.force_amplitude != first.force_amplitude)
        throw InputError(r.where(amplitude_key) + "[[test]] " + std::to_string(t.index) + " is " +
                         (t.force_amplitude ? "force" : "displacement") + "-controlled but [[test]] 1 is " +
                         (first.force_amplitude ? "force" : "displacement") +
                         "-controlled: one index holds one control (amplitude in N or amplitude_m in m); "
                         "split it into two indexes");
    }
    for (const auto& other : idx.tests)
      if (other.file == t.file)
        throw InputError(t.where + "key '" + r.path("file") + "': '" + t.entry +
                         "' is already the history of " + entry_ref(other) + "; each test has its own file");
    root.resolved["test"].push_back(r.resolved);
    idx.tests.push_back(std::move(t));
  }
  if (control)
    idx.force_control = *control == "force";
  else if (idx.tests.front().amplitude)
    idx.force_control = idx.tests.front().force_amplitude;
  root.finish(root_keys);
  idx.resolved = root.resolved;
  return idx;
}

// ---- one history ------------------------------------------------------------------------------

History read_history(const fs::path& file) {
  input::CsvReader csv(file, "cannot read history: the file could not be opened");
  const std::string& f = csv.file();
  History h;
  h.file = file;
  input::CsvLine line;
  if (!csv.header(line, true))
    throw InputError(at(f, std::max<std::size_t>(csv.line_number(), 1)) +
                     "empty history (no header line): the first line that is not a '#' comment must be "
                     "the header time_s,force_N,displacement_m");
  const std::vector<std::string> header = line.cells;
  const std::size_t header_row = line.number;
  const char sep = csv.separator();
  // Column of each quantity and its unit.
  const Quantity wanted[] = {Quantity::time, Quantity::force, Quantity::displacement};
  std::size_t col[3] = {0, 0, 0};
  Unit unit[3] = {};
  bool found[3] = {false, false, false};
  std::string name[3];
  for (std::size_t i = 0; i < header.size(); ++i) {
    const std::string& cell = header[i];
    if (cell.find(';') != std::string::npos)
      throw InputError(at(f, header_row) + "header cell '" + cell +
                       "' holds ';': the separator is ',' or a tab; " + kAllowed);
    const HeaderCell hc = parse_header_cell(cell, Context::history);
    if (!hc.column) {
      const std::string guess = input::closest(cell, si_column_names(Context::history));
      throw InputError(at(f, header_row) + "unknown column '" + cell + "'" +
                       (guess.empty() ? "" : " (did you mean '" + guess + "'?)") + "; " + kAllowed);
    }
    std::size_t k = 0;
    while (wanted[k] != hc.column->quantity) ++k;
    if (!hc.unit) {
      const Dimension d = hc.column->dimensions.front();
      throw InputError(
          at(f, header_row) + "column '" + cell + "': " +
          (hc.unit_text.empty()
               ? "the " + std::string(quantity_name(wanted[k])) + " needs its unit in the header, e.g. '" +
                     si_column_names(Context::history)[k] + "' or '" + cell + " (" + si_unit(d) + ")'"
               : hc.unit_problem) +
          "; " + kAllowed);
    }
    if (found[k])
      throw InputError(at(f, header_row) + "column '" + cell + "' " +
                       (cell == name[k] ? std::string("appears twice")
                                        : "gives the " + std::string(quantity_name(wanted[k])) +
                                              " again (column '" + name[k] + "')") +
                       ": one column per quantity");
    found[k] = true;
    col[k] = i;
    unit[k] = *hc.unit;
    name[k] = cell;
  }
  for (std::size_t k = 0; k < 3; ++k) {
    if (!found[k])
      throw InputError(at(f, header_row) + "missing column '" + si_column_names(Context::history)[k] +
                       "' (the " + quantity_name(wanted[k]) + "); " + kAllowed);
    if (unit[k].factor != 1.0)
      h.conversions.push_back("history column '" + name[k] + "': " + unit[k].name + " -> " +
                              si_unit(unit[k].dimension) + " (" + conversion_text(unit[k]) + ")");
  }
  while (csv.next(line)) {
    const std::size_t row = line.number;
    const auto& cells = line.cells;
    if (cells.size() != header.size())
      throw InputError(at(f, row) + "expected " + std::to_string(header.size()) + " values, found " +
                       std::to_string(cells.size()) +
                       (cells.size() > header.size() && sep == ','
                            ? " (a decimal comma? use '.' for decimals, ',' between values)"
                            : " (a truncated line?)"));
    auto value = [&](std::size_t k) {
      const std::string& s = cells[col[k]];
      const auto v = input::parse_number(s);
      if (!v)
        throw InputError(at(f, row) + "column '" + name[k] + "': '" + s +
                         "' is not a number (plain numbers only, the unit is in the header" +
                         (s.find(',') != std::string::npos ? "; a decimal comma? use '.'" : "") + ")");
      if (!std::isfinite(*v))
        throw InputError(at(f, row) + "column '" + name[k] + "': '" + s +
                         "' is not finite: remove the sample or fill the gap");
      return unit[k].factor * *v;
    };
    const double tv = value(0), fv = value(1), uv = value(2);
    if (!h.t.empty() && !(tv > h.t.back()))
      throw InputError(at(f, row) + "column '" + name[0] + "': " + full(tv) + " s does not follow " +
                       full(h.t.back()) + " s of line " + std::to_string(h.line.back()) +
                       ": time must increase strictly (duplicated or unsorted samples?)");
    h.t.push_back(tv);
    h.f.push_back(fv);
    h.u.push_back(uv);
    h.line.push_back(row);
  }
  if (h.t.size() < kMinSamples)
    throw InputError(at(f, h.line.empty() ? header_row : h.line.back()) + "only " +
                     std::to_string(h.t.size()) + " samples; a history needs at least " +
                     std::to_string(kMinSamples) + " (and " + io::number_text(kMinSamplesPerCycle, 6) +
                     " per cycle)");
  return h;
}

// ---- window -------------------------------------------------------------------------------------

namespace {

// The whole cycles of the samples [a, b], counted back from b: cycle j spans the samples
// start[j] .. start[j + 1] (both included; start[n] = b).
struct Cycles {
  int n = 0;
  std::vector<std::size_t> start;
};

Cycles whole_cycles(const History& h, std::size_t a, std::size_t b, double T, double dt) {
  Cycles c;
  const double available = (h.t[b] - h.t[a] + dt) / T;
  c.n = static_cast<int>(std::floor(available + 1e-9));
  if (c.n < 1) return c;
  const auto begin = h.t.begin() + static_cast<std::ptrdiff_t>(a);
  const auto end = h.t.begin() + static_cast<std::ptrdiff_t>(b) + 1;
  for (int j = 0; j < c.n; ++j) {
    const double threshold = h.t[b] - (c.n - j) * T - 0.5 * dt;
    c.start.push_back(static_cast<std::size_t>(std::lower_bound(begin, end, threshold) - h.t.begin()));
  }
  c.start.push_back(b);
  return c;
}

// The per-cycle values the steady criterion watches: the first-harmonic amplitudes |F1|, |U1|
// (ramps) and K* = F1/U1 (Re: k_eq, Im: c_eq w; the material settling), with the standard error
// of each from its cycle's fit residual.
constexpr std::size_t kChannels = 4;
struct CycleValues {
  std::array<std::vector<double>, kChannels> x, se;
  std::vector<bool> ok;
};

CycleValues cycle_values(const History& h, const Cycles& c, double frequency, int harmonics) {
  CycleValues a;
  PeriodicFitOptions o;
  o.harmonics = std::min(harmonics, kCycleHarmonics);
  o.peak_to_peak = false;
  for (int j = 0; j < c.n; ++j) {
    const std::size_t first = c.start[static_cast<std::size_t>(j)],
                      last = c.start[static_cast<std::size_t>(j) + 1];
    const std::size_t count = last - first + 1;
    const auto off = static_cast<std::ptrdiff_t>(first);
    const std::span<const double> t(h.t.data() + off, count), u(h.u.data() + off, count),
        f(h.f.data() + off, count);
    std::array<double, kChannels> x{}, se{};
    bool ok = false;
    try {
      const HarmonicQuantities q = fit_periodic(t, u, f, frequency, o);
      const double F = std::abs(q.F1), U = std::abs(q.U1), k = std::sqrt(2.0 / static_cast<double>(count));
      x = {F, U, q.K.real(), q.K.imag()};
      const double sf = q.force_rms_residual * k, su = q.displacement_rms_residual * k;
      const double sk = std::abs(q.K) * std::hypot(sf / F, su / U);
      se = {sf, su, sk, sk};
      ok = F > 0 && U > 0;
    } catch (const std::invalid_argument&) {
    }
    for (std::size_t i = 0; i < kChannels; ++i) a.x[i].push_back(x[i]), a.se[i].push_back(se[i]);
    a.ok.push_back(ok);
  }
  return a;
}

// The noise allowance of each channel over the cycles [j0, j1): 4 median standard errors of a
// cycle's value, plus 1e-6 |K*| for Re and Im K* (rounding of exact records).
std::array<double, kChannels> allowances(const CycleValues& a, std::size_t j0, std::size_t j1) {
  std::array<double, kChannels> out{};
  std::vector<double> K;
  for (std::size_t j = j0; j < j1; ++j)
    if (a.ok[j]) K.push_back(std::hypot(a.x[2][j], a.x[3][j]));
  for (std::size_t i = 0; i < kChannels; ++i) {
    std::vector<double> s;
    for (std::size_t j = j0; j < j1; ++j)
      if (a.ok[j]) s.push_back(a.se[i][j]);
    out[i] = kNoiseFactor * median(s) + (i >= 2 ? 1e-6 * median(K) : 0.0);
  }
  return out;
}

// Steady: every channel's range within tol of its mid-range plus the noise allowance,
// max - min <= tol |max + min| + 2 allowance.
bool within(double hi, double lo, double tol, double allowance) {
  return hi - lo <= tol * std::abs(hi + lo) + 2.0 * allowance;
}

// Half-range over |mid-range| of one channel over [j0, j1), for the report.
double spread(const std::vector<double>& x, std::size_t j0, std::size_t j1) {
  const auto [lo, hi] = std::minmax_element(x.begin() + static_cast<std::ptrdiff_t>(j0),
                                            x.begin() + static_cast<std::ptrdiff_t>(j1));
  return *hi == *lo ? 0.0 : (*hi - *lo) / std::abs(*hi + *lo);
}

bool steady_over(const CycleValues& a, std::size_t j0, std::size_t j1, double tol,
                 const std::array<double, kChannels>& allowance) {
  for (std::size_t j = j0; j < j1; ++j)
    if (!a.ok[j]) return false;
  for (std::size_t i = 0; i < kChannels; ++i) {
    const auto [lo, hi] = std::minmax_element(a.x[i].begin() + static_cast<std::ptrdiff_t>(j0),
                                              a.x[i].begin() + static_cast<std::ptrdiff_t>(j1));
    if (!within(*hi, *lo, tol, allowance[i])) return false;
  }
  return true;
}

// Longest run [j0, j0 + length) of usable cycles that is steady (ties: the later run). Monotonic
// deques keep each channel's running max and min.
std::pair<std::size_t, std::size_t> steady_run(const CycleValues& a, double tol,
                                               const std::array<double, kChannels>& allowance) {
  double top_f = 0, top_u = 0;
  for (std::size_t j = 0; j < a.ok.size(); ++j)
    if (a.ok[j]) top_f = std::max(top_f, a.x[0][j]), top_u = std::max(top_u, a.x[1][j]);
  std::vector<bool> usable(a.ok.size());
  for (std::size_t j = 0; j < a.ok.size(); ++j)
    usable[j] = a.ok[j] && a.x[0][j] >= kAmplitudeFloor * top_f && a.x[1][j] >= kAmplitudeFloor * top_u;
  std::array<std::deque<std::size_t>, kChannels> max, min;
  std::size_t best = 0, best_length = 0, lo = 0;
  auto push = [](std::deque<std::size_t>& d, const std::vector<double>& x, std::size_t j, bool is_max) {
    while (!d.empty() && (is_max ? x[d.back()] <= x[j] : x[d.back()] >= x[j])) d.pop_back();
    d.push_back(j);
  };
  auto steady = [&] {
    for (std::size_t i = 0; i < kChannels; ++i)
      if (!within(a.x[i][max[i].front()], a.x[i][min[i].front()], tol, allowance[i])) return false;
    return true;
  };
  for (std::size_t j = 0; j < usable.size(); ++j) {
    if (!usable[j]) {
      for (std::size_t i = 0; i < kChannels; ++i) max[i].clear(), min[i].clear();
      lo = j + 1;
      continue;
    }
    for (std::size_t i = 0; i < kChannels; ++i) push(max[i], a.x[i], j, true), push(min[i], a.x[i], j, false);
    while (!steady()) {
      ++lo;
      for (std::size_t i = 0; i < kChannels; ++i)
        for (auto* d : {&max[i], &min[i]})
          while (!d->empty() && d->front() < lo) d->pop_front();
    }
    if (j + 1 - lo >= best_length) best = lo, best_length = j + 1 - lo;
  }
  return {best, best_length};
}

void set_spreads(HistoryWindow& w, const CycleValues& a, std::size_t j0, std::size_t j1) {
  w.force_spread = spread(a.x[0], j0, j1);
  w.displacement_spread = spread(a.x[1], j0, j1);
  w.stiffness_spread = spread(a.x[2], j0, j1);
  w.damping_spread = spread(a.x[3], j0, j1);
}

}  // namespace

HistoryWindow select_window(const History& h, const HistoryTest& test, const WindowOptions& options) {
  const std::string f = h.file.string();
  const std::size_t n = h.t.size();
  if (n < 2 || h.f.size() != n || h.u.size() != n || h.line.size() != n)
    throw InputError(f + ": a history needs at least 2 samples with time, force and displacement");
  const double dt = median_step(h.t);
  const double T = 1.0 / test.frequency;
  // The stretch [a, b] the window is taken from: after skip_cycles, or the time window.
  std::size_t a = 0, b = n - 1;
  std::string stretch_text;
  if (test.time_window) {
    const auto [t0, t1] = *test.time_window;
    a = static_cast<std::size_t>(std::lower_bound(h.t.begin(), h.t.end(), t0) - h.t.begin());
    const auto e = std::upper_bound(h.t.begin(), h.t.end(), t1);
    if (a >= n || e == h.t.begin() || static_cast<std::size_t>(e - h.t.begin()) <= a + 1)
      throw InputError(at(f, h.line.back()) + "time_window = [" + io::number_text(t0, 6) + ", " +
                       io::number_text(t1, 6) + "] s holds fewer than 2 samples of the record (" +
                       io::number_text(h.t.front(), 6) + " .. " + io::number_text(h.t.back(), 6) + " s; " +
                       entry_ref(test) + "): check the window and the time unit (s)");
    b = static_cast<std::size_t>(e - h.t.begin()) - 1;
    stretch_text = " in time_window = [" + io::number_text(t0, 6) + ", " + io::number_text(t1, 6) + "] s";
  } else {
    const double t_skip = h.t.front() + test.skip_cycles * T;
    a = static_cast<std::size_t>(std::lower_bound(h.t.begin(), h.t.end(), t_skip - 0.5 * dt) - h.t.begin());
    if (a >= n)
      throw InputError(at(f, h.line.back()) + "skip_cycles = " + std::to_string(test.skip_cycles) + " at " +
                       io::number_text(test.frequency, 6) + " Hz drops the whole record (" +
                       io::number_text(h.t.front(), 6) + " .. " + io::number_text(h.t.back(), 6) + " s; " +
                       entry_ref(test) +
                       "): lower skip_cycles, check the frequency (Hz) and the time unit (s)");
    if (test.skip_cycles > 0) stretch_text = " after skip_cycles = " + std::to_string(test.skip_cycles);
  }
  const auto last = at(f, h.line[b]);
  const Cycles record = whole_cycles(h, a, b, T, dt);
  if (record.n < 1) {
    const double available = (h.t[b] - h.t[a] + dt) / T;
    throw InputError(last + "the " + (test.time_window ? "time window" : "record") + stretch_text +
                     " covers " + io::number_text(available, 6) + " cycles (" + io::number_text(h.t[a], 6) +
                     " .. " + io::number_text(h.t[b], 6) + " s at " + io::number_text(test.frequency, 6) +
                     " Hz, " + entry_ref(test) +
                     "); at least one whole cycle is needed: check the frequency (Hz), the time unit (s)" +
                     (test.skip_cycles > 0 ? " and skip_cycles"
                      : test.time_window   ? " and the time window"
                                           : ""));
  }
  auto check_sampling = [&](std::size_t first, std::size_t count, int cycles, const std::string& what) {
    const double span = h.t[first + count - 1] - h.t[first];
    const double per_cycle = span > 0.0 ? static_cast<double>(count - 1) / (span * test.frequency) : 0.0;
    if (per_cycle < kMinSamplesPerCycle)
      throw InputError(at(f, h.line[first]) + what + " (" + std::to_string(cycles) + " cycles at " +
                       io::number_text(test.frequency, 6) + " Hz from this line on, " + entry_ref(test) +
                       ") has " + io::number_text(per_cycle, 6) + " samples per cycle; at least " +
                       io::number_text(kMinSamplesPerCycle, 6) +
                       " are needed: sample faster, or check the frequency (Hz) and the time unit (s)");
  };
  check_sampling(a, b - a + 1, record.n, "the record");
  HistoryWindow w;
  w.record_cycles = record.n;
  w.automatic = !test.window_given();
  const CycleValues cv = cycle_values(h, record, test.frequency, options.harmonics);
  const auto cycles_total = static_cast<std::size_t>(record.n);
  const double tol = options.steady_tolerance;
  w.tolerance = tol;
  if (w.automatic) {
    const auto allowance = allowances(cv, 0, cycles_total);
    const auto [j0, length] = steady_run(cv, tol, allowance);
    const int need = std::min(3, record.n);
    if (static_cast<int>(length) < need) {
      w.steady = false;
      w.unsteady =
          "no steady part: the longest run of cycles whose |F1|, |U1|, k_eq and c_eq stay within +-" +
          percent(tol) + " (and the noise) is " + std::to_string(length) + " cycle(s) of " +
          std::to_string(record.n) + " (at least " + std::to_string(need) +
          " needed); choose the window with skip_cycles, cycles or time_window, raise steady_tolerance, "
          "or check the frequency (" +
          io::number_text(test.frequency, 6) + " Hz)";
      return w;
    }
    w.first_cycle = static_cast<int>(j0);
    w.cycles = static_cast<int>(length);
    w.first = record.start[j0];
    w.count = record.start[j0 + length] - w.first + 1;
    set_spreads(w, cv, j0, j0 + length);
  } else {
    w.cycles = test.cycles.value_or(record.n);
    if (w.cycles > record.n)
      throw InputError(last + "the " + (test.time_window ? "time window" : "record") + " holds " +
                       std::to_string(record.n) + " whole cycles" + stretch_text + " (" +
                       io::number_text(h.t[a], 6) + " .. " + io::number_text(h.t[b], 6) + " s at " +
                       io::number_text(test.frequency, 6) + " Hz) but cycles = " + std::to_string(w.cycles) +
                       " (" + entry_ref(test) + "): lower cycles" +
                       (test.skip_cycles > 0 ? " or skip_cycles"
                        : test.time_window   ? " or widen the window"
                                             : ""));
    const double threshold = h.t[b] - w.cycles * T - 0.5 * dt;
    const auto first =
        static_cast<std::size_t>(std::lower_bound(h.t.begin(), h.t.end(), threshold) - h.t.begin());
    w.first = std::max(a, first);
    w.count = b - w.first + 1;
    w.first_cycle = record.n - w.cycles;
    const auto j0 = static_cast<std::size_t>(w.first_cycle);
    w.steady = steady_over(cv, j0, cycles_total, tol, allowances(cv, j0, cycles_total));
    bool usable = true;
    for (std::size_t j = j0; j < cycles_total; ++j) usable = usable && cv.ok[j];
    if (usable) set_spreads(w, cv, j0, cycles_total);
  }
  check_sampling(w.first, w.count, w.cycles, "the window");
  return w;
}

// ---- reduction ---------------------------------------------------------------------------------

namespace {

// The window in words, for MeasuredTable::trimmed.
std::string window_text(const ExtractedTest& e, const History& h) {
  const HistoryWindow& w = e.window;
  const HistoryTest& t = e.test;
  const std::size_t last = w.first + w.count - 1;
  const std::string where = io::number_text(e.window_start, 6) + " .. " + io::number_text(e.window_end, 6) +
                            " s, lines " + std::to_string(h.line[w.first]) + " .. " +
                            std::to_string(h.line[last]);
  const std::string amplitudes = "between cycles |F1|, |U1|, k_eq, c_eq within +-" + percent(w.force_spread) +
                                 ", +-" + percent(w.displacement_spread) + ", +-" +
                                 percent(w.stiffness_spread) + ", +-" + percent(w.damping_spread);
  if (w.automatic) {
    const int after = w.record_cycles - w.first_cycle - w.cycles;
    return test_name(t) + ": steady window, cycles " + std::to_string(w.first_cycle + 1) + " .. " +
           std::to_string(w.first_cycle + w.cycles) + " of " + std::to_string(w.record_cycles) + " (" +
           where + "): " + amplitudes + " (tolerance +-" + percent(w.tolerance) + "); " +
           std::to_string(w.first_cycle) + " cycle(s) dropped at the start, " + std::to_string(after) +
           " at the end";
  }
  std::string rule = t.time_window ? "time_window = [" + io::number_text(t.time_window->first, 6) + ", " +
                                         io::number_text(t.time_window->second, 6) + "] s"
                                   : "";
  if (t.skip_cycles > 0) rule += "skip_cycles = " + std::to_string(t.skip_cycles);
  if (t.cycles) rule += std::string(rule.empty() ? "" : ", ") + "cycles = " + std::to_string(*t.cycles);
  return test_name(t) + ": " + rule + ": the last " + std::to_string(w.cycles) + " whole cycle(s) of " +
         std::to_string(w.record_cycles) + " (" + where + "); " + amplitudes;
}

}  // namespace

ExtractedHistories extract_histories(const fs::path& index_file) {
  ExtractedHistories out;
  out.index = load_history_index(index_file);
  out.index_hash = io::fnv1a64_file_hex(index_file);
  MeasuredTable& table = out.table;
  table.file = index_file;
  table.sample_length = out.index.sample_length;
  table.quantity = "stiffness";
  const double L = out.index.sample_length.value_or(1.0);
  table.geometry = out.index.sample_length ? "time histories per sample, divided by the sample length " +
                                                 io::number_text(L, 6) + " m"
                                           : "time histories per metre of sample (per_unit_length = true)";
  if (out.index.sample_length)
    add_unique(table.conversions,
               "per sample -> per unit length: / sample_length " + io::number_text(L, 6) + " m");
  add_unique(table.conversions,
             std::string(
                 "preload and amplitude: measured in each window (the fitted mean force, and |F1| or |U1| of "
                 "the controlled channel") +
                 (out.index.force_control ? "" : "; the control is not known: no amplitude") +
                 "); the index's values are the nominal labels");
  const WindowOptions wo{out.index.steady_tolerance, out.index.fit.harmonics};
  std::vector<std::string> hashes;
  for (const HistoryTest& test : out.index.tests) {
    io::throw_if_interrupted();
    std::error_code ec;
    if (!fs::is_regular_file(test.file, ec))
      throw InputError(test.where + "key 'test[" + std::to_string(test.index - 1) + "].file': cannot read '" +
                       test.entry + "' (" + test.file.string() +
                       "): no such file; history paths are relative to the index file");
    const History h = read_history(test.file);
    for (const auto& c : h.conversions) add_unique(table.conversions, c);
    const std::size_t source = table.sources.size();
    table.sources.push_back(test.file);
    ExtractedTest e;
    e.test = test;
    e.samples = h.t.size();
    e.file_hash = io::fnv1a64_file_hex(test.file);
    for (std::size_t k = 0; k < hashes.size(); ++k)
      if (hashes[k] == e.file_hash)
        throw InputError(test.where + "'" + test.entry + "' has the same bytes as the history of " +
                         entry_ref(out.index.tests[k]) + ": a copied file?");
    hashes.push_back(e.file_hash);
    auto reject = [&](const std::string& reason) {
      table.rejected.push_back(test_name(test) + ": " + reason);
      out.rejected.push_back({test, reason});
    };
    e.window = select_window(h, test, wo);
    if (!e.window.unsteady.empty()) {
      reject(e.window.unsteady);
      continue;
    }
    const std::string here = at(h.file.string(), h.line[e.window.first]);
    const auto first = static_cast<std::ptrdiff_t>(e.window.first);
    const std::span<const double> t(h.t.data() + first, e.window.count),
        u(h.u.data() + first, e.window.count), f(h.f.data() + first, e.window.count);
    try {
      e.q = fit_periodic(t, u, f, test.frequency, out.index.fit);
    } catch (const std::invalid_argument& x) {
      throw InputError(here + x.what() + " (window from this line, " + entry_ref(test) + ")");
    }
    e.window_start = t.front();
    e.window_end = t.back();
    const HarmonicQuantities& q = e.q;
    const std::string window_words =
        " over " + std::to_string(e.window.cycles) + " cycles from this line (" + entry_ref(test) + ")";
    if (!(q.k_eq > 0.0))
      throw InputError(here + "the first harmonic gives k_eq = " + io::number_text(q.k_eq, 6) + " N/m <= 0" +
                       window_words +
                       ": force and displacement are in antiphase; both must be positive in compression "
                       "(the force pushes back, the displacement shortens the sample): flip the sign of one "
                       "column");
    const double F1 = std::abs(q.F1), U1 = std::abs(q.U1);
    if (test.amplitude && out.index.sample_length) {
      const double measured = test.force_amplitude ? F1 : U1;
      const double ratio = measured / *test.amplitude;
      if (!(ratio > 0.1 && ratio < 10.0))
        throw InputError(here + "the record's first-harmonic " +
                         (test.force_amplitude
                              ? "force amplitude is " + io::number_text(measured, 6) +
                                    " N but amplitude = " + io::number_text(*test.amplitude, 6) + " N"
                              : "displacement amplitude is " + io::number_text(measured, 6) +
                                    " m but amplitude_m = " + io::number_text(*test.amplitude, 6) + " m") +
                         window_words + ": a unit mistake (kN for N, mm for m) in the history or the index?");
    }
    // Fit quality: what the model leaves, against the first harmonic's rms.
    e.force_fit_residual = q.force_rms_residual / (F1 / std::sqrt(2.0));
    e.displacement_fit_residual = q.displacement_rms_residual / (U1 / std::sqrt(2.0));
    const bool force_worse = e.force_fit_residual >= e.displacement_fit_residual;
    const double quality = std::max(e.force_fit_residual, e.displacement_fit_residual);
    const std::string quality_text =
        "the harmonic fit leaves " + percent(quality) + " of the first harmonic's rms in the " +
        (force_worse ? "force" : "displacement") + " over " + std::to_string(e.window.cycles) + " cycles";
    if (quality > out.index.fit_rejection) {
      reject(quality_text + " (fit_rejection = " + io::number_text(out.index.fit_rejection, 6) +
             "): not a steady harmonic record at " + io::number_text(test.frequency, 6) +
             " Hz (a ramp or transient in the window, another frequency, or noise?)");
      continue;
    }
    if (quality > out.index.fit_warning)
      table.warnings.push_back(test_name(test) + ": " + quality_text + " (above fit_warning = " +
                               io::number_text(out.index.fit_warning, 6) + "; kept)");
    if (!e.window.automatic && !e.window.steady)
      table.warnings.push_back(
          test_name(test) +
          ": the window chosen by the index is not steady: between its cycles |F1|, |U1|, "
          "k_eq, c_eq vary by +-" +
          percent(e.window.force_spread) + ", +-" + percent(e.window.displacement_spread) + ", +-" +
          percent(e.window.stiffness_spread) + ", +-" + percent(e.window.damping_spread) + " (tolerance +-" +
          percent(e.window.tolerance) + " and the noise)");
    MeasuredPoint p;
    p.frequency = test.frequency;
    p.preload = q.mean_force;
    p.nominal_preload = test.preload;
    if (out.index.force_control) {
      p.force_amplitude = *out.index.force_control;
      p.amplitude = p.force_amplitude ? F1 : U1;
    }
    p.nominal_amplitude = test.amplitude;
    p.temperature = test.temperature;
    p.k_eq = q.k_eq / L;
    p.c_eq = q.c_eq / L;
    p.row = test.index;
    p.source = source;
    if (p.amplitude && p.nominal_amplitude &&
        std::abs(*p.amplitude - *p.nominal_amplitude) > kNominalTolerance * *p.nominal_amplitude)
      table.warnings.push_back(
          test_name(test) + ": the measured " + (p.force_amplitude ? "force" : "displacement") +
          " amplitude " + io::number_text(*p.amplitude, 6) + (p.force_amplitude ? " N" : " m") + " is " +
          percent(*p.amplitude / *p.nominal_amplitude - 1.0) + " off the nominal " +
          io::number_text(*p.nominal_amplitude, 6) + ": the measured value drives the models");
    if (p.nominal_preload && std::abs(*p.preload - *p.nominal_preload) >
                                 kNominalTolerance * std::max(std::abs(*p.nominal_preload), F1))
      table.warnings.push_back(
          test_name(test) + ": the measured mean force " + io::number_text(*p.preload, 6) +
          " N is off the nominal preload " + io::number_text(*p.nominal_preload, 6) +
          " N by more than 5 % (of the larger of the preload and |F1|): the measured value "
          "drives the models");
    // The same plausibility as the measured-table reader (the written table must read back).
    if (!(p.k_eq > 1e5 && p.k_eq < 1e11))
      throw InputError(
          here + "k_eq = " + io::number_text(p.k_eq, 6) + " N/m^2 per unit length" + window_words +
          " is implausible for a resilient component (1e5 .. 1e11 N/m^2): is the force in N, the "
          "displacement in m (not kN, mm) and the sample length right?");
    if (!(p.c_eq >= 0.0))
      throw InputError(
          here + "c_eq = " + io::number_text(p.c_eq, 6) + " N s/m^2 < 0" + window_words +
          ": the force lags the displacement, but a passive component dissipates (the force "
          "leads); are both channels sampled at the same instants (no time shift between them)?");
    table.trimmed.push_back(window_text(e, h));
    table.points.push_back(p);
    out.tests.push_back(std::move(e));
  }
  if (table.points.empty()) {
    std::string reasons;
    for (const auto& r : table.rejected) reasons += (reasons.empty() ? "" : "; ") + r;
    throw InputError(index_file.string() + ": every record was left out: " + reasons);
  }
  return out;
}

// ---- output ------------------------------------------------------------------------------------

void write_history_csv(const fs::path& file, std::span<const double> t, std::span<const double> f,
                       std::span<const double> u, const std::vector<std::string>& comment) {
  if (t.size() != f.size() || t.size() != u.size())
    throw std::invalid_argument("write_history_csv: time, force and displacement differ in length");
  std::ofstream out(file);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  for (const auto& c : comment) out << "# " << c << '\n';
  out << "time_s,force_N,displacement_m\n";
  for (std::size_t i = 0; i < t.size(); ++i)
    out << full(t[i]) << ',' << full(f[i]) << ',' << full(u[i]) << '\n';
  write_or_throw(out, file);
}

void write_extraction(const ExtractedHistories& x, const fs::path& out_dir, const std::string& command_line) {
  io::AtomicDirectory dir(out_dir);
  const auto& tests = x.tests;
  const HistoryTest* first = tests.empty() ? nullptr : &tests.front().test;
  const bool preload = first && first->preload.has_value();
  const bool amplitude = first && first->amplitude.has_value();
  const bool force = amplitude && first->force_amplitude;
  const bool temperature = first && first->temperature.has_value();
  const bool measured_amplitude = x.index.force_control.has_value();
  const bool measured_force = x.index.force_control.value_or(true);
  const double L = x.index.sample_length.value_or(1.0);
  const std::string index_name = x.index.file.filename().string();

  // The labels of the index (extraction.csv; table.csv adds the measured conditions).
  auto conditions_header = [&] {
    std::string h = "frequency_Hz";
    if (preload) h += ",preload_N";
    if (amplitude) h += force ? ",amplitude_N" : ",amplitude_m";
    if (temperature) h += ",temperature_C";
    return h;
  };
  auto conditions = [&](const HistoryTest& t) {
    std::string r = full(t.frequency);
    if (preload) r += "," + full(*t.preload);
    if (amplitude) r += "," + full(*t.amplitude);
    if (temperature) r += "," + full(*t.temperature);
    return r;
  };

  {
    const fs::path file = dir.path() / "table.csv";
    std::ofstream o(file);
    o << "# Measured table extracted by trackdyn extract from " << index_name
      << " (first harmonic K* = F1/U1 over each record's window; every quantity in extraction.csv)\n"
      << "# mean_force_N and measured_amplitude_*: measured in the window; preload_N and amplitude_*: the "
         "index's nominal labels\n";
    for (const auto& r : x.table.rejected) o << "# rejected: " << r << '\n';
    if (x.index.sample_length) o << "# sample_length_m = " << full(*x.index.sample_length) << '\n';
    o << "frequency_Hz" << (preload ? ",preload_N" : "") << ",mean_force_N"
      << (amplitude ? (force ? ",amplitude_N" : ",amplitude_m") : "")
      << (measured_amplitude ? (measured_force ? ",measured_amplitude_N" : ",measured_amplitude_m") : "")
      << (temperature ? ",temperature_C" : "") << ",k_eq_N_per_m2,c_eq_Ns_per_m2\n";
    for (const auto& p : x.table.points) {
      o << full(p.frequency);
      if (preload) o << ',' << full(*p.nominal_preload);
      o << ',' << full(*p.preload);
      if (amplitude) o << ',' << full(*p.nominal_amplitude);
      if (measured_amplitude) o << ',' << full(*p.amplitude);
      if (temperature) o << ',' << full(*p.temperature);
      o << ',' << full(p.k_eq) << ',' << full(p.c_eq) << '\n';
    }
    write_or_throw(o, file);
  }
  {
    const fs::path file = dir.path() / "extraction.csv";
    std::ofstream o(file);
    o << "# Every quantity per test of " << index_name
      << ", by lab/periodic_fit (the virtual bench's reduction); _per_m2 and J_per_m: per unit length";
    if (x.index.sample_length)
      o << " (per sample / " << full(*x.index.sample_length) << " m); force_* and mean_force_N per sample\n";
    else
      o << "; the histories are per metre (per_unit_length = true): force_* and mean_force_N in N per m\n";
    o << "test,file," << conditions_header()
      << ",k_storage_N_per_m2,k_loss_N_per_m2,k_abs_N_per_m2,loss_factor,k_eq_N_per_m2,c_eq_Ns_per_m2,"
         "c_energy_Ns_per_m2,k_secant_N_per_m2,loop_energy_J_per_m,force_amplitude_N,"
         "displacement_amplitude_m,mean_force_N,mean_displacement_m,force_rms_residual_N,"
         "displacement_rms_residual_m,harmonics,cycles,window_samples,window_start_s,window_end_s,"
         "force_fit_residual,displacement_fit_residual,window,first_cycle,record_cycles,steady,"
         "force_amplitude_spread,displacement_amplitude_spread,k_eq_spread,c_eq_spread\n";
    for (const auto& e : tests) {
      const auto& q = e.q;
      o << e.test.index << ',' << csv_text(e.test.entry) << ',' << conditions(e.test);
      for (double v :
           {q.K.real() / L, q.K.imag() / L, std::abs(q.K) / L, q.loss_factor, q.k_eq / L, q.c_eq / L,
            q.c_energy / L, q.k_secant / L, q.loop_energy / L, std::abs(q.F1), std::abs(q.U1), q.mean_force,
            q.mean_displacement, q.force_rms_residual, q.displacement_rms_residual})
        o << ',' << full(v);
      o << ',' << q.harmonics << ',' << e.window.cycles << ',' << e.window.count << ','
        << full(e.window_start) << ',' << full(e.window_end) << ',' << full(e.force_fit_residual) << ','
        << full(e.displacement_fit_residual) << ',' << (e.window.automatic ? "steady" : "index") << ','
        << e.window.first_cycle + 1 << ',' << e.window.record_cycles << ',' << (e.window.steady ? 1 : 0)
        << ',' << full(e.window.force_spread) << ',' << full(e.window.displacement_spread) << ','
        << full(e.window.stiffness_spread) << ',' << full(e.window.damping_spread) << '\n';
    }
    write_or_throw(o, file);
  }
  nlohmann::json run;
  run["trackdyn_version"] = TRACKDYN_VERSION;
  run["command"] = "extract";
  run["index_file"] = fs::absolute(x.index.file).string();
  run["index_hash_fnv1a64"] = x.index_hash;
  run["index"] = x.index.resolved;
  run["histories"] = nlohmann::json::array();
  for (const auto& e : tests)
    run["histories"].push_back({{"test", e.test.index},
                                {"file", e.test.entry},
                                {"path", fs::absolute(e.test.file).string()},
                                {"file_hash_fnv1a64", e.file_hash},
                                {"samples", e.samples},
                                {"window_samples", e.window.count},
                                {"window_cycles", e.window.cycles},
                                {"window_start_s", e.window_start},
                                {"window_end_s", e.window_end},
                                {"harmonics", e.q.harmonics},
                                {"window", e.window.automatic ? "steady criterion" : "index override"},
                                {"force_fit_residual", e.force_fit_residual},
                                {"displacement_fit_residual", e.displacement_fit_residual}});
  run["rejected"] = nlohmann::json::array();
  for (const auto& r : x.rejected)
    run["rejected"].push_back({{"test", r.test.index}, {"file", r.test.entry}, {"reason", r.reason}});
  run["conversions"] = x.table.conversions;
  run["trimmed"] = x.table.trimmed;
  run["warnings"] = x.table.warnings;
  run["definitions"] = {
      {"window",
       "default: the longest run of whole cycles whose first-harmonic |F1|, |U1| and K* = F1/U1 (re, im) "
       "stay within +-steady_tolerance of the run's mid-range plus 4 standard errors of one cycle's value; "
       "with "
       "skip_cycles, cycles or time_window: the last N whole cycles of the stretch they give"},
      {"fit_residual", "rms residual of the fit / rms of the first harmonic (|X1| / sqrt 2)"},
      {"measured conditions",
       "mean_force_N: the fitted mean force at the window's middle; measured_amplitude: |F1| (force control) "
       "or |U1| (displacement control)"},
      {"fit",
       "least squares: x(t) = c0 + c1 (t - t_mid) + sum_{n<=H} a_n cos(n w t) + b_n sin(n w t), "
       "for force and displacement (lab/periodic_fit)"},
      {"k_storage/k_loss", "first harmonic K* = F1/U1, e^{+iwt}"},
      {"k_eq/c_eq", "k_eq = Re K*, c_eq = Im K* / w"},
      {"c_energy", "loop area W per cycle / (pi w |U1|^2)"},
      {"k_secant", "peak-to-peak force / peak-to-peak displacement of the periodic parts"},
      {"per_m2", "per unit length: the per-sample value divided by the sample length"},
      {"signs", "force and displacement positive in compression"}};
  run["command_line"] = command_line;
  io::write_json(dir.path() / "run.json", run);
  dir.commit();
}

}  // namespace trackdyn::lab
