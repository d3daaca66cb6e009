// Benchmarks: vehicles and tracks that start in their static equilibrium — Biggs' sprung mass on
// Yang & Yau's bridge, the seed wheelset on a Winkler track, and the static deflection of Zhai's
// three-layer track. References: modal RK4 (tests/support/modal_beam.hpp), the closed-form moving
// load steady state (tests/support/closed_forms.hpp), the flexibility solution of the discretely
// supported rail (tests/support/discrete_track_static.hpp).
#include "benchmark.hpp"
#include "support/closed_forms.hpp"
#include "support/discrete_track_static.hpp"
#include "support/modal_beam.hpp"

using namespace trackdyn;
using namespace trackdyn::benchmarks;

namespace {

void biggs_row(Mode mode) {
  // Expectation: Biggs' sprung mass (Yang & Yau's parameters: M = 5750 kg on 1595 kN/m, 100 km/h,
  // a 57.5 kg wheel on a 1e9 N/m contact) starting in its static equilibrium at the left support
  // follows the 30-mode RK4 solution of the same system: mid-span deflection and the body's
  // dynamic displacement within 1 % (peak) and 2 % (NRMS).
  const std::string file = "scenarios/vehicles/biggs.toml";
  const Trace tr = run_scenario(file, "");
  reference::SprungMassCase p;
  p.beam = {25.0, 8.323e9, 2303.0};
  p.M = 5750.0;
  p.k = 1595e3;
  p.wheel_mass = 57.5;
  p.contact = 1e9;
  p.v = 100.0 / 3.6;
  auto reference_of = [&](const Trace& t) {
    return reference::sprung_mass_modal(p, 30, t.dt, 4, t.t.size() - 1);
  };
  auto compare_beam = [&](const Trace& t) {
    const auto ref = reference_of(t);
    return Comparison{t.probe[0], ref.w_mid};
  };
  const auto ref = reference_of(tr);
  std::vector<double> body, body_ref;
  for (std::size_t i = 0; i < tr.t.size(); ++i) {
    body.push_back(tr.z[1][i] - tr.z[1][0]);
    body_ref.push_back(ref.z_body[i] - ref.z_body[0]);
  }
  const auto one_mode = reference::sprung_mass_modal(p, 1, tr.dt, 4, tr.t.size() - 1);
  Row row("biggs_sprung_mass", "Biggs' sprung mass crossing a simply supported beam (Yang & Yau)", mode);
  row.set("group", "Vehicles starting in equilibrium")
      .set("scenario", file)
      .set("variant", "")
      .set("compared", "mid-span deflection and the sprung mass's dynamic displacement over the crossing")
      .set("reference",
           "the same beam in 30 sine modes with the same wheel, contact and sprung mass, RK4 at a "
           "quarter of the engine's step")
      .set("source",
           "J.M. Biggs, Introduction to Structural Dynamics, McGraw-Hill 1964, §8.5; Y.B. Yang, "
           "J.D. Yau, Vehicle-bridge interaction element for dynamic analysis, J. Struct. Eng. 123 "
           "(1997) 1512-1518")
      .set("peak_midspan_m", max_abs(tr.probe[0]))
      .set("one_mode_peak_m", max_abs(one_mode.w_mid))
      .set("initial_wheel_acceleration_m_per_s2", std::abs(tr.zdd[0][0]))
      .set("initial_body_acceleration_m_per_s2", std::abs(tr.zdd[1][0]));
  row.metric("peak of the body's dynamic displacement", peak_error(body, body_ref), 0.01, "peak error",
             max_abs(body), max_abs(body_ref))
      .metric("body's dynamic displacement", nrms(body, body_ref), 0.02, "NRMS");
  compare_and_converge(row, file, "", tr, compare_beam, 0.01, 0.02, "mid-span deflection");
  row.figure("time_s", "displacement (m)",
             {{"time_s", tr.t},
              {"midspan_engine_m", tr.probe[0]},
              {"midspan_reference_m", ref.w_mid},
              {"body_engine_m", body},
              {"body_reference_m", body_ref}},
             40);
  row.write();
}

void wheelset_row(Mode mode) {
  // Expectation: started in its static equilibrium, the seed wheelset at 200 km/h on an 80 MN/m^2
  // damped Winkler track carries its 55 kN and rides on the closed-form steady-state deflection
  // from the first step: rail deflection under the wheel within 1 % (peak) and 2 % (NRMS) of the
  // closed form, contact force within 1 % of 55 kN; zero acceleration at t = 0. The old start
  // (variant rest) is measured for comparison only.
  const std::string file = "scenarios/benchmarks/wheelset_start.toml";
  const Trace tr = run_scenario(file, "static");
  auto compare = [](const Trace& t) {
    const reference::MovingLoadSteadyState exact(55e3, 6.4155e6, 60.21, 80e6, 1e5, 55.55555555555556);
    Comparison c;
    c.x = t.contact_w[0];
    c.ref.assign(t.t.size(), exact.deflection(0.0));
    return c;
  };
  const Trace rest = run_scenario(file, "rest");
  std::vector<double> load(tr.t.size(), 55e3);
  double rest_peak = 0.0;
  for (double f : rest.contact_force[0]) rest_peak = std::max(rest_peak, f);
  Row row("wheelset_static_start", "The seed wheelset starting in equilibrium on a Winkler track", mode);
  row.set("group", "Vehicles starting in equilibrium")
      .set("scenario", file)
      .set("variant", "static")
      .set("compared", "rail deflection under the wheel and the contact force over 0.5 s from t = 0")
      .set("reference", "the closed-form steady state of the moving load (damped infinite beam)")
      .set("source",
           "J.T. Kenney, Steady-state vibrations of beam on elastic foundation for moving load, J. "
           "Appl. Mech. 21 (1954) 359-364; L. Frýba (1999)")
      .set("initial_contact_force_N", tr.contact_force[0][0])
      .set("initial_wheel_acceleration_m_per_s2", std::abs(tr.zdd[0][0]))
      .set("initial_rail_acceleration_m_per_s2", tr.rail_a0[0])
      .set("rest_start_peak_contact_force_N", rest_peak);
  row.metric("peak contact force", peak_error(tr.contact_force[0], load), 0.01, "peak error",
             max_abs(tr.contact_force[0]), 55e3, "N")
      .metric("contact force", nrms(tr.contact_force[0], load), 0.02, "NRMS");
  compare_and_converge(row, file, "static", tr, compare, 0.01, 0.02, "rail deflection under the wheel");
  row.figure(
      "time_s", "contact force (N)",
      {{"time_s", tr.t}, {"static_start_N", tr.contact_force[0]}, {"rest_start_N", rest.contact_force[0]}},
      50);
  row.write();
}

void zhai_row(const std::string& variant, double at, double k_ballast, double k_subgrade) {
  // Expectation: the static start of the three-layer track equals the flexibility solution of
  // the same rail on the same support chains (no finite elements: closed-form influence lines),
  // under the wheel and at every pad, to 1e-6 (the Hermite element is exact for a static beam
  // loaded at its nodes), and the track stays there (a static start does not move).
  const std::string file = "scenarios/benchmarks/zhai_static.toml";
  const Trace tr = run_scenario(file, variant);
  reference::DiscreteTrackStatic p;
  p.L = 30.0;
  p.EI = 6.41550e6;
  for (int k = 0; k < 50; ++k) p.sleeper_x.push_back(0.3 + 0.6 * k);
  p.k_pad = 6.5e7;
  p.k_ballast = k_ballast;
  p.k_subgrade = k_subgrade;
  p.k_shear = 7.84e7;
  p.P = 55e3;
  p.a = at;
  const auto ref = reference::discrete_track_static(p);
  double drift = 0.0;
  for (double w : tr.contact_w[0]) drift = std::max(drift, std::abs(w - tr.contact_w[0][0]));
  const std::string where = variant == "mid_bay" ? "mid-bay" : "over a sleeper";
  Row row("zhai_static_" + variant,
          "Static deflection of Zhai's three-layer track, wheel " + where +
              (variant == "other_values" ? ", the other ballast and subgrade values" : ""),
          Mode::check);
  row.set("group", "Vehicles starting in equilibrium")
      .set("scenario", file)
      .set("variant", variant)
      .set("compared",
           "rail deflection under the wheel, pad forces of all 50 sleepers, at t = 0 and after "
           "200 steps")
      .set("reference",
           "flexibility method: simply supported rail (closed-form influence lines) on the pad, "
           "ballast, subgrade and shear springs")
      .set("source",
           "M. Hetényi, Beams on Elastic Foundation (1946), beams on discrete elastic supports; track "
           "model after W. Zhai, K. Wang, J. Lin, Modelling and experiment of railway ballast "
           "vibrations, J. Sound Vib. 270 (2004) 673-683")
      .set("convergence_note",
           "no mesh or step dependence to study: the Hermite element is exact for a "
           "static Euler–Bernoulli beam under loads and supports at its nodes, and a static "
           "start has no time step error (the drift row shows it stays put)")
      .set("ballast_stiffness_N_per_m", k_ballast)
      .set("subgrade_stiffness_N_per_m", k_subgrade)
      .set("rail_deflection_m", tr.contact_w[0][0])
      .set("rail_deflection_reference_m", ref.w_load)
      .set("largest_pad_force_N", max_abs(tr.pad_force_first))
      .set("drift_m", drift);
  // (1e-6, not the 1 % and 2 % of the dynamic rows: both solutions are exact for this static beam)
  row.metric("rail deflection under the wheel", std::abs(tr.contact_w[0][0] - ref.w_load) / ref.w_load, 1e-6,
             "relative error", tr.contact_w[0][0], ref.w_load, "m")
      .metric("pad forces", nrms(tr.pad_force_first, ref.pad_force), 1e-6, "NRMS")
      .metric("pad forces after 200 steps", nrms(tr.pad_force_last, ref.pad_force), 1e-6, "NRMS")
      .metric("drift of the deflection under the wheel", drift / ref.w_load, 1e-6,
              "max |w(t) - w(0)| / w(0)");
  std::vector<double> x(p.sleeper_x.begin(), p.sleeper_x.end());
  row.figure("sleeper position (m)", "pad force (N)",
             {{"x_m", x}, {"engine_N", tr.pad_force_first}, {"reference_N", ref.pad_force}});
  row.write();
}
}  // namespace

