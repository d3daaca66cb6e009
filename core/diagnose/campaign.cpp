#include "diagnose/campaign.hpp"

#include "input/reader.hpp"
#include "io/atomic_dir.hpp"
#include "io/json_file.hpp"
#include "io/text.hpp"
#include "lab/measured_histories.hpp"
#include "lab/periodic_fit.hpp"
#include "plugin/provenance.hpp"
#include "random/rng.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#ifndef TRACKDYN_VERSION
#define TRACKDYN_VERSION "0.0.0"
#endif

namespace trackdyn::diagnose {

namespace fs = std::filesystem;
using input::InputError;

namespace {

// ---- small helpers -------------------------------------------------------------------------------

std::string full(double v) { return io::round_trip_text(v); }

using random::Rng;
using random::splitmix64;

// Stream tags: the baseline, the effects, the k/c noise and each record's noise draw from their
// own streams, so changing one part of a campaign leaves the others' numbers as they were.
constexpr std::uint64_t kBaseStream = 0x62617365ull, kEffectStream = 0x65666665ull,
                        kTableStream = 0x7461626cull, kSignalStream = 0x7369676eull;

// The plausible range the measured-table reader accepts for k_eq (N/m^2).
constexpr double kMinK = 1e5, kMaxK = 1e11;

// ---- the baseline and its effects -----------------------------------------------------------------

struct Zener {
  double k1, k2, c2, x;
  [[nodiscard]] std::complex<double> K(double w) const {  // K*_ref (g = 1), per unit length
    const std::complex<double> iwc(0.0, w * c2);
    return k1 + k2 * iwc / (k2 + iwc);
  }
  [[nodiscard]] double tau() const { return c2 / k2; }
};

// Berg's steady loop under u = a sin(wt): k' / (F_fmax / x2) as a function of r = a / x2 (README
// of friction_zener: k' = (2 / (pi a)) int_{-pi/2}^{pi/2} F_up(a sin t) sin t dt, Simpson's rule).
double berg_storage_ratio(double r) {
  const double f = 0.5 * (-(1.0 + r) + std::sqrt((1.0 + r) * (1.0 + r) + 4.0 * r));  // F_a / F_fmax
  auto up = [&](double s) {  // F_up / F_fmax at u = a s (u / x2 = r s)
    const double e = r * s + r;
    return -f + e / ((1.0 + f) + e) * (1.0 + f);
  };
  constexpr int n = 256;
  double sum = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double th = -0.5 * M_PI + M_PI * k / n;
    const double w = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
    sum += w * up(std::sin(th)) * std::sin(th);
  }
  const double integral = sum * (M_PI / n) / 3.0;
  return 2.0 / (M_PI * r) * integral;
}

/// The upper median (the middle element; for an even count the larger of the two middle ones).
double upper_median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double geometric_mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += std::log(x);
  return std::exp(s / static_cast<double>(v.size()));
}

struct Friction {
  double F_fmax, x2, share;
};

// Berg friction whose k' is `share` of the baseline's k_eq at the protocol's smallest force
// amplitude (middle preload, geometric mean frequency); the baseline's parallel spring gives up
// that share, so the level stays.
Friction size_friction(Zener& z, double share, double x2, const CampaignProtocol& p, double P0) {
  const double P = upper_median(p.preloads), w = 2.0 * M_PI * geometric_mean(p.frequencies);
  const double g = std::pow(1.0 + P / P0, z.x);
  const double A = *std::min_element(p.amplitudes.begin(), p.amplitudes.end());
  const std::complex<double> K = z.K(w);
  const double a = p.control == lab::Control::force ? A / (p.sample_length * g * std::abs(K))
                                                    : A;  // displacement amplitude, m
  const double k_friction = share * K.real();
  z.k1 -= k_friction;
  return {k_friction * x2 / berg_storage_ratio(a / x2), x2, share};
}

// The Iwan element of a Payne truth: a share of the drawn Zener's storage at the smallest
// amplitude moves to it (so k_eq there is unchanged), its median slip a multiple of the
// geometric-mean displacement amplitude.
struct IwanSize {
  double k = 0.0, delta = 0.0;
};
IwanSize size_iwan(Zener& z, double share, double slip, const CampaignProtocol& p, double P0) {
  const double P = upper_median(p.preloads), w = 2.0 * M_PI * geometric_mean(p.frequencies);
  const double g = std::pow(1.0 + P / P0, z.x);
  const std::complex<double> K = z.K(w);
  const double a = p.control == lab::Control::force
                       ? geometric_mean(p.amplitudes) / (p.sample_length * g * std::abs(K))
                       : geometric_mean(p.amplitudes);
  const double k = share * K.real();
  z.k1 = std::max(0.2 * z.k1, z.k1 - k);
  return {k, slip * a};
}

