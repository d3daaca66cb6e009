// Hidden-effect trials for the diagnosis tests (unit and validation): a truth with hidden effects
// drawn at random (seeded), measured on the virtual bench with the tests of a design, must be
// diagnosed with exactly the hidden causes (`none` when nothing is hidden).
#pragma once

#include "diagnose/hidden_effect.hpp"
#include "plugin/registry.hpp"
#include "random/rng.hpp"

#include <doctest/doctest.h>

#include <string>
#include <vector>

namespace trackdyn::testing {

inline const plugin::Registry& diagnose_registry() {
  static const plugin::Registry reg({TRACKDYN_BUILTIN_PLUGIN_DIR});
  return reg;
}

/// The draws: seeds picked by a seeded generator, so the test set is random but reproducible.
inline std::vector<unsigned long long> trial_seeds(unsigned long long master, int count) {
  random::Rng g = random::Rng::unmixed(master);
  std::vector<unsigned long long> out;
  for (int i = 0; i < count; ++i) out.push_back(g.bits() % 100000);
  return out;
}

/// A drawn truth with `hidden` effects measured with the tests of `design` and relative noise.
inline diagnose::Campaign design_campaign(const std::vector<diagnose::Effect>& hidden,
                                          unsigned long long truth_seed, const std::string& design,
                                          double relative_noise, unsigned long long noise_seed) {
  const auto protocol = diagnose::design_protocol(design);
  diagnose::CampaignNoise noise;
  noise.relative = relative_noise;
  noise.seed = noise_seed;
  return diagnose::make_campaign(diagnose::draw_truth(hidden, truth_seed, protocol), protocol, noise,
                                 diagnose_registry());
}

inline diagnose::TrialResult check_trial(const std::vector<diagnose::Effect>& hidden, double noise,
                                         unsigned long long seed, const std::string& design = "factorial",
                                         const diagnose::DiagnoseOptions& options = {},
                                         double required_gain = 0.2) {
  const auto r = diagnose::run_trial(hidden, noise, 1, seed, diagnose_registry(), options, design);
  std::string named;
  for (const auto& c : r.causes) named += c + " ";
  INFO("design " << design << "; truth: " << r.truth << "; noise " << noise << ", seed " << seed
                 << "; named: " << named << "; gain " << r.gain);
  CHECK(r.correct);
  if (!hidden.empty()) CHECK(r.min_gain >= required_gain);  // 0.2 unless stated (README)
  return r;
}

}  // namespace trackdyn::testing
