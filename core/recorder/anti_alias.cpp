#include "recorder/anti_alias.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace trackdyn::recorder {

std::vector<double> design_anti_alias(std::size_t decimation) {
  if (decimation < 2) throw std::logic_error("design_anti_alias: decimation must be >= 2");
  const double m = static_cast<double>(decimation);
  // Kaiser's formulas are estimates: designed for 2 dB more, the stated bounds hold (tested).
  const double a = AntiAliasDesign::attenuation_dB + 2.0;
  const double beta = 0.1102 * (a - 8.7);
  const double dw =
      2.0 * std::numbers::pi * (AntiAliasDesign::stopband_edge - AntiAliasDesign::passband_edge) / m;
  const auto half = static_cast<std::size_t>(std::ceil((a - 7.95) / (2.285 * dw) / 2.0));
  const double wc = std::numbers::pi * (AntiAliasDesign::passband_edge + AntiAliasDesign::stopband_edge) / m;
  const double k = static_cast<double>(half);
  std::vector<double> h(2 * half + 1);
  double sum = 0.0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const double n = static_cast<double>(i) - k;
    const double ideal = n == 0.0 ? wc / std::numbers::pi : std::sin(wc * n) / (std::numbers::pi * n);
    const double r = n / k;
    const double window =
        std::cyl_bessel_i(0.0, beta * std::sqrt(std::max(0.0, 1.0 - r * r))) / std::cyl_bessel_i(0.0, beta);
    h[i] = ideal * window;
    sum += h[i];
  }
  for (auto& v : h) v /= sum;
  return h;
}

DecimatingWriter::DecimatingWriter(std::unique_ptr<io::TableWriter> out, std::size_t columns,
                                   std::size_t decimation)
    : out_(std::move(out)),
      columns_(columns),
      decimation_(decimation),
      taps_(design_anti_alias(decimation)),
      ring_(taps_.size() * columns),
      first_(columns),
      result_(columns) {
  half_ = taps_.size() / 2;
}

void DecimatingWriter::row(std::span<const double> values) {
  if (values.size() != columns_) throw std::logic_error("DecimatingWriter: a row of the wrong width");
  if (received_ == 0) std::copy(values.begin(), values.end(), first_.begin());
  std::copy(values.begin(), values.end(),
            ring_.begin() + static_cast<std::ptrdiff_t>((received_ % taps_.size()) * columns_));
  ++received_;
  // The row centred on next_centre_ needs the inputs up to next_centre_ + half_.
  if (received_ == next_centre_ + half_ + 1) {
    emit(next_centre_);
    next_centre_ += decimation_;
  }
}

void DecimatingWriter::emit(std::size_t centre) {
  const std::size_t n = taps_.size();
  const std::size_t last = received_ - 1;
  for (std::size_t c = 1; c < columns_; ++c) result_[c] = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    // Input index centre - half_ + j, held at the first and at the last row.
    const double* x = nullptr;
    if (centre + j < half_) {
      x = first_.data();
    } else {
      const std::size_t i = std::min(centre + j - half_, last);
      x = ring_.data() + (i % n) * columns_;
    }
    const double w = taps_[j];
    for (std::size_t c = 1; c < columns_; ++c) result_[c] += w * x[c];
  }
  result_[0] = ring_[(centre % n) * columns_];
  out_->row(result_);
}

void DecimatingWriter::close() {
  if (closed_) return;
  closed_ = true;
  for (; received_ > 0 && next_centre_ < received_; next_centre_ += decimation_) emit(next_centre_);
  out_->close();
}

}  // namespace trackdyn::recorder