// kappa_u such that the parallel spring is stiffer by `gain` at the largest static deflection
// u0 = P_max / (l k1_0 g(P_max)): (kappa_u u0)^2 = gain.
double stiffening_kappa(const Zener& z, double gain, const CampaignProtocol& p, double P0) {
  const double P = *std::max_element(p.preloads.begin(), p.preloads.end());
  const double u0 = P / (p.sample_length * z.k1 * std::pow(1.0 + P / P0, z.x));
  return std::sqrt(gain) / u0;
}

std::string effects_text(const TruthLaw& truth) {
  const std::vector<Effect>& hidden = truth.hidden;
  if (hidden.empty()) return truth.draw_seed ? "none" : "none declared";
  std::string s;
  for (Effect e : hidden) s += (s.empty() ? "" : ", ") + to_string(e);
  return s;
}

bool has(const std::vector<Effect>& v, Effect e) { return std::find(v.begin(), v.end(), e) != v.end(); }

// ---- validation -----------------------------------------------------------------------------------

void require(bool ok, const std::string& what) {
  if (!ok) throw InputError("campaign: " + what);
}

void validate(const CampaignProtocol& p, const CampaignNoise& n) {
  require(p.sample_length > 0.0 && std::isfinite(p.sample_length), "the sample length must be > 0 m");
  require(!p.preloads.empty() && !p.frequencies.empty() && !p.amplitudes.empty(),
          "preloads, frequencies and amplitudes must each hold at least one value");
  for (double P : p.preloads) require(P >= 0.0 && std::isfinite(P), "a preload must be >= 0 N");
  for (double f : p.frequencies) require(f > 0.0 && std::isfinite(f), "a frequency must be > 0 Hz");
  for (double a : p.amplitudes)
    require(a > 0.0 && std::isfinite(a),
            p.control == lab::Control::force ? "an amplitude must be > 0 N" : "an amplitude must be > 0 m");
  for (double T : p.temperatures)
    require(T > -100.0 && T < 200.0, "a temperature must lie in -100 .. 200 deg C");
  require(p.jitter.frequency >= 0.0 && p.jitter.frequency <= 0.1 && p.jitter.preload >= 0.0 &&
              p.jitter.preload <= 0.1 && p.jitter.amplitude >= 0.0 && p.jitter.amplitude <= 0.1 &&
              p.jitter.temperature >= 0.0 && p.jitter.temperature <= 2.0,
          "jitter must lie in [0, 0.1] (relative) and [0, 2] K (temperature)");
  require(n.relative >= 0.0 && n.relative <= 0.5, "noise.relative must be in [0, 0.5]");
  require(n.absolute_k >= 0.0 && n.absolute_c >= 0.0 && std::isfinite(n.absolute_k) &&
              std::isfinite(n.absolute_c),
          "noise.absolute_k and noise.absolute_c must be >= 0");
  require(n.signal >= 0.0 && n.signal <= 0.5, "noise.signal must be in [0, 0.5]");
  require(n.replicates >= 1 && n.replicates <= 100000, "noise.replicates must be in [1, 100000]");
  require(n.replicates == 1 || n.relative > 0.0 || n.absolute_k > 0.0 || n.absolute_c > 0.0 || n.signal > 0.0,
          "replicates = " + std::to_string(n.replicates) +
              " without noise would give identical rows, which a measured table refuses: give noise "
              "or replicates = 1");
}

nlohmann::json parameters_json(const TruthLaw& t) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, v] : t.parameters) std::visit([&, &name = name](const auto& x) { j[name] = x; }, v);
  return j;
}

std::string parameter_text(const ParameterValue& v, bool quote) {
  if (const double* d = std::get_if<double>(&v)) return full(*d);
  const std::string& s = std::get<std::string>(v);
  return quote ? "\"" + s + "\"" : s;
}

}  // namespace

// ---- effects --------------------------------------------------------------------------------------

std::string to_string(Effect effect) {
  switch (effect) {
    case Effect::frequency:
      return "frequency_dependence";
    case Effect::amplitude:
      return "amplitude_dependence";
    case Effect::preload:
      return "preload_dependence";
    case Effect::temperature:
      return "temperature_dependence";
    case Effect::payne:
      return "payne_softening";
    case Effect::stiffening:
      return "preload_stiffening";
  }
  return "unknown";
}

std::string cause_name(Effect effect) {
  switch (effect) {
    case Effect::payne:
      return to_string(Effect::amplitude);
    case Effect::stiffening:
      return to_string(Effect::preload);
    default:
      return to_string(effect);
  }
}

std::vector<std::string> effect_names() {
  std::vector<std::string> out;
  for (Effect e : kAllEffects) out.push_back(to_string(e));
  return out;
}

std::optional<Effect> parse_effect(std::string_view name) {
  for (Effect e : kAllEffects)
    if (to_string(e) == name) return e;
  return std::nullopt;
}

