// Scenario files: TOML -> validated, SI-unit structs with every default filled in.
//
// One table per part: [track], [foundation], [vehicle], [contact], [integrator], [output];
// optional [[variants]] (each with a `name`) override only the keys they name. Every key, its
// unit, default and range is listed by `trackdyn scenario-keys` (and in README.md).
#pragma once

#include "contact/contact_law.hpp"
#include "input/input_error.hpp"
#include "integrator/scheme.hpp"
#include "irregularity/irregularity.hpp"
#include "plugin/registry.hpp"
#include "recorder/summary_windows.hpp"
#include "recorder/table_output.hpp"
#include "temperature/shift_keys.hpp"
#include "track/beam.hpp"
#include "vehicle/force_signal.hpp"
#include "vehicle/half_car.hpp"
#include "vehicle/sprung_mass.hpp"
#include "vehicle/types.hpp"

#include <toml++/toml.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace trackdyn::scenario {

struct Probe {
  std::string name;
  double position = 0.0;  ///< m along the rail
};

enum class FoundationType { continuous, nodal, discrete };

/// [[vehicle.forces]] of a moving_force vehicle: a massless force `offset` m behind the vehicle's
/// position (at start_position - offset at t = 0), with its time function.
struct ForceChoice {
  double offset = 0.0;  ///< m
  vehicle::ForceSignal signal;
};

/// [initial]: the state at t = 0.
struct InitialChoice {
  enum class State { rest, static_equilibrium, given };
  State state = State::rest;
  // given: a sine shape w = amplitude sin(n pi x / L), v = velocity_amplitude sin(n pi x / L) ...
  bool sine = false;
  double amplitude = 0.0, velocity_amplitude = 0.0;  ///< m, m/s
  int half_waves = 1;
  // ... or the fields of a file: x (m, increasing), deflection (m), slope (rad, empty: from the
  // deflection), velocity (m/s, empty: 0)
  std::vector<double> x, deflection, slope, velocity;
};

/// A stretch of consecutive nodes of a nodal foundation with one law instance (zones, tapers).
struct NodalStretch {
  std::size_t first = 0, count = 0;  ///< nodes
  std::shared_ptr<const plugin::LawInstance> law;
  std::optional<temperature::Setting> temperature;  ///< the stretch's temperature and shift, if any
  std::string where;  ///< the zone's "file:line:column: key '...': " (errors raised later)
};

struct Scenario {
  std::string name;  ///< variant name ("" for a single scenario)
  std::filesystem::path file;

  // [track]
  double length = 0.0;           ///< m
  double element_size = 0.0;     ///< m (target; the mesh uses length / round(length / element_size))
  double bending_stiffness = 0;  ///< EI, N m^2
  double mass_per_length = 0;    ///< kg/m
  double rayleigh_alpha = 0.0;   ///< 1/s
  double rayleigh_beta = 0.0;    ///< s
  track::EndCondition left = track::EndCondition::pinned, right = track::EndCondition::pinned;
  track::BeamTheory beam = track::BeamTheory::euler_bernoulli;  ///< [track] beam
  double shear_stiffness = 0.0;                                 ///< kappa G A, N (Timoshenko)
  double rotary_inertia = 0.0;                                  ///< rho I, kg m (Timoshenko)
  track::AbsorbingLayer absorb_left, absorb_right;              ///< [track.absorbing] (length 0: none)

  // [foundation]
  FoundationType foundation = FoundationType::continuous;
  double winkler_stiffness = 0.0;  ///< N/m^2
  double winkler_damping = 0.0;    ///< N s/m^2
  std::string law;                 ///< nodal law name
  std::vector<double> law_values;  ///< schema order
  std::shared_ptr<const plugin::LawInstance> law_instance;
  std::string law_where;  ///< "file:line:column: key 'foundation.law': ", prefix of later plugin errors
  std::optional<temperature::Setting> law_temperature;  ///< [foundation.temperature] (nodal)
  bool unilateral = false;                              ///< nodal supports carry no tension (lift off)
  /// [[foundation.zones]] of a continuous foundation (other k, c along the track; none: uniform).
  std::vector<track::FoundationZone> winkler_zones;
  /// A nodal foundation with zones: every node's law as stretches (empty: law_instance everywhere).
  std::vector<NodalStretch> nodal_stretches;
  struct DiscreteTrack;
  /// type = "discrete": sleepers, pads, ballast (engine/discrete_supports.hpp); null otherwise.
  std::shared_ptr<const DiscreteTrack> discrete;

