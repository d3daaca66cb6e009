// [integrator] scheme keys: each scheme's parameters fill Scenario::scheme through the makers of
// core/integrator/schemes.hpp; Newmark's beta/gamma keep working; a parameter of another scheme
// and an unstable Zhai pair are refused with the key's position.
#include <doctest/doctest.h>

#include "support/setups.hpp"
#include "support/temp_dir.hpp"

#include "input/input_error.hpp"
#include "plugin/registry.hpp"
#include "scenario/scenario.hpp"

#include <filesystem>
#include <string>

namespace fs = std::filesystem;
using trackdyn::input::InputError;
using trackdyn::integrator::SchemeKind;
using trackdyn::scenario::load_study;

namespace {
// A continuous-foundation scenario whose [integrator] table holds `keys` (from line 19).
trackdyn::scenario::Scenario with_integrator(const std::string& keys) {
  const std::string text = R"([track]
length = 20.0

[foundation]
type = "continuous"
stiffness = 80e6
damping = 1e3

[vehicle]
mass = 750.0
static_load = 55e3
speed = 50.0

[output]
probes = [{ name = "midspan", position = 10.0 }]

[integrator]
duration = 0.01
)" + keys;
  trackdyn::testing::TempDir dir("trackdyn_scheme_keys");
  return load_study(dir.write("s.toml", text), trackdyn::testing::builtin_registry()).runs.at(0);
}

std::string error_of(const std::string& keys) {
  try {
    (void)with_integrator(keys);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("scenario: integrator scheme keys fill the scheme with the makers' parameters") {
  // Default: Newmark average acceleration, resolved JSON as before (scheme, beta, gamma).
  const auto nm = with_integrator("");
  CHECK(nm.scheme.kind == SchemeKind::newmark);
  CHECK(nm.scheme.beta == 0.25);
  CHECK(nm.scheme.gamma == 0.5);
  CHECK(nm.resolved["integrator"].contains("beta"));
  CHECK_FALSE(nm.resolved["integrator"].contains("alpha"));
  const auto nm2 = with_integrator("beta = 0.3025\ngamma = 0.6\n");
  CHECK(nm2.scheme.beta == 0.3025);
  CHECK(nm2.scheme.gamma == 0.6);
  // HHT: alpha_f = -alpha, gamma = 1/2 - alpha, beta = (1 - alpha)^2/4.
  const auto h = with_integrator("scheme = \"hht\"\nalpha = -0.1\n");
  CHECK(h.scheme.kind == SchemeKind::hht);
  CHECK(h.scheme.alpha_f == doctest::Approx(0.1).epsilon(1e-15));
  CHECK(h.scheme.gamma == doctest::Approx(0.6).epsilon(1e-15));
  CHECK(h.scheme.beta == doctest::Approx(0.3025).epsilon(1e-15));
  CHECK(with_integrator("scheme = \"hht\"\n").scheme.alpha_f == doctest::Approx(0.05).epsilon(1e-15));
  const auto g = with_integrator("scheme = \"generalized_alpha\"\nrho_inf = 0.5\n");
  CHECK(g.scheme.alpha_m == doctest::Approx(0.0).epsilon(1e-15));
  CHECK(g.scheme.alpha_f == doctest::Approx(1.0 / 3.0).epsilon(1e-15));
  const auto z = with_integrator("scheme = \"zhai\"\nzhai_psi = 0.75\n");
  CHECK(z.scheme.kind == SchemeKind::zhai);
  CHECK(z.scheme.zhai_psi == 0.75);
  CHECK(z.scheme.zhai_phi == 0.5);
}

TEST_CASE("scenario: a parameter of another scheme or an unstable Zhai pair is refused at its key") {
  const std::string e1 = error_of("rho_inf = 0.5\n");
  CHECK(e1.find("s.toml:19:11: key 'integrator.rho_inf' belongs to scheme = \"generalized_alpha\"") !=
        std::string::npos);
  const std::string e2 = error_of("scheme = \"hht\"\nbeta = 0.3\n");
  CHECK(e2.find("s.toml:20:8: key 'integrator.beta' belongs to scheme = \"newmark\"") != std::string::npos);
  const std::string e3 = error_of("scheme = \"zhai\"\nzhai_psi = 0.25\n");
  CHECK(e3.find("s.toml:20:12:") != std::string::npos);
  CHECK(e3.find("psi = 0.25, phi = 0.5 is unstable for every time step") != std::string::npos);
  const std::string e4 = error_of("scheme = \"hht\"\nalpha = -0.5\n");
  CHECK(e4.find("key 'integrator.alpha': value -0.5") != std::string::npos);
}