namespace {
std::vector<double> log_spaced(double lo, double hi, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(lo * std::pow(hi / lo, static_cast<double>(i) / (n - 1)));
  return v;
}
}  // namespace

std::vector<std::string> design_names() {
  return {"factorial", "amplitude_sweep", "master_curve", "preload_series", "isotherms", "measured"};
}

CampaignProtocol design_protocol(const std::string& design) {
  CampaignProtocol p;
  if (design == "factorial") return p;
  if (design == "amplitude_sweep") {
    p.frequencies = {5.0};
    p.preloads = {20e3};
    p.amplitudes = log_spaced(0.5e3, 10e3, 12);
  } else if (design == "master_curve") {
    p.frequencies = log_spaced(0.5, 50.0, 15);
    p.preloads = {20e3};
    p.amplitudes = {2.5e3};
  } else if (design == "preload_series") {
    p.frequencies = {5.0};
    p.amplitudes = {2.5e3};
    p.preloads = log_spaced(5e3, 60e3, 10);
  } else if (design == "isotherms") {
    p.frequencies = log_spaced(0.5, 40.0, 8);
    p.preloads = {20e3};
    p.amplitudes = {2.5e3};
    p.temperatures = {-10.0, 0.0, 10.0, 20.0, 30.0, 40.0, 50.0};
  } else if (design == "measured") {
    p.jitter.frequency = 0.005;
    p.jitter.preload = 0.02;
    p.jitter.amplitude = 0.04;
  } else {
    std::string all;
    for (const auto& d : design_names()) all += (all.empty() ? "" : ", ") + d;
    throw InputError("campaign: unknown design '" + design + "' (one of: " + all + ")");
  }
  return p;
}

lab::HarmonicTest campaign_numerics() {
  lab::HarmonicTest t;
  t.cycles = 4;
  t.settle_cycles = 8;
  t.steps_per_cycle = 128;
  t.preload_ramp = 0.25;
  t.preload_hold = 0.5;
  t.steady_tolerance = 1e-6;
  t.max_cycles = 4000;
  return t;
}

// ---- the truth ------------------------------------------------------------------------------------