  // [vehicle]
  vehicle::VehicleType vehicle_type = vehicle::VehicleType::wheelset;
  double vehicle_mass = 0.0;    ///< kg (type "wheelset"; other types: the lightest wheel's mass)
  double static_load = 0.0;     ///< N (type "wheelset"; other types: the largest static wheel load)
  double speed = 0.0;           ///< m/s
  double start_position = 0.0;  ///< m (the leading wheel)
  // type "wheelsets": per wheel (wheel 0 leads): distance behind wheel 0 (m), mass (kg), load (N,
  // gravity included when asked for)
  std::vector<double> wheel_offsets, wheel_masses, wheel_loads;
  vehicle::HalfCarParameters half_car;        ///< type "half_car"
  vehicle::SprungMassParameters sprung_mass;  ///< type "sprung_mass"
  std::vector<ForceChoice> forces;            ///< type "moving_force"
  double ramp = 0.0;                          ///< s: every load rises smoothly over ramp (0: at once)

  // [initial]
  InitialChoice initial;

  // [contact]
  contact::ContactLaw contact;

  // [integrator]
  double dt = 0.0;              ///< s
  std::string time_step_where;  ///< "file:line:column: key 'integrator.time_step': " (later errors)
  double duration = 0.0;        ///< s
  std::size_t steps = 0;
  double beta = 0.25, gamma = 0.5;
  integrator::SchemeChoice scheme;  ///< scheme + its parameters (beta, gamma above are its Newmark ones)
  double rtol = 1e-9;
  int max_iterations = 30;
  bool full_newton = false;
  bool sparse_solver = false;
  double max_deflection = 1.0;  ///< m

  // [irregularity] (null: smooth wheel and rail; see irregularity/irregularity.hpp)
  std::shared_ptr<const irregularity::Model> irregularity;

  // [output]
  std::vector<Probe> probes;
  std::size_t record_every = 1;
  bool foundation_forces = false;  ///< write foundation_forces.csv (all nodes, decimated)
  std::size_t foundation_every = 100;
  recorder::SummaryWindows summary_windows;  ///< [output.summary]; absent: the seed study's windows
  recorder::FileFormat output_format = recorder::FileFormat::csv;  ///< [output] format ("csv" | "npy")
  double sample_rate = 0.0;           ///< Hz, [output] sample_rate (0: every record_every-th step)
  std::size_t sample_decimation = 1;  ///< 1 / (time_step sample_rate), anti-alias filtered (1: none)
  /// How the per-step recorders write (format, record_every, sample_decimation).
  [[nodiscard]] recorder::TableOutput table_output() const {
    return {output_format, record_every, sample_decimation};
  }

  nlohmann::json resolved;                   ///< the scenario with defaults, as read
  std::map<std::string, std::string> units;  ///< unit of every real value read, by key path
  [[nodiscard]] std::string hash() const;    ///< FNV-1a 64 of resolved.dump()
};

/// One resilient layer of a discretely supported track: a law and how it is attached.
struct SupportLayerChoice {
  std::string name, where;  ///< law name; "file:line:column: key '...law': "
  std::vector<double> values;
  std::shared_ptr<const plugin::LawInstance> instance;
  bool unilateral = false;
  double gap = 0.0;                                 ///< m (unilateral only)
  double length = 1.0;                              ///< m the law is evaluated on
  std::optional<temperature::Setting> temperature;  ///< the layer's temperature and shift, if given
};
/// [[foundation.zones]]: sleepers with from <= x <= to use these layers / masses instead.
struct SupportZone {
  double from = 0.0, to = 0.0;  ///< m
  std::optional<double> sleeper_mass, ballast_mass;
  std::optional<SupportLayerChoice> pad, ballast, subgrade;
};
/// [foundation] type = "discrete" (after Zhai's three-layer model).
struct Scenario::DiscreteTrack {
  double spacing = 0.6;                               ///< m between sleepers
  double first_sleeper = 0.3;                         ///< m, x of the first sleeper
  double sleeper_mass = 0.0;                          ///< kg per (half) sleeper
  double ballast_mass = 0.0;                          ///< kg per sleeper's ballast block (0: two layers)
  double shear_stiffness = 0.0, shear_damping = 0.0;  ///< N/m, N s/m between ballast blocks
  SupportLayerChoice pad, ballast;
  std::optional<SupportLayerChoice> subgrade;
  std::vector<SupportZone> zones;
  [[nodiscard]] std::size_t sleepers(double rail_length) const;  ///< first + k spacing <= rail_length
};

