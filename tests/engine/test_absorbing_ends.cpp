// Non-reflecting ends (track::add_absorbing_layers, called by the engine): a wheel set down at
// mid-span of a short pinned-end seed track sends flexural waves to both ends; what comes back to
// mid-span is the difference between the short track's response and that of a track five times
// longer (same wheel, same mid-span), from which nothing returns within the window. The absorbing
// layers must cut that reflected wave by a stated factor.
#include "support/compare.hpp"
#include "support/setups.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

using namespace trackdyn;
using namespace trackdyn::testing;

namespace {

constexpr double kStepDt = 2e-5, kWindow = 0.04;  // s: 2000 steps

struct Midspan final : recorder::Recorder {
  double x;
  std::vector<double> w, a;  // m, m/s^2
  explicit Midspan(double x_) : x(x_) {}
  void record(const recorder::StepView& v) override {
    w.push_back(v.rail_field(v.u, x));
    a.push_back(v.rail_field(v.a, x));
  }
};

// Mid-span deflection and acceleration of a seed-like linear track (80 MN/m^2, 1 kN s/m^2,
// beta 2e-5, h = 0.1 m) of length L under the half wheelset (750 kg, 55 kN, contact 1e9 N/m)
// standing at mid-span, loaded from t = 0 (a step load).
Midspan midspan_response(double L, const track::AbsorbingLayer& layer) {
  auto s = seed_setup(L, 0.1, kStepDt, false, kWindow);
  s.vehicle = std::make_shared<vehicle::Wheelset>(750.0, 55e3, 0.0, 0.5 * L);
  s.track.left_absorber = layer;
  s.track.right_absorber = layer;
  engine::Simulation sim(s);
  Midspan rec(0.5 * L);
  recorder::Recorder* recs[] = {&rec};
  sim.run(recs);
  return rec;
}

}  // namespace

TEST_CASE(
    "absorbing ends: the wave reflected to mid-span is cut by more than 100x (deflection and acceleration)") {
  // 30 m track (ends 15 m from the wheel) vs a 150 m reference: flexural waves of the step load
  // travel 30 m to the ends and back and reach mid-span from ~9 ms on (first arrivals ~3 km/s,
  // 400-700 Hz) within the 40 ms window; from the reference's ends (150 m round trip) nothing
  // arrives (the 300 m check below: 2e-15 m). Layers: 10 m, c_max = 5e5 N s/m^2, p = 2 (the scenario
  // defaults). The reference's own reflection-free error is bounded by comparing it with 300 m.
  const track::AbsorbingLayer none{}, layer{10.0, 5e5, 2.0};
  const auto ref = midspan_response(150.0, none), longer = midspan_response(300.0, none);
  const auto pinned = midspan_response(30.0, none);
  const auto absorbed = midspan_response(30.0, layer);
  const double peak_a =
      std::max(*std::max_element(ref.a.begin(), ref.a.end()), -*std::min_element(ref.a.begin(), ref.a.end()));
  const double rw_pinned = testing::max_abs_diff(pinned.w, ref.w),
               rw_absorbed = testing::max_abs_diff(absorbed.w, ref.w);
  const double ra_pinned = testing::max_abs_diff(pinned.a, ref.a),
               ra_absorbed = testing::max_abs_diff(absorbed.a, ref.a);
  const double ref_error_w = testing::max_abs_diff(ref.w, longer.w),
               ref_error_a = testing::max_abs_diff(ref.a, longer.a);
  MESSAGE("reflected deflection at mid-span: pinned " << rw_pinned << " m, absorbing " << rw_absorbed
                                                      << " m, factor " << rw_pinned / rw_absorbed);
  MESSAGE("reflected acceleration: pinned " << ra_pinned << " m/s^2, absorbing " << ra_absorbed
                                            << " m/s^2 (peak " << peak_a << "), factor "
                                            << ra_pinned / ra_absorbed);
  MESSAGE("150 m reference vs 300 m: " << ref_error_w << " m, " << ref_error_a << " m/s^2");
  CHECK(ra_pinned > 0.01 * peak_a);         // the pinned ends really reflect
  CHECK(ref_error_w < 1e-3 * rw_absorbed);  // the reference is reflection-free far below what is measured
  CHECK(ref_error_a < 1e-3 * ra_absorbed);
  CHECK(rw_pinned / rw_absorbed > 100.0);  // measured 264
  CHECK(ra_pinned / ra_absorbed > 100.0);  // measured 978
}

TEST_CASE("absorbing ends: the layer's damping profile and matrix") {
  // c(s) = c_max (s/L_a)^p, s measured from the layer's inner edge; the consistent damping
  // matrix's total sum_ij C_ij over w DOFs equals int c dx = c_max L_a / (p + 1) (the w
  // interpolation sums to 1), for Euler-Bernoulli and Timoshenko alike.
  const track::AbsorbingLayer layer{4.0, 3e5, 2.0};
  CHECK(track::absorbing_damping(layer, 0.0) == doctest::Approx(3e5));
  CHECK(track::absorbing_damping(layer, 2.0) == doctest::Approx(3e5 * 0.25));
  CHECK(track::absorbing_damping(layer, 4.0) == 0.0);
  CHECK(track::absorbing_damping(layer, 5.0) == 0.0);
  const auto mesh = track::Mesh::uniform(20.0, 0.3);  // the layer edge falls inside an element
  for (const track::RailProperties& rail :
       {track::RailProperties{kEI, kRailMass},
        track::RailProperties{kEI, kRailMass, track::BeamTheory::timoshenko, 2.485e8, 0.24}}) {
    solver::SymmetricBandMatrix C(mesh.dofs(), 3);
    track::add_absorbing_layers(mesh, rail, layer, {}, C);
    double total = 0.0, right_part = 0.0;
    for (std::size_t i = 0; i < mesh.nodes(); ++i)
      for (std::size_t j = 0; j < mesh.nodes(); ++j) {
        if ((i > j ? i - j : j - i) > 1) continue;
        total += C(2 * i, 2 * j);
        if (mesh.node_position(i) > 5.0) right_part += std::abs(C(2 * i, 2 * j));
      }
    CHECK(total == doctest::Approx(3e5 * 4.0 / 3.0).epsilon(1e-6));
    CHECK(right_part == 0.0);  // nothing beyond the layer
  }
}