TruthLaw draw_truth(const std::vector<Effect>& hidden_in, unsigned long long seed,
                    const CampaignProtocol& protocol) {
  std::vector<Effect> hidden;
  for (Effect e : kAllEffects)
    if (has(hidden_in, e)) hidden.push_back(e);
  if (has(hidden, Effect::amplitude) && has(hidden, Effect::payne))
    throw InputError(
        "campaign: amplitude_dependence and payne_softening are both amplitude causes; hide one");
  if (has(hidden, Effect::preload) && has(hidden, Effect::stiffening))
    throw InputError("campaign: preload_dependence and preload_stiffening are both preload causes; hide one");
  if (has(hidden, Effect::temperature) && protocol.temperatures.size() < 2)
    throw InputError(
        "campaign: a hidden temperature dependence needs a protocol with two temperatures or more");
  Rng base(seed ^ kBaseStream), fx(seed ^ kEffectStream);
  constexpr double spread = 1.4;  // log-uniform factor x/÷ 1.4 on the seed's values
  Zener z{62e6 * base.log_uniform(1.0 / spread, spread), 9.6e6 * base.log_uniform(1.0 / spread, spread),
          0.7e6 * base.log_uniform(1.0 / spread, spread), base.uniform(0.10, 0.35)};
  constexpr double P0 = 64e3;
  // Which law carries a single frequency or amplitude effect (drawn even when not used, so the
  // draws below do not depend on it).
  const bool alternative = fx.uniform() < 0.5;
  const double alpha = fx.uniform(0.3, 0.7);
  const double k3_ratio = fx.log_uniform(0.3, 1.0), tau_decades = fx.uniform(1.0, 2.0);
  const double x2 = fx.log_uniform(20e-6, 150e-6), share = fx.uniform(0.10, 0.40);
  const double dx_c = fx.sign() * fx.uniform(0.20, 0.45);
  // Temperature (drawn in its own stream so the draws above stay): WLF about the protocol's middle
  // temperature with C1 in [6, 12] and C2 in [80, 150] K, kept above the divergence: over -10..50 C
  // a_T spans 4-9 decades, the range rubber pads and ERS compounds show near room temperature.
  Rng tx(seed ^ 0x74656d70ull);
  const double c1 = tx.uniform(6.0, 12.0), c2 = tx.uniform(80.0, 150.0);
  // Payne softening and deflection stiffening (their own stream too): an Iwan element carrying
  // 20-45 % of k_eq at the smallest amplitude, its median slip 0.3-1.5 times the geometric-mean
  // amplitude (so the storage falls across the protocol's amplitudes), sharpness m 0.4-0.8; a
  // spring that stiffens by 15-60 % at the largest static deflection.
  Rng px(seed ^ 0x7061796eull);
  const double iwan_share = px.uniform(0.20, 0.45), iwan_slip = px.log_uniform(0.3, 1.5),
               iwan_m = px.uniform(0.4, 0.8), stiffening = px.uniform(0.15, 0.60);

  TruthLaw t;
  t.hidden = hidden;
  t.draw_seed = seed;
  const std::vector<std::pair<std::string, ParameterValue>> preload{
      {"P0", P0},
      {"x", z.x},
      {"preload_measure", std::string("per_support")},
      {"form", std::string("incremental")}};
  std::ostringstream d;
  d << "ERS-like Zener (draw seed " << seed << ": k1_0 " << io::number_text(z.k1 / 1e6, 4) << " MN/m^2, k2_0 "
    << io::number_text(z.k2 / 1e6, 4) << " MN/m^2, c2_0 " << io::number_text(z.c2 / 1e6, 4) << " MN s/m^2, x "
    << io::number_text(z.x, 4) << ")";
  // The law carries the effects but temperature (the host's shift).
  std::vector<Effect> in_law = hidden;
  std::erase(in_law, Effect::temperature);
  const bool extended = in_law.size() > 1 || has(in_law, Effect::preload) || has(in_law, Effect::payne) ||
                        has(in_law, Effect::stiffening) ||
                        (in_law.size() == 1 && in_law[0] != Effect::preload && alternative);
  if (in_law.empty()) {
    t.law = "zener_preload";
    t.parameters = {{"k1_0", z.k1}, {"k2_0", z.k2}, {"c2_0", z.c2}};
    d << (hidden.empty() ? ", no hidden effect" : ", no effect in the law");
  } else if (!extended && in_law[0] == Effect::frequency) {
    // Cole-Cole broadening of the drawn Zener: the same relaxed (k1) and unrelaxed (k1 + k2)
    // stiffness and relaxation time; K = ks (k0 + c0 s) / (ks + k0 + c0 s), s = (iw)^alpha.
    const double E0 = z.k1, Einf = z.k1 + z.k2;
    const double k0 = E0 * Einf / (Einf - E0), ks = Einf, c0 = std::pow(z.tau(), alpha) * (k0 + ks);
    t.law = "fractional_zener";
    t.parameters = {
        {"k_0", k0}, {"c_0", c0}, {"alpha", alpha}, {"variant", std::string("zener")}, {"k_series_0", ks}};
    d << "; frequency dependence: fractional (Cole-Cole) Zener, alpha " << io::number_text(alpha, 4)
      << ", same relaxed/unrelaxed stiffness and relaxation time";
  } else if (!extended && in_law[0] == Effect::amplitude) {
    const Friction fr = size_friction(z, share, x2, protocol, P0);
    t.law = "friction_zener";
    t.parameters = {{"k_e", z.k1}, {"k2", z.k2}, {"c2", z.c2}, {"F_fmax", fr.F_fmax}, {"x2", fr.x2}};
    d << "; amplitude dependence: Berg friction F_fmax " << io::number_text(fr.F_fmax, 4) << " N/m, x2 "
      << io::number_text(fr.x2 * 1e6, 4) << " um, " << io::number_text(100 * share, 4)
      << " % of k_eq at the smallest amplitude";
  } else {
    t.law = "zener_extended";
    std::vector<std::pair<std::string, ParameterValue>> extra;
    std::string what;
    if (has(hidden, Effect::frequency)) {
      // A faster branch: its relaxation frequency 1/(2 pi tau3) lies in or just above the band, where
      // it stiffens k_eq and keeps c_eq from falling as 1/w^2 as a single Zener's does. (A slower one
      // is a spring in the band, nearly absorbed by k1_0, and needs ~tau3 of settling on the bench.)
      const double k3 = k3_ratio * z.k2, tau3 = z.tau() * std::pow(10.0, -tau_decades);
      extra.insert(extra.end(), {{"k3_0", k3}, {"c3_0", k3 * tau3}});
      what += "; frequency dependence: second Maxwell branch k3_0 " + io::number_text(k3 / 1e6, 4) +
              " MN/m^2, tau3 " + io::number_text(tau3 * 1e3, 4) + " ms (" + io::number_text(tau_decades, 4) +
              " decades faster than tau2)";
    }
    if (has(hidden, Effect::amplitude)) {
      const Friction fr = size_friction(z, share, x2, protocol, P0);
      extra.insert(extra.end(), {{"F_fmax", fr.F_fmax}, {"x2", fr.x2}});
      what += "; amplitude dependence: Berg friction F_fmax " + io::number_text(fr.F_fmax, 4) + " N/m, x2 " +
              io::number_text(fr.x2 * 1e6, 4) + " um, " + io::number_text(100 * share, 4) +
              " % of k_eq at the smallest amplitude";
    }
    if (has(hidden, Effect::preload)) {
      extra.emplace_back("dx_c", dx_c);
      what += "; preload dependence: dashpots scale with (1 + P/P0)^(x + " + io::number_text(dx_c, 4) + ")";
    }
    if (has(hidden, Effect::payne)) {
      const IwanSize iw = size_iwan(z, iwan_share, iwan_slip, protocol, P0);
      extra.insert(extra.end(), {{"k_iwan", iw.k}, {"delta_iwan", iw.delta}, {"m_iwan", iwan_m}});
      what += "; Payne softening: Iwan element k_iwan " + io::number_text(iw.k / 1e6, 4) +
              " MN/m^2, median slip " + io::number_text(iw.delta * 1e6, 4) + " um, m " +
              io::number_text(iwan_m, 4) + ", " + io::number_text(100 * iwan_share, 4) +
              " % of k_eq at the smallest amplitude";
    }
    if (has(hidden, Effect::stiffening)) {
      const double kappa = stiffening_kappa(z, stiffening, protocol, P0);
      extra.emplace_back("kappa_u", kappa);
      what += "; preload stiffening: k1_0 (1 + (kappa_u u)^2), kappa_u " + io::number_text(kappa, 4) +
              " 1/m (+" + io::number_text(100 * stiffening, 4) + " % at the largest static deflection)";
    }
    t.parameters = {{"k1_0", z.k1}, {"k2_0", z.k2}, {"c2_0", z.c2}};
    t.parameters.insert(t.parameters.end(), extra.begin(), extra.end());
    d << what;
  }
  t.parameters.insert(t.parameters.end(), preload.begin(), preload.end());
  if (has(hidden, Effect::temperature)) {
    std::vector<double> temps = protocol.temperatures;
    std::sort(temps.begin(), temps.end());
    t.shift.horizontal = temperature::Horizontal::wlf;
    t.shift.reference = temps[temps.size() / 2];
    t.shift.c1 = c1;
    t.shift.c2 = std::max(c2, t.shift.reference - temps.front() + 20.0);
    d << "; temperature dependence: " << t.shift.describe();
  }
  t.description = d.str();
  return t;
}

