// The one seeded random number generator of trackdyn: std::mt19937_64 (its output sequence is
// fixed by the C++ standard) with our own transforms to uniform and normal numbers, so a seed
// gives the same draws with every standard library and compiler (the std:: distributions are
// implementation-defined and differ between them). Used by the synthetic campaign, the fit (random
// starts, noise study), the Kramers-Kronig bootstrap, random irregularity profiles and sweeps.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace trackdyn::random {

/// SplitMix64 (Steele, Lea and Flood, "Fast splittable pseudorandom number generators", 2014):
/// a bijective 64-bit mix. Seeds that differ in a few bits (seed ^ stream tag, seed + 1) give
/// unrelated engines after it.
[[nodiscard]] std::uint64_t splitmix64(std::uint64_t x);

/// A stream of draws. Not thread-safe: one Rng per thread or per independent stream.
class Rng {
 public:
  /// The engine seeded with splitmix64(seed) (the campaign's streams: seed ^ tag per stream).
  explicit Rng(std::uint64_t seed);
  /// The engine seeded with `seed` itself: streams whose seed is documented as the mt19937_64
  /// seed (irregularity phases, sweep draws, fit starts and noise).
  [[nodiscard]] static Rng unmixed(std::uint64_t seed);

  /// The next 64 bits of the engine.
  std::uint64_t bits() { return engine_(); }
  /// Uniform on [0, 1): the top 53 bits times 2^-53 (every double of the form k 2^-53).
  double unit() { return static_cast<double>(bits() >> 11) * 0x1.0p-53; }
  /// Uniform on [0, 1): all 64 bits rounded to the nearest double times 2^-64, 1 replaced by the
  /// largest double below it. It is what libstdc++'s std::generate_canonical (and so
  /// std::uniform_real_distribution) gives for this engine; the fit's random starts were drawn so
  /// and keep their values (the diagnosis fits with them).
  double unit_rounded() { return std::min(static_cast<double>(bits()) * 0x1.0p-64, kBelowOne); }
  /// Uniform on (0, 1), never 0 or 1: (top 53 bits + 1/2) 2^-53 (safe under log).
  double uniform() { return (static_cast<double>(bits() >> 11) + 0.5) * 0x1.0p-53; }
  /// Uniform on (lo, hi): lo + (hi - lo) uniform().
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Log-uniform on (lo, hi), 0 < lo < hi: exp(uniform(log lo, log hi)).
  double log_uniform(double lo, double hi) { return std::exp(uniform(std::log(lo), std::log(hi))); }
  /// -1 or +1 with probability 1/2 each.
  double sign() { return uniform() < 0.5 ? -1.0 : 1.0; }
  /// Standard normal N(0, 1) by the Box-Muller transform of two uniform() draws: r = sqrt(-2 ln u1),
  /// phi = 2 pi u2, r cos(phi) returned now and r sin(phi) kept for the next call.
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double r = std::sqrt(-2.0 * std::log(uniform())), phi = 2.0 * std::numbers::pi * uniform();
    spare_ = r * std::sin(phi);
    has_spare_ = true;
    return r * std::cos(phi);
  }
  /// N(mean, sd^2): mean + sd normal().
  double normal(double mean, double sd) { return mean + sd * normal(); }

 private:
  static constexpr double kBelowOne = 1.0 - 0x1.0p-53;  // the largest double below 1
  struct Unmixed {};
  Rng(std::uint64_t seed, Unmixed) : engine_(seed) {}
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace trackdyn::random
