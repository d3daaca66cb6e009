// Benchmarks on a beam on a Kelvin–Voigt (Winkler) foundation: the steady state of a moving force
// below and near the critical speed (undamped and damped), and standing step, hammer and harmonic
// loads. References: the closed-form steady state (tests/support/closed_forms.hpp) and the
// Fourier-integral transient of the infinite beam (tests/support/winkler_transient.hpp).
#include "benchmark.hpp"
#include "support/closed_forms.hpp"
#include "support/winkler_transient.hpp"

using namespace trackdyn;
using namespace trackdyn::benchmarks;

namespace {

constexpr double kEI = 6.4155e6;  // N m^2 (UIC60)

void steady_row(const std::string& variant, const std::string& title, double c, Mode mode) {
  // Expectation: after the 0.4 s load ramp the force rides on the closed-form steady state of
  // the infinite beam: as it passes the probe at 300 m (|x - 300| <= 20 m) the probe's deflection
  // matches the steady shape w(300 - x(t)) within 1 % (peak) and 2 % (NRMS).
  const std::string file = "scenarios/benchmarks/winkler_steady.toml";
  const Trace tr = run_scenario(file, variant);
  const double v = (tr.force_x[0].back() - tr.force_x[0].front()) / tr.t.back();
  const reference::MovingLoadSteadyState exact(100e3, kEI, 300.0, 10e6, c, v);
  auto compare = [&](const Trace& t) {
    Comparison cmp;
    for (std::size_t i = 0; i < t.t.size(); ++i) {
      const double s = 300.0 - t.force_x[0][i];
      if (std::abs(s) > 20.0) continue;
      cmp.x.push_back(t.probe[0][i]);
      cmp.ref.push_back(exact.deflection(s));
    }
    return cmp;
  };
  const Comparison cmp = compare(tr);
  const double vcr = reference::moving_load_critical_speed(kEI, 300.0, 10e6);
  Row row("winkler_" + variant, title, mode);
  row.set("group", "Moving force on a Winkler beam")
      .set("scenario", file)
      .set("variant", variant)
      .set("compared",
           "deflection at x = 300 m while the force passes within 20 m of it (after a 0.4 s load "
           "ramp, 20 m absorbing ends)")
      .set("reference", "closed-form steady state of the infinite beam on a Kelvin–Voigt foundation")
      .set("source",
           "J.T. Kenney, Steady-state vibrations of beam on elastic foundation for moving load, J. "
           "Appl. Mech. 21 (1954) 359-364; L. Frýba, Vibration of Solids and Structures under Moving "
           "Loads, 3rd ed. 1999")
      .set("speed_ratio", v / vcr)
      .set("deflection_under_load_reference_m", exact.deflection(0.0));
  // (the step is within 1.5 of the h/4 limit: the step study halves it)
  compare_and_converge(row, file, variant, tr, compare, 0.01, 0.02, "deflection at the probe", 0.5);
  std::vector<double> s, x, ref;
  for (std::size_t i = 0; i < tr.t.size(); ++i) {
    const double d = 300.0 - tr.force_x[0][i];
    if (std::abs(d) > 20.0) continue;
    s.push_back(-d);  // the probe's position relative to the force (behind it: < 0)
    x.push_back(tr.probe[0][i]);
    ref.push_back(exact.deflection(d));
  }
  row.figure("probe behind the force (m)", "deflection (m)",
             {{"s_m", s}, {"engine_m", x}, {"reference_m", ref}}, 2);
  row.write();
}

/// A standing force at x = 30 m: the reference at every `every` x 1e-5 s from the engine's own
/// force samples there.
void standing_row(const std::string& variant, const std::string& title, double c, std::size_t every,
                  Mode mode) {
  // Expectation: the rail (absorbing ends, 20 m from the load) responds at the load like the
  // infinite beam: the deflection under the force over 50 ms within 1 % (peak) and 2 % (NRMS) of
  // the Fourier-integral solution.
  const std::string file = "scenarios/benchmarks/standing.toml";
  const Trace tr = run_scenario(file, variant);
  const reference::WinklerBeam beam{kEI, 60.21, 80e6, c};
  const double dt_ref = static_cast<double>(every) * 1e-5;
  std::vector<double> t_ref;
  auto compare = [&](const Trace& t) {
    const auto stride = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(dt_ref / t.dt)));
    Comparison cmp;
    std::vector<double> force;
    t_ref.clear();
    for (std::size_t i = 0; i < t.t.size(); i += stride) {
      force.push_back(t.force_value[0][i]);
      cmp.x.push_back(t.probe[0][i]);
      t_ref.push_back(t.t[i]);
    }
    // (at the samples compared: every stride-th step of this run, which need not be dt_ref)
    cmp.ref =
        reference::winkler_standing_force(beam, 0.0, force, static_cast<double>(stride) * t.dt, 30.0, 60000);
    return cmp;
  };
  Row row("standing_" + variant, title, mode);
  row.set("group", "Standing and impulsive loads")
      .set("scenario", file)
      .set("variant", variant)
      .set("compared", "deflection under the force over 50 ms, from rest")
      .set("reference",
           "Fourier-integral solution of the infinite beam on a Kelvin–Voigt foundation, each "
           "wavenumber an exactly integrated oscillator (Simpson, 60 000 intervals to 30 1/m)")
      .set("source",
           "L. Frýba, Vibration of Solids and Structures under Moving Loads, 3rd ed. 1999 (infinite "
           "beam on an elastic foundation); M. Hetényi, Beams on Elastic Foundation, 1946")
      .set("static_deflection_m", reference::hetenyi_deflection(0.0, 50e3, kEI, 80e6));
  compare_and_converge(row, file, variant, tr, compare, 0.01, 0.02, "deflection under the force");
  const Comparison cmp = compare(tr);
  row.figure("time_s", "deflection under the force (m)",
             {{"time_s", t_ref}, {"engine_m", cmp.x}, {"reference_m", cmp.ref}});
  row.write();
}

}  // namespace

