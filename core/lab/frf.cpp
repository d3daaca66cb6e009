#include "lab/frf.hpp"

#include "input/reader.hpp"
#include "io/atomic_dir.hpp"
#include "io/interrupt.hpp"
#include "io/json_file.hpp"
#include "io/text.hpp"
#include "lab/harmonic_test.hpp"
#include "parallel/parallel_for.hpp"
#include "plugin/provenance.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>

#ifndef TRACKDYN_VERSION
#define TRACKDYN_VERSION "0.0.0"
#endif

namespace trackdyn::lab {

namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kGolden = 0.38196601125010515;  // (3 - sqrt 5) / 2
constexpr int kMaxRefinements = 200;

/// A CSV file with text and number cells (numbers as %.10g); throws naming the file on failure.
class TextCsv {
 public:
  TextCsv(fs::path file, const std::vector<std::string>& columns) : file_(std::move(file)) {
    out_ = std::fopen(file_.c_str(), "w");
    if (out_ == nullptr)
      throw std::runtime_error("cannot write " + file_.string() + ": " + std::strerror(errno));
    std::string header;
    for (const auto& c : columns) header += (header.empty() ? "" : ",") + c;
    put(header + "\n");
  }
  ~TextCsv() {
    if (out_ != nullptr) std::fclose(out_);
  }
  TextCsv(const TextCsv&) = delete;
  TextCsv& operator=(const TextCsv&) = delete;
  /// Cells: strings as given (identifiers, never quoted), doubles as %.10g.
  void row(const std::vector<std::string>& cells) {
    std::string line;
    for (const auto& c : cells) line += (line.empty() ? "" : ",") + c;
    put(line + "\n");
  }
  static std::string cell(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.10g", v);
    return b;
  }
  void close() {
    if (out_ == nullptr) return;
    const bool flushed = std::fflush(out_) == 0 && !std::ferror(out_);
    const int rc = std::fclose(out_);
    out_ = nullptr;
    if (!flushed || rc != 0) throw io::write_failed(file_);
  }

 private:
  void put(const std::string& s) {
    if (std::fputs(s.c_str(), out_) < 0 || std::ferror(out_)) throw io::write_failed(file_);
  }
  fs::path file_;
  std::FILE* out_ = nullptr;
};

FrfPoint evaluate(const FrfCurveSpec& s, double f, const FrfNumerics& n) {
  if (s.method == FrfMethod::time_domain) {
    try {
      return time_domain_receptance(*s.law, f, s.preload, s.amplitude, s.settle_time, n);
    } catch (const io::Interrupted&) {
      throw;
    } catch (const std::exception& e) {
      const std::string why = e.what();
      const bool steady = why.find("no steady state") != std::string::npos;
      throw std::runtime_error("frf case '" + s.case_name + "': " + why +
                               (steady ? " (here: raise [numerics] max_time, s of harmonic forcing, or "
                                         "steady_tolerance)"
                                       : ""));
    }
  }
  const auto H = analytic_receptance(*s.law, f, s.preload, n.mass);
  if (!H) throw std::logic_error("frf: analytic curve of a law without complex stiffness");
  FrfPoint p;
  p.frequency = f;
  p.H = *H;
  const auto K = s.law->complex_stiffness(2.0 * kPi * f, s.preload, 1.0);
  p.sample_force = std::abs(*K * *H) * s.amplitude;
  return p;
}

std::string curve_label(const FrfCurveSpec& s) {
  return "case '" + s.case_name + "', P = " + io::number_text(s.preload, 6) + " N, " + method_name(s.method);
}

}  // namespace

const char* method_name(FrfMethod m) { return m == FrfMethod::time_domain ? "time_domain" : "analytic"; }

double phase_delay_deg(std::complex<double> H) {
  double d = std::atan2(-H.imag(), H.real()) * 180.0 / kPi;  // -arg H, in [-180, 180]
  if (d <= -90.0) d += 360.0;
  return d;
}

