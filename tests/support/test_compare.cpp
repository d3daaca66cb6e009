// The trace comparison of the engine tests (support/compare.hpp) must be able to fail: a trace
// that stops early, or runs on, is not the reference, whatever its overlap.
#include "support/compare.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

using trackdyn::testing::max_abs_diff;
using trackdyn::testing::max_rel_diff;
using trackdyn::testing::nrms_diff;

TEST_CASE("compare: a trace that stops early fails the comparison although its overlap is exact") {
  // The first 50 samples are the reference's own: an overlap-only measure would give 0.
  std::vector<double> reference(100);
  for (std::size_t i = 0; i < reference.size(); ++i) reference[i] = std::sin(0.1 * static_cast<double>(i));
  const std::vector<double> truncated(reference.begin(), reference.begin() + 50);
  CHECK_FALSE(max_rel_diff(reference, truncated) < 1e-9);
  CHECK_FALSE(max_abs_diff(reference, truncated) < 1e-9);
  CHECK_FALSE(max_rel_diff(truncated, reference) < 1e-9);  // one that runs on, either way round
  CHECK_FALSE(max_rel_diff(reference, {}) < 1e-9);         // an empty trace (a run that recorded nothing)
  CHECK_FALSE(nrms_diff(reference, truncated) < 1e-9);     // the benchmark rows' NRMS too
  CHECK_FALSE(nrms_diff(truncated, reference) < 1e-9);
}

TEST_CASE("compare: equal traces give 0 and a perturbed one its relative difference") {
  // x = ref + 1e-3 at one sample, max |ref| = 2: relative difference 5e-4.
  const std::vector<double> reference{0.0, 1.0, -2.0, 0.5};
  std::vector<double> x = reference;
  CHECK(max_rel_diff(reference, x) == 0.0);
  x[2] += 1e-3;
  CHECK(max_rel_diff(reference, x) == doctest::Approx(5e-4).epsilon(1e-9));
  CHECK(max_abs_diff(reference, x) == doctest::Approx(1e-3).epsilon(1e-9));
  // NRMS: sqrt(1e-6 / (0 + 1 + 4 + 0.25)) = 1e-3 / sqrt(5.25).
  CHECK(nrms_diff(reference, x) == doctest::Approx(1e-3 / std::sqrt(5.25)).epsilon(1e-9));
  CHECK(nrms_diff(reference, reference) == 0.0);
}
