// The diagnosis on the designs real laboratories run (diagnose/campaign.hpp design_protocol): one-
// factor sweeps without replicates, an isotherm grid, measured (not nominal) conditions, a cause the
// library has no law for, and a noise estimate that the baseline's misfit cannot inflate. One seeded
// draw each at 2 % noise; the rates over 20 draws at 1-3 % are bench/bench_diagnose's.
#include "diagnose/campaign.hpp"
#include "diagnose/diagnose.hpp"
#include "support/diagnose_trials.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace trackdyn;
using diagnose::Effect;

TEST_CASE("diagnose designs: an amplitude sweep at one frequency names the amplitude dependence") {
  testing::check_trial({Effect::amplitude}, 0.02, testing::trial_seeds(11, 1)[0], "amplitude_sweep");
}

TEST_CASE(
    "diagnose designs: Payne softening (an Iwan element) on an amplitude sweep is an amplitude dependence") {
  // Expectation: the storage falls across the sweep as the Iwan element's slips open; the Zener
  // cannot follow it, and a library amplitude extension (Berg friction or the Iwan element) gains.
  testing::check_trial({Effect::payne}, 0.02, testing::trial_seeds(21, 1)[0], "amplitude_sweep");
}

TEST_CASE("diagnose designs: a spring stiffening with the static deflection is a preload dependence") {
  // Expectation: k_eq grows about quadratically with the static deflection across the preload
  // series, a shape the power law g(P) of the baseline does not take.
  testing::check_trial({Effect::stiffening}, 0.02, testing::trial_seeds(22, 1)[0], "preload_series", {}, 0.1);
}

TEST_CASE("diagnose designs: a master curve at one amplitude names the frequency dependence") {
  testing::check_trial({Effect::frequency}, 0.02, testing::trial_seeds(12, 1)[0], "master_curve");
}

TEST_CASE("diagnose designs: a preload series names the preload dependence") {
  // The preload effect is the subtlest (README, Limits): a damping exponent on 10 points without
  // replicates leaves the baseline a non-centrality of 27-227 noise units^2 at 1 % noise (20 draws,
  // `bench_diagnose --oracle`; detection needs about 13), but only 5.8-70 at 2 %, where 14 of 20
  // draws are detectable even with the noise known. So 1 % here, with the usual gain of 0.2.
  testing::check_trial({Effect::preload}, 0.01, testing::trial_seeds(13, 1)[0], "preload_series");
}

TEST_CASE("diagnose designs: an isotherm grid names the temperature dependence, without one, nothing") {
  testing::check_trial({Effect::temperature}, 0.02, testing::trial_seeds(14, 1)[0], "isotherms");
  testing::check_trial({}, 0.02, testing::trial_seeds(15, 1)[0], "isotherms");
}

TEST_CASE(
    "diagnose designs: measured conditions are grouped into the nominal levels and the effect is found") {
  // Expectation: preload, amplitude and frequency scatter by 2 %, 4 % and 0.5 % about the grid; the
  // grouping tolerances (5 %, 10 %, 2 %; gaps between sorted values) recover 4, 3 and 6 levels, and the
  // hidden friction is named as on the nominal grid.
  const auto c = testing::design_campaign({Effect::amplitude}, 16, "measured", 0.02, 77);
  std::size_t distinct_amplitudes = 0;
  {
    std::vector<double> a;
    for (const auto& p : c.table.points)
      if (std::find(a.begin(), a.end(), *p.amplitude) == a.end()) a.push_back(*p.amplitude);
    distinct_amplitudes = a.size();
  }
  CHECK(distinct_amplitudes == c.table.points.size());  // every point its own measured value
  const auto vars = diagnose::variables_of(c.table);
  REQUIRE(vars.size() == 3);
  CHECK(vars[0].values.size() == 6);  // frequency
  CHECK(vars[1].values.size() == 4);  // preload
  CHECK(vars[2].values.size() == 3);  // amplitude
  testing::check_trial({Effect::amplitude}, 0.02, testing::trial_seeds(16, 1)[0], "measured");
}

