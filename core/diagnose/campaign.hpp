// Synthetic measured lab campaigns: a known "truth" law run through the virtual lab bench
// (lab/harmonic_test.hpp, the same path as `trackdyn lab`) at a realistic force-controlled
// protocol, with measurement noise added. They feed the diagnosis and its tests: hide an effect
// in the truth, and the diagnosis must name it.
//
// The measurement (per test = preload x amplitude x frequency, each condition `replicates` times):
//   1. the bench runs the truth law on the sample (steady state by `steady_tolerance`); its
//      first-harmonic K* = k_eq + i w c_eq (per unit length) is the clean value;
//   2. measurement error, independently for k_eq and c_eq and for every replicate:
//        measured = clean (1 + relative N(0,1)) + absolute N(0,1)
//      (a draw that would give c_eq < 0 or an implausible k_eq, which no measured table holds,
//      is drawn again: the noise is a normal truncated there; at relative <= 0.1 and no absolute
//      part it never happens);
//   3. the record of each row is the bench's measured window with a first harmonic added to the
//      force, Re(L (dk + i w dc) U1 e^{iwt}), so that it reduces exactly to the measured row, and
//      white noise of `signal` x the signal's first-harmonic amplitude on each sample of force and
//      displacement. With signal > 0 the row is what the bench's reduction (lab/periodic_fit)
//      extracts from that noisy record, so table.csv and histories/ always agree.
// Draws are reproducible from the seeds: mt19937_64 (fully specified) with our own uniform and
// Box-Muller transforms, not the standard library's distributions; separate streams for the truth's
// baseline, its effects, the k/c noise and each record, so changing one leaves the others alone.
//
// draw_truth: an ERS-like preload-dependent Zener (the seed's, scenarios/seed/ers_lab.toml) with
// log-uniform factors within x/÷ 1.4 on k1_0 = 62 MN/m^2, k2_0 = 9.6 MN/m^2, c2_0 = 0.7 MN s/m^2
// and x uniform in [0.1, 0.35] (P0 = 64 kN per support, incremental form), plus the hidden
// effects, each sized to move the response by several times a lab's 1-3 % noise yet stay within
// what rail pads and ERS show. The ranges, and what a Zener fitted to the clean default campaign
// (log residuals, k_eq and c_eq weighted alike) leaves of each effect over 6 seeds:
//   - none: zener_preload (the fit leaves < 0.01 %: the bench's own accuracy).
//   - frequency: either fractional_zener (variant zener) with alpha uniform in [0.3, 0.7] and the
//     drawn Zener's relaxed stiffness k1_0, unrelaxed k1_0 + k2_0 and relaxation time c2_0/k2_0 —
//     the Cole-Cole broadening of its relaxation, K* = E0 + (Einf - E0) (iwt)^a / (1 + (iwt)^a),
//     so the level is the Zener's but c_eq falls as w^(a-1), not w^-2, above the loss peak (the
//     fit leaves 35-41 % rms in c_eq, ~1 % in k_eq); or zener_extended with a second Maxwell
//     branch, k3_0 log-uniform in [0.3, 1] x k2_0 and tau3 = c3_0/k3_0 one to two decades
//     (log-uniform) faster than tau2: relaxing at 10-200 Hz it stiffens k_eq by up to 4-14 % at the
//     top of the band and carries the damping there (16-52 % rms in c_eq, 1-3 % in k_eq). A slower
//     branch would be a spring in the band, nearly absorbed by k1_0, and slow to settle.
//   - amplitude: Berg friction (F_fmax, x2) in friction_zener or zener_extended: x2 log-uniform in
//     [20, 150] um, the range of the protocol's displacement amplitudes (1-5 kN on 0.75 m of
//     ~70 MN/m^2: ~20-100 um), and F_fmax such that the friction's share of k_eq at the smallest
//     amplitude (middle preload, geometric mean frequency) is uniform in [0.10, 0.40]; the parallel
//     spring gives that share up, so the level stays. Berg's k' falls from 0.55 to 0.25 of
//     F_fmax/x2 between a = x2/2 and 2 x2: k_eq falls by 7-35 % from the smallest to the largest
//     amplitude (12 seeds), and the loop adds rate-independent damping (the fit leaves 5-16 % rms
//     in k_eq, ~30-45 % in c_eq).
//   - preload: zener_extended with |dx_c| uniform in [0.2, 0.45] (sign drawn): the dashpots scale
//     with (1 + P/P0)^(x + dx_c), the springs with (1 + P/P0)^x; between 6 and 55 kN (1 + P/P0
//     from 1.09 to 1.86) the damping moves by 1.7^dx_c = 11-27 % against the stiffness (the fit
//     leaves ~3-4.5 % rms in c_eq: the subtlest effect, 1-4 x the noise per point, over 72
//     points). Below |dx_c| = 0.2 (< 11 %) it is not reliably detectable at 3 % noise without
//     replicates (bench/bench_diagnose measured 1 in 3 at |dx_c| ~ 0.16), so the draw starts there.
//   - several: zener_extended with all of them.
// zener_extended is a separate plugin; a campaign that needs it fails (input::InputError naming
// the law and what is there) when it is not built.
#pragma once