std::vector<std::pair<std::string, ParameterValue>> law_parameters(const plugin::LawInstance& instance) {
  std::vector<std::pair<std::string, ParameterValue>> out;
  const auto schema = instance.law().schema();
  const auto values = instance.values();
  for (std::size_t k = 0; k < schema.size(); ++k) {
    if (schema[k].kind == TD_PARAM_CHOICE)
      out.emplace_back(schema[k].name, io::split(schema[k].choices ? schema[k].choices : "",
                                                 '|')[static_cast<std::size_t>(values[k])]);
    else
      out.emplace_back(schema[k].name, values[k]);
  }
  return out;
}

scenario::LawChoice instantiate(const TruthLaw& truth, const plugin::Registry& registry) {
  toml::table params;
  for (const auto& [name, v] : truth.parameters) {
    if (params.contains(name))
      throw InputError("truth law '" + truth.law + "': parameter '" + name + "' given twice");
    std::visit([&, &name = name](const auto& x) { params.insert(name, x); }, v);
  }
  toml::table t;
  t.insert("law", truth.law);
  t.insert("parameters", std::move(params));
  input::Reader r({&t}, "truth", "truth law '" + truth.law + "'");
  r.expect({"law", "parameters"});
  scenario::LawChoice choice = scenario::read_law(r, registry);
  r.finish({"law", "parameters"});
  return choice;
}

// ---- the campaign ---------------------------------------------------------------------------------

