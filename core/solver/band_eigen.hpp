// The largest eigenvalue of a banded symmetric-definite pencil, K x = lambda M x, by LAPACK.
#pragma once

#include "solver/band_matrix.hpp"

namespace trackdyn::solver {

/// lambda_max of K x = lambda M x: K symmetric, M symmetric positive definite, both n x n in lower
/// band storage (band_matrix.hpp) with bandwidths kd_K >= kd_M. LAPACK dsbgvx (RANGE = 'I',
/// IL = IU = n, eigenvalues only): M's split Cholesky factor reduces the pencil to a standard
/// banded problem, which is tridiagonalised and bisected to the largest eigenvalue, exact to
/// LAPACK's tolerance 2 DLAMCH('S') in O(n kd^2) operations. For a stiffness K (N/m) and a mass M
/// (kg) it is omega_max^2 in rad^2/s^2. The inputs are copied (LAPACK overwrites its arrays). Throws
/// std::invalid_argument for mismatched sizes, kd_K < kd_M or an M that is not positive definite.
[[nodiscard]] double max_generalized_eigenvalue(const SymmetricBandMatrix& K, const SymmetricBandMatrix& M);

}  // namespace trackdyn::solver
