// Synthetic measured campaigns (diagnose/campaign.hpp): reproducible draws, the requested noise
// statistics, a clean campaign equal to the law's K*, outputs that read back (table, histories,
// truth.toml), the hidden effects present in the data, and bad input refused with file:line:column
// and no output folder.
#include "commands/campaign_command.hpp"
#include "diagnose/campaign.hpp"
#include "input/reader.hpp"
#include "lab/measured_histories.hpp"
#include "lab/measured_table.hpp"
#include "support/message_checks.hpp"
#include "support/read_text.hpp"
#include "support/setups.hpp"
#include "support/temp_dir.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using namespace trackdyn;
using diagnose::Effect;

namespace {

using testing::read_text;

/// A small protocol: few tests, the default numerics.
diagnose::CampaignProtocol small_protocol(std::vector<double> preloads, std::vector<double> frequencies,
                                          std::vector<double> amplitudes) {
  diagnose::CampaignProtocol p;
  p.preloads = std::move(preloads);
  p.frequencies = std::move(frequencies);
  p.amplitudes = std::move(amplitudes);
  return p;
}

diagnose::CampaignNoise no_noise() {
  diagnose::CampaignNoise n;
  n.relative = 0.0;
  return n;
}

double value_of(const diagnose::TruthLaw& t, const std::string& name) {
  for (const auto& [k, v] : t.parameters)
    if (k == name) return std::get<double>(v);
  FAIL("no parameter " << name << " in the truth");
  return 0.0;
}

bool law_available(const std::string& name) {
  for (const auto& law : testing::builtin_registry().laws())
    if (law.name() == name) return true;
  return false;
}

}  // namespace

TEST_CASE("campaign: the same seeds give the same truth and table, other seeds others") {
  const auto& reg = testing::builtin_registry();
  // The truth: a seed fixes every parameter; the baseline Zener is the same whatever the effects.
  const auto a = diagnose::draw_truth({}, 11), b = diagnose::draw_truth({}, 11),
             other = diagnose::draw_truth({}, 12);
  REQUIRE(a.law == "zener_preload");
  CHECK(a.parameters == b.parameters);
  CHECK(value_of(a, "k2_0") != value_of(other, "k2_0"));
  const auto pre = diagnose::draw_truth({Effect::preload}, 11);
  CHECK(pre.law == "zener_extended");
  CHECK(value_of(pre, "k1_0") == value_of(a, "k1_0"));
  CHECK(value_of(pre, "k2_0") == value_of(a, "k2_0"));
  CHECK(value_of(pre, "x") == value_of(a, "x"));
  // The campaign: same truth and noise seed -> bit-identical rows; another noise seed -> others.
  const auto p = small_protocol({6e3, 40e3}, {2.0, 20.0}, {2.5e3});
  diagnose::CampaignNoise n;
  n.relative = 0.02;
  n.replicates = 2;
  n.seed = 5;
  const auto c1 = diagnose::make_campaign(a, p, n, reg), c2 = diagnose::make_campaign(a, p, n, reg);
  REQUIRE(c1.rows.size() == 8);
  for (std::size_t k = 0; k < c1.rows.size(); ++k) {
    CHECK(c1.rows[k].k_eq == c2.rows[k].k_eq);
    CHECK(c1.rows[k].c_eq == c2.rows[k].c_eq);
  }
  n.seed = 6;
  const auto c3 = diagnose::make_campaign(a, p, n, reg);
  CHECK(c3.rows[0].k_eq != c1.rows[0].k_eq);
  CHECK(c3.clean[0].k_eq == c1.clean[0].k_eq);  // the bench does not depend on the noise
}

