#include "scenario/scenario_keys.hpp"

#include "irregularity/irregularity.hpp"
#include "recorder/summary_windows.hpp"
#include "temperature/shift_keys.hpp"
#include "vehicle/half_car.hpp"

namespace trackdyn::scenario {

using namespace input::declare;
using input::Key;
using input::Table;

namespace {

// UIC60 (EN 13674-1): A = 76.70 cm^2, I = 3055 cm^4, steel E = 210 GPa, G = 81 GPa, rho = m / A;
// shear coefficient kappa = 0.4 (Grassie, Gregory, Harrison & Johnson 1982, the usual rail value).
constexpr double uic60_shear_stiffness = 0.4 * 81e9 * 76.70e-4;      // kappa G A = 2.485e8 N
constexpr double uic60_rotary_inertia = 60.21 * 3055e-8 / 76.70e-4;  // rho I = 0.2398 kg m
constexpr double absorbing_default_length = 10.0;                    // m (measured, README)
constexpr double absorbing_default_damping = 5e5;                    // N s/m^2 (measured, README)

const std::vector<std::string> rail_ends{"pinned", "clamped", "free"};
const std::vector<std::string> wheeled{"wheelset", "wheelsets", "half_car", "sprung_mass"};

Table root() {
  return {"scenario",
          "top level",
          "a scenario file: the tables below; [[variants]] and [sweep] build several runs from it",
          {text("description", "free text", ""),
           table("track", "the rail: length, mesh, properties, ends", "track", required),
           table("foundation", "the rail support: continuous Kelvin-Voigt, nodal law or discrete sleepers",
                 "foundation", required),
           table("vehicle", "the moving wheelset", "vehicle", optional),
           table("contact", "wheel-rail contact law", "contact", optional),
           table("integrator", "time integration and nonlinear solve", "integrator", optional),
           table("irregularity", "wheel and rail irregularities", "irregularity", optional),
           table("initial", "the state at t = 0", "initial", optional),
           table("output", "recorders", "output", optional),
           tables("variants", "runs of this file: a name plus any keys above, overriding the base", ""),
           table("sweep", "a parameter study (`trackdyn sweep FILE --out DIR`)", "sweep", optional),
           identifier("name", "variant name", required).only({"variant"})}};
}

Table track() {
  return {"track",
          "[track]",
          "the rail: length, mesh, properties, ends",
          {real("length", "m", "rail length", required, 1e-3, 1e5),
           real("element_size", "m", "target beam element length", 0.1, 1e-4, 100.0),
           real("bending_stiffness", "N m^2", "rail bending stiffness EI (default UIC60: 210e9 x 30.55e-6)",
                210e9 * 30.55e-6, 1e-6, inf),
           real("mass_per_length", "kg/m", "rail mass per length (default UIC60)", 60.21, 1e-6, inf),
           real("rayleigh_alpha", "1/s", "Rayleigh damping on the rail mass", 0.0, 0.0, inf),
           real("rayleigh_beta", "s", "Rayleigh damping on the rail stiffness", 0.0, 0.0, inf),
           word("boundary", "condition at both rail ends", rail_ends, "pinned"),
           word("boundary_left", "condition at x = 0 (overrides boundary)", rail_ends, computed("boundary")),
           word("boundary_right", "condition at x = length (overrides boundary)", rail_ends,
                computed("boundary")),
           word("beam", "rail beam theory", {"euler_bernoulli", "timoshenko"}, "euler_bernoulli"),
           real("shear_stiffness", "N",
                "Timoshenko shear stiffness kappa G A (default UIC60: 0.4 x 81e9 x 76.70e-4)",
                uic60_shear_stiffness, 1.0, inf)
               .only({"timoshenko"}),
           real("rotary_inertia", "kg m",
                "Timoshenko rotary inertia rho I per length (default UIC60: 60.21 x 3055e-8 / 76.70e-4)",
                uic60_rotary_inertia, 0.0, inf)
               .only({"timoshenko"}),
           table("absorbing", "non-reflecting ends: viscous layers inside the rail ends", "track.absorbing",
                 optional)},
          true};
}

Table absorbing() {
  return {
      "track.absorbing",
      "[track.absorbing]",
      "non-reflecting ends: viscous layers c(s) = damping (s / length)^power inside each rail end",
      {real("length", "m", "layer length at each end (inside the rail)", absorbing_default_length, 1e-3, inf),
       real("damping", "N s/m^2", "damping per unit length at the rail end (c_max)",
            absorbing_default_damping, 0.0, inf),
       real("power", "-", "ramp exponent p of c = c_max (s/length)^p", 2.0, 0.0, 10.0),
       word("ends", "which rail ends get a layer", {"both", "left", "right"}, "both")}};
}

Table foundation() {
  return {
      "foundation",
      "[foundation]",
      "the rail support: continuous Kelvin-Voigt, nodal law or discrete sleepers (the keys of its type)",
      {word("type",
            "continuous Kelvin-Voigt (Winkler) foundation, a law at every node, or sleepers on pads and "
            "ballast",
            {"continuous", "nodal", "discrete"}, required),
       real("stiffness", "N/m^2", "foundation stiffness per unit length", required, 0.0, inf)
           .only({"continuous"}),
       real("damping", "N s/m^2", "foundation damping per unit length", 0.0, 0.0, inf).only({"continuous"}),
       Key(law_key()).only({"nodal"}), Key(parameters_key()).only({"nodal"}),
       Key(temperature::table_key()).only({"nodal"}),
       flag("unilateral", "supports carry no tension: they lift off the rail", false).only({"nodal"}),
       real("sleeper_spacing", "m", "distance between sleepers", 0.6, 0.05, 5.0).only({"discrete"}),
       real("first_sleeper", "m", "x of the first sleeper", computed("sleeper_spacing / 2"), 0.0, inf)
           .bounds_text("", "track.length")
           .only({"discrete"}),
       real("sleeper_mass", "kg", "mass of a (half) sleeper under this rail", 125.5, 1e-3, 1e4)
           .only({"discrete"}),
       real("ballast_mass", "kg", "mass of a sleeper's ballast block (0: two layers, no subgrade)", 0.0, 0.0,
            1e5)
           .only({"discrete"}),
       real("ballast_shear_stiffness", "N/m", "shear stiffness between neighbouring ballast blocks", 0.0, 0.0,
            inf)
           .only({"discrete"}),
       real("ballast_shear_damping", "N s/m", "shear damping between neighbouring ballast blocks", 0.0, 0.0,
            inf)
           .only({"discrete"}),
       table("pad", "rail pad: law between the rail and each sleeper", "support_layer", required)
           .only({"discrete"}),
       table("ballast", "ballast: law below each sleeper (to the ballast block or the ground)",
             "support_layer", required)
           .only({"discrete"}),
       table("subgrade", "subgrade: law below each ballast block (three-layer track)", "support_layer",
             optional)
           .only({"discrete"}),
       tables("zones", "stretches of other stiffness and damping in [from, to] (a later zone wins)",
              "continuous_zone")
           .only({"continuous"}),
       tables("zones", "stretches of another law or other parameters in [from, to] (a later zone wins)",
              "nodal_zone")
           .only({"nodal"}),
       tables("zones", "stretches of other sleepers, pads, ballast or subgrade (a later zone wins)",
              "discrete_zone")
           .only({"discrete"})},
      true};
}

std::vector<Key> zone_extent() {
  return {real("from", "m", "start of the zone", required, 0.0, inf).bounds_text("0", "track.length"),
          real("to", "m", "end of the zone", required, 0.0, inf).bounds_text("from", "track.length"),
          real("taper", "m",
               "length over which the values change linearly at each zone edge inside the zone (0: a jump)",
               0.0, 0.0, inf)
              .bounds_text("0", "track.length")};
}

Table continuous_zone() {
  Table t{"continuous_zone", "[[foundation.zones]] (continuous)",
          "a stretch of other stiffness and damping (a continuous foundation)", zone_extent()};
  t.keys.push_back(real("stiffness", "N/m^2", "foundation stiffness in the zone",
                        computed("the foundation's stiffness"), 0.0, inf));
  t.keys.push_back(real("damping", "N s/m^2", "foundation damping in the zone",
                        computed("the foundation's damping"), 0.0, inf));
  return t;
}

Table nodal_zone() {
  Table t{"nodal_zone", "[[foundation.zones]] (nodal)",
          "a stretch of another law or other parameters (a zone of the foundation's law inherits the "
          "parameters it does not give; a taper blends the parameters node by node)",
          zone_extent()};
  Key law = law_key();
  law.fallback = {};
  law.computed = "the foundation's law";
  t.keys.push_back(law);
  t.keys.push_back(parameters_key());
  t.keys.push_back(temperature::table_key());
  return t;
}

Table discrete_zone() {
  return {"discrete_zone",
          "[[foundation.zones]] (discrete)",
          "sleepers in [from, to] use the zone's values where given",
          {real("from", "m", "start of the zone", required, 0.0, inf).bounds_text("0", "track.length"),
           real("to", "m", "end of the zone", required, 0.0, inf).bounds_text("from", "track.length"),
           real("sleeper_mass", "kg", "sleeper mass in the zone", optional, 1e-3, 1e4),
           real("ballast_mass", "kg", "ballast block mass in the zone", optional, 1e-3, 1e5),
           table("pad", "pad law in the zone", "support_layer", optional),
           table("ballast", "ballast law in the zone", "support_layer", optional),
           table("subgrade", "subgrade law in the zone", "support_layer", optional)}};
}

Table support_layer() {
  return {"support_layer",
          "[foundation.pad], [foundation.ballast], [foundation.subgrade] (and in a zone)",
          "a layer of a discrete track: a law evaluated on `length` of its per-length parameters",
          {law_key(), parameters_key(), temperature::table_key(),
           flag("unilateral", "the elements carry no tension: they lift off", false),
           real("length", "m", "length the law is evaluated on (its per-length parameters x length)", 1.0,
                1e-6, 1e3),
           real("gap", "m", "free play before the element is compressed (a hanging sleeper; unilateral)", 0.0,
                0.0, 0.1)
               .only({"ballast"})}};
}

Table vehicle() {
  const vehicle::HalfCarParameters d;
  const auto half = [](Key k) { return std::move(k).only({"half_car"}); };
  return {
      "vehicle",
      "[vehicle]",
      "the moving vehicle on this rail (the keys of its type)",
      {word("type", "vehicle model", {"wheelset", "wheelsets", "half_car", "sprung_mass", "moving_force"},
            "wheelset"),
       real("mass", "kg", "wheelset mass carried by this rail", required, 1e-6, inf).only({"wheelset"}),
       real("static_load", "N", "constant vertical load on the wheel (downward)", required, 0.0, inf)
           .only({"wheelset"}),
       real("speed", "m/s", "constant speed along +x (0: standing)", required, 0.0, 300.0).only(wheeled),
       real("speed", "m/s", "constant speed of the forces along +x (0: standing)", required, 0.0, 300.0)
           .only({"moving_force"}),
       real("start_position", "m", "wheel position at t = 0", 0.0, -inf, inf).only({"wheelset"}),
       real("start_position", "m", "position of the forces' reference at t = 0 (each force offset behind it)",
            0.0, -inf, inf)
           .only({"moving_force"}),
       real("start_position", "m", "position of the leading wheel at t = 0", 0.0, -inf, inf)
           .only({"wheelsets", "half_car", "sprung_mass"}),
       real("ramp", "s", "every load rises smoothly from 0 over this time ((1 - cos(pi t / T)) / 2)",
            optional, 0.0, 1e6),
       tables("forces", "the moving forces (at least one), each with its time function", "vehicle.forces")
           .only({"moving_force"}),
       reals("spacings", "m", "distance of each further wheel behind the first (wheel 0)", 1e-6, inf)
           .only({"wheelsets"}),
       real("mass", "kg", "wheelset mass carried by this rail", required, 1e-6, inf).only({"wheelsets"}),
       reals("masses", "kg", "wheelset mass carried by this rail, one per wheel", 1e-6, inf)
           .only({"wheelsets"}),
       real("static_load", "N", "constant vertical load on the wheel (downward)",
            computed("required; 0 with gravity"), 0.0, inf)
           .only({"wheelsets"}),
       reals("static_loads", "N", "constant vertical load on the wheel (downward), one per wheel", 0.0, inf)
           .only({"wheelsets"}),
       flag("gravity", "loads from gravity: static load = m g + static_load", false).only({"wheelsets"}),
       half(real("body_mass", "kg", "car body mass carried by this rail (half the body)", d.body_mass, 1e-3,
                 inf)),
       half(real("body_pitch_inertia", "kg m^2", "car body pitch inertia (half)", d.body_pitch_inertia, 1e-3,
                 inf)),
       half(real("bogie_mass", "kg", "mass of each bogie (half)", d.bogie_mass, 1e-3, inf)),
       half(real("bogie_pitch_inertia", "kg m^2", "pitch inertia of each bogie (half)", d.bogie_pitch_inertia,
                 1e-3, inf)),
       half(real("wheelset_mass", "kg", "mass of each wheelset (half)", d.wheelset_mass, 1e-3, inf)),
       half(real("primary_stiffness", "N/m", "primary suspension stiffness per wheel", d.primary_stiffness,
                 1.0, inf)),
       half(real("primary_damping", "N s/m", "primary suspension damping per wheel", d.primary_damping, 0.0,
                 inf)),
       half(real("secondary_stiffness", "N/m", "secondary suspension stiffness per bogie",
                 d.secondary_stiffness, 1.0, inf)),
       half(real("secondary_damping", "N s/m", "secondary suspension damping per bogie", d.secondary_damping,
                 0.0, inf)),
       half(real("half_bogie_spacing", "m", "l_c: the bogie centres are 2 l_c apart", d.half_bogie_spacing,
                 1e-3, 1e3)),
       half(real("half_wheelbase", "m", "l_t: the wheels of a bogie are 2 l_t apart", d.half_wheelbase, 1e-3,
                 1e3)),
       half(real("body_cg_offset", "m", "car body centre of gravity ahead of the middle between the bogies",
                 d.body_cg_offset, -1e3, 1e3)),
       real("mass", "kg", "sprung mass carried by this rail", required, 1e-6, inf).only({"sprung_mass"}),
       real("stiffness", "N/m", "suspension stiffness", required, 1e-6, inf).only({"sprung_mass"}),
       real("damping", "N s/m", "suspension damping", 0.0, 0.0, inf).only({"sprung_mass"}),
       real("wheel_mass", "kg", "mass of the wheel under the spring (default: mass / 100)",
            computed("mass / 100"), 1e-6, inf)
           .only({"sprung_mass"})}};
}

Table forces() {
  const std::vector<std::string> given_magnitude{"constant", "step", "half_sine"};
  return {
      "vehicle.forces",
      "[[vehicle.forces]]",
      "a massless moving force (no contact; it acts while it is on the rail)",
      {real("offset", "m", "distance behind the vehicle's position (start_position at t = 0)", 0.0, -inf,
            inf),
       word("signal", "time function of the force", {"constant", "harmonic", "step", "half_sine", "file"},
            "constant"),
       real("magnitude", "N", "force P (downward)", required, -inf, inf).only(given_magnitude),
       real("magnitude", "N", "force P (downward)", 0.0, -inf, inf).only({"harmonic"}),
       real("amplitude", "N", "harmonic amplitude dP of P + dP sin(2 pi f t + phase)", required, -inf, inf)
           .only({"harmonic"}),
       real("frequency", "Hz", "frequency f of the harmonic part", required, 0.0, 1e6).only({"harmonic"}),
       real("phase", "rad", "phase of the harmonic part", 0.0, -inf, inf).only({"harmonic"}),
       real("start", "s", "time the force is applied (0 before)", 0.0, 0.0, inf).only({"step"}),
       real("start", "s", "time the blow begins", 0.0, 0.0, inf).only({"half_sine"}),
       real("duration", "s", "duration of the half sine", required, 1e-9, inf).only({"half_sine"}),
       text("file", "measured force signal CSV (time_s,force_N), relative to the scenario file", required)
           .only({"file"}),
       real("scale", "-", "factor on the measured force", 1.0, -inf, inf).only({"file"})}};
}

Table contact() {
  return {"contact",
          "[contact]",
          "wheel-rail contact law",
          {word("law", "contact law", {"linear", "hertz"}, "linear"),
           real("stiffness", "N/m", "contact spring stiffness", 1e9, 1.0, inf).only({"linear"}),
           real("coefficient", "N/m^1.5", "Hertz constant C in F = C delta^1.5", required, 1.0, inf)
               .only({"hertz"})}};
}

Table integrator() {
  return {
      "integrator",
      "[integrator]",
      "time integration and nonlinear solve (the scheme's own parameters)",
      {word("scheme", "time integrator", {"newmark", "hht", "generalized_alpha", "zhai"}, "newmark"),
       real("time_step", "s", "time step", 2e-5, 1e-9, 1.0),
       real("duration", "s",
            "simulated time (default: until the leading wheel or force reaches the rail end)",
            computed("until the leading wheel or force reaches the rail end; required when the loads do not "
                     "travel"),
            1e-9, 1e6),
       real("beta", "-", "Newmark beta", 0.25, 1e-6, 1.0).only({"newmark"}),
       real("gamma", "-", "Newmark gamma", 0.5, 0.0, 1.5).only({"newmark"}),
       real("alpha", "-", "HHT-alpha: Hilber's alpha (0: average acceleration)", -0.05, -1.0 / 3.0, 0.0)
           .only({"hht"}),
       real("rho_inf", "-", "generalised-alpha: spectral radius at infinite omega dt", 0.8, 0.0, 1.0)
           .only({"generalized_alpha"}),
       real("zhai_psi", "-", "Zhai's psi (displacement)", 0.5, 0.0, 1.0).only({"zhai"}),
       real("zhai_phi", "-", "Zhai's phi (velocity)", 0.5, 0.5, 1.0).only({"zhai"}),
       real("tolerance", "-", "relative tolerance of the nonlinear iteration on the displacement correction",
            1e-9, 1e-15, 1e-2),
       integer("max_iterations", "nonlinear iterations per step", 30, 1, 1000),
       word("newton", "modified (fixed matrix) or full (refactorise every iteration)", {"modified", "full"},
            "modified"),
       word("linear_solver", "banded LAPACK or general sparse CHOLMOD", {"banded", "sparse"}, "banded"),
       real("max_deflection", "m", "displacement beyond which the response counts as diverging", 1.0, 1e-9,
            inf)}};
}

Table output() {
  return {
      "output",
      "[output]",
      "recorders",
      {tables("probes", "points of the rail recorded in probe_<name>.csv", "output.probes"),
       integer("record_every", "write every n-th step", 1, 1, 1000000),
       flag("foundation_forces", "write foundation_forces.csv (all nodes)", false),
       integer("foundation_every", "steps between foundation_forces.csv rows", 100, 1, 1000000),
       word("format", "file format of the recorded tables (npy: NumPy 1.0 float64, a .npy.json sidecar)",
            {"csv", "npy"}, "csv"),
       real("sample_rate", "Hz", "rate of the recorded rows, anti-alias filtered (instead of record_every)",
            optional, 0.0, inf)
           .bounds_text("1/(1000 time_step)", "1/time_step"),
       table("summary", "the measurement windows of summary.json", "output.summary", optional)}};
}

Table probes() {
  return {"output.probes",
          "[[output.probes]]",
          "a point of the rail whose deflection, velocity and acceleration are recorded",
          {identifier("name", "probe name (file probe_<name>.csv)", required),
           real("position", "m", "position along the rail", required, -inf, inf)
               .bounds_text("0", "track.length")}};
}

Table summary() {
  const recorder::SummaryWindows d;
  return {
      "output.summary",
      "[output.summary]",
      "the measurement windows of summary.json (defaults: the seed study's)",
      {real("contact_window", "m", "mean rail deflection under wheel 0 while it is this close to mid-span",
            d.contact_half_width, 0.0, inf),
       real("passage_window", "m", "largest mid-span acceleration while wheel 0 is this close to mid-span",
            d.passage_half_width, 0.0, inf),
       real("entry_fraction", "-", "entry window [0, entry_fraction x duration]", d.entry_fraction, 1e-6,
            1.0),
       real("exit_fraction", "-", "exit window [exit_fraction x duration, duration]", d.exit_fraction, 0.0,
            1.0 - 1e-6)}};
}

Table irregularity() {
  return {
      "irregularity",
      "[irregularity]",
      "wheel and rail irregularities: a random profile from a spectrum or a measured file, plus defects "
      "(r > 0 opens the wheel-rail gap)",
      {word("spectrum", "one-sided vertical track-irregularity spectrum", irregularity::spectrum_names(),
            required)
           .only({"spectrum"}),
       integer("seed", "seed of the random phases (std::mt19937_64)", 1, 0, 4611686018427387904LL)
           .only({"spectrum"}),
       real("wavelength_min", "m", "shortest wavelength of the band (default: the spectrum's)",
            computed("the spectrum's"), 0.0, inf)
           .bounds_text("the spectrum's", "the spectrum's")
           .only({"spectrum"}),
       real("wavelength_max", "m", "longest wavelength of the band (default: the spectrum's)",
            computed("the spectrum's"), 0.0, inf)
           .bounds_text("the spectrum's", "the spectrum's")
           .only({"spectrum"}),
       integer("harmonics", "number of harmonics of the random profile", 2048, 1, 1000000).only({"spectrum"}),
       real("scale", "-", "factor on the profile (1: the spectrum as published)", 1.0, 0.0, 100.0)
           .only({"spectrum"}),
       text("file", "measured irregularity CSV (x_m,irregularity_m), relative to the scenario file", required)
           .only({"file"}),
       real("wavelength_min", "m", "band-pass: shortest wavelength kept (default: no filter)", 0.0, 0.0, 1e5)
           .only({"file"}),
       real("wavelength_max", "m", "band-pass: longest wavelength kept (default: no filter)", 1e5, 0.0, 1e5)
           .only({"file"}),
       real("taper_length", "m",
            "the profile fades in over this length from the wheel's start (raised cosine)", 5.0, 0.0, inf)
           .bounds_text("0", "track.length")
           .only({"spectrum", "file"}),
       tables("defects", "local defects of the rail or the wheel", "irregularity.defects")},
      true};
}

Table defects() {
  const std::vector<std::string> dips{"cosine_dip", "dipped_joint"};
  return {"irregularity.defects",
          "[[irregularity.defects]]",
          "a local defect: a cosine dip, a dipped joint or a wheel flat (repeated every 2 pi R of travel)",
          {word("type", "defect shape", {"cosine_dip", "dipped_joint", "wheel_flat"}, required),
           real("depth", "m", "depth of the dip (r > 0: the rail surface is lower)", required, 1e-7, 0.05)
               .only(dips),
           real("length", "m", "length of the cosine dip", required, 1e-3, 1000.0).only({"cosine_dip"}),
           real("half_length", "m", "length of the dip on each side of the joint", required, 1e-3, 100.0)
               .only({"dipped_joint"}),
           real("length", "m", "flat length (chord)", required, 1e-3, inf)
               .bounds_text("1e-3", "wheel_radius / 2")
               .only({"wheel_flat"}),
           real("wheel_radius", "m", "wheel rolling radius", 0.46, 0.1, 1.5).only({"wheel_flat"}),
           real("first_contact", "m",
                "distance the wheel has travelled when the flat's centre first meets the rail",
                computed("pi wheel_radius"), 0.0, inf)
               .only({"wheel_flat"}),
           integer("wheel", "contact index of the wheel carrying the flat", 0, 0, 0).only({"wheel_flat"}),
           real("position", "m", "centre of the dip (the joint) along the rail", required, -inf, inf)
               .bounds_text("0", "track.length")
               .only(dips)}};
}

Table initial() {
  return {
      "initial",
      "[initial]",
      "the state at t = 0: rest (undeformed), static (the static equilibrium under the loads at t = 0) or "
      "given rail fields (a sine shape or a file)",
      {word(
           "state",
           "rest (undeformed, loads applied at t = 0), static (the static equilibrium under the loads at t = "
           "0) or given (rail fields)",
           {"rest", "static", "given"},
           computed("\"rest\"; \"static\" for moving forces loaded at t = 0; \"given\" without a vehicle")),
       word("shape",
            "initial rail deflection w = amplitude sin(n pi x / L), velocity velocity_amplitude sin(n pi x / "
            "L)",
            {"sine"}, required)
           .only({"sine"}),
       real("amplitude", "m", "deflection amplitude of the sine shape", required, -1.0, 1.0).only({"sine"}),
       integer("half_waves", "number n of half waves over the rail", 1, 1, 100000).only({"sine"}),
       real("velocity_amplitude", "m/s", "velocity amplitude of the sine shape", 0.0, -1e3, 1e3)
           .only({"sine"}),
       text("file",
            "initial rail fields CSV x_m,deflection_m[,slope_rad][,velocity_m_per_s], relative to the "
            "scenario",
            required)
           .only({"file"})}};
}

Table sweep() {
  return {"sweep",
          "[sweep]",
          "a parameter study over the file's scenario (`trackdyn sweep FILE --out DIR`; `trackdyn run` "
          "refuses it)",
          {word("mode", "how axes combine", {"grid", "zip", "random"}, "grid"),
           integer("draws", "number of random cases", required, 1, static_cast<long long>(sweep_max_cases))
               .only({"random"}),
           integer("seed", "random generator seed", 1, 0, 2147483647).only({"random"}),
           tables("axes", "the keys varied, at least one", "sweep.axes"),
           value("history",
                 "\"FILE:COLUMN\" time histories overlaid in the figures (default "
                 "[\"wheelset_0.csv:contact_force_N\"])",
                 optional),
           value("history_cases", "1-based case numbers shown in the figures (default: up to 6 spread cases)",
                 optional)}};
}

Table axes() {
  return {"sweep.axes",
          "[[sweep.axes]]",
          "one key varied: listed values, a range (grid, zip) or random draws (random)",
          {identifier("key", "key path of the scenario value to vary, e.g. \"vehicle.speed\"", required),
           value("variants", "the [[variants]] the axis applies to (default all)", optional),
           value("values", "the values, any type", optional),
           real("from", "the key's SI unit", "first value of the range", required, -inf, inf).only({"grid"}),
           real("to", "the key's SI unit", "last value of the range", required, -inf, inf).only({"grid"}),
           integer("steps", "number of values from `from` to `to`, both included", required, 2, 100000)
               .only({"grid"}),
           real("lower", "the key's SI unit", "smallest value drawn", required, -inf, inf).only({"random"}),
           real("upper", "the key's SI unit", "largest value drawn", required, -inf, inf).only({"random"}),
           word("scale", "spacing of the values", {"linear", "log"}, "linear").only({"grid"}),
           word("scale", "distribution of the draws", {"linear", "log"}, "linear").only({"random"})}};
}

}  // namespace

const Key& law_key() {
  static const Key key = identifier("law", "foundation law plugin name (see `trackdyn plugins`)", required);
  return key;
}

const Key& parameters_key() {
  static const Key key = table("parameters", "the law's parameters", "", optional);
  return key;
}

const input::Schema& scenario_keys() {
  static const input::Schema schema(
      "scenario", "Scenario keys (`trackdyn run`, `trackdyn sweep`)",
      {root(),       track(),         absorbing(),     foundation(),        continuous_zone(),
       nodal_zone(), discrete_zone(), support_layer(), temperature::keys(), vehicle(),
       forces(),     contact(),       integrator(),    irregularity(),      defects(),
       initial(),    output(),        probes(),        summary(),           sweep(),
       axes()});
  return schema;
}

}  // namespace trackdyn::scenario