Campaign make_campaign(const TruthLaw& truth, const CampaignProtocol& protocol, const CampaignNoise& noise,
                       const plugin::Registry& registry, const CampaignProgress& progress) {
  validate(protocol, noise);
  const auto wall0 = std::chrono::steady_clock::now();
  const scenario::LawChoice choice = instantiate(truth, registry);
  Campaign c;
  c.truth = truth;
  c.truth.parameters = law_parameters(*choice.instance);
  c.protocol = protocol;
  c.noise = noise;
  const double L = protocol.sample_length;

  // The bench, in the order `trackdyn lab` runs a protocol.
  const std::vector<double> temperatures =
      protocol.temperatures.empty() ? std::vector<double>{20.0} : protocol.temperatures;
  const std::size_t total = temperatures.size() * protocol.preloads.size() * protocol.amplitudes.size() *
                            protocol.frequencies.size();
  Rng jitter_rng(noise.seed ^ 0x6a697474ull);
  const auto jittered = [&](double nominal, double sd, bool relative) {
    if (sd == 0.0) return nominal;
    const double z = std::clamp(jitter_rng.normal(), -3.0, 3.0);
    return relative ? nominal * (1.0 + sd * z) : nominal + sd * z;
  };
  for (double T : temperatures)
    for (double P : protocol.preloads)
      for (double A : protocol.amplitudes)
        for (double f : protocol.frequencies) {
          lab::HarmonicTest t = protocol.numerics;
          t.sample_length = L;
          t.control = protocol.control;
          t.preload = jittered(P, protocol.jitter.preload, true);
          t.amplitude = jittered(A, protocol.jitter.amplitude, true);
          t.frequency = jittered(f, protocol.jitter.frequency, true);
          t.temperature = jittered(T, protocol.jitter.temperature, false);
          t.shift = truth.shift;
          c.clean.push_back(lab::run_harmonic_test(*choice.instance, t));
          c.tests.push_back(t);
          if (progress) progress(c.tests.size(), total, t);
        }
  const auto wall1 = std::chrono::steady_clock::now();

  // The measurement: k/c noise per row, then (signal > 0) the noisy record's reduction.
  Rng table_rng(noise.seed ^ kTableStream);
  c.table.file = "(synthetic campaign)";
  c.table.sample_length = L;
  for (std::size_t i = 0; i < c.tests.size(); ++i) {
    const double k_clean = c.clean[i].k_eq / L, c_clean = c.clean[i].c_eq / L;
    for (int rep = 1; rep <= noise.replicates; ++rep) {
      CampaignRow row;
      row.test = i;
      row.replicate = rep;
      for (int attempt = 0;; ++attempt) {
        const double zk = table_rng.normal(), ak = table_rng.normal();
        const double zc = table_rng.normal(), ac = table_rng.normal();
        row.k_target = k_clean * (1.0 + noise.relative * zk) + noise.absolute_k * ak;
        row.c_target = c_clean * (1.0 + noise.relative * zc) + noise.absolute_c * ac;
        if (row.k_target > kMinK && row.k_target < kMaxK && row.c_target >= 0.0) break;
        if (attempt == 1000)
          throw InputError("campaign: the noise (relative " + io::number_text(noise.relative, 4) +
                           ", absolute " + io::number_text(noise.absolute_k, 4) + " N/m^2, " +
                           io::number_text(noise.absolute_c, 4) +
                           " N s/m^2) gives c_eq < 0 or an implausible k_eq in 1000 draws at " +
                           io::number_text(c.tests[i].frequency, 4) + " Hz: lower it");
      }
      row.k_eq = row.k_target;
      row.c_eq = row.c_target;
      c.rows.push_back(row);
      if (noise.signal > 0.0) {
        // A record whose reduction gives c_eq < 0 (possible at tiny loss angles) is drawn again.
        for (int attempt = 0;; ++attempt) {
          c.rows.back().signal_seed = splitmix64(noise.seed ^ kSignalStream) + c.rows.size() * 1000003ull +
                                      static_cast<std::uint64_t>(attempt);
          const SyntheticHistory h = campaign_history(c, c.rows.size() - 1);
          const lab::HarmonicQuantities q =
              lab::fit_periodic(h.t, h.u, h.f, c.tests[i].frequency, {.peak_to_peak = false});
          c.rows.back().k_eq = q.k_eq / L;
          c.rows.back().c_eq = q.c_eq / L;
          if (q.c_eq >= 0.0 && q.k_eq / L > kMinK) break;
          if (attempt == 1000)
            throw InputError("campaign: noise.signal = " + io::number_text(noise.signal, 4) +
                             " gives c_eq < 0 in 1000 records at " +
                             io::number_text(c.tests[i].frequency, 4) + " Hz: lower it");
        }
      }
      lab::MeasuredPoint p;
      p.frequency = c.tests[i].frequency;
      p.preload = c.tests[i].preload;
      p.amplitude = c.tests[i].amplitude;
      p.force_amplitude = protocol.control == lab::Control::force;
      if (!protocol.temperatures.empty()) p.temperature = c.tests[i].temperature;
      p.k_eq = c.rows.back().k_eq;
      p.c_eq = c.rows.back().c_eq;
      p.row = c.rows.size();
      c.table.points.push_back(p);
    }
  }

  const lab::HarmonicTest& nm = protocol.numerics;
  int max_cycles = 0;
  double max_change = 0.0;
  for (const auto& r : c.clean) {
    max_cycles = std::max(max_cycles, r.harmonic_cycles);
    max_change = std::max(max_change, r.steady_change);
  }
  nlohmann::json& j = c.provenance;
  j["trackdyn_version"] = TRACKDYN_VERSION;
  j["command"] = "campaign";
  j["synthetic"] = true;
  j["truth"] = {{"law", c.truth.law},
                {"parameters", parameters_json(c.truth)},
                {"hidden", nlohmann::json::array()},
                {"description", c.truth.description},
                {"draw_seed", truth.draw_seed ? nlohmann::json(*truth.draw_seed) : nlohmann::json("given")}};
  for (Effect e : c.truth.hidden) j["truth"]["hidden"].push_back(to_string(e));
  j["plugins"] = nlohmann::json::array({plugin::provenance(choice.instance->law())});
  j["protocol"] = {
      {"control", protocol.control == lab::Control::force ? "force" : "displacement"},
      {"temperatures_C", protocol.temperatures},
      {"jitter",
       {{"frequency", protocol.jitter.frequency},
        {"preload", protocol.jitter.preload},
        {"amplitude", protocol.jitter.amplitude},
        {"temperature_K", protocol.jitter.temperature}}},
      {"sample_length_m", L},
      {"preloads_N", protocol.preloads},
      {protocol.control == lab::Control::force ? "amplitudes_N" : "amplitudes_m", protocol.amplitudes},
      {"frequencies_Hz", protocol.frequencies},
      {"order", "preload x amplitude x frequency"},
      {"cycles", nm.cycles},
      {"settle_cycles", nm.settle_cycles},
      {"steps_per_cycle", nm.steps_per_cycle},
      {"preload_ramp_s", nm.preload_ramp},
      {"preload_hold_s", nm.preload_hold},
      {"steady_tolerance", nm.steady_tolerance},
      {"max_cycles", nm.max_cycles}};
  j["noise"] = {{"relative", noise.relative},
                {"absolute_k_N_per_m2", noise.absolute_k},
                {"absolute_c_Ns_per_m2", noise.absolute_c},
                {"signal", noise.signal},
                {"replicates", noise.replicates},
                {"seed", noise.seed},
                {"model",
                 "measured = clean (1 + relative N(0,1)) + absolute N(0,1), independently for k_eq and c_eq "
                 "and every replicate (redrawn where c_eq < 0 or k_eq is implausible); each record: the "
                 "bench's window with the force's first harmonic moved to the measured K*, plus white noise "
                 "of signal x each signal's first-harmonic amplitude (the row is then that record's "
                 "reduction)"}};
  j["tests"] = c.tests.size();
  j["rows"] = c.rows.size();
  j["bench"] = {{"max_harmonic_cycles", max_cycles}, {"max_steady_change", max_change}};
  j["timings_s"] = {
      {"bench", std::chrono::duration<double>(wall1 - wall0).count()},
      {"total", std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count()}};
  return c;
}