TEST_CASE("campaign: noise statistics over many replicates match the requested noise") {
  // measured = clean (1 + relative z1) + absolute z2, z ~ N(0,1) independent: the relative
  // deviations have mean 0 and standard deviation sqrt(relative^2 + (absolute/clean)^2); k_eq
  // and c_eq are uncorrelated. n = 4000 draws: the mean is known to ~1/sqrt(n) sigma, the
  // standard deviation to ~1/sqrt(2n) = 1.1 % of itself; the tolerances are 4 of those.
  const auto& reg = testing::builtin_registry();
  const auto p = small_protocol({20e3}, {5.0}, {2.5e3});
  diagnose::CampaignNoise n;
  n.relative = 0.02;
  n.absolute_k = 1.2e6;  // N/m^2, ~1.7 % of k_eq
  n.replicates = 4000;
  n.seed = 3;
  const auto c = diagnose::make_campaign(diagnose::draw_truth({}, 2), p, n, reg);
  REQUIRE(c.rows.size() == 4000);
  const double L = p.sample_length, k0 = c.clean[0].k_eq / L, c0 = c.clean[0].c_eq / L;
  double mk = 0, mc = 0, sk = 0, sc = 0, skc = 0;
  for (const auto& row : c.rows) {
    mk += row.k_eq / k0 - 1.0;
    mc += row.c_eq / c0 - 1.0;
  }
  const double N = 4000.0;
  mk /= N;
  mc /= N;
  for (const auto& row : c.rows) {
    const double dk = row.k_eq / k0 - 1.0 - mk, dc = row.c_eq / c0 - 1.0 - mc;
    sk += dk * dk;
    sc += dc * dc;
    skc += dk * dc;
  }
  sk = std::sqrt(sk / (N - 1));
  sc = std::sqrt(sc / (N - 1));
  const double expected_k = std::hypot(n.relative, n.absolute_k / k0), expected_c = n.relative;
  CHECK(std::abs(mk) < 4.0 * expected_k / std::sqrt(N));
  CHECK(std::abs(mc) < 4.0 * expected_c / std::sqrt(N));
  CHECK(sk == doctest::Approx(expected_k).epsilon(4.0 / std::sqrt(2.0 * N)));
  CHECK(sc == doctest::Approx(expected_c).epsilon(4.0 / std::sqrt(2.0 * N)));
  CHECK(std::abs(skc / ((N - 1) * sk * sc)) < 4.0 / std::sqrt(N));  // correlation
  // The table holds every replicate as a row of the same condition, per unit length.
  REQUIRE(c.table.points.size() == 4000);
  REQUIRE(c.table.sample_length.has_value());
  CHECK(*c.table.sample_length == 0.75);
  CHECK(c.table.points[3999].preload == 20e3);
  CHECK(c.table.points[3999].amplitude == 2.5e3);
  CHECK(c.table.points[3999].k_eq == c.rows[3999].k_eq);
}

TEST_CASE("campaign: a clean zener_preload campaign equals the law's K* within the bench accuracy") {
  // The default protocol (4 preloads x 6 frequencies x 3 amplitudes, 1-5 kN about 6-55 kN) and
  // numerics (128 steps per cycle, steady to 1e-6). The first harmonic equals the linearisation
  // g(P) K*_ref(w) about the preload up to the law's non-linearity over the cycle (g varies by up
  // to 5 % over a 5 kN cycle about 6 kN) and the trapezoidal rule's frequency warping,
  // (w h)^2/12 = 2e-4 at 128 steps per cycle (measured: 2.2e-4 in k_eq, 5e-4 in c_eq, largest at
  // 40 Hz where the loss angle is 0.5 %).
  const auto& reg = testing::builtin_registry();
  const diagnose::CampaignProtocol p;
  REQUIRE(p.preloads.size() * p.frequencies.size() * p.amplitudes.size() == 72);
  const auto c = diagnose::make_campaign(diagnose::draw_truth({}, 7, p), p, no_noise(), reg);
  REQUIRE(c.truth.law == "zener_preload");
  const auto law = diagnose::instantiate(c.truth, reg);
  REQUIRE(c.tests.size() == 72);
  double worst_k = 0, worst_c = 0;
  for (std::size_t i = 0; i < c.tests.size(); ++i) {
    const auto& t = c.tests[i];
    const double w = 2.0 * M_PI * t.frequency, L = t.sample_length;
    const auto K = law.instance->complex_stiffness(w, t.preload, L);
    REQUIRE(K.has_value());
    worst_k = std::max(worst_k, std::abs(c.table.points[i].k_eq / (K->real() / L) - 1.0));
    worst_c = std::max(worst_c, std::abs(c.table.points[i].c_eq / (K->imag() / (w * L)) - 1.0));
    CHECK(c.clean[i].steady_change <= 1e-6);
  }
  CHECK(worst_k < 6e-4);
  CHECK(worst_c < 1.5e-3);
  MESSAGE("clean zener_preload vs K*: k_eq " << worst_k << ", c_eq " << worst_c);
}

