#include "analysis/signal.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <fstream>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <unsupported/Eigen/FFT>

namespace trackdyn::analysis {
namespace {

using Complex = std::complex<double>;

std::size_t next_power_of_two(std::size_t n) {
  std::size_t p = 1;
  while (p < n) p <<= 1;
  return p;
}

// One-sided spectrum (bins 0..n/2) of a real sequence.
std::vector<Complex> half_spectrum(const std::vector<double>& in) {
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  std::vector<Complex> out;
  fft.fwd(out, in);
  out.resize(in.size() / 2 + 1);
  return out;
}

// Hann window of n samples. Symmetric: w[0] = w[n-1] = 0; periodic: w[i] = 0.5(1 - cos 2 pi i / n).
std::vector<double> hann(std::size_t n, bool periodic) {
  std::vector<double> w(n, 1.0);
  if (n < 2) return w;
  const double denom = static_cast<double>(periodic ? n : n - 1);
  for (std::size_t i = 0; i < n; ++i)
    w[i] = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * static_cast<double>(i) / denom);
  return w;
}

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(what);
}

}  // namespace

double dominant_frequency(std::span<const double> x, double dt, double f_min, double f_max,
                          bool detrend_linear, int pad_factor) {
  require(std::isfinite(dt) && dt > 0.0, "dominant_frequency: dt must be > 0");
  require(std::isfinite(f_min) && std::isfinite(f_max) && f_min >= 0.0 && f_min <= f_max,
          "dominant_frequency: need 0 <= f_min <= f_max");
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t n = x.size();
  if (n == 0) return nan;

  // Mean removal, optionally a least-squares line a + b*(i - ibar) instead.
  const double nd = static_cast<double>(n);
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= nd;
  double slope = 0.0;
  const double ibar = 0.5 * (nd - 1.0);
  if (detrend_linear && n > 1) {
    double sxy = 0.0, sxx = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double di = static_cast<double>(i) - ibar;
      sxy += di * (x[i] - mean);
      sxx += di * di;
    }
    slope = sxy / sxx;
  }

  const std::size_t factor = static_cast<std::size_t>(std::max(pad_factor, 1));
  const std::size_t nfft = std::max<std::size_t>(next_power_of_two(factor * n), 2);
  const std::vector<double> w = hann(n, /*periodic=*/false);
  std::vector<double> buf(nfft, 0.0);
  bool any_nonzero = false;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = x[i] - mean - slope * (static_cast<double>(i) - ibar);
    buf[i] = r * w[i];
    any_nonzero = any_nonzero || buf[i] != 0.0;
  }
  if (!any_nonzero) return nan;

  const std::vector<Complex> spec = half_spectrum(buf);
  const double df = 1.0 / (static_cast<double>(nfft) * dt);
  const std::size_t last_bin = spec.size() - 1;
  const double k_lo = std::ceil(f_min / df);
  const double k_hi = std::floor(f_max / df);
  if (k_lo > static_cast<double>(last_bin) || k_hi < k_lo) return nan;
  const std::size_t lo = static_cast<std::size_t>(k_lo);
  const std::size_t hi = std::min(last_bin, static_cast<std::size_t>(k_hi));

  std::size_t best = lo;
  double best_mag = -1.0;
  for (std::size_t k = lo; k <= hi; ++k) {
    const double m = std::abs(spec[k]);
    if (m > best_mag) {
      best_mag = m;
      best = k;
    }
  }
  if (!(best_mag > 0.0)) return nan;

  double offset = 0.0;
  if (best > 0 && best < last_bin) {
    const double a = std::abs(spec[best - 1]);
    const double c = std::abs(spec[best + 1]);
    if (a > 0.0 && c > 0.0) {
      const double la = std::log(a), lb = std::log(best_mag), lc = std::log(c);
      const double denom = la - 2.0 * lb + lc;
      if (denom < 0.0) offset = std::clamp(0.5 * (la - lc) / denom, -0.5, 0.5);
    }
  }
  const double f = (static_cast<double>(best) + offset) * df;
  return std::clamp(f, f_min, f_max);
}

Spectrogram spectrogram(std::span<const double> x, double dt, double t0, double window_s, double overlap) {
  require(std::isfinite(dt) && dt > 0.0, "spectrogram: dt must be > 0");
  require(std::isfinite(overlap) && overlap >= 0.0 && overlap < 1.0,
          "spectrogram: overlap must be in [0, 1)");
  require(std::isfinite(window_s) && window_s > 0.0, "spectrogram: window_s must be > 0");
  const double nwin_d = std::round(window_s / dt);
  require(nwin_d >= 2.0 && nwin_d < 1e9, "spectrogram: window must span at least 2 samples");
  const std::size_t nwin = static_cast<std::size_t>(nwin_d);
  const std::size_t hop =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::round(nwin_d * (1.0 - overlap))));

  Spectrogram s;
  const std::size_t nbins = nwin / 2 + 1;
  const double df = 1.0 / (nwin_d * dt);
  s.frequencies_Hz.resize(nbins);
  for (std::size_t k = 0; k < nbins; ++k) s.frequencies_Hz[k] = static_cast<double>(k) * df;

  const std::size_t nwindows = x.size() >= nwin ? 1 + (x.size() - nwin) / hop : 0;
  if (nwindows == 0) return s;

  const std::vector<double> w = hann(nwin, /*periodic=*/true);
  double wsum = 0.0;
  for (double v : w) wsum += v;
  const double scale_dc = 1.0 / wsum;
  const double scale = 2.0 / wsum;
  const bool has_nyquist = nwin % 2 == 0;

  s.times_s.resize(nwindows);
  s.magnitude.resize(nwindows * nbins);
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  std::vector<double> buf(nwin);
  std::vector<Complex> spec;
  for (std::size_t j = 0; j < nwindows; ++j) {
    const std::size_t start = j * hop;
    s.times_s[j] = t0 + (static_cast<double>(start) + 0.5 * nwin_d) * dt;
    for (std::size_t i = 0; i < nwin; ++i) buf[i] = x[start + i] * w[i];
    fft.fwd(spec, buf);
    double* row = s.magnitude.data() + j * nbins;
    for (std::size_t k = 0; k < nbins; ++k) {
      const bool edge = k == 0 || (has_nyquist && k == nbins - 1);
      row[k] = std::abs(spec[k]) * (edge ? scale_dc : scale);
    }
  }
  return s;
}

void write_spectrogram_csv(const Spectrogram& spectrogram, const std::string& path, double f_max_Hz) {
  const std::size_t nbins = spectrogram.frequencies_Hz.size();
  if (spectrogram.magnitude.size() != spectrogram.times_s.size() * nbins)
    throw std::invalid_argument("write_spectrogram_csv: magnitude size does not match " +
                                std::to_string(spectrogram.times_s.size()) + " x " + std::to_string(nbins));
  std::ofstream out(path);
  if (!out) throw std::runtime_error("write_spectrogram_csv: cannot open '" + path + "'");
  out.precision(10);
  out << "time_s,frequency_Hz,magnitude\n";
  for (std::size_t j = 0; j < spectrogram.times_s.size(); ++j) {
    if (j > 0) out << '\n';
    for (std::size_t k = 0; k < nbins; ++k) {
      const double f = spectrogram.frequencies_Hz[k];
      if (f > f_max_Hz) break;
      out << spectrogram.times_s[j] << ',' << f << ',' << spectrogram.magnitude[j * nbins + k] << '\n';
    }
  }
  out.flush();
  if (!out) throw std::runtime_error("write_spectrogram_csv: write failed for '" + path + "'");
}

}  // namespace trackdyn::analysis