#include "lab/harmonic_test.hpp"
#include "lab/measured_table.hpp"
#include "plugin/registry.hpp"
#include "scenario/scenario.hpp"
#include "temperature/shift.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace trackdyn::diagnose {

/// A hidden effect of a drawn truth. payne (an Iwan element: amplitude softening of the Payne /
/// Kraus kind) is an amplitude cause like amplitude (Berg friction); stiffening (the parallel
/// spring stiffening with the static deflection, which the power law g(P) cannot shape) a preload
/// cause like preload (a separate damping exponent). One effect per cause at a time.
enum class Effect { frequency, amplitude, preload, temperature, payne, stiffening };
inline constexpr Effect kAllEffects[] = {Effect::frequency,   Effect::amplitude, Effect::preload,
                                         Effect::temperature, Effect::payne,     Effect::stiffening};

/// "frequency_dependence", "amplitude_dependence", "preload_dependence", "temperature_dependence",
/// "payne_softening", "preload_stiffening".
[[nodiscard]] std::string to_string(Effect effect);
/// The cause the diagnosis must name for `effect` ("amplitude_dependence" for payne, ...).
[[nodiscard]] std::string cause_name(Effect effect);
/// The effect named `name` (to_string's words), or nullopt.
[[nodiscard]] std::optional<Effect> parse_effect(std::string_view name);
/// Every effect's name, in enum order.
[[nodiscard]] std::vector<std::string> effect_names();

/// The bench numerics of a campaign (preload, amplitude and frequency are set per test): 128 steps
/// per cycle, preload ramp 0.25 s + hold 0.5 s, 8 settling cycles, then 4-cycle windows until K*
/// and U1 change by < 1e-6 (friction needs 20-124 cycles to shake down, the others 12-60).
/// Against a fine run (1024 steps, ramp 1 s + hold 2 s, 20 settling, 8-cycle windows to 1e-7/1e-8)
/// the default campaign differs by <= 6e-5 in k_eq and <= 5e-4 in c_eq (zener_preload, fractional
/// Zener, friction, zener_extended; worst at 40 Hz, where the loss angle is ~0.5 %), 20-60 x below
/// a 1 % noise. A tolerance of 1e-4 instead would cost up to 1.2 % in c_eq at 40 Hz (the creep after
/// the preload leaks into the short windows). 72 tests: 0.3-1.0 s of CPU on the project machine.
[[nodiscard]] lab::HarmonicTest campaign_numerics();

/// Measured conditions: the condition a test really ran at scatters about its nominal value (the
/// table records the measured one, the bench runs it): relative standard deviations for
/// frequency, preload and amplitude, K for temperature. All zero: nominal conditions.
struct ConditionJitter {
  double frequency = 0.0, preload = 0.0, amplitude = 0.0;  ///< relative
  double temperature = 0.0;                                ///< K
};

struct CampaignProtocol {
  double sample_length = 0.75;                           ///< m
  std::vector<double> preloads{6e3, 20e3, 40e3, 55e3};   ///< N, static force on the sample
  std::vector<double> frequencies{1, 2, 5, 10, 20, 40};  ///< Hz
  std::vector<double> amplitudes{1e3, 2.5e3, 5e3};       ///< N (force control) or m (displacement)
  lab::Control control = lab::Control::force;            ///< what the amplitudes are
  std::vector<double> temperatures;                      ///< deg C; empty: no temperature column (20 C)
  ConditionJitter jitter;                                ///< measured, not nominal, conditions
  lab::HarmonicTest numerics = campaign_numerics();      ///< cycles, steps, steady tolerance, ...
};

/// Named designs of the tests labs run (bench_diagnose and the tests):
///   factorial      the default grid above (preload x amplitude x frequency, force control);
///   amplitude_sweep  one frequency (5 Hz) and preload (20 kN), 12 force amplitudes 0.5-10 kN;
///   master_curve   one amplitude (2.5 kN) and preload (20 kN), 15 frequencies 0.5-50 Hz;
///   preload_series one frequency (5 Hz) and amplitude (2.5 kN), 10 preloads 5-60 kN;
///   isotherms      7 temperatures -10..50 C x 8 frequencies 0.5-40 Hz at 20 kN, 2.5 kN;
///   measured       the factorial grid with measured conditions (jitter: frequency 0.5 %,
///                  preload 2 %, amplitude 4 %).
[[nodiscard]] CampaignProtocol design_protocol(const std::string& design);
[[nodiscard]] std::vector<std::string> design_names();