TEST_CASE("campaign: the written table, truth.toml and run.json read back") {
  const auto& reg = testing::builtin_registry();
  testing::TempDir dir("trackdyn_campaign_test");
  const auto p = small_protocol({6e3, 55e3}, {1.0, 10.0}, {1e3, 5e3});
  diagnose::CampaignNoise n;
  n.relative = 0.01;
  n.absolute_c = 2e3;
  n.replicates = 3;
  n.seed = 9;
  for (const auto& effects : std::vector<std::vector<Effect>>{{}, {Effect::frequency}, {Effect::amplitude}}) {
    const auto truth = diagnose::draw_truth(effects, 4, p);  // seed 4: fractional_zener, friction_zener
    CAPTURE(truth.law);
    const auto c = diagnose::make_campaign(truth, p, n, reg);
    const auto out = dir.path() / truth.law;
    diagnose::write_campaign(c, out, false, "test");
    CHECK(!std::filesystem::exists(out / "histories"));
    // The measured table: every replicate a row, conditions and values exactly as made.
    const auto table = lab::read_measured_table(out / "table.csv");
    REQUIRE(table.sample_length.has_value());
    CHECK(*table.sample_length == 0.75);
    REQUIRE(table.points.size() == 24);
    for (std::size_t k = 0; k < table.points.size(); ++k) {
      const auto& a = table.points[k];
      const auto& b = c.table.points[k];
      CHECK(a.frequency == b.frequency);
      CHECK(a.preload == b.preload);
      CHECK(a.amplitude == b.amplitude);
      CHECK(a.force_amplitude);
      CHECK(a.k_eq == b.k_eq);
      CHECK(a.c_eq == b.c_eq);
    }
    CHECK(table.points[0].frequency == table.points[2].frequency);  // replicates in consecutive rows
    CHECK(table.points[0].k_eq != table.points[1].k_eq);
    const std::string csv = read_text(out / "table.csv");
    CHECK_CONTAINS(csv, "# SYNTHETIC measured table");
    CHECK_CONTAINS(csv, "law '" + truth.law + "'");
    CHECK_CONTAINS(csv, "truth drawn with seed 4, noise seed 9");
    CHECK_CONTAINS(csv, "\nfrequency_Hz,preload_N,amplitude_N,k_eq_N_per_m2,c_eq_Ns_per_m2\n");
    // truth.toml: a scenario [foundation] block that gives the same law and values.
    const toml::table doc = input::parse_toml_file(out / "truth.toml", "truth");
    input::Reader root({&doc}, "", (out / "truth.toml").string());
    auto f = root.table("foundation", true, "");
    CHECK(f->word("type", "", {"nodal"}, std::nullopt) == "nodal");
    const auto choice = scenario::read_law(*f, reg);
    f->finish({"type", "law", "parameters"});
    CHECK(choice.name == truth.law);
    const auto made = diagnose::instantiate(c.truth, reg);
    REQUIRE(choice.values.size() == made.values.size());
    for (std::size_t k = 0; k < made.values.size(); ++k) CHECK(choice.values[k] == made.values[k]);
    // run.json: provenance of the plugin, the seeds, protocol and noise.
    const auto run = nlohmann::json::parse(read_text(out / "run.json"));
    CHECK(run["synthetic"] == true);
    CHECK(run["truth"]["law"] == truth.law);
    CHECK(run["truth"]["draw_seed"] == 4);
    CHECK(run["noise"]["seed"] == 9);
    CHECK(run["noise"]["replicates"] == 3);
    CHECK(run["protocol"]["steps_per_cycle"] == p.numerics.steps_per_cycle);
    CHECK(run["plugins"][0]["law"] == truth.law);
    CHECK(run["plugins"][0]["file_hash_fnv1a64"].get<std::string>().size() == 16);
    CHECK(run["command_line"] == "test");
  }
}

