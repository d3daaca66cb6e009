#include "diagnose/hidden_effect.hpp"

#include <algorithm>
#include <chrono>

namespace trackdyn::diagnose {

TrialResult run_trial(const std::vector<Effect>& hidden, double relative_noise, int replicates,
                      unsigned long long seed, const plugin::Registry& registry,
                      const DiagnoseOptions& options, const std::string& design) {
  const auto t0 = std::chrono::steady_clock::now();
  TrialResult r;
  r.hidden = hidden;
  r.noise = relative_noise;
  r.seed = seed;
  r.design = design;
  const CampaignProtocol protocol = design_protocol(design);
  CampaignNoise noise;
  noise.relative = relative_noise;
  noise.replicates = replicates;
  noise.seed = seed + 1000003ULL;
  const TruthLaw truth = draw_truth(hidden, seed, protocol);
  r.truth = truth.description;
  const Campaign campaign = make_campaign(truth, protocol, noise, registry);
  const Diagnosis d = diagnose(campaign.table, registry, options);
  r.cause = d.cause();
  r.baseline_chi2 = d.baseline.chi2;
  for (const auto& t : d.baseline.tests)
    if (t.testable) r.baseline_p = std::min(r.baseline_p, t.p);
  std::vector<std::string> expected;
  for (Effect e : hidden) expected.push_back(cause_name(e));
  r.min_gain = d.named.empty() ? 0.0 : 1.0;
  for (const auto& nc : d.named) {
    r.causes.push_back(to_string(nc.cause));
    r.min_gain = std::min(r.min_gain, nc.candidate ? d.candidates[*nc.candidate].gain : 0.0);
  }
  r.gain =
      d.named.empty() || !d.named.front().candidate ? 0.0 : d.candidates[*d.named.front().candidate].gain;
  std::vector<std::string> a = r.causes, b = expected;
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  r.correct = a == b;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace trackdyn::diagnose
