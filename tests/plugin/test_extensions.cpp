// ABI 1.2 extension and nesting declarations (abi.h td_extension, td_nesting, from_nested): what
// the library laws declare is consistent with what they compute. A law with every extension off
// must be the law it nests (same K* to rounding); from_nested must reproduce the nested law.
#include <doctest/doctest.h>

#include "plugin/registry.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <string>
#include <vector>

using trackdyn::plugin::Law;
using trackdyn::plugin::Registry;

namespace {

const Registry& registry() {
  static const Registry r({TRACKDYN_BUILTIN_PLUGIN_DIR});
  return r;
}

std::vector<double> defaults(const Law& law) {
  std::vector<double> v;
  for (const auto& p : law.schema()) v.push_back(p.default_value);
  return v;
}

void set(const Law& law, std::vector<double>& v, const std::string& name, double value) {
  const auto s = law.schema();
  for (std::size_t i = 0; i < s.size(); ++i)
    if (name == s[i].name) {
      v[i] = value;
      return;
    }
  FAIL("no parameter " << name);
}

// The seed's identified Zener (per unit length) with a preload exponent.
std::vector<double> seed_zener(const Law& zp) {
  auto v = defaults(zp);
  set(zp, v, "k1_0", 62e6);
  set(zp, v, "k2_0", 9.6e6);
  set(zp, v, "c2_0", 0.7e6);
  set(zp, v, "x", 0.25);
  return v;
}

double rel(std::complex<double> a, std::complex<double> b) { return std::abs(a - b) / std::abs(b); }

}  // namespace

TEST_CASE("extensions: every library law's declarations name its own parameters") {
  for (const auto& law : registry().laws()) {
    std::vector<std::string> names;
    for (const auto& p : law.schema()) names.emplace_back(p.name);
    for (const auto& e : law.extensions()) {
      CHECK_FALSE(e.parameters.empty());
      for (const auto& p : e.parameters)
        CHECK_MESSAGE(std::find(names.begin(), names.end(), p) != names.end(), law.name() << ": " << p);
      for (const auto& off : e.off) {
        const std::string& p = off.first;
        CHECK_MESSAGE(std::find(names.begin(), names.end(), p) != names.end(), law.name() << ": " << p);
      }
    }
    for (const auto& nested : law.nested_laws()) CHECK_NOTHROW((void)registry().find(nested));
  }
}

TEST_CASE("extensions: zener_extended with every extension off is zener_preload (K* to 1e-14)") {
  const Law& zp = registry().find("zener_preload");
  const Law& ze = registry().find("zener_extended");
  REQUIRE(std::find(ze.nested_laws().begin(), ze.nested_laws().end(), "zener_preload") !=
          ze.nested_laws().end());
  const auto base = seed_zener(zp);
  auto values = defaults(ze);
  for (const auto& e : ze.extensions())
    for (const auto& [name, off] : e.off) set(ze, values, name, off);
  ze.from_nested(zp, base, values);
  const auto a = zp.create(base), b = ze.create(values);
  for (double f : {0.5, 5.0, 50.0})
    for (double P : {0.0, 20e3, 55e3}) {
      const double w = 2 * M_PI * f;
      CHECK(rel(*b->complex_stiffness(w, P, 0.6), *a->complex_stiffness(w, P, 0.6)) < 1e-14);
    }
  // Switching one extension on changes the law: the declaration is not empty talk.
  for (const auto& e : ze.extensions()) {
    if (e.off.empty()) continue;
    auto on = values;
    for (const auto& [name, off] : e.off) set(ze, on, name, off == 0.0 ? 0.3 * 9.6e6 : 2.0 * off);
    if (e.id == "damping_exponent") set(ze, on, "dx_c", 0.3);
    if (e.id == "berg_friction") set(ze, on, "x2", 5e-5);
    if (e.id == "iwan") set(ze, on, "delta_iwan", 2e-5);
    if (e.id == "deflection_stiffening") set(ze, on, "kappa_u", 1e3);  // doubles k1_0 at u = 1 mm
    const auto c = ze.create(on);
    CHECK_MESSAGE(rel(*c->harmonic_stiffness(2 * M_PI * 20.0, 30e3, 5e-5, 0.6),
                      *a->complex_stiffness(2 * M_PI * 20.0, 30e3, 0.6)) > 1e-3,
                  e.id);
  }
}

TEST_CASE("extensions: zener_extended declares each effect it models (1.2.0: iwan, deflection_stiffening)") {
  // The diagnosis looks extensions up by effect: each id under the effect it models, with the
  // parameters it frees and the values that switch it off.
  const Law& ze = registry().find("zener_extended");
  struct Expected {
    const char *effect, *id, *off;
    std::vector<std::string> parameters;
  };
  const Expected expected[] = {{"frequency_dependence", "maxwell2", "k3_0", {"k3_0", "c3_0"}},
                               {"amplitude_dependence", "berg_friction", "F_fmax", {"F_fmax", "x2"}},
                               {"preload_dependence", "damping_exponent", "dx_c", {"dx_c"}},
                               {"amplitude_dependence", "iwan", "k_iwan", {"k_iwan", "delta_iwan", "m_iwan"}},
                               {"preload_dependence", "deflection_stiffening", "kappa_u", {"kappa_u"}}};
  const auto extensions = ze.extensions();
  for (const auto& x : expected) {
    const auto it =
        std::find_if(extensions.begin(), extensions.end(), [&](const auto& e) { return e.id == x.id; });
    REQUIRE_MESSAGE(it != extensions.end(), x.id);
    CHECK(it->effect == x.effect);
    CHECK(it->parameters == x.parameters);
    REQUIRE(it->off.size() == 1);
    CHECK(it->off[0].first == x.off);
    CHECK(it->off[0].second == 0.0);
  }
}

TEST_CASE("extensions: fractional_zener from zener_preload approaches the Zener as alpha -> 1") {
  const Law& zp = registry().find("zener_preload");
  const Law& fz = registry().find("fractional_zener");
  const auto base = seed_zener(zp);
  const auto zener = zp.create(base);
  double previous = HUGE_VAL;
  for (double alpha : {0.9, 0.97, 0.99}) {
    auto values = defaults(fz);
    set(fz, values, "alpha", alpha);
    for (const auto& [name, word] : fz.fit_choices()) {
      CHECK(name == "method");
      CHECK(word == "grunwald");
      set(fz, values, "method", 1.0);
    }
    fz.from_nested(zp, base, values);
    const auto f = fz.create(values);
    double worst = 0.0;
    for (double hz : {0.3, 2.0, 20.0, 200.0}) {
      const double w = 2 * M_PI * hz;
      worst =
          std::max(worst, rel(*f->complex_stiffness(w, 30e3, 0.6), *zener->complex_stiffness(w, 30e3, 0.6)));
    }
    MESSAGE("alpha " << alpha << ": max relative K* difference " << worst);
    CHECK(worst < previous);  // closer as alpha -> 1
    previous = worst;
  }
  CHECK(previous < 0.02);
}
