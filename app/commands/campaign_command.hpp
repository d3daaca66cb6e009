// `trackdyn campaign FILE --out DIR [--quiet]`: a synthetic measured lab campaign (campaign.hpp)
// from a TOML file. Every key is optional except the truth (one of [truth] or [draw]):
//
//   description = "..."
//   [truth]      law = "NAME", [truth.parameters] (the law's schema, as a scenario's
//                [law.parameters]), description = "..."
//   [draw]       effects = ["frequency_dependence", "amplitude_dependence", "preload_dependence"]
//                (any of them, [] = no hidden effect), seed (1): draw_truth
//   [protocol]   sample_length (m, 0.75), preloads (N), frequencies (Hz), amplitudes (N force
//                amplitudes), the bench numerics cycles, settle_cycles, steps_per_cycle,
//                steady_tolerance, max_cycles, preload_ramp (s), preload_hold (s); defaults:
//                CampaignProtocol{} (4 preloads x 6 frequencies x 3 amplitudes, campaign_numerics())
//   [noise]      relative (0.01), absolute_k (N/m^2, 0), absolute_c (N s/m^2, 0), signal (0: white
//                noise on the histories, x each signal's amplitude), replicates (1), seed (1)
//   [output]     histories (false): also DIR/histories/ (index.toml + one CSV per row)
//
// Errors name file:line:column, the key, the value and the allowed range (input::InputError,
// exit code 2); nothing is written on any error. Progress goes to stderr unless quiet.
#pragma once

#include "diagnose/campaign.hpp"
#include "plugin/registry.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace trackdyn::diagnose {

struct CampaignInput {
  std::filesystem::path file;
  TruthLaw truth;  ///< given, or drawn
  CampaignProtocol protocol;
  CampaignNoise noise;
  bool histories = false;
  nlohmann::json resolved;  ///< every value used, defaults included
};

/// Parse and validate (the truth is instantiated, so an unknown law or parameter is reported here).
[[nodiscard]] CampaignInput load_campaign_input(const std::filesystem::path& file,
                                                const plugin::Registry& registry);

struct CampaignRequest {
  std::filesystem::path file, out;
  bool quiet = false;
  std::string command_line;
};

/// Load, make and write the campaign; returns it (the table rows, the truth, ...).
Campaign run_campaign_command(const CampaignRequest& request, const plugin::Registry& registry);

}  // namespace trackdyn::diagnose