std::optional<std::complex<double>> analytic_receptance(const plugin::LawInstance& law, double frequency,
                                                        double preload, double mass) {
  const double w = 2.0 * kPi * frequency;
  const auto K = law.complex_stiffness(w, preload, 1.0);
  if (!K) return std::nullopt;
  return 1.0 / (*K - mass * w * w);
}

FrfPoint time_domain_receptance(const plugin::LawInstance& law, double frequency, double preload,
                                double amplitude, double settle_time, const FrfNumerics& n) {
  HarmonicTest t;
  t.sample_length = 1.0;
  t.preload = preload;
  t.amplitude = amplitude;
  t.control = Control::force;
  t.frequency = frequency;
  t.cycles = n.cycles;
  t.mass = n.mass;
  t.steps_per_cycle = n.steps_per_cycle;
  t.preload_ramp = n.preload_ramp;
  t.preload_hold = n.preload_hold;
  t.steady_tolerance = n.steady_tolerance;
  t.settle_cycles = static_cast<int>(std::min(1e8, std::ceil(settle_time * frequency)));
  t.max_cycles =
      static_cast<int>(std::min(1e9, std::max(std::ceil(n.max_time * frequency),
                                              static_cast<double>(t.settle_cycles) + 2.0 * n.cycles)));
  const HarmonicResult r = run_harmonic_test(law, t);
  FrfPoint p;
  p.frequency = frequency;
  p.H = r.receptance;
  p.harmonic_cycles = r.harmonic_cycles;
  p.steady_change = r.steady_change;
  p.sample_force = r.force_amplitude;
  return p;
}

double automatic_settle_time(const plugin::LawInstance& law, double preload, const FrfNumerics& n) {
  if (!law.law().has_complex_stiffness() || !(n.mass > 0.0)) return 0.0;
  // Undamped natural frequency: w^2 = Re K*(w) / M, by fixed-point iteration from K*(0).
  double w = 0.0;
  for (int it = 0; it < 200; ++it) {
    const double k = law.complex_stiffness(w, preload, 1.0)->real();
    if (!(k > 0.0)) return 0.0;
    const double next = std::sqrt(k / n.mass);
    const bool done = std::abs(next - w) <= 1e-12 * next;
    w = next;
    if (done) break;
  }
  const auto K = *law.complex_stiffness(w, preload, 1.0);
  const double eta = K.imag() / K.real();
  if (!(eta > 0.0)) return 0.5 * n.max_time;
  return std::min(n.settle_decay_times * 2.0 / (eta * w), 0.5 * n.max_time);
}

// Interior points above both neighbours by more than 1e-6 relative: a flat curve (a static
// spring) is not a peak however its last digits round (they differ between compilers).
std::vector<std::size_t> local_maxima(const std::vector<FrfPoint>& points) {
  constexpr double kFlat = 1e-6;
  std::vector<std::size_t> out;
  for (std::size_t i = 1; i + 1 < points.size(); ++i) {
    const double g = std::abs(points[i].H) / (1.0 + kFlat);
    if (g > std::abs(points[i - 1].H) && g > std::abs(points[i + 1].H)) out.push_back(i);
  }
  return out;
}

FrfPeak refine_peak(const std::vector<FrfPoint>& points, std::size_t i,
                    const std::function<FrfPoint(double)>& evaluate_at, double resolution,
                    std::vector<FrfPoint>& added) {
  if (i == 0 || i + 1 >= points.size()) throw std::invalid_argument("refine_peak: not an interior point");
  double a = points[i - 1].frequency, b = points[i].frequency, c = points[i + 1].frequency;
  double gb = std::abs(points[i].H);
  FrfPeak peak;
  peak.frequency = b;
  peak.H = points[i].H;
  while (c - a > resolution && peak.evaluations < kMaxRefinements) {
    const double x = c - b > b - a ? b + kGolden * (c - b) : b - kGolden * (b - a);
    if (!(x > a && x < c) || x == b) break;  // the bracket is at rounding level
    FrfPoint p = evaluate_at(x);
    p.refined = true;
    added.push_back(p);
    ++peak.evaluations;
    const double gx = std::abs(p.H);
    if (gx > gb) {
      (x > b ? a : c) = b;
      b = x;
      gb = gx;
      peak.frequency = x;
      peak.H = p.H;
    } else {
      (x > b ? c : a) = x;
    }
  }
  peak.bracket_low = a;
  peak.bracket_high = c;
  return peak;
}