SyntheticHistory campaign_history(const Campaign& c, std::size_t row_index) {
  const CampaignRow& row = c.rows.at(row_index);
  const lab::HarmonicResult& r = c.clean.at(row.test);
  const double L = c.protocol.sample_length, freq = c.tests[row.test].frequency, w = 2.0 * M_PI * freq;
  const lab::HarmonicQuantities q = lab::fit_periodic(r.t, r.u, r.f, freq, {.peak_to_peak = false});
  // Per sample: move the force's first harmonic by dK U1 so the record reduces to the target.
  const std::complex<double> dK(L * row.k_target - q.k_eq, w * (L * row.c_target - q.c_eq));
  const std::complex<double> dF1 = dK * q.U1;
  SyntheticHistory h{r.t, r.f, r.u};
  for (std::size_t k = 0; k < h.t.size(); ++k)
    h.f[k] += (dF1 * std::exp(std::complex<double>(0.0, w * h.t[k]))).real();
  if (c.noise.signal > 0.0) {
    Rng rng(row.signal_seed);
    const double sf = c.noise.signal * std::abs(q.F1 + dF1), su = c.noise.signal * std::abs(q.U1);
    for (std::size_t k = 0; k < h.t.size(); ++k) {
      h.f[k] += sf * rng.normal();
      h.u[k] += su * rng.normal();
    }
  }
  return h;
}

// ---- output ---------------------------------------------------------------------------------------

