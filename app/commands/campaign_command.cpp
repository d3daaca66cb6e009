#include "commands/campaign_command.hpp"

#include "input/reader.hpp"
#include "io/fnv1a.hpp"

#include <iostream>
#include <limits>

namespace trackdyn::diagnose {

namespace fs = std::filesystem;
using input::InputError;

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr long long kMaxSeed = 1LL << 62;

std::vector<Effect> read_effects(input::Reader& draw) {
  draw.consume("effects");
  std::vector<Effect> out;
  const toml::node* n = draw.node("effects");
  if (n == nullptr) draw.report_missing("effects", "the hidden effects, a list (may be empty)", "key", "");
  std::string allowed;
  for (const auto& e : effect_names()) allowed += (allowed.empty() ? "" : ", ") + ("\"" + e + "\"");
  const toml::array* arr = n->as_array();
  if (arr == nullptr)
    throw InputError(draw.where("effects") + "key '" + draw.path("effects") +
                     "': expected a list of effects (" + allowed + "; [] for none), found " +
                     input::type_name(*n));
  nlohmann::json resolved = nlohmann::json::array();
  for (const auto& item : *arr) {
    const auto* s = item.as_string();
    const std::optional<Effect> e = s ? parse_effect(s->get()) : std::nullopt;
    if (!e) {
      const std::string found = s ? "\"" + s->get() + "\"" : input::type_name(item);
      std::string guess = s ? input::closest(s->get(), effect_names()) : "";
      for (const auto& name : effect_names())  // "amplitude" for "amplitude_dependence"
        if (s && guess.empty() && !s->get().empty() && name.rfind(s->get(), 0) == 0) guess = name;
      throw InputError(input::where(item, draw.file()) + "key '" + draw.path("effects") + "': " + found +
                       " is not an effect; use any of " + allowed +
                       (guess.empty() ? "" : " (did you mean \"" + guess + "\"?)"));
    }
    if (std::find(out.begin(), out.end(), *e) != out.end())
      throw InputError(input::where(item, draw.file()) + "key '" + draw.path("effects") + "': \"" +
                       to_string(*e) + "\" is listed twice");
    out.push_back(*e);
    resolved.push_back(to_string(*e));
  }
  draw.resolved["effects"] = resolved;
  return out;
}

void read_protocol(input::Reader& root, CampaignProtocol& p) {
  static const toml::table empty;
  auto opt = root.table("protocol", false, "the test matrix and the bench numerics");
  input::Reader r = opt ? *opt : input::Reader({&empty}, "protocol", root.file());
  const std::vector<std::string> keys{"design",     "sample_length", "preloads",        "frequencies",
                                      "amplitudes", "temperatures",  "control",         "jitter",
                                      "cycles",     "settle_cycles", "steps_per_cycle", "steady_tolerance",
                                      "max_cycles", "preload_ramp",  "preload_hold"};
  r.expect(keys);
  // A design (diagnose/campaign.hpp design_protocol) gives the defaults; the keys below override.
  const std::string design =
      r.word("design", "the test design the defaults come from", design_names(), "factorial");
  const CampaignProtocol d = design_protocol(design);
  auto list = [&](const char* key, const char* unit, const char* doc, double lo, double hi,
                  const std::vector<double>& fallback) {
    if (!r.has(key)) {
      r.consume(key);
      r.resolved[key] = fallback;
      return fallback;
    }
    return r.reals(key, unit, doc, lo, hi);
  };
  p.sample_length = r.real("sample_length", "m", "sample length", d.sample_length, 1e-6, 1e3);
  p.preloads = list("preloads", "N", "static force on the sample", 0.0, inf, d.preloads);
  p.frequencies = list("frequencies", "Hz", "test frequency", 1e-3, 1e4, d.frequencies);
  p.control =
      r.word("control", "what the amplitudes are: forces (N) or displacements (m)", {"force", "displacement"},
             d.control == lab::Control::force ? "force" : "displacement") == "force"
          ? lab::Control::force
          : lab::Control::displacement;
  p.amplitudes =
      list("amplitudes", p.control == lab::Control::force ? "N" : "m", "amplitude", 0.0, inf, d.amplitudes);
  p.temperatures = list("temperatures", "deg C", "test temperature (none: no temperature column)", -100.0,
                        300.0, d.temperatures);
  p.jitter = d.jitter;
  if (auto j = r.table("jitter", false, "scatter of the measured conditions about the nominal ones")) {
    j->expect({"frequency", "preload", "amplitude", "temperature"});
    p.jitter.frequency =
        j->real("frequency", "1", "relative scatter of the frequency", d.jitter.frequency, 0.0, 0.1);
    p.jitter.preload = j->real("preload", "1", "relative scatter of the preload", d.jitter.preload, 0.0, 0.1);
    p.jitter.amplitude =
        j->real("amplitude", "1", "relative scatter of the amplitude", d.jitter.amplitude, 0.0, 0.1);
    p.jitter.temperature =
        j->real("temperature", "K", "scatter of the temperature", d.jitter.temperature, 0.0, 2.0);
    j->finish({"frequency", "preload", "amplitude", "temperature"});
    r.resolved["jitter"] = j->resolved;
  }
  for (double a : p.amplitudes)
    if (!(a > 0.0))
      throw InputError(r.where("amplitudes") + "key '" + r.path("amplitudes") +
                       "': an amplitude must be > 0 " + (p.control == lab::Control::force ? "N" : "m"));
  lab::HarmonicTest& n = p.numerics;
  n.cycles = static_cast<int>(r.integer("cycles", "measured cycles per window", d.numerics.cycles, 1, 1000));
  n.settle_cycles = static_cast<int>(
      r.integer("settle_cycles", "cycles before the first window", d.numerics.settle_cycles, 0, 100000));
  n.steps_per_cycle = static_cast<int>(
      r.integer("steps_per_cycle", "time steps per cycle", d.numerics.steps_per_cycle, 16, 100000));
  n.steady_tolerance = r.real("steady_tolerance", "-",
                              "relative change of K* and U1 between windows that counts as steady (0: one "
                              "window after settle_cycles)",
                              d.numerics.steady_tolerance, 0.0, 0.1);
  n.max_cycles = static_cast<int>(r.integer("max_cycles", "harmonic cycles allowed to reach steady state",
                                            d.numerics.max_cycles, 1, 10000000));
  n.preload_ramp =
      r.real("preload_ramp", "s", "linear ramp of the preload", d.numerics.preload_ramp, 1e-6, 1e4);
  n.preload_hold = r.real("preload_hold", "s", "hold of the preload before the harmonic",
                          d.numerics.preload_hold, 0.0, 1e5);
  if (n.max_cycles < n.settle_cycles + n.cycles)
    throw InputError(r.where("max_cycles") + "key '" + r.path("max_cycles") + "': value " +
                     std::to_string(n.max_cycles) +
                     " is below settle_cycles + cycles = " + std::to_string(n.settle_cycles + n.cycles));
  r.finish(keys);
  root.resolved["protocol"] = r.resolved;
}

void read_noise(input::Reader& root, CampaignNoise& n) {
  static const toml::table empty;
  auto opt = root.table("noise", false, "the measurement noise");
  input::Reader r = opt ? *opt : input::Reader({&empty}, "noise", root.file());
  const std::vector<std::string> keys{"relative", "absolute_k", "absolute_c", "signal", "replicates", "seed"};
  r.expect(keys);
  const CampaignNoise d;
  n.relative = r.real("relative", "-", "relative standard deviation of k_eq and c_eq", d.relative, 0.0, 0.5);
  n.absolute_k = r.real("absolute_k", "N/m^2", "absolute standard deviation of k_eq", d.absolute_k, 0.0, inf);
  n.absolute_c =
      r.real("absolute_c", "N s/m^2", "absolute standard deviation of c_eq", d.absolute_c, 0.0, inf);
  n.signal = r.real("signal", "-", "white noise on each history sample, relative to the signal's amplitude",
                    d.signal, 0.0, 0.5);
  n.replicates =
      static_cast<int>(r.integer("replicates", "rows per test condition", d.replicates, 1, 100000));
  n.seed = static_cast<unsigned long long>(
      r.integer("seed", "random seed of the noise", static_cast<long long>(d.seed), 0, kMaxSeed));
  if (n.replicates > 1 && n.relative == 0.0 && n.absolute_k == 0.0 && n.absolute_c == 0.0 && n.signal == 0.0)
    throw InputError(
        r.where("replicates") + "key '" + r.path("replicates") + "': " + std::to_string(n.replicates) +
        " replicates without noise would be identical rows, which a measured table refuses; give "
        "noise (relative, absolute_k, absolute_c or signal > 0) or replicates = 1");
  r.finish(keys);
  root.resolved["noise"] = r.resolved;
}

}  // namespace