std::vector<FrfCurve> compute_curves(const std::vector<FrfCurveSpec>& specs, const FrfNumerics& n,
                                     unsigned jobs, const std::function<void(const std::string&)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  auto report = [&](const std::string& msg) {  // from parallel_for's progress: one at a time
    if (progress) progress(msg);
  };

  std::vector<FrfCurve> curves(specs.size());
  struct Task {
    std::size_t curve, point;
    double cost;
  };
  std::vector<Task> tasks;
  for (std::size_t c = 0; c < specs.size(); ++c) {
    curves[c].spec = specs[c];
    const bool td = specs[c].method == FrfMethod::time_domain;
    for (double f : specs[c].grid) {
      if (td && !(f > 0.0)) continue;
      FrfPoint p;
      p.frequency = f;
      curves[c].points.push_back(p);
      // Steps of a time-domain test ~ f (ramp + hold + settle + windows); analytic ones are free.
      const double cost =
          td ? f * (n.preload_ramp + n.preload_hold + specs[c].settle_time) + 2.0 * n.cycles : 0.0;
      tasks.push_back({c, curves[c].points.size() - 1, cost});
    }
  }
  // The most expensive first, so the threads finish together.
  std::stable_sort(tasks.begin(), tasks.end(), [](const Task& x, const Task& y) { return x.cost > y.cost; });
  std::vector<std::size_t> remaining(curves.size());
  for (std::size_t c = 0; c < curves.size(); ++c) remaining[c] = curves[c].points.size();
  // SIGINT/SIGTERM (io/interrupt.hpp) stops at the next task.
  parallel::parallel_for(
      tasks.size(), jobs,
      [&](std::size_t k) {
        io::throw_if_interrupted();
        const Task& t = tasks[k];
        FrfCurve& curve = curves[t.curve];
        curve.points[t.point] = evaluate(curve.spec, curve.points[t.point].frequency, n);
      },
      [&](std::size_t k, std::size_t) {
        const FrfCurve& curve = curves[tasks[k].curve];
        if (--remaining[tasks[k].curve] == 0)
          report("frf: " + curve_label(curve.spec) + ": " + std::to_string(curve.points.size()) +
                 " grid points done (" + io::number_text(elapsed(), 6) + " s)");
      });

  // Peaks of every curve, refined in parallel (each refinement is sequential).
  struct PeakTask {
    std::size_t curve, index;
    FrfPeak peak;
    std::vector<FrfPoint> added;
  };
  std::vector<PeakTask> peak_tasks;
  for (std::size_t c = 0; c < curves.size(); ++c)
    for (std::size_t i : local_maxima(curves[c].points)) peak_tasks.push_back({c, i, {}, {}});
  // Time-domain refinements (the slow ones) first.
  std::stable_sort(peak_tasks.begin(), peak_tasks.end(), [&](const PeakTask& x, const PeakTask& y) {
    auto weight = [&](const PeakTask& p) {
      const auto& s = curves[p.curve].spec;
      return s.method == FrfMethod::time_domain
                 ? curves[p.curve].points[p.index].frequency * (1.0 + s.settle_time)
                 : 0.0;
    };
    return weight(x) > weight(y);
  });
  parallel::parallel_for(
      peak_tasks.size(), jobs,
      [&](std::size_t k) {
        io::throw_if_interrupted();
        PeakTask& t = peak_tasks[k];
        const FrfCurve& curve = curves[t.curve];
        t.peak = refine_peak(
            curve.points, t.index, [&](double f) { return evaluate(curve.spec, f, n); }, n.peak_resolution,
            t.added);
      },
      [&](std::size_t k, std::size_t) {
        const PeakTask& t = peak_tasks[k];
        report("frf: " + curve_label(curves[t.curve].spec) + ": peak at " +
               io::number_text(t.peak.frequency, 6) + " Hz, |H| = " + io::number_text(std::abs(t.peak.H), 6) +
               " m/N (" + std::to_string(t.peak.evaluations) + " refinements, " +
               io::number_text(elapsed(), 6) + " s)");
      });
  for (auto& t : peak_tasks) {
    FrfCurve& curve = curves[t.curve];
    curve.peaks.push_back(t.peak);
    curve.points.insert(curve.points.end(), t.added.begin(), t.added.end());
  }
  for (auto& curve : curves) {
    std::stable_sort(curve.points.begin(), curve.points.end(),
                     [](const FrfPoint& x, const FrfPoint& y) { return x.frequency < y.frequency; });
    std::sort(curve.peaks.begin(), curve.peaks.end(),
              [](const FrfPeak& x, const FrfPeak& y) { return x.frequency < y.frequency; });
  }
  return curves;
}

