// [track] beam / shear_stiffness / rotary_inertia and [track.absorbing]: defaults (UIC60 values,
// the measured absorbing-layer defaults), what the model builder hands the engine, and that a
// scenario without them resolves to the Euler-Bernoulli rail with no layer.
#include <doctest/doctest.h>

#include "support/setups.hpp"
#include "support/temp_dir.hpp"

#include "model/build.hpp"
#include "plugin/registry.hpp"
#include "scenario/scenario.hpp"

#include <filesystem>
#include <string>

using namespace trackdyn;

namespace {

scenario::Scenario load(const std::string& track_extra) {
  testing::TempDir dir("trackdyn_rail_keys");
  const auto file = dir.write("s.toml", "[track]\nlength = 40.0\n" + track_extra +
                                            "\n[foundation]\ntype = \"continuous\"\nstiffness = 80e6\n"
                                            "[vehicle]\nmass = 750.0\nstatic_load = 55e3\nspeed = 50.0\n"
                                            "[integrator]\nduration = 0.01\n");
  return scenario::load_study(file, testing::builtin_registry()).runs.at(0);
}

}  // namespace

TEST_CASE("scenario: no beam key is the Euler-Bernoulli rail without absorbing layers") {
  // The default behaviour is unchanged: EB, no layer; `beam` is resolved with its default.
  const auto s = load("");
  CHECK(s.beam == track::BeamTheory::euler_bernoulli);
  CHECK(s.absorb_left.length == 0.0);
  CHECK(s.absorb_right.length == 0.0);
  CHECK(s.resolved["track"]["beam"] == "euler_bernoulli");
  CHECK_FALSE(s.resolved["track"].contains("absorbing"));
  const auto setup = model::build_setup(s);
  CHECK(setup.track.rail.theory == track::BeamTheory::euler_bernoulli);
}

TEST_CASE("scenario: a Timoshenko rail takes the UIC60 shear stiffness and rotary inertia by default") {
  // kappa G A = 0.4 x 81e9 Pa x 76.70e-4 m^2 = 2.48508e8 N; rho I = 60.21 kg/m x 3055e-8 m^4 / 76.70e-4 m^2.
  const auto s = load("beam = \"timoshenko\"");
  const auto rail = model::build_setup(s).track.rail;
  CHECK(rail.theory == track::BeamTheory::timoshenko);
  CHECK(rail.shear_stiffness == doctest::Approx(2.48508e8).epsilon(1e-12));
  CHECK(rail.rotary_inertia == doctest::Approx(0.239822).epsilon(1e-5));
  const auto t =
      model::build_setup(load("beam = \"timoshenko\"\nshear_stiffness = 3e8\nrotary_inertia = 0.1"))
          .track.rail;
  CHECK(t.shear_stiffness == 3e8);
  CHECK(t.rotary_inertia == 0.1);
}

TEST_CASE("scenario: [track.absorbing] puts layers at the chosen ends") {
  // Defaults: 10 m, 5e5 N s/m^2, p = 2 at both ends; `ends` selects one.
  const auto both = model::build_setup(load("[track.absorbing]")).track;
  CHECK(both.left_absorber.length == 10.0);
  CHECK(both.right_absorber.damping == 5e5);
  CHECK(both.right_absorber.power == 2.0);
  const auto right =
      model::build_setup(load("[track.absorbing]\nends = \"right\"\nlength = 5.0\npower = 1.0")).track;
  CHECK(right.left_absorber.length == 0.0);
  CHECK(right.right_absorber.length == 5.0);
  CHECK(right.right_absorber.power == 1.0);
}
