// Identification (core/fit): the seed round trip through the virtual bench, exact recovery from
// the law's own K*, confidence intervals that cover the truth at their stated rate, a
// non-identifiable setup reported as such, the bench model, and configuration errors with
// file:line:column and no result folder.
#include "commands/fit_command.hpp"
#include "fit/law_fit.hpp"
#include "lab/measured_table.hpp"
#include "lab/protocol.hpp"
#include "random/rng.hpp"
#include "support/message_checks.hpp"
#include "support/setups.hpp"
#include "support/temp_dir.hpp"

#include <doctest/doctest.h>

#include <tuple>

#include <cmath>
#include <string>

using namespace trackdyn;

namespace {

// The seed law in the lab convention (P = force on the sample).
const std::vector<std::pair<std::string, double>> kTruth{
    {"k1_0", 62e6}, {"k2_0", 9.6e6}, {"c2_0", 0.7e6}, {"x", 0.21}};

std::size_t index_of(const plugin::Law& law, const std::string& name) {
  const auto schema = law.schema();
  for (std::size_t k = 0; k < schema.size(); ++k)
    if (name == schema[k].name) return k;
  throw std::runtime_error("no parameter " + name);
}

std::vector<double> defaults(const plugin::Law& law) {
  std::vector<double> v;
  for (const auto& s : law.schema()) v.push_back(s.default_value);
  return v;
}

fit::FitSetup seed_setup(fit::Objective objective, double start_factor) {
  const auto& law = testing::builtin_registry().find("zener_preload");
  fit::FitSetup s;
  s.law = &law;
  s.values = defaults(law);
  s.values[index_of(law, "P0")] = 64e3;
  s.values[index_of(law, "preload_measure")] = 1;  // per_support
  for (const auto& [name, value] : kTruth) {
    fit::FreeParameter fp;
    fp.index = index_of(law, name);
    fp.initial = value * start_factor;
    fp.lower = law.schema()[fp.index].lower;
    fp.upper = law.schema()[fp.index].upper;
    s.values[fp.index] = fp.initial;
    s.free.push_back(fp);
  }
  s.objective = objective;
  s.damping_weight = objective == fit::Objective::eq2 ? 10.0 : 1.0;
  s.starts = 3;
  return s;
}

// The paper's matrix evaluated with the law's own K* (exact data for the analytic model).
lab::MeasuredTable analytic_table(const fit::FitSetup& setup) {
  std::vector<double> v = setup.values;
  for (const auto& [name, value] : kTruth) v[index_of(*setup.law, name)] = value;
  lab::MeasuredTable t;
  t.sample_length = 0.75;
  for (double P : {6e3, 18e3, 37e3, 55e3})
    for (double f : {1.0, 3.0, 5.0, 10.0, 20.0}) {
      lab::MeasuredPoint p;
      p.frequency = f;
      p.preload = P;
      p.amplitude = 5e3;
      const auto m = fit::model_point(setup, v, p, 0.75);
      p.k_eq = m.k_eq;
      p.c_eq = m.c_eq;
      t.points.push_back(p);
    }
  return t;
}

double value(const fit::FitOutcome& r, const plugin::Law& law, const std::string& name) {
  return r.values[index_of(law, name)];
}

}  // namespace

TEST_CASE("fit: the seed lab table from the virtual bench gives back the four parameters within 0.5 %") {
  testing::TempDir dir("trackdyn_fit_test");
  const auto protocol =
      lab::load_lab_protocol(TRACKDYN_SOURCE_DIR "/scenarios/seed/ers_lab.toml", testing::builtin_registry());
  lab::run_lab(protocol, dir.path() / "lab", "test", true);
  const auto table = lab::read_measured_table(dir.path() / "lab" / "table.csv");
  REQUIRE(table.points.size() == 20);
  const auto setup = seed_setup(fit::Objective::eq2, 0.6);  // start 40 % low on every parameter
  const auto r = fit::fit_law(setup, table);
  for (const auto& item :
       kTruth) {  // no structured binding: clang 14 cannot capture one in doctest's lambdas
    const auto& name = std::get<0>(item);
    const auto& truth = std::get<1>(item);
    INFO(name);
    CHECK(std::abs(value(r, *setup.law, name) / truth - 1.0) < 0.005);
  }
  CHECK(r.identifiable);
  CHECK(r.rms_rel_k < 1e-3);
}

TEST_CASE("fit: exact data of the analytic model are recovered to 1e-6 from any start, both objectives") {
  for (auto objective : {fit::Objective::eq2, fit::Objective::relative}) {
    for (double start : {0.3, 2.5}) {
      const auto setup = seed_setup(objective, start);
      const auto r = fit::fit_law(setup, analytic_table(setup));
      for (const auto& item :
           kTruth) {  // no structured binding: clang 14 cannot capture one in doctest's lambdas
        const auto& name = std::get<0>(item);
        const auto& truth = std::get<1>(item);
        INFO(name << " objective " << fit::to_string(objective) << " start x" << start);
        CHECK(value(r, *setup.law, name) == doctest::Approx(truth).epsilon(1e-6));
      }
      CHECK(r.ssr < 1e-16);
    }
  }
}

