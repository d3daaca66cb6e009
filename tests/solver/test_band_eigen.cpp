// The largest eigenvalue of a banded pencil (solver/band_eigen.hpp) against closed forms and a
// dense generalised eigensolver.
#include "random/rng.hpp"
#include "solver/band_eigen.hpp"

#include <doctest/doctest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <numbers>
#include <stdexcept>

using namespace trackdyn;

TEST_CASE("band eigen: a fixed-fixed rod of linear elements with consistent mass has its closed form") {
  // n interior nodes, element length h, EA, rho A: K = EA/h tridiag(-1, 2, -1), M = rho A h/6
  // tridiag(1, 4, 1). Both share the eigenvectors sin(j i pi/(n + 1)), so
  // lambda_j = (6 EA / (rho A h^2)) (1 - cos t_j) / (2 + cos t_j), t_j = j pi/(n + 1); the largest is j = n.
  const std::size_t n = 200;
  const double EA = 2.1e11 * 7.7e-3, rhoA = 7850.0 * 7.7e-3, h = 0.05;
  solver::SymmetricBandMatrix K(n, 1), M(n, 1);
  for (std::size_t i = 0; i < n; ++i) {
    K.add(i, i, 2.0 * EA / h);
    M.add(i, i, 4.0 * rhoA * h / 6.0);
    if (i + 1 < n) {
      K.add(i + 1, i, -EA / h);
      M.add(i + 1, i, rhoA * h / 6.0);
    }
  }
  const double t = static_cast<double>(n) * std::numbers::pi / static_cast<double>(n + 1);
  const double exact = 6.0 * EA / (rhoA * h * h) * (1.0 - std::cos(t)) / (2.0 + std::cos(t));
  CHECK(solver::max_generalized_eigenvalue(K, M) == doctest::Approx(exact).epsilon(1e-12));
  // The same pencil stored with a wider band (zeros beyond the first sub-diagonal) and a narrower M.
  solver::SymmetricBandMatrix K3(n, 3);
  for (std::size_t i = 0; i < n; ++i) {
    K3.add(i, i, K(i, i));
    if (i + 1 < n) K3.add(i + 1, i, K(i + 1, i));
  }
  CHECK(solver::max_generalized_eigenvalue(K3, M) == doctest::Approx(exact).epsilon(1e-12));
}

TEST_CASE("band eigen: a random banded pencil agrees with a dense generalised eigensolver") {
  // K symmetric (indefinite is allowed), M diagonally dominant hence positive definite, kd = 4 and 2.
  const std::size_t n = 60;
  random::Rng rng(11);
  solver::SymmetricBandMatrix K(n, 4), M(n, 2);
  for (std::size_t j = 0; j < n; ++j) {
    for (std::size_t i = j; i <= std::min(n - 1, j + 4); ++i) K.add(i, j, rng.uniform(-1.0, 1.0));
    M.add(j, j, 6.0 + rng.uniform());
    for (std::size_t i = j + 1; i <= std::min(n - 1, j + 2); ++i) M.add(i, j, rng.uniform(-1.0, 1.0));
  }
  Eigen::MatrixXd Kd(n, n), Md(n, n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      Kd(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = K(i, j);
      Md(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = M(i, j);
    }
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> dense(Kd, Md, Eigen::EigenvaluesOnly);
  const double reference = dense.eigenvalues().maxCoeff();
  CHECK(solver::max_generalized_eigenvalue(K, M) == doctest::Approx(reference).epsilon(1e-10));
}

TEST_CASE("band eigen: a mass that is not positive definite, or mismatched sizes, are refused") {
  solver::SymmetricBandMatrix K(3, 1), M(3, 1), small(2, 1);
  for (std::size_t i = 0; i < 3; ++i) {
    K.add(i, i, 1.0);
    M.add(i, i, i == 1 ? -1.0 : 1.0);
  }
  CHECK_THROWS_AS((void)solver::max_generalized_eigenvalue(K, M), std::invalid_argument);
  CHECK_THROWS_AS((void)solver::max_generalized_eigenvalue(K, small), std::invalid_argument);
}
