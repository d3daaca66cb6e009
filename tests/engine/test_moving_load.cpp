// The engine against closed forms for moving loads on a beam on a Kelvin-Voigt foundation:
//   - a slowly moving wheel leaves the static (Hetényi) deflection line around it;
//   - at 200 km/h the deflection around the wheel is the steady-state solution of the infinite
//     beam (Frýba/Mathews), once the entry transient has decayed.
#include "support/closed_forms.hpp"
#include "support/setups.hpp"

#include <doctest/doctest.h>

#include <cmath>

using namespace trackdyn;
using namespace trackdyn::testing;

TEST_CASE("engine: a slowly moving load gives the static Hetényi shape") {
  // 1 m/s (v/v_cr ~ 1e-3). The wheel (1e4 kg) starts with no contact compression and bounces on
  // the track at ~17 Hz; c = 1e5 N s/m^2 damps that (damping ratio ~0.06) long before the wheel
  // nears the probe. Static load 55 kN.
  engine::SimulationSetup s;
  s.track.mesh = track::Mesh::uniform(40.0, 0.1);
  s.track.rail = {kEI, kRailMass};
  s.track.winkler_stiffness = 80e6;
  s.track.winkler_damping = 1e5;
  s.vehicle = std::make_shared<vehicle::Wheelset>(1e4, 55e3, 1.0, 4.0);
  s.contact = {contact::ContactKind::linear, 1e9};
  s.dt = 2.5e-4;
  s.steps = 80000;  // 20 s: the wheel runs from x = 4 m to 24 m
  const auto tr = run_trace(s, 20.0);
  const double wmax = reference::hetenyi_deflection(0.0, 55e3, kEI, 80e6);
  double worst = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < tr.t.size(); ++i) {
    const double d = 20.0 - tr.x_wheel[i];
    if (std::abs(d) > 4.0) continue;
    worst = std::max(worst, std::abs(tr.w_probe[i] - reference::hetenyi_deflection(d, 55e3, kEI, 80e6)));
    ++n;
  }
  REQUIRE(n > 1000);
  MESSAGE("slow load: max deviation from Hetényi " << worst / wmax * 100 << " % of w_max");
  CHECK(worst / wmax < 5e-3);
}

TEST_CASE("engine: steady moving load at 200 km/h matches the infinite-beam solution") {
  // Damping c = 1e5 N s/m^2 lets the entry transient die out before the wheel reaches the
  // probe; the closed form includes that damping (the maximum trails the load).
  engine::SimulationSetup s = seed_setup(100.0, 0.1, 5e-5, false);
  s.track.winkler_damping = 1e5;
  s.track.rayleigh_beta = 0.0;
  const auto tr = run_trace(s, 60.0);
  const reference::MovingLoadSteadyState exact(55e3, kEI, kRailMass, 80e6, 1e5, kSpeed);
  const double wmax = exact.deflection(0.0);
  double worst = 0.0;
  for (std::size_t i = 0; i < tr.t.size(); ++i) {
    const double d = 60.0 - tr.x_wheel[i];  // probe position relative to the wheel
    if (std::abs(d) > 5.0) continue;
    worst = std::max(worst, std::abs(tr.w_probe[i] - exact.deflection(d)));
  }
  MESSAGE("steady moving load: max deviation " << worst / wmax * 100 << " % of w(0) = " << wmax);
  CHECK(worst / wmax < 5e-3);
}