CampaignInput load_campaign_input(const fs::path& file, const plugin::Registry& registry) {
  const std::string f = file.string();
  toml::table doc = input::parse_toml_file(file, "campaign");
  CampaignInput in;
  in.file = file;
  const std::vector<std::string> root_keys{"description", "truth", "draw", "protocol", "noise", "output"};
  input::Reader root({&doc}, "", f);
  root.expect(root_keys);
  root.text("description", "free text", "", false);
  if (root.has("truth") && root.has("draw"))
    throw InputError(root.where("draw") +
                     "give either [truth] (a law and its parameters) or [draw] (effects, seed), not both");
  if (!root.has("truth") && !root.has("draw"))
    throw InputError(root.where_table() +
                     "missing the truth: give [truth] (law = NAME and [truth.parameters]) or [draw] "
                     "(effects = [...], seed = N)");
  // The protocol first: a drawn truth sizes its friction on it.
  read_protocol(root, in.protocol);
  read_noise(root, in.noise);
  if (auto truth = root.table("truth", false, "the truth law: law = NAME and [truth.parameters]")) {
    const std::vector<std::string> keys{"law", "parameters", "description"};
    truth->expect(keys);
    const scenario::LawChoice choice = scenario::read_law(*truth, registry);
    in.truth.law = choice.name;
    in.truth.parameters = law_parameters(*choice.instance);
    in.truth.description = truth->text("description", "what the truth stands for",
                                       "given in " + file.filename().string(), false);
    truth->finish(keys);
    root.resolved["truth"] = truth->resolved;
  } else {
    auto draw = root.table("draw", true, "a drawn truth: effects = [...], seed = N");
    const std::vector<std::string> keys{"effects", "seed"};
    draw->expect(keys);
    const std::vector<Effect> effects = read_effects(*draw);
    const auto seed =
        static_cast<unsigned long long>(draw->integer("seed", "random seed of the truth", 1, 0, kMaxSeed));
    draw->finish(keys);
    in.truth = draw_truth(effects, seed, in.protocol);
    try {
      (void)instantiate(in.truth, registry);
    } catch (const std::exception& e) {
      throw InputError(draw->where("effects") + "key '" + draw->path("effects") +
                       "': the drawn truth (law '" + in.truth.law + "') cannot be made: " + e.what());
    }
    root.resolved["draw"] = draw->resolved;
  }
  static const toml::table empty;
  auto opt = root.table("output", false, "what is written");
  input::Reader out = opt ? *opt : input::Reader({&empty}, "output", f);
  out.expect({"histories"});
  in.histories = out.flag("histories", "also write histories/ (index.toml + one CSV per row)", false);
  out.finish({"histories"});
  root.resolved["output"] = out.resolved;
  root.finish(root_keys);
  in.resolved = root.resolved;
  return in;
}

Campaign run_campaign_command(const CampaignRequest& rq, const plugin::Registry& registry) {
  const CampaignInput in = load_campaign_input(rq.file, registry);
  CampaignProgress progress;
  if (!rq.quiet)
    progress = [](std::size_t done, std::size_t total, const lab::HarmonicTest& t) {
      std::cerr << "campaign: test " << done << "/" << total << ": P = " << t.preload
                << " N, A = " << t.amplitude << " N, f = " << t.frequency << " Hz\n";
    };
  Campaign c = make_campaign(in.truth, in.protocol, in.noise, registry, progress);
  c.provenance["input_file"] = fs::absolute(rq.file).string();
  c.provenance["input_hash_fnv1a64"] = io::fnv1a64_file_hex(rq.file);
  c.provenance["input"] = in.resolved;
  write_campaign(c, rq.out, in.histories, rq.command_line);
  return c;
}

}  // namespace trackdyn::diagnose
