// Banded (LAPACK + specialised substitution) and sparse (CHOLMOD) factorisations solve the same
// SPD band systems; the band products agree with the reference product.
#include "random/rng.hpp"
#include "solver/spd_solver.hpp"
#include "support/band_systems.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

using namespace trackdyn;

using testing::rail_like;
using testing::residual;

TEST_CASE("solver: banded and sparse Cholesky agree and solve to rounding") {
  for (std::size_t elements : {1u, 2u, 3u, 50u, 400u}) {
    for (double mf : {0.0, 1e10}) {
      const auto a = rail_like(elements, mf);
      random::Rng rng(7);
      std::vector<double> b(a.size());
      for (auto& v : b) v = rng.uniform(-1.0, 1.0);
      auto banded = solver::make_spd_solver(solver::SolverKind::banded);
      auto sparse = solver::make_spd_solver(solver::SolverKind::sparse);
      banded->factor(a);
      sparse->factor(a);
      std::vector<double> x1 = b, x2 = b, x3 = b, y3(b.size(), 0.0);
      banded->solve_in_place(x1);
      sparse->solve_in_place(x2);
      y3 = b;
      banded->solve_in_place(x3, y3);  // fused two right-hand sides
      CHECK(residual(a, x1, b) < 1e-13);
      double diff = 0.0, scale = 0.0;
      for (std::size_t i = 0; i < b.size(); ++i) {
        diff = std::max(diff, std::abs(x1[i] - x2[i]));
        scale = std::max(scale, std::abs(x1[i]));
        CHECK(x3[i] == x1[i]);
        CHECK(y3[i] == x1[i]);
      }
      CHECK(diff / scale < 1e-9);
    }
  }
}

TEST_CASE("solver: a matrix that is not positive definite is refused with a message") {
  solver::SymmetricBandMatrix a(4, 1);
  a.add(0, 0, 1.0);
  a.add(1, 1, -1.0);
  a.add(2, 2, 1.0);
  a.add(3, 3, 1.0);
  auto banded = solver::make_spd_solver(solver::SolverKind::banded);
  CHECK_THROWS_WITH_AS(banded->factor(a), doctest::Contains("not positive definite"), std::runtime_error);
}

TEST_CASE("solver: band operators reproduce the band product") {
  const auto a = rail_like(30, 1e3);
  std::vector<double> x(a.size()), u(a.size()), w(a.size()), ref(a.size()), tmp(a.size()), y(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    x[i] = std::sin(0.3 * static_cast<double>(i));
    u[i] = std::cos(0.7 * static_cast<double>(i));
    w[i] = 1.0 / (1.0 + static_cast<double>(i));
  }
  solver::SymmetricBandMatrix b = a, c = a;
  b.add_scaled(1.0, a);   // 2a
  c.add_scaled(-0.5, a);  // 0.5a
  a.multiply(x, ref);
  b.multiply(u, tmp);
  for (std::size_t i = 0; i < a.size(); ++i) ref[i] += tmp[i];
  solver::BandOperator::multiply2(solver::BandOperator(a), x, solver::BandOperator(b), u, y);
  for (std::size_t i = 0; i < a.size(); ++i) CHECK(y[i] == doctest::Approx(ref[i]).epsilon(1e-12).scale(1e3));
  c.multiply(w, tmp);
  for (std::size_t i = 0; i < a.size(); ++i) ref[i] += tmp[i];
  solver::BandOperator::multiply3(solver::BandOperator(a), x, solver::BandOperator(b), u,
                                  solver::BandOperator(c), w, y);
  for (std::size_t i = 0; i < a.size(); ++i) CHECK(y[i] == doctest::Approx(ref[i]).epsilon(1e-12).scale(1e3));
}

TEST_CASE("solver: other band widths go through LAPACK and agree with CHOLMOD") {
  // A tridiagonal SPD matrix (band width 1): 2 on the diagonal, -1 beside it.
  const std::size_t n = 300;
  solver::SymmetricBandMatrix a(n, 1);
  for (std::size_t i = 0; i < n; ++i) {
    a.add(i, i, 2.0 + 1e-3);
    if (i + 1 < n) a.add(i + 1, i, -1.0);
  }
  std::vector<double> b(n), x1, x2;
  for (std::size_t i = 0; i < n; ++i) b[i] = std::cos(0.05 * static_cast<double>(i));
  x1 = b;
  x2 = b;
  auto banded = solver::make_spd_solver(solver::SolverKind::banded);
  auto sparse = solver::make_spd_solver(solver::SolverKind::sparse);
  banded->factor(a);
  sparse->factor(a);
  banded->solve_in_place(x1);
  sparse->solve_in_place(x2);
  for (std::size_t i = 0; i < n; ++i) CHECK(x1[i] == doctest::Approx(x2[i]).epsilon(1e-10));
  CHECK(residual(a, x1, b) < 1e-13);
}
