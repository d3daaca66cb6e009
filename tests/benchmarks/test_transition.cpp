// Benchmarks: a stiffness transition on a continuous foundation ([[foundation.zones]]), sharp and
// tapered, crossed by a moving force. Reference: the Rayleigh–Ritz solution of the same beam in
// 240 sine modes (tests/support/galerkin_beam.hpp), independent of the finite elements.
#include "benchmark.hpp"
#include "support/galerkin_beam.hpp"
#include "track/beam.hpp"

using namespace trackdyn;
using namespace trackdyn::benchmarks;

namespace {

void transition_row(const std::string& variant, double taper, Mode mode) {
  // Expectation: the deflection under the force and at the jump (x = 30 m) while the force runs
  // from 5 to 55 m follow the modal solution within 1 % (peak) and 2 % (NRMS); the zone costs the
  // time loop nothing (in the convergence mode, measured against the uniform track and reported,
  // not a pass criterion: the machine is shared).
  const std::string file = "scenarios/benchmarks/transition.toml";
  const Trace tr = run_scenario(file, variant);
  reference::VaryingFoundationCase p;
  p.L = 60.0;
  p.EI = 6.4155e6;
  p.m = 60.21;
  p.c = 1e4;
  p.P = 100e3;
  p.x0 = 0.0;
  p.v = 50.0;
  p.k = [taper](double x) { return 40e6 + (160e6 - 40e6) * track::zone_weight(30.0, 60.0, taper, 60.0, x); };
  p.breakpoints = {30.0, 30.0 + taper};
  const double dt_ref = 1e-4;
  const std::size_t steps = static_cast<std::size_t>(std::llround(60.0 / 50.0 / dt_ref));
  const auto ref = reference::varying_foundation_moving_force(p, 240, 30.0, dt_ref, steps);
  auto window = [&](const Trace& t, bool under) {
    Comparison c;
    const auto stride = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(dt_ref / t.dt)));
    for (std::size_t i = 0, r = 0; i < t.t.size() && r < ref.t.size(); i += stride, ++r) {
      const double x = t.force_x[0][i];
      if (x < 5.0 || x > 55.0) continue;
      c.x.push_back(under ? t.force_w[0][i] : t.probe[0][i]);
      c.ref.push_back(under ? ref.w_load[r] : ref.w_probe[r]);
    }
    return c;
  };
  Row row("transition_" + variant,
          std::string("A stiffness jump (40 to 160 MN/m²) on a continuous foundation, ") +
              (taper > 0.0 ? "tapered over 3 m" : "sharp"),
          mode);
  row.set("group", "Foundations that vary along the track")
      .set("scenario", file)
      .set("variant", variant)
      .set("compared",
           "deflection under the force and at the jump (x = 30 m) while the force runs from 5 to 55 m")
      .set("reference",
           "Rayleigh–Ritz (Galerkin) solution in 240 sine modes of the same beam and foundation, "
           "modes integrated exactly")
      .set("source",
           "S.P. Timoshenko, D.H. Young, Vibration Problems in Engineering (Rayleigh–Ritz method); "
           "L. Frýba (1999), ch. 1 (moving-force projection)")
      .set("time_loop_s", tr.seconds);
  if (mode == Mode::convergence) {
    const Trace uniform = run_scenario(file, "uniform");
    MESSAGE("transition " << variant << ": time loop " << tr.seconds << " s, uniform foundation "
                          << uniform.seconds << " s");
  }
  const Comparison at_jump = window(tr, false);
  row.metric("peak deflection at the jump", peak_error(at_jump.x, at_jump.ref), 0.01, "peak error",
             max_abs(at_jump.x), max_abs(at_jump.ref))
      .metric("deflection at the jump", nrms(at_jump.x, at_jump.ref), 0.02, "NRMS");
  compare_and_converge(
      row, file, variant, tr, [&](const Trace& t) { return window(t, true); }, 0.01, 0.02,
      "deflection under the force");
  const Comparison under = window(tr, true);
  std::vector<double> x;  // the force's positions of the compared samples
  const auto stride = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(dt_ref / tr.dt)));
  for (std::size_t i = 0, r = 0; i < tr.t.size() && r < ref.t.size(); i += stride, ++r)
    if (tr.force_x[0][i] >= 5.0 && tr.force_x[0][i] <= 55.0) x.push_back(tr.force_x[0][i]);
  row.figure("force position (m)", "deflection (m)",
             {{"x_m", x},
              {"under_engine_m", under.x},
              {"under_reference_m", under.ref},
              {"jump_engine_m", at_jump.x},
              {"jump_reference_m", at_jump.ref}},
             2);
  row.write();
}

}  // namespace

TEST_CASE("validation_ci: benchmark: stiffness jump on a continuous foundation") {
  transition_row("jump", 0.0, Mode::check);
}
TEST_CASE("validation_ci: benchmark: tapered stiffness transition on a continuous foundation") {
  transition_row("taper", 3.0, Mode::check);
}
TEST_CASE("validation: benchmark: stiffness jump on a continuous foundation, convergence") {
  transition_row("jump", 0.0, Mode::convergence);
}
TEST_CASE("validation: benchmark: tapered stiffness transition on a continuous foundation, convergence") {
  transition_row("taper", 3.0, Mode::convergence);
}
