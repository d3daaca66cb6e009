// Signal analysis of recorded time histories: dominant frequency and short-time spectra.
//
// All routines take uniformly sampled data (sample interval dt seconds) and use Eigen's FFT
// module (unsupported/Eigen/FFT, kissfft backend). Frequencies are in Hz, times in seconds,
// spectral magnitudes in the units of the input signal.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace trackdyn::analysis {

// Dominant frequency of a uniformly sampled signal x (sample interval dt seconds) in
// [f_min, f_max] Hz:
//  1. remove the mean (and a least-squares linear trend if detrend_linear),
//  2. apply a (symmetric) Hann window,
//  3. zero-pad to the smallest power of two >= pad_factor * x.size() (pad_factor < 1 acts as 1),
//  4. FFT, take the largest-magnitude one-sided bin whose frequency lies in [f_min, f_max],
//  5. refine it by parabolic interpolation of the log-magnitudes of that bin and its two
//     neighbours; the refined value is clamped to [f_min, f_max].
// Returns NaN if x is empty, all zero (after mean/trend removal), or no FFT bin lies inside
// [f_min, f_max]. Throws std::invalid_argument if dt <= 0, f_min < 0 or f_min > f_max
// (or any of them is not finite).
double dominant_frequency(std::span<const double> x, double dt, double f_min, double f_max,
                          bool detrend_linear, int pad_factor = 8);

struct Spectrogram {
  std::vector<double> times_s;         // window centre times
  std::vector<double> frequencies_Hz;  // one-sided bins 0..fs/2 (spacing 1/(window length))
  // Row-major [time][frequency], size times_s.size() * frequencies_Hz.size().
  // One-sided amplitude spectrum in units of x, Hann-corrected: |X_k| / (sum(w)/2)
  // (DC and Nyquist bins: |X_k| / sum(w)), so a sine of amplitude A centred on a bin reads A.
  // Off-bin sines read lower (Hann scalloping loss, at most ~15 % halfway between bins).
  std::vector<double> magnitude;

  [[nodiscard]] double at(std::size_t time_index, std::size_t frequency_index) const {
    return magnitude[time_index * frequencies_Hz.size() + frequency_index];
  }
};

// Short-time Fourier transform. Window length N = round(window_s / dt) samples (periodic Hann,
// FFT length N, no zero padding), hop H = max(1, round(N * (1 - overlap))) samples; window k
// covers samples [k*H, k*H + N) i.e. starts at t0 + k*H*dt, and its centre time is
// t0 + (k*H + N/2) * dt. Only windows that fit completely inside x are produced (none if x is
// shorter than one window; frequencies_Hz is filled regardless). No mean removal is done.
// Throws std::invalid_argument if dt <= 0, N < 2, or overlap is outside [0, 1).
Spectrogram spectrogram(std::span<const double> x, double dt, double t0, double window_s, double overlap);

// Writes header "time_s,frequency_Hz,magnitude" then one row per (time, frequency) with
// frequency <= f_max_Hz, time-major, with a blank line between time blocks (gnuplot pm3d
// friendly). Throws std::runtime_error naming the path on I/O failure.
void write_spectrogram_csv(const Spectrogram& spectrogram, const std::string& path, double f_max_Hz);

}  // namespace trackdyn::analysis
