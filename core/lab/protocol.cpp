#include "lab/protocol.hpp"

#include "input/reader.hpp"
#include "io/atomic_dir.hpp"
#include "io/csv_writer.hpp"
#include "io/json_file.hpp"
#include "plugin/provenance.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <fstream>
#include <iomanip>
#include <limits>

#ifndef TRACKDYN_VERSION
#define TRACKDYN_VERSION "0.0.0"
#endif

namespace trackdyn::lab {

namespace fs = std::filesystem;

LabProtocol load_lab_protocol(const fs::path& file, const plugin::Registry& registry) {
  const std::string f = file.string();
  toml::table doc = input::parse_toml_file(file, "lab protocol");
  constexpr double inf = std::numeric_limits<double>::infinity();
  LabProtocol p;
  p.file = file;
  input::Reader root({&doc}, "", f);
  root.text("description", "free text", "", false);
  auto law = root.table("law", true, "the law under test: law = NAME and [law.parameters]");
  law->expect({"law", "parameters", "temperature"});
  p.law = scenario::read_law(*law, registry, true);
  law->finish({"law", "parameters", "temperature"});
  root.resolved["law"] = law->resolved;

  static const toml::table empty;
  auto sample = root.table("sample", false, "the sample");
  input::Reader sr = sample ? *sample : input::Reader({&empty}, "sample", f);
  p.base.sample_length = sr.real("length", "m", "sample length", 0.75, 1e-6, 1e3);
  p.base.mass = sr.real("mass", "kg", "rigid mass on the sample", 0.0, 0.0, inf);
  if (p.law.temperature) {
    p.base.temperature = p.law.temperature->value;
    p.base.shift = p.law.temperature->shift;
  }
  sr.finish({"length", "mass"});
  root.resolved["sample"] = sr.resolved;

  auto proto = root.table("protocol", true, "the test matrix");
  const std::string control =
      proto->word("control", "force- or displacement-controlled", {"force", "displacement"}, "force");
  p.base.control = control == "force" ? Control::force : Control::displacement;
  p.preloads = proto->reals("preloads", "N", "static force on the sample", 0.0, inf);
  p.amplitudes = proto->reals("amplitudes", control == "force" ? "N" : "m", "dynamic amplitude", 0.0, inf);
  p.frequencies = proto->reals("frequencies", "Hz", "test frequency", 1e-3, 1e4);
  p.base.cycles = static_cast<int>(proto->integer("cycles", "measured cycles", 4, 1, 1000));
  p.base.settle_cycles =
      static_cast<int>(proto->integer("settle_cycles", "cycles before measuring", 6, 0, 10000));
  p.base.steps_per_cycle =
      static_cast<int>(proto->integer("steps_per_cycle", "time steps per cycle", 400, 16, 100000));
  p.base.preload_ramp = proto->real("preload_ramp", "s", "linear ramp of the preload", 1.0, 1e-6, 1e4);
  p.base.preload_hold =
      proto->real("preload_hold", "s", "hold of the preload before the harmonic", 2.0, 0.0, 1e5);
  proto->finish({"control", "preloads", "amplitudes", "frequencies", "cycles", "settle_cycles",
                 "steps_per_cycle", "preload_ramp", "preload_hold"});
  for (double a : p.amplitudes)
    if (!(a > 0.0))
      throw input::InputError(proto->where("amplitudes") +
                              "key 'protocol.amplitudes': an amplitude must be > 0");
  root.resolved["protocol"] = proto->resolved;
  root.finish({"description", "law", "sample", "protocol"});
  p.resolved = root.resolved;
  return p;
}

std::size_t run_lab(const LabProtocol& p, const fs::path& out, const std::string& command_line, bool quiet) {
  const auto wall0 = std::chrono::steady_clock::now();
  io::AtomicDirectory dir(out);
  const bool force = p.base.control == Control::force;
  const double L = p.base.sample_length;
  // Per unit length first (the seed table's columns, readable by `trackdyn fit`), then the other
  // definitions, then the per-sample values (sample_*; the sample length is in the comment).
  io::CsvWriter csv(dir.path() / "table.csv",
                    {"preload_N",
                     "frequency_Hz",
                     force ? "amplitude_N" : "amplitude_m",
                     "k_eq_N_per_m2",
                     "c_eq_Ns_per_m2",
                     "loss_factor",
                     "k_abs_N_per_m2",
                     "c_energy_Ns_per_m2",
                     "k_secant_N_per_m2",
                     "static_displacement_m",
                     "displacement_amplitude_m",
                     "force_amplitude_N",
                     "loop_energy_J",
                     "model_k_eq_N_per_m2",
                     "model_c_eq_Ns_per_m2",
                     "sample_k_eq_N_per_m",
                     "sample_c_eq_Ns_per_m",
                     "sample_k_abs_N_per_m",
                     "sample_c_energy_Ns_per_m",
                     "sample_k_secant_N_per_m"},
                    {"trackdyn lab: law '" + p.law.name + "' on the virtual bench (simulated, not measured)",
                     "sample_length_m = " + std::to_string(L)});
  std::size_t cases = 0;
  const std::size_t total = p.preloads.size() * p.amplitudes.size() * p.frequencies.size();
  try {
    for (double P : p.preloads)
      for (double A : p.amplitudes)
        for (double fr : p.frequencies) {
          HarmonicTest t = p.base;
          t.preload = P;
          t.amplitude = A;
          t.frequency = fr;
          const HarmonicResult r = run_harmonic_test(*p.law.instance, t);
          // The law's own model of the test (NaN when it offers none): its first-harmonic stiffness
          // at the test's displacement amplitude when it has one (an amplitude-dependent law), else
          // its linearisation K* about the preload.
          double mk = std::numeric_limits<double>::quiet_NaN(), ml = mk;
          // At a temperature: b_T K(a_T w; P / b_T, a), the shifted law (temperature/shift.hpp; the
          // displacement amplitude is not shifted).
          const double aT = p.base.shift.a(p.base.temperature), bT = p.base.shift.b(p.base.temperature);
          const double a_test = force ? r.displacement_amplitude : A;
          if (const auto K = p.law.instance->harmonic_stiffness(2.0 * M_PI * fr * aT, P / bT, a_test, L)) {
            mk = bT * K->real();
            ml = bT * K->imag();
          }
          const double w = 2.0 * M_PI * fr;
          csv.row({P,
                   fr,
                   A,
                   r.k_eq / L,
                   r.c_eq / L,
                   r.loss_factor,
                   r.k_abs / L,
                   r.c_energy / L,
                   r.k_secant / L,
                   r.static_displacement,
                   r.displacement_amplitude,
                   r.force_amplitude,
                   r.loop_energy,
                   mk / L,
                   ml / (w * L),
                   r.k_eq,
                   r.c_eq,
                   r.k_abs,
                   r.c_energy,
                   r.k_secant});
          ++cases;
          if (!quiet) spdlog::info("lab: case {}/{}: P = {} N, f = {} Hz", cases, total, P, fr);
        }
  } catch (const plugin::PluginError& e) {  // a plugin fault: where the protocol names the law
    throw plugin::PluginError(p.law.where + e.what());
  }
  csv.close();
  nlohmann::json run;
  run["trackdyn_version"] = TRACKDYN_VERSION;
  run["protocol_file"] = fs::absolute(p.file).string();
  run["protocol"] = p.resolved;
  run["plugins"] = nlohmann::json::array({plugin::provenance(p.law.instance->law())});
  run["cases"] = cases;
  run["definitions"] = {
      {"K*",
       "first harmonic K* = F1/U1 by least squares over whole measured cycles (mean, drift and 9 "
       "harmonics fitted), e^{+iwt}"},
      {"k_eq_N_per_m2/c_eq_Ns_per_m2", "k_eq = Re K* / L, c_eq = Im K* / (w L): the seed paper's quantities"},
      {"loss_factor", "Im K* / Re K*"},
      {"k_abs_N_per_m2", "|K*| / L"},
      {"c_energy_Ns_per_m2", "loop area W per cycle / (pi w |U1|^2 L)"},
      {"k_secant_N_per_m2", "(F_max - F_min) / (u_max - u_min) / L of the periodic part"},
      {"sample_*", "the same quantities per sample (N/m, N s/m): the per-unit-length value times L"},
      {"model_*",
       "the law's harmonic_stiffness at the test's displacement amplitude (the measured |U1| under force "
       "control) when it has one, else its complex_stiffness about the preload (NaN when it has neither)"}};
  run["command_line"] = command_line;
  run["timings_s"] = {
      {"total", std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count()}};
  io::write_json(dir.path() / "run.json", run);
  dir.commit();
  return cases;
}

}  // namespace trackdyn::lab
