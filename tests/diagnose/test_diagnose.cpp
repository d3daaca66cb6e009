// The diagnosis (diagnose/diagnose.hpp): the residual statistics on planted data, and the
// hidden-effect tests — a truth with a hidden effect drawn at random (seeded), measured on the
// virtual bench with noise, must be diagnosed with the right cause, `none` when nothing is hidden,
// both causes when two are hidden, and a held-out gain above the stated threshold.
#include "diagnose/diagnose.hpp"
#include "diagnose/hidden_effect.hpp"
#include "random/rng.hpp"
#include "support/diagnose_trials.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

using namespace trackdyn;
using diagnose::Effect;

namespace {

// A full factorial table (3 variables) with log residuals made by `effect` + N(0, sigma).
struct Planted {
  lab::MeasuredTable table;
  std::vector<double> rk, rc;
};

template <class F>
Planted planted(F effect, double sigma, int replicates, unsigned seed, double sigma_c = -1.0) {
  Planted p;
  random::Rng rng(seed);
  const double sc = sigma_c > 0.0 ? sigma_c : sigma;
  p.table.sample_length = 0.75;
  for (double P : {6e3, 20e3, 40e3, 55e3})
    for (double A : {1e3, 2.5e3, 5e3})
      for (double f : {1.0, 2.0, 5.0, 10.0, 20.0, 40.0})
        for (int r = 0; r < replicates; ++r) {
          lab::MeasuredPoint q;
          q.frequency = f;
          q.preload = P;
          q.amplitude = A;
          q.k_eq = 5e7;
          q.c_eq = 1e5;
          p.table.points.push_back(q);
          p.rk.push_back(effect(f, P, A) + rng.normal(0.0, sigma));
          p.rc.push_back(rng.normal(0.0, sc));
        }
  return p;
}

double p_of(const std::vector<diagnose::ResidualTest>& tests, diagnose::Variable v, char q) {
  for (const auto& t : tests)
    if (t.variable == v && t.quantity == q) return t.p;
  return -1.0;
}

}  // namespace

TEST_CASE("diagnose: residual tests find a planted level effect of one variable and nothing else") {
  using diagnose::Variable;
  // k residual rises by 5 % from the smallest to the largest amplitude; noise 1 %.
  const auto p = planted([](double, double, double A) { return 0.05 * (A - 1e3) / 4e3; }, 0.01, 1, 11);
  const auto vars = diagnose::variables_of(p.table);
  REQUIRE(vars.size() == 3);
  const auto noise = diagnose::estimate_noise(vars, p.rk, p.rc, p.table);
  CHECK(noise.method == "smoothness");
  const auto tests = diagnose::residual_tests(vars, p.rk, p.rc, p.table, noise);
  CHECK(p_of(tests, Variable::amplitude, 'k') < 1e-10);
  CHECK(p_of(tests, Variable::frequency, 'k') > 1e-3);
  CHECK(p_of(tests, Variable::preload, 'k') > 1e-3);
  for (Variable v : {Variable::frequency, Variable::preload, Variable::amplitude})
    CHECK(p_of(tests, v, 'c') > 1e-3);
}

TEST_CASE("diagnose: under pure noise the residual tests reject at about their nominal rate") {
  // 200 tables of pure noise: the share of p < 0.05 must be near 5 % (binomial 3 sigma: 0.4-9.6 %).
  int rejected = 0, total = 0;
  for (unsigned s = 0; s < 200; ++s) {
    const auto p = planted([](double, double, double) { return 0.0; }, 0.02, 1, 1000 + s);
    const auto vars = diagnose::variables_of(p.table);
    const auto noise = diagnose::estimate_noise(vars, p.rk, p.rc, p.table);
    for (const auto& t : diagnose::residual_tests(vars, p.rk, p.rc, p.table, noise)) {
      rejected += t.p < 0.05;
      ++total;
    }
  }
  const double rate = static_cast<double>(rejected) / total;
  MESSAGE("rejection rate at p < 0.05 under the null: " << rate);
  // Each test is the Bonferroni min of two: at most nominal, not much below it.
  CHECK(rate < 0.08);
  CHECK(rate > 0.01);
}

TEST_CASE(
    "diagnose: the noise comes from replicates when there are any, else from smoothness along the sweeps") {
  const auto with = planted([](double f, double, double) { return 0.03 * std::log(f); }, 0.02, 3, 5);
  const auto vars = diagnose::variables_of(with.table);
  const auto e = diagnose::estimate_noise(vars, with.rk, with.rc, with.table);
  CHECK(e.method == "replicates");
  CHECK(e.replicate_groups == 72);
  // 144 degrees of freedom per quantity; k_eq and c_eq have the same noise, so it is pooled: 288.
  CHECK(e.dof == 288);
  CHECK(e.sigma_k == e.sigma_c);
  CHECK(e.detail.find("pooled") != std::string::npos);
  CHECK(e.sigma_k == doctest::Approx(0.02).epsilon(0.15));  // 288 dof: sampling spread ~4 %
  const auto without = planted([](double f, double, double) { return 0.03 * std::log(f); }, 0.02, 1, 6);
  const auto e1 =
      diagnose::estimate_noise(diagnose::variables_of(without.table), without.rk, without.rc, without.table);
  CHECK(e1.method == "smoothness");
  // The planted frequency trend is smooth (linear in ln f): it does not inflate the estimate.
  CHECK(e1.sigma_k == doctest::Approx(0.02).epsilon(0.3));
  CHECK(e1.sigma_c == doctest::Approx(0.02).epsilon(0.3));
}

TEST_CASE("diagnose: k_eq and c_eq keep their own noise where the data tell them apart") {
  // Replicates with 1 % noise on k_eq and 4 % on c_eq: the variance ratio 1/16 is far outside
  // F(144, 144) (95 %: 0.72-1.39), so the two are not pooled and each keeps 144 dof.
  const auto p = planted([](double, double, double) { return 0.0; }, 0.01, 3, 7, 0.04);
  const auto e = diagnose::estimate_noise(diagnose::variables_of(p.table), p.rk, p.rc, p.table);
  CHECK(e.method == "replicates");
  CHECK(e.dof == 144);
  CHECK(e.sigma_k == doctest::Approx(0.01).epsilon(0.15));
  CHECK(e.sigma_c == doctest::Approx(0.04).epsilon(0.15));
  CHECK(e.detail.find("kept apart") != std::string::npos);
}

// ---- hidden effects (one draw each; the rates over many draws: tests/validation and bench_diagnose) --

TEST_CASE("diagnose: no hidden effect gives `none` (no false alarm), factorial grid, 2 % noise") {
  testing::check_trial({}, 0.02, testing::trial_seeds(101, 1)[0]);
}

TEST_CASE("diagnose: a hidden frequency dependence is named, factorial grid, 2 % noise") {
  testing::check_trial({Effect::frequency}, 0.02, testing::trial_seeds(202, 1)[0]);
}

TEST_CASE("diagnose: a hidden amplitude dependence (friction) is named, factorial grid, 2 % noise") {
  testing::check_trial({Effect::amplitude}, 0.02, testing::trial_seeds(303, 1)[0]);
}

TEST_CASE("diagnose: a hidden preload dependence (damping exponent) is named, factorial grid, 2 % noise") {
  testing::check_trial({Effect::preload}, 0.02, testing::trial_seeds(404, 1)[0]);
}
