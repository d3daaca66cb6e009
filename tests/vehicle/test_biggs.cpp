// Biggs' moving sprung mass on a simply supported beam (no foundation, pinned ends), the classic
// vehicle-bridge example (Biggs 1964; parameters of Yang & Yau 1997): L = 25 m, E = 2.87 GPa and
// I = 2.9 m^4 (EI = 8.323e9 N m^2), m = 2303 kg/m, sprung mass M = 5750 kg on k = 1595 kN/m,
// 100 km/h. The engine's model (Hermite FE beam, Newmark) is checked against an independent
// reference: the beam in its sine modes coupled to the same light wheel (m_w = M/100), contact
// spring and sprung mass, integrated with classical RK4 at a quarter of the engine's time step
// (tests/support/modal_beam.hpp). Both start from rest (the spring in equilibrium, the contact
// uncompressed) and from the static equilibrium.
#include "support/modal_beam.hpp"
#include "support/setups.hpp"
#include "vehicle/sprung_mass.hpp"
#include "vehicle/static_state.hpp"
#include "vehicle_runs.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

using namespace trackdyn;
using namespace trackdyn::testing;

namespace {

constexpr double kL = 25.0, kBeamEI = 8.323e9, kBeamMass = 2303.0;
constexpr double kM = 5750.0, kK = 1595e3, kWheel = kM / 100.0, kContact = 1e9;
constexpr double kV = 100.0 / 3.6;
constexpr double kDt = 1e-5;
const double kDuration = kL / kV;  // until the wheel reaches the far support

reference::SprungMassCase biggs_case(bool static_start) {
  reference::SprungMassCase p;
  p.beam = {kL, kBeamEI, kBeamMass};
  p.M = kM;
  p.k = kK;
  p.wheel_mass = kWheel;
  p.contact = kContact;
  p.v = kV;
  p.g = vehicle::gravity;
  p.static_start = static_start;
  return p;
}

engine::SimulationSetup biggs_setup(double h, bool static_start) {
  engine::SimulationSetup s;
  s.track.mesh = track::Mesh::uniform(kL, h);
  s.track.rail = {kBeamEI, kBeamMass};  // no foundation, no damping, pinned ends
  vehicle::SprungMassParameters p;
  p.mass = kM;
  p.stiffness = kK;
  p.wheel_mass = kWheel;
  s.vehicle = std::make_shared<vehicle::SprungMass>(p, kV, 0.0);
  s.contact = {contact::ContactKind::linear, kContact};
  s.dt = kDt;
  s.steps = static_cast<std::size_t>(std::floor(kDuration / kDt));
  if (static_start) s.initial.kind = engine::InitialKind::static_equilibrium;
  return s;
}

}  // namespace

TEST_CASE("vehicle: Biggs' sprung mass on a simply supported beam matches the modal reference") {
  // Expectation: the FE beam (h = 0.1 m) with Newmark (dt = 1e-5 s) and the 30-mode RK4 solution
  // of the same system give the same mid-span deflection and sprung-mass displacement, from rest
  // and from the static equilibrium: their largest difference over the passage is below 0.1 % of
  // the peak mid-span deflection (about 2.4 mm) and of the peak dynamic body displacement. The
  // 30-mode reference is converged: it differs from the 15-mode one by less than 0.1 % of the peak.
  for (bool static_start : {false, true}) {
    CAPTURE(static_start);
    const auto setup = biggs_setup(0.1, static_start);
    const auto tr = run_vehicle(setup, 0.5 * kL);
    const auto ref = reference::sprung_mass_modal(biggs_case(static_start), 30, kDt, 4, setup.steps);
    const auto ref15 = reference::sprung_mass_modal(biggs_case(static_start), 15, kDt, 4, setup.steps);
    REQUIRE(ref.w_mid.size() == tr.t.size());
    std::vector<double> body_dyn;
    double dw = 0.0, dz = 0.0, dconv = 0.0;
    for (std::size_t i = 0; i < tr.t.size(); ++i) {
      dw = std::max(dw, std::abs(tr.w_probe[i] - ref.w_mid[i]));
      dz = std::max(dz, std::abs(tr.z[i][1] - ref.z_body[i]));
      dconv = std::max(dconv, std::abs(ref.w_mid[i] - ref15.w_mid[i]));
      body_dyn.push_back(ref.z_body[i] - ref.z_body[0]);
    }
    const double wpeak = max_abs(ref.w_mid), zpeak = max_abs(body_dyn);
    MESSAGE("Biggs (static start " << static_start << "): peak mid-span deflection " << wpeak * 1e3
                                   << " mm (engine " << max_abs(tr.w_probe) * 1e3
                                   << " mm), peak dynamic body displacement " << zpeak * 1e3
                                   << " mm; engine - reference: " << dw / wpeak * 100 << " % and "
                                   << dz / zpeak * 100 << " %; 15 vs 30 modes " << dconv / wpeak * 100
                                   << " %");
    CHECK(dw / wpeak < 1e-3);
    CHECK(dz / zpeak < 1e-3);
    CHECK(dconv / wpeak < 1e-3);
  }
}

TEST_CASE("vehicle: Biggs' single-mode approximation gives the sprung mass's dynamic amplification") {
  // Biggs treats the beam in its first mode only. The higher modes carry about 1.5 % of the
  // mid-span deflection (for a static point load at mid-span, sum over odd k of 1/k^4 = 1.0147),
  // so the engine's peak mid-span deflection (static start) must be within 2 % of the one-mode
  // solution's. The dynamic amplification (peak over the static mid-span deflection
  // (M + m_w) g L^3 / (48 EI) of the whole weight) is reported.
  const auto setup = biggs_setup(0.1, true);
  const auto tr = run_vehicle(setup, 0.5 * kL);
  const auto one = reference::sprung_mass_modal(biggs_case(true), 1, kDt, 4, setup.steps);
  const double engine_peak = max_abs(tr.w_probe), one_mode = max_abs(one.w_mid);
  const double w_static = (kM + kWheel) * vehicle::gravity * kL * kL * kL / (48.0 * kBeamEI);
  MESSAGE("Biggs single mode: peak " << one_mode * 1e3 << " mm, engine " << engine_peak * 1e3
                                     << " mm; dynamic amplification " << engine_peak / w_static
                                     << " (one mode " << one_mode / w_static << ")");
  CHECK(std::abs(engine_peak - one_mode) <= 0.02 * one_mode);
}
