// [irregularity] in a scenario: read into the model the engine samples, with the measured file
// relative to the scenario, the taper from the wheel's start, and nothing added when absent.
#include "irregularity/irregularity.hpp"
#include "model/build.hpp"
#include "scenario/scenario.hpp"
#include "support/setups.hpp"
#include "support/temp_dir.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <string>

using namespace trackdyn;

namespace {
// A 20 m seed-like track; the wheel starts at x = 2 m at 10 m/s and runs 0.5 s (to x = 7 m).
const std::string base = R"(track = { length = 20.0 }
foundation = { type = "continuous", stiffness = 80e6 }
vehicle = { mass = 750.0, static_load = 55e3, speed = 10.0, start_position = 2.0 }
integrator = { duration = 0.5 }
)";
}  // namespace

TEST_CASE("irregularity scenario: absent table adds nothing, a measured file and a dip are sampled") {
  // Without [irregularity]: no model, no engine input, no 'irregularity' in the resolved JSON
  // (smooth scenarios keep their hash). With a measured file (relative to the scenario), a taper
  // of 1 m from the start x = 2 m and a cosine dip at 5 m: the engine input at step n is
  // taper(x) r_file(x) + dip(x), x = 2 + 10 n dt.
  testing::TempDir dir;
  const auto smooth = scenario::load_study(dir.write("smooth.toml", base), testing::builtin_registry());
  REQUIRE(smooth.runs.size() == 1);
  CHECK(smooth.runs[0].irregularity == nullptr);
  CHECK(!smooth.runs[0].resolved.contains("irregularity"));
  CHECK(model::build_setup(smooth.runs[0]).contact_irregularity.empty());

  dir.write("profile.csv", "x_m,irregularity_m\n0,1e-4\n20,1e-4\n");
  const auto rough = scenario::load_study(dir.write("rough.toml", base + R"([irregularity]
file = "profile.csv"
taper_length = 1.0
[[irregularity.defects]]
type = "cosine_dip"
depth = 1e-3
length = 1.0
position = 5.0
)"),
                                          testing::builtin_registry());
  const auto& s = rough.runs[0];
  REQUIRE(s.irregularity != nullptr);
  CHECK(s.resolved["irregularity"].contains("file_hash"));
  const auto setup = model::build_setup(s);
  REQUIRE(setup.contact_irregularity.size() == 1);
  const auto& r = setup.contact_irregularity[0];
  REQUIRE(r.size() == setup.steps + 1);
  auto at_x = [&](double x) {
    return r[static_cast<std::size_t>(std::llround((x - 2.0) / (10.0 * setup.dt)))];
  };
  CHECK(at_x(2.0) == 0.0);                                                     // taper starts at 0
  CHECK(at_x(2.5) == doctest::Approx(0.5e-4).epsilon(1e-9).scale(0.0));        // half way up the taper
  CHECK(at_x(4.0) == doctest::Approx(1e-4).epsilon(1e-12).scale(0.0));         // the file alone
  CHECK(at_x(5.0) == doctest::Approx(1e-4 + 1e-3).epsilon(1e-12).scale(0.0));  // file + dip centre
}