TEST_CASE("validation_ci: benchmark: Winkler steady state, sub-critical undamped") {
  steady_row("subcritical_undamped", "Moving force on a Winkler beam at 0.5 v_cr, undamped", 0.0,
             Mode::check);
}
TEST_CASE("validation_ci: benchmark: Winkler steady state, sub-critical damped") {
  steady_row("subcritical_damped", "Moving force on a Winkler beam at 0.5 v_cr, damped", 1.1e4, Mode::check);
}
TEST_CASE("validation_ci: benchmark: Winkler steady state, near-critical undamped") {
  steady_row("near_critical_undamped", "Moving force on a Winkler beam at 0.9 v_cr, undamped", 0.0,
             Mode::check);
}
TEST_CASE("validation_ci: benchmark: Winkler steady state, near-critical damped") {
  steady_row("near_critical_damped", "Moving force on a Winkler beam at 0.95 v_cr, damped", 1.1e4,
             Mode::check);
}
TEST_CASE("validation_ci: benchmark: standing step load, undamped") {
  standing_row("step_undamped", "Step load on a beam on a Winkler foundation, undamped", 0.0, 5, Mode::check);
}
TEST_CASE("validation_ci: benchmark: standing step load, damped") {
  standing_row("step_damped", "Step load on a beam on a Winkler foundation, damped", 2e4, 5, Mode::check);
}
TEST_CASE("validation_ci: benchmark: hammer blow") {
  standing_row("hammer", "A 1 ms hammer blow (half sine) on a beam on a Winkler foundation", 0.0, 2,
               Mode::check);
}
TEST_CASE("validation_ci: benchmark: standing harmonic force") {
  standing_row("harmonic", "A standing 150 Hz harmonic force on a beam on a Winkler foundation", 0.0, 5,
               Mode::check);
}

TEST_CASE("validation: benchmark: Winkler steady state, sub-critical undamped, convergence") {
  steady_row("subcritical_undamped", "Moving force on a Winkler beam at 0.5 v_cr, undamped", 0.0,
             Mode::convergence);
}
TEST_CASE("validation: benchmark: Winkler steady state, sub-critical damped, convergence") {
  steady_row("subcritical_damped", "Moving force on a Winkler beam at 0.5 v_cr, damped", 1.1e4,
             Mode::convergence);
}
TEST_CASE("validation: benchmark: Winkler steady state, near-critical undamped, convergence") {
  steady_row("near_critical_undamped", "Moving force on a Winkler beam at 0.9 v_cr, undamped", 0.0,
             Mode::convergence);
}
TEST_CASE("validation: benchmark: Winkler steady state, near-critical damped, convergence") {
  steady_row("near_critical_damped", "Moving force on a Winkler beam at 0.95 v_cr, damped", 1.1e4,
             Mode::convergence);
}
TEST_CASE("validation: benchmark: standing step load, undamped, convergence") {
  standing_row("step_undamped", "Step load on a beam on a Winkler foundation, undamped", 0.0, 5,
               Mode::convergence);
}
TEST_CASE("validation: benchmark: standing step load, damped, convergence") {
  standing_row("step_damped", "Step load on a beam on a Winkler foundation, damped", 2e4, 5,
               Mode::convergence);
}
TEST_CASE("validation: benchmark: hammer blow, convergence") {
  standing_row("hammer", "A 1 ms hammer blow (half sine) on a beam on a Winkler foundation", 0.0, 2,
               Mode::convergence);
}
TEST_CASE("validation: benchmark: standing harmonic force, convergence") {
  standing_row("harmonic", "A standing 150 Hz harmonic force on a beam on a Winkler foundation", 0.0, 5,
               Mode::convergence);
}