TEST_CASE("fit: with 2 % relative noise the 95 % intervals cover the truth about 95 % of the time") {
  // Relative objective: the 2 % multiplicative noise is then homoscedastic, as the intervals
  // assume. 200 draws: the binomial standard deviation of the coverage is 1.5 %.
  auto setup = seed_setup(fit::Objective::relative, 1.0);
  setup.starts = 1;
  const auto clean = analytic_table(setup);
  random::Rng rng(2024);
  const int draws = 200;
  std::vector<int> covered(kTruth.size(), 0);
  for (int d = 0; d < draws; ++d) {
    auto noisy = clean;
    for (auto& p : noisy.points) {
      p.k_eq *= 1.0 + 0.02 * rng.normal();
      p.c_eq *= 1.0 + 0.02 * rng.normal();
    }
    const auto r = fit::fit_law(setup, noisy);
    for (std::size_t j = 0; j < kTruth.size(); ++j) {
      const auto& e = r.parameters[index_of(*setup.law, kTruth[j].first)];
      if (e.ci_lower <= kTruth[j].second && kTruth[j].second <= e.ci_upper) ++covered[j];
    }
  }
  for (std::size_t j = 0; j < kTruth.size(); ++j) {
    INFO(kTruth[j].first << " coverage " << covered[j] << "/" << draws);
    CHECK(covered[j] >= 180);  // 90 %: more than 3 sigma below 95 %
    CHECK(covered[j] <= 198);  // 99 %
  }
}

TEST_CASE("fit: one preload cannot separate x from the reference parameters: reported, not hidden") {
  auto setup = seed_setup(fit::Objective::relative, 1.3);
  auto table = analytic_table(setup);
  std::erase_if(table.points, [](const lab::MeasuredPoint& p) { return *p.preload != 18e3; });
  const auto r = fit::fit_law(setup, table);
  CHECK_FALSE(r.identifiable);
  CHECK_CONTAINS(r.identifiability_note, "not determined");
  for (const auto& [name, truth] : kTruth)
    CHECK(std::isnan(r.parameters[index_of(*setup.law, name)].std_error));
}

TEST_CASE("fit: the bench model (time-domain lab test) identifies a Kelvin-Voigt sample") {
  const auto& law = testing::builtin_registry().find("kelvin_voigt");
  fit::FitSetup setup;
  setup.law = &law;
  setup.values = defaults(law);
  setup.model = fit::ModelKind::bench;
  setup.starts = 1;
  for (const auto& [name, initial] : std::vector<std::pair<std::string, double>>{{"k", 50e6}, {"c", 5e4}}) {
    fit::FreeParameter fp;
    fp.index = index_of(law, name);
    fp.initial = initial;
    fp.lower = law.schema()[fp.index].lower;
    fp.upper = law.schema()[fp.index].upper;
    setup.values[fp.index] = initial;
    setup.free.push_back(fp);
  }
  setup.bench.cycles = 2;
  setup.bench.settle_cycles = 2;
  setup.bench.preload_hold = 0.2;
  setup.bench.preload_ramp = 0.1;
  lab::MeasuredTable t;
  t.sample_length = 0.5;
  const double k = 80e6, c = 2e4;  // N/m^2, N s/m^2: K* per unit length = k + i w c exactly
  for (double f : {2.0, 8.0, 20.0}) {
    lab::MeasuredPoint p;
    p.frequency = f;
    p.preload = 10e3;
    p.amplitude = 2e3;
    p.k_eq = k;
    p.c_eq = c;
    t.points.push_back(p);
  }
  const auto r = fit::fit_law(setup, t);
  CHECK(value(r, law, "k") == doctest::Approx(k).epsilon(2e-3));
  CHECK(value(r, law, "c") == doctest::Approx(c).epsilon(2e-3));
}

TEST_CASE("fit: configuration mistakes name file:line:column and leave no result folder") {
  testing::TempDir dir("trackdyn_fit_test");
  const auto data = TRACKDYN_SOURCE_DIR "/scenarios/lab/example_table.csv";
  struct Case {
    std::string toml, where, what;
  };
  const std::vector<Case> cases{
      {"[fit]\nlaw = \"zener_preload\"\n[fit.free]\nk1_O = 5e7\n", ":4:1", "k1_O"},
      {"[fit]\nlaw = \"zener_preload\"\n[fit.free]\nform = 1\n", ":4:", "cannot be fitted"},
      {"[fit]\nlaw = \"zener_preload\"\n[fit.parameters]\nx = 0.2\n[fit.free]\nx = 0.3\n",
       ":6:", "also fixed"},
      {"[fit]\nlaw = \"zener_preload\"\nobjective = \"least\"\n", ":3:", "objective"},
      {"[fit]\nlaw = \"zener_preload\"\n[fit.free]\nk1_0 = { initial = 5e7, lower = 6e7 }\n",
       ":4:", "lower <= initial"},
      {"[fit]\nlaw = \"zener_prelod\"\n", ":2:", "zener_preload"},
      {"[fit]\nlaw = \"zener_preload\"\n[noise]\nrelative = 2\n", ":4:", "relative"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto cfg = dir.write("fit" + std::to_string(i) + ".toml", cases[i].toml);
    fit::FitRequest rq;
    rq.data = data;
    rq.config = cfg;
    rq.out = dir.path() / ("out" + std::to_string(i));
    rq.quiet = true;
    rq.figure = false;
    INFO(cases[i].toml);
    try {
      (void)fit::run_fit(rq, testing::builtin_registry());
      FAIL("the configuration must be refused");
    } catch (const input::InputError& e) {
      CHECK_CONTAINS(std::string(e.what()), cfg.string() + cases[i].where);
      CHECK_CONTAINS(std::string(e.what()), cases[i].what);
    }
    CHECK_FALSE(std::filesystem::exists(rq.out));
  }
}