std::vector<double> frequency_grid(const FrfCase& c) {
  const double span = c.frequency_max - c.frequency_min;
  const auto count = static_cast<long>(std::floor(span / c.frequency_step + 1e-9));
  std::vector<double> grid;
  for (long k = 0; k <= count; ++k)
    grid.push_back(c.frequency_min + static_cast<double>(k) * c.frequency_step);
  return grid;
}

FrfProtocol load_frf(const fs::path& file, const plugin::Registry& registry) {
  const std::string f = file.string();
  toml::table doc = input::parse_toml_file(file, "frf input");
  FrfProtocol p;
  p.file = file;
  static const toml::table empty;
  input::Reader root({&doc}, "", f);
  root.text("description", "free text", "", false);

  auto sample = root.table("sample", false, "the sample: a rigid mass on 1 m of the law");
  input::Reader sr = sample ? *sample : input::Reader({&empty}, "sample", f);
  FrfNumerics& n = p.numerics;
  if (sr.has("length"))
    throw input::InputError(
        sr.where("length") +
        "key 'sample.length': the frf sample is fixed at 1 m (per-unit-length receptance); "
        "remove the key");
  n.mass = sr.real("mass", "kg", "rigid mass on the 1 m sample (UIC60 rail: 60.21 kg)", 60.21, 0.0, 1e9);
  sr.finish({"mass"});
  root.resolved["sample"] = sr.resolved;
  root.resolved["sample"]["length"] = 1.0;

  auto numerics = root.table("numerics", false, "time integration, steady state and peak refinement");
  input::Reader nr = numerics ? *numerics : input::Reader({&empty}, "numerics", f);
  n.steps_per_cycle =
      static_cast<int>(nr.integer("steps_per_cycle", "time steps per cycle", 200, 200, 100000));
  n.steady_tolerance = nr.real("steady_tolerance", "-",
                               "relative window-to-window change of K* and U1 for steady", 1e-5, 1e-9, 0.1);
  n.cycles = static_cast<int>(nr.integer("cycles", "cycles per measured window", 8, 1, 1000));
  n.preload_ramp = nr.real("preload_ramp", "s", "linear ramp of the preload", 1.0, 1e-6, 1e4);
  n.preload_hold =
      nr.real("preload_hold", "s", "hold of the preload before the harmonic force", 1.0, 0.0, 1e4);
  n.max_time = nr.real("max_time", "s", "harmonic forcing allowed to reach steady state", 60.0, 1e-3, 1e5);
  n.settle_decay_times =
      nr.real("settle_decay_times", "-", "decay times 2/(eta w_n) settled before measuring (automatic)", 10.0,
              0.0, 100.0);
  n.peak_resolution = nr.real("peak_resolution", "Hz", "final bracket of each refined peak", 0.05, 1e-6, 1e3);
  nr.finish({"steps_per_cycle", "steady_tolerance", "cycles", "preload_ramp", "preload_hold", "max_time",
             "settle_decay_times", "peak_resolution"});
  root.resolved["numerics"] = nr.resolved;

  const std::vector<std::string> case_keys{"name",        "law",           "parameters",    "preloads",
                                           "amplitude",   "frequency_min", "frequency_max", "frequency_step",
                                           "settle_time", "time_domain",   "analytic"};
  if (!root.has("cases"))
    root.report_missing("cases", "[[cases]] tables: name, law, parameters, preloads, frequency range", "key",
                        "");
  auto cases = root.tables("cases");
  if (cases.empty())
    throw input::InputError(root.where("cases") + "key 'cases': expected at least one [[cases]] table");
  root.resolved["cases"] = nlohmann::json::array();
  std::set<std::string> names;
  for (auto& cr : cases) {
    cr.expect(case_keys);
    FrfCase c;
    c.name = cr.text("name", "case name (for the output's `case` column)", std::nullopt, true);
    if (!names.insert(c.name).second)
      throw input::InputError(cr.where("name") + "key '" + cr.path("name") + "': case name \"" + c.name +
                              "\" is used twice; names must be unique");
    c.law = scenario::read_law(cr, registry);
    c.preloads = cr.reals("preloads", "N", "static preload on the sample", 0.0, 1e9);
    c.amplitude = cr.real("amplitude", "N", "harmonic force amplitude", 1e3, 1e-9, 1e9);
    c.frequency_min = cr.real("frequency_min", "Hz", "first grid frequency", std::nullopt, 0.0, 1e4);
    c.frequency_max = cr.real("frequency_max", "Hz", "last grid frequency", std::nullopt, 0.0, 1e4);
    c.frequency_step = cr.real("frequency_step", "Hz", "grid step", std::nullopt, 1e-6, 1e4);
    if (c.frequency_max < c.frequency_min)
      throw input::InputError(cr.where("frequency_max") + "key '" + cr.path("frequency_max") + "': value " +
                              io::number_text(c.frequency_max, 6) +
                              " Hz is below frequency_min = " + io::number_text(c.frequency_min, 6) +
                              " Hz; allowed [" + io::number_text(c.frequency_min, 6) + ", 10000] Hz");
    if ((c.frequency_max - c.frequency_min) / c.frequency_step > 1e5)
      throw input::InputError(cr.where("frequency_step") + "key '" + cr.path("frequency_step") + "': value " +
                              io::number_text(c.frequency_step, 6) +
                              " Hz gives more than 100000 grid points; allowed >= " +
                              io::number_text((c.frequency_max - c.frequency_min) / 1e5, 6) + " Hz");
    if (cr.has("settle_time"))
      c.settle_time =
          cr.real("settle_time", "s", "harmonic forcing before measuring", std::nullopt, 0.0, 1e5);
    c.time_domain = cr.flag("time_domain", "compute the time-domain curve", true);
    c.analytic = cr.flag("analytic", "compute the linearised analytic curve (if the law has K*)", true);
    const bool has_k = c.law.instance->law().has_complex_stiffness();
    if (!c.time_domain && !(c.analytic && has_k))
      throw input::InputError(cr.where("time_domain") + "key '" + cr.path("time_domain") +
                              "': false leaves nothing to compute" +
                              (c.analytic ? " (law '" + c.law.name + "' has no complex stiffness K*)" : "") +
                              "; set time_domain = true");
    if (c.time_domain && !(c.frequency_max > 0.0))
      throw input::InputError(cr.where("frequency_max") + "key '" + cr.path("frequency_max") +
                              "': value 0 Hz leaves the time-domain curve empty; allowed (0, 10000] Hz");
    cr.finish(case_keys);
    root.resolved["cases"].push_back(cr.resolved);
    p.cases.push_back(std::move(c));
  }
  root.finish({"description", "sample", "numerics", "cases"});
  p.resolved = root.resolved;
  return p;
}