TEST_CASE("validation_ci: benchmark: Biggs' sprung mass on a simply supported beam") {
  biggs_row(Mode::check);
}
TEST_CASE("validation_ci: benchmark: a wheelset starting in equilibrium rides at the steady state") {
  wheelset_row(Mode::check);
}
// (1.8e8 / 6.5e7 N/m: the ballast and subgrade of scenarios/discrete_track/zhai_track.toml;
// 1.3775e8 / 7.75e7 N/m: the values another open code quotes from the same paper)
TEST_CASE("validation_ci: benchmark: Zhai track static deflection over a sleeper") {
  zhai_row("over_sleeper", 15.3, 1.8e8, 6.5e7);
}
TEST_CASE("validation_ci: benchmark: Zhai track static deflection mid-bay") {
  zhai_row("mid_bay", 15.0, 1.8e8, 6.5e7);
}
TEST_CASE(
    "validation_ci: benchmark: Zhai track static deflection with the other ballast and subgrade values") {
  zhai_row("other_values", 15.3, 1.3775e8, 7.75e7);
}

TEST_CASE("validation: benchmark: Biggs' sprung mass on a simply supported beam, convergence") {
  biggs_row(Mode::convergence);
}
TEST_CASE(
    "validation: benchmark: a wheelset starting in equilibrium rides at the steady state, convergence") {
  wheelset_row(Mode::convergence);
}
