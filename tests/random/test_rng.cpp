// The one seeded generator (random/rng.hpp): reproducible from its seed, the documented transforms
// of the mt19937_64 bits (so every platform draws the same numbers), and the moments of its
// uniform, log-uniform, sign and normal draws within a few standard errors.
#include "random/rng.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

using trackdyn::random::Rng;
using trackdyn::random::splitmix64;

TEST_CASE("rng: SplitMix64 gives the published first output for state 0") {
  // Vigna's reference splitmix64.c: state 0, next() = mix(0 + 0x9E3779B97F4A7C15) = 0xE220A8397B1DCDAF.
  CHECK(splitmix64(0) == 0xE220A8397B1DCDAFull);
  CHECK(splitmix64(1) != splitmix64(0));
}

TEST_CASE("rng: a seed gives the same draws every time, another seed other draws") {
  Rng a(42), b(42), c(43);
  int differ = 0;
  for (int k = 0; k < 1000; ++k) {
    const double x = a.normal(), y = b.normal(), z = c.normal();
    REQUIRE(x == y);
    differ += x != z;
    REQUIRE(a.uniform() == b.uniform());
    REQUIRE(a.unit() == b.unit());
  }
  CHECK(differ == 1000);
}

TEST_CASE("rng: the draws are the documented transforms of the mt19937_64 bits") {
  // The definition, written out: the engine seeded with splitmix64(seed) (or the seed itself for
  // unmixed), u = (top 53 bits + 1/2) 2^-53, [0, 1) = top 53 bits 2^-53, Box-Muller
  // r = sqrt(-2 ln u1), phi = 2 pi u2, giving r cos(phi) then r sin(phi). The campaign's streams
  // (scenarios/diagnose) were drawn so, and keep their values.
  const std::uint64_t seed = 2026;
  std::mt19937_64 engine(splitmix64(seed));
  auto u = [&] { return (static_cast<double>(engine() >> 11) + 0.5) * 0x1.0p-53; };
  Rng rng(seed);
  for (int k = 0; k < 100; ++k) {
    const double r = std::sqrt(-2.0 * std::log(u())), phi = 2.0 * std::numbers::pi * u();
    REQUIRE(rng.normal() == r * std::cos(phi));
    REQUIRE(rng.normal() == r * std::sin(phi));
    REQUIRE(rng.uniform() == u());
    volatile double lo = 0.5, hi = 8.0;  // computed at run time on both sides, not folded
    REQUIRE(rng.log_uniform(lo, hi) == std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * u()));
  }
  std::mt19937_64 plain(seed);
  Rng unmixed = Rng::unmixed(seed);
  for (int k = 0; k < 100; ++k) {
    REQUIRE(unmixed.unit() == static_cast<double>(plain() >> 11) * 0x1.0p-53);
    REQUIRE(unmixed.bits() == plain());
  }
}

#ifdef __GLIBCXX__
TEST_CASE("rng: unit_rounded is what libstdc++'s uniform_real_distribution draws (the fit's starts)") {
  // libstdc++'s generate_canonical for a 64-bit engine: double(g()) / 2^64, 1 replaced by the
  // double below it. The fit's random starts were drawn with std::uniform_real_distribution(0, 1).
  std::mt19937_64 engine(7);
  std::uniform_real_distribution<double> reference(0.0, 1.0);
  Rng rng = Rng::unmixed(7);
  for (int k = 0; k < 10000; ++k) REQUIRE(rng.unit_rounded() == reference(engine));
}
#endif

TEST_CASE("rng: uniform, log-uniform, sign and normal draws have their moments") {
  // N = 200000 draws; each check allows 5 standard errors of its estimator, so a correct generator
  // fails one with probability ~6e-7. Uniform (0, 1): mean 1/2 (SE sqrt(1/12 / N) = 6.5e-4),
  // E(u - 1/2)^2 = 1/12 (SE sqrt((1/80 - 1/144) / N) = 1.7e-4). Log-uniform on (1, e^2): ln x uniform
  // on (0, 2), mean 1 (SE 2 x 6.5e-4). Sign: mean 0 (SE 1/sqrt N = 2.2e-3). Normal: mean 0 (SE 2.2e-3),
  // E z^2 = 1 (SE sqrt(2/N) = 3.2e-3), E z^4 = 3 (SE sqrt(96/N) = 2.2e-2: the shape, not only the scale).
  const int n = 200000;
  const double dn = n;
  Rng rng(12345);
  double um = 0, uv = 0, lm = 0, sm = 0, zm = 0, z2 = 0, z4 = 0, umin = 1, umax = 0;
  for (int k = 0; k < n; ++k) {
    const double u = rng.uniform();
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    um += u;
    uv += (u - 0.5) * (u - 0.5);
    lm += std::log(rng.log_uniform(1.0, std::exp(2.0)));
    sm += rng.sign();
    const double z = rng.normal();
    zm += z;
    z2 += z * z;
    z4 += z * z * z * z;
  }
  CHECK(umin > 0.0);
  CHECK(umax < 1.0);
  CHECK(std::abs(um / dn - 0.5) < 5 * std::sqrt(1.0 / 12.0 / dn));
  CHECK(std::abs(uv / dn - 1.0 / 12.0) < 5 * std::sqrt((1.0 / 80.0 - 1.0 / 144.0) / dn));
  CHECK(std::abs(lm / dn - 1.0) < 5 * 2.0 * std::sqrt(1.0 / 12.0 / dn));
  CHECK(std::abs(sm / dn) < 5 / std::sqrt(dn));
  CHECK(std::abs(zm / dn) < 5 / std::sqrt(dn));
  CHECK(std::abs(z2 / dn - 1.0) < 5 * std::sqrt(2.0 / dn));
  CHECK(std::abs(z4 / dn - 3.0) < 5 * std::sqrt(96.0 / dn));
}