TEST_CASE("campaign: the histories extract to the table's k_eq and c_eq") {
  // Each record is the bench's window with the force's first harmonic moved to the noisy K*:
  // without signal noise it reduces to the row to rounding; with signal noise the row is that
  // record's reduction, and it scatters about the k/c draw by ~signal sqrt(2/N) per component
  // (N = 512 samples: 6e-4 of |K| at 1 %).
  const auto& reg = testing::builtin_registry();
  testing::TempDir dir("trackdyn_campaign_hist");
  const auto p = small_protocol({6e3, 40e3}, {2.0, 20.0}, {1e3, 5e3});
  const auto truth = diagnose::draw_truth({Effect::amplitude}, 4, p);  // friction_zener
  for (const double signal : {0.0, 0.01}) {
    CAPTURE(signal);
    diagnose::CampaignNoise n;
    n.relative = 0.01;
    n.signal = signal;
    n.replicates = 2;
    const auto c = diagnose::make_campaign(truth, p, n, reg);
    const auto out = dir.path() / ("s" + std::to_string(signal > 0));
    diagnose::write_campaign(c, out, true, "test");
    const auto x = lab::extract_histories(out / "histories" / "index.toml");
    const auto table = lab::read_measured_table(out / "table.csv");
    REQUIRE(x.table.points.size() == 16);
    REQUIRE(table.points.size() == 16);
    CHECK(*x.table.sample_length == 0.75);
    double spread = 0;
    for (std::size_t k = 0; k < 16; ++k) {
      const auto& h = x.table.points[k];
      CHECK(h.frequency == table.points[k].frequency);
      // The table's conditions are the nominal labels; the extraction's are measured in each
      // record (force control: the mean force and |F1|), the labels kept beside them. A record's
      // force harmonic is the bench's moved to the noisy K* (1 % relative noise): |F1| within 5 %;
      // the fitted mean force (at the window's middle, beside the drift term) within 0.1 %.
      CHECK(h.nominal_preload == table.points[k].preload);
      CHECK(h.nominal_amplitude == table.points[k].amplitude);
      CHECK(*h.preload == doctest::Approx(*table.points[k].preload).epsilon(1e-3));
      CHECK(*h.amplitude == doctest::Approx(*table.points[k].amplitude).epsilon(0.05));
      CHECK(h.k_eq == doctest::Approx(table.points[k].k_eq).epsilon(1e-11));
      CHECK(h.c_eq == doctest::Approx(table.points[k].c_eq).epsilon(1e-9));
      CHECK(x.tests[k].window.cycles == c.tests[c.rows[k].test].cycles);
      spread += std::pow(c.rows[k].k_eq / c.rows[k].k_target - 1.0, 2);
    }
    spread = std::sqrt(spread / 16);
    if (signal == 0.0) {
      CHECK(spread == 0.0);
    } else {
      CHECK(spread > 1e-4);
      CHECK(spread < 2e-3);
    }
    // read_measured_data takes the index as well.
    CHECK(lab::read_measured_data(out / "histories" / "index.toml").points.size() == 16);
  }
}

