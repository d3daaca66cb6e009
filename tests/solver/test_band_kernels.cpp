// The band-3 kernels of the banded solver: the SIMD-lane split solver (eight blocks in AVX2 lanes,
// truncated Z columns) against LAPACK dpbtrs and against the previous scalar-chain kernel, on
// random SPD band-3 matrices and on the rail, for sizes below the split thresholds, every block
// length remainder (mod 4, the lane row groups) and block count remainder (mod 8), up to > 10 000.
//   backward error ||A x - b|| / (||A|| ||x|| + ||b||)  <= 1e-14 (any conditioning),
//   max |x - x_ref| / max |x_ref|                       <= 1e-12 (well-conditioned systems),
//   the two-right-hand-side overload                     == two single solves (bitwise).
#include "random/rng.hpp"
#include "solver/spd_solver.hpp"
#include "support/band_systems.hpp"
#include "support/compare.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

extern "C" {
void dpbtrf_(const char* uplo, const int* n, const int* kd, double* ab, const int* ldab, int* info,
             std::size_t uplo_len);
void dpbtrs_(const char* uplo, const int* n, const int* kd, const int* nrhs, const double* ab,
             const int* ldab, double* b, const int* ldb, int* info, std::size_t uplo_len);
}

using namespace trackdyn;
using testing::max_rel_diff;
using testing::rail_like;
using testing::residual;

namespace {
/// Symmetric band-3 matrix, off-diagonals uniform in (-1, 1), diagonal = dominance x the row's
/// off-diagonal sum + 1e-3: SPD, with condition number ~ (dominance + 1) / (dominance - 1).
solver::SymmetricBandMatrix random_band3(std::size_t n, double dominance, unsigned seed) {
  random::Rng rng(seed);
  solver::SymmetricBandMatrix a(n, 3);
  std::vector<double> sum(n, 0.0);
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t i = j + 1; i <= j + 3 && i < n; ++i) {
      const double v = rng.uniform(-1.0, 1.0);
      a.add(i, j, v);
      sum[i] += std::abs(v);
      sum[j] += std::abs(v);
    }
  for (std::size_t i = 0; i < n; ++i) a.add(i, i, dominance * sum[i] + 1e-3);
  return a;
}

std::vector<double> lapack_solve(const solver::SymmetricBandMatrix& a, std::vector<double> b) {
  std::vector<double> ab(a.data().begin(), a.data().end());
  const int n = static_cast<int>(a.size()), kd = static_cast<int>(a.bandwidth()), ld = kd + 1, nrhs = 1;
  int info = 0;
  dpbtrf_("L", &n, &kd, ab.data(), &ld, &info, 1);
  REQUIRE(info == 0);
  dpbtrs_("L", &n, &kd, &nrhs, ab.data(), &ld, b.data(), &n, &info, 1);
  REQUIRE(info == 0);
  return b;
}

std::vector<double> random_vector(std::size_t n, unsigned seed) {
  random::Rng rng(seed);
  std::vector<double> b(n);
  for (auto& v : b) v = rng.uniform(-1.0, 1.0);
  return b;
}

/// Solves A x = b with the default (lanes) and the reference (scalar chains) kernels and checks
/// them as stated at the top; `well_conditioned` enables the forward-error checks, `local` (A^{-1}
/// decays fast) the check that the lanes kernel is the one used.
void check_kernels(const solver::SymmetricBandMatrix& a, bool well_conditioned, bool local, unsigned seed) {
  const std::size_t n = a.size();
  CAPTURE(n);
  // b = A x_true with x_true of order one everywhere, so that every row weighs in the residual
  // (the rail's identity rows would otherwise dominate ||x||).
  std::vector<double> b(n), b2(n);
  a.multiply(random_vector(n, seed), b);
  a.multiply(random_vector(n, seed + 1), b2);
  auto lanes = solver::make_spd_solver(solver::SolverKind::banded);
  auto chains = solver::make_spd_solver(solver::SolverKind::banded, solver::BandKernel::scalar_chains);
  lanes->factor(a);
  chains->factor(a);
  if (n >= 600 && local) CHECK(lanes->name().find("SIMD lanes") != std::string::npos);
  if (n >= 128) CHECK(chains->name().find("scalar chains") != std::string::npos);
  std::vector<double> x = b, x_old = b, p1 = b, p2 = b2, x2 = b2;
  lanes->solve_in_place(x);
  chains->solve_in_place(x_old);
  lanes->solve_in_place(x2);
  lanes->solve_in_place(p1, p2);
  CHECK(residual(a, x, b) <= 1e-14);
  CHECK(residual(a, x2, b2) <= 1e-14);
  if (well_conditioned) {
    CHECK(max_rel_diff(lapack_solve(a, b), x) <= 1e-12);
    CHECK(max_rel_diff(x_old, x) <= 1e-12);
  }
  bool same = true;
  for (std::size_t i = 0; i < n; ++i) same = same && p1[i] == x[i] && p2[i] == x2[i];
  CHECK(same);
}
}  // namespace

TEST_CASE("band kernels: random SPD band-3 matrices of every padding and remainder case") {
  std::vector<std::size_t> sizes = {1, 2, 3, 4, 7, 31, 64, 127, 128, 129, 140, 148};
  for (std::size_t n = 149; n <= 156; ++n) sizes.push_back(n);  // the lanes' minimum size
  // Every block length mod 4 (the lane row groups) x interior length mod 8 (the blocks), with
  // blocks long enough (~75 rows) for A^{-1} to decay within them, so the lanes kernel is used.
  for (std::size_t n = 621; n < 621 + 32; ++n) sizes.push_back(n);
  for (std::size_t n : {801u, 802u, 3202u, 10007u, 12802u}) sizes.push_back(n);
  unsigned seed = 1;
  for (std::size_t n : sizes)
    for (double dominance : {8.0, 1.01}) {
      CAPTURE(dominance);
      check_kernels(random_band3(n, dominance, seed), true, dominance > 2.0, seed);
      seed += 2;
    }
}

TEST_CASE("band kernels: the rail's matrix, time-loop (K + a0 M) and static (K only)") {
  // elements -> n = 2 elements + 2: below the lanes' threshold, just above it, the seed (3 202)
  // and beyond 10 000.
  for (std::size_t elements : {70u, 74u, 75u, 77u, 400u, 1600u, 5003u, 6400u}) {
    CAPTURE(elements);
    check_kernels(rail_like(elements, 1e10), true, true, 11);
    // K alone is ill-conditioned (~ elements^4): only the backward error is meaningful. Its
    // A^{-1} is not local, so the default solver takes one LAPACK chain, which is backward stable
    // (the split's explicit Z combination is not: ~1e-9 at n = 3 202, the scalar chains too).
    check_kernels(rail_like(elements, 0.0), false, false, 13);
  }
}
