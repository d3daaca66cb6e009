// One hidden-effect trial: draw a truth with the given effects (diagnose/campaign.hpp), measure it
// on the virtual bench with noise, diagnose it against the Zener baseline and say whether the
// diagnosis found exactly the hidden effects. Shared by the tests and bench/bench_diagnose.
#pragma once

#include "diagnose/campaign.hpp"
#include "diagnose/diagnose.hpp"

#include <string>
#include <vector>

namespace trackdyn::diagnose {

struct TrialResult {
  std::vector<Effect> hidden;
  double noise = 0.0;
  unsigned long long seed = 0;
  std::string cause;                 ///< primary named cause or "none"
  std::vector<std::string> causes;   ///< every named cause, strongest first
  bool correct = false;              ///< the named set equals the hidden set (none: nothing named)
  double gain = 0.0;                 ///< primary cause's held-out gain (0 for none)
  double min_gain = 0.0;             ///< smallest gain among the named causes
  double seconds = 0.0;              ///< campaign + diagnosis
  double baseline_chi2 = 0.0;        ///< the baseline's chi^2 in noise units (sum over both quantities)
  double baseline_p = 1.0;           ///< smallest residual-test p of the baseline over all variables
  std::string truth;                 ///< the truth's description
  std::string design = "factorial";  ///< the protocol (design_protocol)
};

/// Seeds: the truth from `seed`, the noise from seed + 1000003. Replicates as given; the tests
/// of `design` (diagnose/campaign.hpp design_protocol).
[[nodiscard]] TrialResult run_trial(const std::vector<Effect>& hidden, double relative_noise, int replicates,
                                    unsigned long long seed, const plugin::Registry& registry,
                                    const DiagnoseOptions& options = {},
                                    const std::string& design = "factorial");

}  // namespace trackdyn::diagnose