TEST_CASE("campaign: the drawn truths hold their hidden effects, the baseline does not") {
  // Same seed: the same baseline Zener, with the effect added. Each effect is looked at on the
  // variable it is a claim about, the others held fixed, against the baseline's own change.
  const auto& reg = testing::builtin_registry();
  const bool extended = law_available("zener_extended");
  std::vector<unsigned> seeds{4};  // seed 4: fractional_zener / friction_zener
  if (extended)
    seeds.push_back(1);  // seed 1: zener_extended for both
  else
    MESSAGE("zener_extended is not built: its truths are not checked");
  for (unsigned seed : seeds) {
    CAPTURE(seed);
    // Amplitude: k_eq(1 kN) / k_eq(5 kN) - 1 at 20 kN, 5 Hz.
    {
      const auto p = small_protocol({20e3}, {5.0}, {1e3, 5e3});
      const auto base = diagnose::make_campaign(diagnose::draw_truth({}, seed, p), p, no_noise(), reg);
      const auto fx =
          diagnose::make_campaign(diagnose::draw_truth({Effect::amplitude}, seed, p), p, no_noise(), reg);
      const double b = base.clean[0].k_eq / base.clean[1].k_eq - 1,
                   e = fx.clean[0].k_eq / fx.clean[1].k_eq - 1;
      MESSAGE(fx.truth.law << ": k_eq(1 kN)/k_eq(5 kN) - 1 = " << e << " (baseline " << b << ")");
      CHECK(std::abs(b) < 2e-3);
      CHECK(e > 0.05);
      // The level stays ERS-like: k_eq at the smallest amplitude within 10 % of the baseline's.
      CHECK(fx.clean[0].k_eq == doctest::Approx(base.clean[0].k_eq).epsilon(0.1));
    }
    // Frequency: c_eq(40 Hz) / c_eq(1 Hz) against the baseline's, at 20 kN, 2.5 kN.
    {
      const auto p = small_protocol({20e3}, {1.0, 40.0}, {2.5e3});
      const auto base = diagnose::make_campaign(diagnose::draw_truth({}, seed, p), p, no_noise(), reg);
      const auto fx =
          diagnose::make_campaign(diagnose::draw_truth({Effect::frequency}, seed, p), p, no_noise(), reg);
      const double b = base.clean[1].c_eq / base.clean[0].c_eq, e = fx.clean[1].c_eq / fx.clean[0].c_eq;
      MESSAGE(fx.truth.law << ": c_eq(40 Hz)/c_eq(1 Hz) = " << e << " (baseline " << b << ")");
      CHECK(e > 1.5 * b);
      CHECK(fx.clean[0].k_eq == doctest::Approx(base.clean[0].k_eq).epsilon(0.1));
    }
    // Preload: (c_eq/k_eq at 55 kN) / (c_eq/k_eq at 6 kN) against the baseline's, 1 Hz, 2.5 kN.
    if (extended) {
      const auto p = small_protocol({6e3, 55e3}, {1.0}, {2.5e3});
      const auto base = diagnose::make_campaign(diagnose::draw_truth({}, seed, p), p, no_noise(), reg);
      const auto fx =
          diagnose::make_campaign(diagnose::draw_truth({Effect::preload}, seed, p), p, no_noise(), reg);
      auto ratio = [](const diagnose::Campaign& c) {
        return (c.clean[1].c_eq / c.clean[1].k_eq) / (c.clean[0].c_eq / c.clean[0].k_eq);
      };
      MESSAGE(fx.truth.law << ": damping/stiffness 55 kN vs 6 kN " << ratio(fx) << " (baseline "
                           << ratio(base) << ")");
      CHECK(std::abs(std::log(ratio(fx) / ratio(base))) > 0.05);
    }
  }
}

TEST_CASE("campaign: a truth needing a law that is not there, or bad noise, is an input error") {
  const auto& reg = testing::builtin_registry();
  diagnose::TruthLaw t;
  t.law = "no_such_law";
  CHECK_THROWS_AS((void)diagnose::instantiate(t, reg), input::InputError);
  t = diagnose::draw_truth({}, 1);
  t.parameters.emplace_back("k1_0", 1.0);
  CHECK_THROWS_WITH_AS((void)diagnose::instantiate(t, reg), doctest::Contains("given twice"),
                       input::InputError);
  const auto p = small_protocol({6e3}, {1.0}, {1e3});
  diagnose::CampaignNoise n = no_noise();
  n.replicates = 2;  // identical rows: a measured table refuses them
  CHECK_THROWS_WITH_AS((void)diagnose::make_campaign(diagnose::draw_truth({}, 1), p, n, reg),
                       doctest::Contains("identical rows"), input::InputError);
}

