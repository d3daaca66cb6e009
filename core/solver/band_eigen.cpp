#include "solver/band_eigen.hpp"

#include <stdexcept>
#include <string>
#include <vector>

extern "C" {
// LAPACK (Fortran) banded generalised symmetric-definite eigenproblem, selected eigenvalues; the
// trailing size_t are gfortran's hidden string lengths.
void dsbgvx_(const char* jobz, const char* range, const char* uplo, const int* n, const int* ka,
             const int* kb, double* ab, const int* ldab, double* bb, const int* ldbb, double* q,
             const int* ldq, const double* vl, const double* vu, const int* il, const int* iu,
             const double* abstol, int* m, double* w, double* z, const int* ldz, double* work, int* iwork,
             int* ifail, int* info, std::size_t jobz_len, std::size_t range_len, std::size_t uplo_len);
double dlamch_(const char* cmach, std::size_t cmach_len);
}

namespace trackdyn::solver {

double max_generalized_eigenvalue(const SymmetricBandMatrix& K, const SymmetricBandMatrix& M) {
  if (K.size() != M.size() || K.size() == 0)
    throw std::invalid_argument("max_generalized_eigenvalue: K and M must be non-empty and of the same size");
  if (K.bandwidth() < M.bandwidth())
    throw std::invalid_argument("max_generalized_eigenvalue: M's bandwidth must not exceed K's");
  const int n = static_cast<int>(K.size()), ka = static_cast<int>(K.bandwidth()),
            kb = static_cast<int>(M.bandwidth());
  const int ldab = ka + 1, ldbb = kb + 1, one = 1;
  std::vector<double> ab(K.data().begin(), K.data().end()), bb(M.data().begin(), M.data().end());
  std::vector<double> w(K.size()), work(7 * K.size());
  std::vector<int> iwork(5 * K.size()), ifail(K.size());
  const double abstol = 2.0 * dlamch_("S", 1), unused = 0.0;
  double q = 0.0, z = 0.0;  // eigenvectors are not asked for
  int found = 0, info = 0;
  dsbgvx_("N", "I", "L", &n, &ka, &kb, ab.data(), &ldab, bb.data(), &ldbb, &q, &one, &unused, &unused, &n, &n,
          &abstol, &found, w.data(), &z, &one, work.data(), iwork.data(), ifail.data(), &info, 1, 1, 1);
  if (info > n)
    throw std::invalid_argument("max_generalized_eigenvalue: M is not positive definite (leading minor " +
                                std::to_string(info - n) + ")");
  if (info != 0 || found != 1)
    throw std::runtime_error("max_generalized_eigenvalue: LAPACK dsbgvx failed (info " +
                             std::to_string(info) + ")");
  return w[0];
}

}  // namespace trackdyn::solver
