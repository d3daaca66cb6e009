// The one thread pool (parallel/parallel_for.hpp): every index once, the same result for every
// job count, the exception a serial loop would stop at, and a serialised progress.
#include "parallel/parallel_for.hpp"

#include <doctest/doctest.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

using trackdyn::parallel::parallel_for;

TEST_CASE("parallel_for: every index runs once and the result does not depend on the job count") {
  // Each index writes only its own slot: 1, 2 and 8 jobs (more than the hardware may have) give
  // the same vector, and a count of calls shows no index ran twice or was left out.
  const std::size_t n = 1000;
  auto run = [&](unsigned jobs) {
    std::vector<double> out(n, -1.0);
    std::atomic<std::size_t> calls{0};
    parallel_for(n, jobs, [&](std::size_t i) {
      out[i] = static_cast<double>(i * i) + 0.5;
      ++calls;
    });
    CHECK(calls.load() == n);
    return out;
  };
  const auto serial = run(1);
  for (std::size_t i = 0; i < n; ++i) REQUIRE(serial[i] == static_cast<double>(i * i) + 0.5);
  CHECK(run(2) == serial);
  CHECK(run(8) == serial);
  parallel_for(0, 4, [](std::size_t) { FAIL("no index in an empty range"); });
}

TEST_CASE("parallel_for: the exception of the lowest failing index reaches the caller") {
  // Indices 300 and 700 throw: a serial loop stops at 300, so every job count must report 300,
  // and no index is started after the failure is known far beyond it (the tail stays untouched).
  for (unsigned jobs : {1u, 2u, 4u}) {
    std::atomic<std::size_t> started_beyond{0};
    try {
      parallel_for(2000, jobs, [&](std::size_t i) {
        if (i >= 1500) ++started_beyond;
        if (i == 300 || i == 700) throw std::runtime_error("index " + std::to_string(i));
      });
      FAIL("the exception was lost");
    } catch (const std::runtime_error& e) {
      CHECK(std::string(e.what()) == "index 300");
    }
    if (jobs == 1) CHECK(started_beyond.load() == 0);
  }
}

TEST_CASE("parallel_for: progress runs once per finished index, one call at a time, counting 1..n") {
  const std::size_t n = 200;
  std::vector<int> reported(n, 0);
  std::vector<std::size_t> counts;
  int inside = 0, overlap = 0;
  parallel_for(
      n, 4, [](std::size_t) {},
      [&](std::size_t i, std::size_t done) {
        if (++inside != 1) ++overlap;
        ++reported[i];
        counts.push_back(done);
        --inside;
      });
  CHECK(overlap == 0);
  CHECK(std::vector<int>(n, 1) == reported);
  REQUIRE(counts.size() == n);
  for (std::size_t k = 0; k < n; ++k) CHECK(counts[k] == k + 1);
}
