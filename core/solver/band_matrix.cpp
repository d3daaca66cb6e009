#include "solver/band_matrix.hpp"

#include <algorithm>
#include <cassert>
#include <stdexcept>

namespace trackdyn::solver {

void SymmetricBandMatrix::add(std::size_t i, std::size_t j, double value) {
  if (i < j) std::swap(i, j);
  if (i - j > kd_ || i >= n_) throw std::out_of_range("SymmetricBandMatrix::add outside the band");
  data_[(i - j) + j * (kd_ + 1)] += value;
}

double SymmetricBandMatrix::operator()(std::size_t i, std::size_t j) const {
  if (i < j) std::swap(i, j);
  if (i - j > kd_ || i >= n_) return 0.0;
  return data_[(i - j) + j * (kd_ + 1)];
}

void SymmetricBandMatrix::set_identity_row(std::size_t i) {
  for (std::size_t j = (i > kd_ ? i - kd_ : 0); j <= std::min(n_ - 1, i + kd_); ++j) {
    const std::size_t r = std::max(i, j), c = std::min(i, j);
    data_[(r - c) + c * (kd_ + 1)] = (i == j) ? 1.0 : 0.0;
  }
}

void SymmetricBandMatrix::multiply(std::span<const double> x, std::span<double> y) const {
  std::fill(y.begin(), y.end(), 0.0);
  multiply_add(1.0, x, y);
}

void SymmetricBandMatrix::multiply_add(double alpha, std::span<const double> x,
                                       std::span<double> y) const {
  assert(x.size() == n_ && y.size() == n_);
  const std::size_t ld = kd_ + 1;
  for (std::size_t j = 0; j < n_; ++j) {
    const double* col = data_.data() + j * ld;
    const std::size_t last = std::min(kd_, n_ - 1 - j);
    double yj = col[0] * x[j];
    const double xj = x[j];
    for (std::size_t k = 1; k <= last; ++k) {
      y[j + k] += alpha * col[k] * xj;  // lower part
      yj += col[k] * x[j + k];          // mirrored upper part
    }
    y[j] += alpha * yj;
  }
}

void SymmetricBandMatrix::add_scaled(double alpha, const SymmetricBandMatrix& other) {
  if (other.n_ != n_ || other.kd_ != kd_)
    throw std::invalid_argument("SymmetricBandMatrix::add_scaled: shape mismatch");
  for (std::size_t k = 0; k < data_.size(); ++k) data_[k] += alpha * other.data_[k];
}

BandOperator::BandOperator(const SymmetricBandMatrix& a)
    : n_(a.size()), kd_(a.bandwidth()), rows_(a.size() * (2 * a.bandwidth() + 1), 0.0) {
  const std::size_t w = 2 * kd_ + 1;
  for (std::size_t i = 0; i < n_; ++i)
    for (std::size_t k = 0; k < w; ++k) {
      const std::ptrdiff_t j = static_cast<std::ptrdiff_t>(i + k) - static_cast<std::ptrdiff_t>(kd_);
      if (j >= 0 && j < static_cast<std::ptrdiff_t>(n_)) rows_[i * w + k] = a(i, static_cast<std::size_t>(j));
    }
}

void BandOperator::multiply_add(double alpha, std::span<const double> x, std::span<double> y) const {
  const std::size_t w = 2 * kd_ + 1;
  auto row = [&](std::size_t i) {
    double s = 0.0;
    for (std::size_t k = 0; k < w; ++k) {
      const std::ptrdiff_t j = static_cast<std::ptrdiff_t>(i + k) - static_cast<std::ptrdiff_t>(kd_);
      if (j >= 0 && j < static_cast<std::ptrdiff_t>(n_)) s += rows_[i * w + k] * x[static_cast<std::size_t>(j)];
    }
    return s;
  };
  const std::size_t lo = std::min(kd_, n_), hi = n_ > kd_ ? n_ - kd_ : 0;
  for (std::size_t i = 0; i < lo; ++i) y[i] += alpha * row(i);
  if (kd_ == 3) {
    for (std::size_t i = lo; i < hi; ++i) {
      const double* r = rows_.data() + i * 7;
      const double* xp = x.data() + i - 3;
      y[i] += alpha * (r[0] * xp[0] + r[1] * xp[1] + r[2] * xp[2] + r[3] * xp[3] + r[4] * xp[4] + r[5] * xp[5] +
                       r[6] * xp[6]);
    }
  } else {
    for (std::size_t i = lo; i < hi; ++i) {
      const double* r = rows_.data() + i * w;
      const double* xp = x.data() + i - kd_;
      double s = 0.0;
      for (std::size_t k = 0; k < w; ++k) s += r[k] * xp[k];
      y[i] += alpha * s;
    }
  }
  for (std::size_t i = std::max(lo, hi); i < n_; ++i) y[i] += alpha * row(i);
}

}  // namespace trackdyn::solver