TEST_CASE("campaign command: bad input names file:line:column, the key and the range, nothing is written") {
  const auto& reg = testing::builtin_registry();
  testing::TempDir dir("trackdyn_campaign_bad");
  struct Case {
    std::string text, expected;
  };
  const std::vector<Case> cases{
      {"[draw]\neffects = []\n[noise]\nrelativ = 0.01\n",
       "bad.toml:4:1: unknown key 'noise.relativ' (did you mean 'relative'?)"},
      {"[draw]\neffects = []\n[noise]\nrelative = 0.9\n",
       "bad.toml:4:12: key 'noise.relative': value 0.9 - is outside the allowed range [0, 0.5]"},
      {"[draw]\neffects = [\"amplitude\"]\n",
       "bad.toml:2:12: key 'draw.effects': \"amplitude\" is not an effect; use any of "
       "\"frequency_dependence\", "
       "\"amplitude_dependence\", \"preload_dependence\", \"temperature_dependence\", \"payne_softening\", "
       "\"preload_stiffening\" (did you mean \"amplitude_dependence\"?)"},
      {"[draw]\neffects = []\n[truth]\nlaw = \"zener_preload\"\n", "bad.toml:1:1: give either [truth]"},
      {"description = \"x\"\n", "bad.toml:1:1: missing the truth: give [truth]"},
      {"[truth]\nlaw = \"zener_preload\"\n[truth.parameters]\nk2_0 = 9.6e6\nc2_0 = 0.7e6\n",
       "missing required law parameter 'truth.parameters.k1_0' of law 'zener_preload'"},
      {"[truth]\nlaw = \"zener_preload\"\n[truth.parameters]\nk1_0 = -1.0\nk2_0 = 9.6e6\nc2_0 = 0.7e6\n",
       "bad.toml:4:8: key 'truth.parameters.k1_0': value -1 N/m^2 is outside the allowed range [0, inf]"},
      {"[draw]\neffects = []\n[noise]\nrelative = 0.0\nreplicates = 3\n",
       "bad.toml:5:14: key 'noise.replicates': 3 replicates without noise would be identical rows"},
      {"[draw]\neffects = []\n[protocol]\nfrequencies = [1.0, -2.0]\n",
       "bad.toml:4:21: key 'protocol.frequencies': value -2 Hz is outside the allowed range [0.001, 10000] "
       "Hz"},
      {"[draw]\neffects = []\n[protocol]\nsettle_cycles = 10\nmax_cycles = 12\n",
       "bad.toml:5:14: key 'protocol.max_cycles': value 12 is below settle_cycles + cycles = 14"},
      {"[draw]\neffects = []\n[output]\nhistories = 1\n",
       "bad.toml:4:13: key 'output.histories': expected true or false"},
  };
  for (const auto& c : cases) {
    CAPTURE(c.text);
    const auto file = dir.write("bad.toml", c.text);
    const auto out = dir.path() / "out";
    diagnose::CampaignRequest rq{file, out, true, "test"};
    std::string message;
    try {
      (void)diagnose::run_campaign_command(rq, reg);
    } catch (const input::InputError& e) {
      message = e.what();
    }
    CHECK_CONTAINS(message, c.expected);
    CHECK(!std::filesystem::exists(out));
  }
  // A bench that cannot reach steady state fails the whole campaign: no output either.
  const auto file =
      dir.write("bench.toml",
                "[draw]\neffects = []\n[protocol]\npreloads = [6e3]\nfrequencies = [40.0]\n"
                "amplitudes = [1e3]\nsteady_tolerance = 1e-12\nsettle_cycles = 0\nmax_cycles = 8\n");
  diagnose::CampaignRequest rq{file, dir.path() / "bench_out", true, "test"};
  CHECK_THROWS_WITH_AS((void)diagnose::run_campaign_command(rq, reg), doctest::Contains("no steady state"),
                       std::runtime_error);
  CHECK(!std::filesystem::exists(dir.path() / "bench_out"));
}

TEST_CASE("campaign command: the example runs and writes every output") {
  const auto& reg = testing::builtin_registry();
  testing::TempDir dir("trackdyn_campaign_example");
  const std::filesystem::path file = TRACKDYN_SOURCE_DIR "/scenarios/diagnose/campaign_example.toml";
  const auto in = diagnose::load_campaign_input(file, reg);
  if (in.truth.law == "zener_extended" && !law_available("zener_extended")) {
    MESSAGE("zener_extended is not built: the example is not run");
    return;
  }
  diagnose::CampaignRequest rq{file, dir.path() / "out", true, "test"};
  const auto c = diagnose::run_campaign_command(rq, reg);
  CHECK(c.truth.hidden == std::vector<Effect>{Effect::amplitude});
  CHECK(c.rows.size() == 36);
  for (const char* f :
       {"table.csv", "truth.toml", "run.json", "histories/index.toml", "histories/row_0036.csv"})
    CHECK(std::filesystem::exists(dir.path() / "out" / f));
  const auto run = nlohmann::json::parse(read_text(dir.path() / "out" / "run.json"));
  CHECK(run["input"]["draw"]["seed"] == 3);
  CHECK(run["input_hash_fnv1a64"].get<std::string>().size() == 16);
}