struct Study {
  std::filesystem::path file;
  bool has_variants = false;
  std::vector<Scenario> runs;  ///< one per variant, or the single scenario
};

}  // namespace trackdyn::scenario
namespace trackdyn::input {
class Reader;
}
namespace trackdyn::scenario {
using input::Reader;

/// A law named in a table (`law = "NAME"` + `[...parameters]`), validated against its schema
/// and instantiated; errors point at the table's keys. Shared by scenarios and lab protocols.
struct LawChoice {
  std::string name;
  std::vector<double> values;
  std::shared_ptr<const plugin::LawInstance> instance;
  std::string where;  ///< "file:line:column: key 'T.law': ": prefix of errors the law raises later
  /// The law table's optional [T.temperature] (temperature/shift_keys.hpp): the law runs at that
  /// temperature through the host's time-temperature shift. Only tables that list the key take it.
  std::optional<temperature::Setting> temperature;
};
/// With `inherit`: the law key may be absent (the inherited law), and a parameter the table does
/// not name takes the inherited law's value when the law is the same (a zone of a foundation).
[[nodiscard]] LawChoice read_law(Reader& table, const plugin::Registry& registry,
                                 bool with_temperature = false, const LawChoice* inherit = nullptr);

/// Parse and validate a scenario file. Laws are looked up in `registry` and instantiated, so
/// every error — syntax, key, type, range, unknown law, bad plugin — is raised here. A file
/// with a [sweep] table is refused (it is run by `trackdyn sweep`, see load_case()).
[[nodiscard]] Study load_study(const std::filesystem::path& file, const plugin::Registry& registry);

/// The names of the [[variants]] of a parsed scenario file, in file order (empty when it has
/// none), after checking that each is a table with a unique, valid `name` and no [sweep] of its own.
[[nodiscard]] std::vector<std::string> variant_names(const toml::table& doc,
                                                     const std::filesystem::path& file);

/// One case of a parameter sweep: the scenario of the parsed file `doc` (read from `file`),
/// variant `variant` ("" when the file has no variants), with `overrides` as the topmost layer
/// (a key is taken from `overrides` first, then the variant, then the base table). The file's
/// top-level [sweep] table is not part of the scenario. Errors point at the node that holds the
/// offending value, so override nodes that carry source positions of the file are reported
/// there. The resolved JSON names no variant: equal content gives an equal resolved scenario.
[[nodiscard]] Scenario load_case(const toml::table& doc, const std::filesystem::path& file,
                                 const std::string& variant, const toml::table& overrides,
                                 const plugin::Registry& registry);

/// Element length of the mesh, m: length / round(length / element_size).
[[nodiscard]] double element_length(const Scenario& s);

/// Cut-on frequency of the track, Hz: the rail (mass m per length, kg/m) on its foundation
/// (stiffness k per unit length, N/m^2) resonates at f0 = sqrt(k / m) / (2 pi). A continuous
/// foundation has k = [foundation] stiffness; a nodal law has k = Re K*(2 pi f0; P = 0) of a unit
/// length, found by the fixed point f = sqrt(Re K*(2 pi f) / m) / (2 pi) (a frequency-dependent
/// law is taken at f0 itself, unloaded). 0 when there is no stiffness or the law states no K*.
/// Throws plugin::PluginError when the law's K* fails. Seed track: 80 MN/m^2, 60.21 kg/m: 183.5 Hz.
[[nodiscard]] double cut_on_frequency(const Scenario& s);
/// The same fixed point for one law instance on a rail of mass m (kg/m), Hz (0: no K*).
[[nodiscard]] double cut_on_frequency(const plugin::LawInstance& law, double mass_per_length);

/// The moving contact goes from node to node at the mesh-passing frequency v/h (h the element
/// length), a ripple of the load that the track's cut-on resonance f0 amplifies by
/// 1/|1 - (v/h / f0)^2| (the rail on its foundation as an oscillator). Scenarios where that
/// amplification exceeds 2, i.e. lower * f0 < v/h < upper * f0 with lower = 1/sqrt(2) and
/// upper = sqrt(3/2), are refused. The seed case: h = 0.1 m at 55.6 m/s gives 556 Hz = 3.0 f0;
/// at 55.6 m/s any h <= 0.247 m passes; the seed mesh h = 0.1 m passes from 22.5 m/s up.
struct MeshPassingBand {
  double lower = 0.70710678118654752, upper = 1.2247448713915890;
};
inline constexpr MeshPassingBand mesh_passing_band{};

/// The scenario's vehicle has wheels (contact points): every type but moving_force and none.
[[nodiscard]] bool has_wheels(const Scenario& s);

/// One accuracy limit on the time step: time_step <= dt_max, s.
struct TimeStepLimit {
  double dt_max;
  std::string reason;
};
/// The accuracy limits the Newmark integrator can state (it is unconditionally stable, so these
/// are limits of accuracy, not of stability): the wheel crosses at most h/4 per step; >= 20 steps
/// per period 2 pi sqrt(M / k_c) of the wheelset mass M on the linearised contact stiffness k_c
/// (the spring, or Hertz 1.5 C^(2/3) P^(1/3) at the static load P); >= 20 steps per period of the
/// track's cut-on frequency `cut_on` (Hz; 0: no such limit).
[[nodiscard]] std::vector<TimeStepLimit> time_step_limits(const Scenario& s, double cut_on);

/// Human-readable list of the scenario keys (for `trackdyn scenario-keys`).
[[nodiscard]] std::string describe_keys();
/// docs/keys.md: the declared keys of every input kind as markdown (`trackdyn scenario-keys --markdown`).
[[nodiscard]] std::string keys_page();

}  // namespace trackdyn::scenario