void write_campaign(const Campaign& c, const fs::path& out_dir, bool histories,
                    const std::string& command_line) {
  io::AtomicDirectory dir(out_dir);
  const double L = c.protocol.sample_length;
  const std::string law = "law '" + c.truth.law + "'";
  std::string params;
  for (const auto& [name, v] : c.truth.parameters)
    params += (params.empty() ? "" : ", ") + name + " = " + parameter_text(v, false);
  auto one_line = [](std::string s) {
    std::replace(s.begin(), s.end(), '\n', ' ');
    return s;
  };
  const std::string seeds = (c.truth.draw_seed ? "truth drawn with seed " + std::to_string(*c.truth.draw_seed)
                                               : std::string("truth given")) +
                            ", noise seed " + std::to_string(c.noise.seed);
  const std::string noise_text = "k_eq, c_eq each x (1 + " + full(c.noise.relative) +
                                 " N(0,1)) + N(0,1) x (" + full(c.noise.absolute_k) + " N/m^2, " +
                                 full(c.noise.absolute_c) + " N s/m^2); record noise " +
                                 full(c.noise.signal) + " x amplitude";
  {
    std::ostringstream o;
    o << "# SYNTHETIC measured table made by trackdyn campaign: a known truth on the virtual lab bench, not "
         "a "
         "lab measurement\n"
      << "# truth: " << law << ", hidden effects: " << effects_text(c.truth) << "; "
      << one_line(c.truth.description) << "\n# truth parameters: " << params << "\n# " << seeds
      << "; noise: " << noise_text
      << "\n# rows: " << (c.protocol.temperatures.empty() ? "" : "temperature x ")
      << "preload x amplitude x frequency ("
      << (c.protocol.control == lab::Control::force ? "force" : "displacement")
      << " control); each condition " << c.noise.replicates << " time(s) in consecutive rows (replicates 1.."
      << c.noise.replicates << ")\n"
      << "# sample_length_m = " << full(L) << "\n"
      << "frequency_Hz,preload_N,"
      << (c.protocol.control == lab::Control::force ? "amplitude_N" : "amplitude_m")
      << (c.protocol.temperatures.empty() ? "" : ",temperature_C") << ",k_eq_N_per_m2,c_eq_Ns_per_m2\n";
    for (const auto& row : c.rows) {
      const auto& t = c.tests[row.test];
      o << full(t.frequency) << ',' << full(t.preload) << ',' << full(t.amplitude);
      if (!c.protocol.temperatures.empty()) o << ',' << full(t.temperature);
      o << ',' << full(row.k_eq) << ',' << full(row.c_eq) << '\n';
    }
    io::write_text_file(dir.path() / "table.csv", o.str());
  }
  {
    std::ostringstream o;
    o << "# Truth law of a SYNTHETIC campaign (trackdyn campaign); hidden effects: " << effects_text(c.truth)
      << "\n# " << one_line(c.truth.description) << "\n# " << seeds
      << "\n# Paste into a scenario ([foundation] or [variants.foundation]); for a lab protocol rename the\n"
      << "# tables to [law] and [law.parameters].\n"
      << "[foundation]\ntype = \"nodal\"\nlaw = \"" << c.truth.law << "\"\n[foundation.parameters]\n";
    for (const auto& [name, v] : c.truth.parameters) o << name << " = " << parameter_text(v, true) << '\n';
    io::write_text_file(dir.path() / "truth.toml", o.str());
  }
  nlohmann::json run = c.provenance;
  run["command_line"] = command_line;
  run["outputs"] = {{"table.csv", "the measured table (per unit length), one row per replicate"},
                    {"truth.toml", "the truth law as a scenario [foundation] block"}};
  if (histories) {
    const fs::path hd = dir.path() / "histories";
    fs::create_directories(hd);
    std::ostringstream idx;
    idx << "# SYNTHETIC time histories made by trackdyn campaign (" << law
        << ", hidden effects: " << effects_text(c.truth) << "; " << seeds << ")\n"
        << "# One record per row of ../table.csv (row_0001.csv is its first data row): the bench's measured\n"
        << "# window (whole cycles), force and displacement per sample, + = compression.\n"
        << "[measured]\nsample_length = " << full(L) << "\n";
    char name[32];
    for (std::size_t k = 0; k < c.rows.size(); ++k) {
      const auto& row = c.rows[k];
      const auto& t = c.tests[row.test];
      std::snprintf(name, sizeof name, "row_%04zu.csv", k + 1);
      const SyntheticHistory h = campaign_history(c, k);
      lab::write_history_csv(hd / name, h.t, h.f, h.u,
                             {"SYNTHETIC record (trackdyn campaign, " + law + "): preload " +
                                  full(t.preload) + " N, force amplitude " + full(t.amplitude) + " N, " +
                                  full(t.frequency) + " Hz, replicate " + std::to_string(row.replicate),
                              "the bench's last " + std::to_string(t.cycles) + " cycles (" +
                                  std::to_string(c.clean[row.test].harmonic_cycles) +
                                  " harmonic cycles run); noise: " + noise_text});
      idx << "\n[[test]]\nfile = \"" << name << "\"\nfrequency = " << full(t.frequency)
          << "\npreload = " << full(t.preload)
          << (c.protocol.control == lab::Control::force ? "\namplitude = " : "\namplitude_m = ")
          << full(t.amplitude) << "\n";
      if (!c.protocol.temperatures.empty()) idx << "temperature = " << full(t.temperature) << "\n";
    }
    io::write_text_file(hd / "index.toml", idx.str());
    run["outputs"]["histories/index.toml"] = "a histories index (trackdyn extract), one CSV per row";
  }
  io::write_json(dir.path() / "run.json", run);
  dir.commit();
}

}  // namespace trackdyn::diagnose