TEST_CASE(
    "diagnose designs: a cause the library has no extension for is named from the evidence, never none") {
  // Expectation: kelvin_voigt as the baseline — no law nests it, it declares no amplitude
  // extension — on an amplitude sweep with hidden friction: the residual moves with amplitude far
  // beyond the noise, so amplitude_dependence is named, with no extension and a suggestion.
  const auto c = testing::design_campaign({Effect::amplitude}, 17, "amplitude_sweep", 0.02, 78);
  diagnose::DiagnoseOptions o;
  o.baseline_law = "kelvin_voigt";
  const auto d = diagnose::diagnose(c.table, testing::diagnose_registry(), o);
  REQUIRE_FALSE(d.named.empty());
  CHECK(d.cause() == "amplitude_dependence");
  CHECK_FALSE(d.named.front().candidate.has_value());
  CHECK_FALSE(d.named.front().suggestion.empty());
  CHECK(d.named.front().evidence.effect >= 2.0);
}

TEST_CASE(
    "diagnose designs: a noise estimate that came out low by chance does not name a cause without a law") {
  // Expectation: no hidden effect, 3 % noise on a 12-point amplitude sweep (bench_diagnose draw
  // 634839): its 10 second differences happen to be smooth, so the noise comes out at 1.25 % and
  // the baseline's residual looks systematic against it (p ~ 6e-4), while no extension gains on
  // held-out data. Against the residuals' own scatter the trend is ordinary (p ~ 0.01 > alpha/3),
  // so nothing is named and the report says why.
  const auto c = testing::design_campaign({}, 634839, "amplitude_sweep", 0.03, 634839ULL + 1000003ULL);
  const auto d = diagnose::diagnose(c.table, testing::diagnose_registry(), diagnose::DiagnoseOptions{});
  CHECK(d.cause() == "none");
  CHECK(d.noise.sigma_k < 0.02);  // the chance underestimate this case is about
  const bool flagged = std::any_of(d.evidence.begin(), d.evidence.end(), [](const auto& e) {
    return e.variable == diagnose::Variable::amplitude && e.systematic;
  });
  CHECK(flagged);
  const bool said = std::any_of(d.notes.begin(), d.notes.end(), [](const std::string& n) {
    return n.find("own scatter") != std::string::npos;
  });
  CHECK(said);
}

TEST_CASE("diagnose designs: the noise estimate is not inflated by the baseline's misfit") {
  // Expectation: a fractional (Cole-Cole) truth on a master curve at 1 % noise, no replicates. A
  // Zener leaves a large systematic misfit in c_eq (tens of %); the smoothness estimate along the
  // frequency sweep stays near the true 1 % (the additive-model estimate it replaces absorbed the
  // misfit).
  const auto c = testing::design_campaign({Effect::frequency}, 18, "master_curve", 0.01, 79);
  const auto d = diagnose::diagnose(c.table, testing::diagnose_registry(), {});
  MESSAGE("noise " << d.noise.method << ": k " << d.noise.sigma_k << ", c " << d.noise.sigma_c
                   << "; baseline misfit RMS k " << d.baseline.outcome.rms_rel_k << ", c "
                   << d.baseline.outcome.rms_rel_c);
  CHECK(d.noise.method == "smoothness");
  CHECK(d.noise.sigma_k < 0.02);
  CHECK(d.noise.sigma_c < 0.02);
  CHECK(d.baseline.outcome.rms_rel_c > 5 * d.noise.sigma_c);
  CHECK(d.cause() == "frequency_dependence");
}

TEST_CASE(
    "diagnose designs: without replicates, sweeps or a stated precision the data are refused with what to "
    "add") {
  // A 2 x 2 x 2 grid, no replicates: no sweep of 3 points, so no noise estimate.
  diagnose::CampaignProtocol p;
  p.preloads = {10e3, 40e3};
  p.frequencies = {2.0, 20.0};
  p.amplitudes = {1e3, 4e3};
  diagnose::CampaignNoise noise;
  noise.relative = 0.02;
  const auto& reg = testing::diagnose_registry();
  const auto c = diagnose::make_campaign(diagnose::draw_truth({}, 19, p), p, noise, reg);
  try {
    (void)diagnose::diagnose(c.table, reg, {});
    FAIL("accepted");
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    CHECK(m.find("the noise cannot be estimated") != std::string::npos);
    CHECK(m.find("--noise") != std::string::npos);
  }
  // With the instrument's precision stated, the same data are diagnosed (nothing hidden: none).
  diagnose::DiagnoseOptions o;
  o.noise.stated_k = o.noise.stated_c = 0.02;
  const auto d = diagnose::diagnose(c.table, reg, o);
  CHECK(d.noise.method == "stated");
  CHECK(d.cause() == "none");
}