struct CampaignNoise {
  double relative = 0.01;   ///< relative standard deviation of k_eq and c_eq
  double absolute_k = 0.0;  ///< N/m^2, absolute standard deviation of k_eq
  double absolute_c = 0.0;  ///< N s/m^2, absolute standard deviation of c_eq
  double signal = 0.0;      ///< white noise on each history sample, x the signal's amplitude
  int replicates = 1;       ///< rows per condition, each its own draw
  unsigned long long seed = 1;
};

using ParameterValue = std::variant<double, std::string>;  ///< a real, or a choice's word

struct TruthLaw {
  std::string law;
  std::vector<std::pair<std::string, ParameterValue>> parameters;  ///< as a scenario's [law.parameters]
  temperature::Shift shift{};  ///< the host's time-temperature shift (temperature effect), else inactive
  std::vector<Effect> hidden;  ///< the effects the truth holds beyond an ERS-like Zener
  std::string description;
  std::optional<unsigned long long> draw_seed;  ///< draw_truth's seed; empty for a given truth
};

/// A random truth with the `hidden` effects (see the header comment), reproducible from `seed`;
/// the friction is sized on `protocol`'s smallest amplitude. The same seed gives the same
/// baseline Zener whatever the effects.
[[nodiscard]] TruthLaw draw_truth(const std::vector<Effect>& hidden, unsigned long long seed,
                                  const CampaignProtocol& protocol = {});

/// Every parameter of an instance's schema (choices as their words), in schema order.
[[nodiscard]] std::vector<std::pair<std::string, ParameterValue>> law_parameters(
    const plugin::LawInstance& instance);

/// The truth's law validated against its schema and instantiated (errors: input::InputError,
/// plugin::PluginError for a law that is not there).
[[nodiscard]] scenario::LawChoice instantiate(const TruthLaw& truth, const plugin::Registry& registry);

/// One row of the table: a test's replicate.
struct CampaignRow {
  std::size_t test = 0;               ///< index into Campaign::tests / clean
  int replicate = 1;                  ///< 1-based
  double k_target = 0, c_target = 0;  ///< N/m^2, N s/m^2: clean value with the k/c noise
  double k_eq = 0, c_eq = 0;          ///< N/m^2, N s/m^2: the measured row (k/c and signal noise)
  std::uint64_t signal_seed = 0;      ///< the record's noise stream
};

struct Campaign {
  TruthLaw truth;  ///< every parameter of the schema, defaults filled in
  CampaignProtocol protocol;
  CampaignNoise noise;
  std::vector<lab::HarmonicTest> tests;    ///< preload x amplitude x frequency, as run
  std::vector<lab::HarmonicResult> clean;  ///< per test, per sample (N/m), with the measured window
  std::vector<CampaignRow> rows;           ///< table order: each test's replicates in a row
  lab::MeasuredTable table;   ///< per unit length, sample_length set; point k is rows[k] (row = k + 1)
  nlohmann::json provenance;  ///< truth, plugin, protocol, noise, seeds, timings
};

/// Called after each bench test: (tests done, tests in all, the test).
using CampaignProgress = std::function<void(std::size_t, std::size_t, const lab::HarmonicTest&)>;

/// Run the truth on the bench and measure it. Throws input::InputError (a protocol or noise
/// out of range, replicates of a noise-free campaign), plugin::PluginError, std::runtime_error
/// (a bench test that fails or does not reach steady state).
[[nodiscard]] Campaign make_campaign(const TruthLaw& truth, const CampaignProtocol& protocol,
                                     const CampaignNoise& noise, const plugin::Registry& registry,
                                     const CampaignProgress& progress = {});

/// The record of row `row` (s, N, m per sample; + = compression): the bench's measured window
/// with the row's noise (see the header comment); deterministic.
struct SyntheticHistory {
  std::vector<double> t, f, u;
};
[[nodiscard]] SyntheticHistory campaign_history(const Campaign& campaign, std::size_t row);

/// Write `out_dir` atomically (nothing on error): table.csv (measured-table format, per unit
/// length, a SYNTHETIC header with the truth, its parameters and the seeds), truth.toml (the truth
/// as a scenario [foundation] block), run.json (provenance) and, with `histories`,
/// histories/index.toml with one history CSV per row (row_0001.csv, ... in table order).
void write_campaign(const Campaign& campaign, const std::filesystem::path& out_dir, bool histories,
                    const std::string& command_line);

}  // namespace trackdyn::diagnose