std::string format_peaks(const std::vector<FrfCurve>& curves) {
  std::ostringstream out;
  out << std::left << std::setw(18) << "case" << std::right << std::setw(12) << "preload_N" << std::setw(13)
      << "method" << std::setw(14) << "peak_Hz" << std::setw(14) << "|H|_m_per_N" << std::setw(11)
      << "phase_deg"
      << "\n";
  for (const auto& c : curves)
    for (const auto& p : c.peaks) {
      char line[160];
      std::snprintf(line, sizeof line, "%12.0f%13s%14.3f%14.4e%11.2f", c.spec.preload,
                    method_name(c.spec.method), p.frequency, std::abs(p.H), phase_delay_deg(p.H));
      out << std::left << std::setw(18) << c.spec.case_name << line << "\n";
    }
  return out.str();
}

std::vector<FrfCurve> run_frf(const FrfProtocol& p, const fs::path& out, const FrfRunOptions& options) {
  const auto wall0 = std::chrono::steady_clock::now();
  io::AtomicDirectory dir(out);
  const FrfNumerics& n = p.numerics;
  std::vector<FrfCurveSpec> specs;
  nlohmann::json notes = nlohmann::json::array();
  for (const auto& c : p.cases) {
    const bool has_k = c.law.instance->law().has_complex_stiffness();
    if (c.analytic && !has_k) {
      const std::string note = "case '" + c.name + "': law '" + c.law.name +
                               "' has no complex stiffness K*: only the time-domain curve is computed";
      notes.push_back(note);
      if (!options.quiet) spdlog::warn("frf: {}", note);
    }
    const auto grid = frequency_grid(c);
    for (double P : c.preloads) {
      FrfCurveSpec s;
      s.case_name = c.name;
      s.law = c.law.instance;
      s.preload = P;
      s.amplitude = c.amplitude;
      s.grid = grid;
      if (c.time_domain) {
        s.method = FrfMethod::time_domain;
        s.settle_time = c.settle_time ? *c.settle_time : automatic_settle_time(*c.law.instance, P, n);
        specs.push_back(s);
      }
      if (c.analytic && has_k) {
        s.method = FrfMethod::analytic;
        s.settle_time = 0.0;
        specs.push_back(s);
      }
    }
  }
  if (!options.quiet) spdlog::info("frf: {} curves of {} cases", specs.size(), p.cases.size());
  std::function<void(const std::string&)> progress;
  if (!options.quiet) progress = [](const std::string& m) { spdlog::info("{}", m); };
  const auto curves = compute_curves(specs, n, options.jobs, progress);
  const double compute_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  // Static compliance 1/K*(0; P) for the amplification column (NaN without K*).
  auto static_compliance = [&](const FrfCurveSpec& s) {
    const auto H0 = analytic_receptance(*s.law, 0.0, s.preload, n.mass);
    return H0 ? std::abs(*H0) : kNaN;
  };
  TextCsv frf(dir.path() / "frf.csv",
              {"case", "preload_N", "frequency_Hz", "method", "amplitude_ratio_m_per_N", "phase_deg",
               "receptance_real_m_per_N", "receptance_imag_m_per_N", "amplitude_N", "refined",
               "harmonic_cycles", "steady_change", "sample_force_amplitude_N"});
  TextCsv peaks(dir.path() / "peaks.csv",
                {"case", "preload_N", "peak_frequency_Hz", "peak_amplitude_m_per_N", "method", "phase_deg",
                 "bracket_low_Hz", "bracket_high_Hz", "refinements", "amplitude_N", "amplification",
                 "sample_force_amplitude_N"});
  const auto C = TextCsv::cell;
  nlohmann::json curve_json = nlohmann::json::array();
  for (const auto& c : curves) {
    const auto& s = c.spec;
    for (const auto& pt : c.points)
      frf.row({s.case_name, C(s.preload), C(pt.frequency), method_name(s.method), C(std::abs(pt.H)),
               C(phase_delay_deg(pt.H)), C(pt.H.real()), C(pt.H.imag()), C(s.amplitude),
               pt.refined ? "1" : "0", std::to_string(pt.harmonic_cycles), C(pt.steady_change),
               C(pt.sample_force)});
    const double h0 = static_compliance(s);
    nlohmann::json pj = nlohmann::json::array();
    for (const auto& pk : c.peaks) {
      // |F1| in the sample at the peak frequency (from the evaluated point).
      double force = kNaN;
      for (const auto& pt : c.points)
        if (pt.frequency == pk.frequency) force = pt.sample_force;
      peaks.row({s.case_name, C(s.preload), C(pk.frequency), C(std::abs(pk.H)), method_name(s.method),
                 C(phase_delay_deg(pk.H)), C(pk.bracket_low), C(pk.bracket_high),
                 std::to_string(pk.evaluations), C(s.amplitude), C(std::abs(pk.H) / h0), C(force)});
      pj.push_back({{"frequency_Hz", pk.frequency},
                    {"amplitude_m_per_N", std::abs(pk.H)},
                    {"phase_deg", phase_delay_deg(pk.H)},
                    {"bracket_Hz", {pk.bracket_low, pk.bracket_high}},
                    {"refinements", pk.evaluations}});
    }
    curve_json.push_back({{"case", s.case_name},
                          {"preload_N", s.preload},
                          {"amplitude_N", s.amplitude},
                          {"method", method_name(s.method)},
                          {"points", c.points.size()},
                          {"settle_time_s", s.settle_time},
                          {"peaks", pj}});
  }
  frf.close();
  peaks.close();

  nlohmann::json run;
  run["trackdyn_version"] = TRACKDYN_VERSION;
  run["frf_file"] = fs::absolute(p.file).string();
  run["input"] = p.resolved;
  nlohmann::json plugins = nlohmann::json::array();
  std::set<std::string> seen;
  for (const auto& c : p.cases) {
    if (!seen.insert(c.law.name).second) continue;
    plugins.push_back(plugin::provenance(c.law.instance->law()));
  }
  run["plugins"] = plugins;
  run["curves"] = curve_json;
  run["notes"] = notes;
  const double x = kPi / n.steps_per_cycle;
  run["newmark_frequency_warp"] = std::tan(x) / x - 1.0;
  run["definitions"] = {
      {"receptance",
       "H = U1/Fa1 (m/N), first harmonics of the mass displacement (down +) and of the actuator "
       "force, e^{+iwt}; sample length 1 m"},
      {"phase_deg", "phase delay -arg H in degrees, in (-90, 270]"},
      {"time_domain",
       "run_harmonic_test (force control, Newmark average acceleration) until the window-to-window "
       "change of K* and U1 <= steady_tolerance"},
      {"analytic", "1/(K*(w; P) - M w^2), the law's linearisation about the preload"},
      {"newmark_frequency_warp",
       "e = tan(pi/N)/(pi/N) - 1: the time-domain response at f is the exact one at "
       "f (1 + e) for a linear law"},
      {"peaks",
       "strict local maxima of |H| on the grid, refined by golden-section search to a bracket <= "
       "peak_resolution; the peak is the evaluated point of largest |H|"},
      {"amplification", "|H_peak| / |H(0)|, H(0) = 1/K*(0; P) the static compliance"},
      {"sample_force_amplitude_N", "|F1| of the law force in the sample (analytic: |K* H| A)"}};
  run["command_line"] = options.command_line;
  run["timings_s"] = {
      {"compute", compute_s},
      {"total", std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count()}};
  io::write_json(dir.path() / "run.json", run);
  dir.commit();
  return curves;
}

}  // namespace trackdyn::lab
