// Kramers–Kronig consistency of measured storage and loss parts: can the loss a lab measured come
// from the storage it measured, through a causal linear viscoelastic response?
//
// Relaxation spectrum. Any generalised Maxwell body with non-negative weights is causal, and its
// storage and loss parts satisfy the Kramers–Kronig relations exactly:
//   K'(w)  = K_e + sum_j g_j (w tau_j)^2 / (1 + (w tau_j)^2),
//   K''(w) =       sum_j g_j  w tau_j    / (1 + (w tau_j)^2),      K_e >= 0, g_j >= 0,
// with w = 2 pi f (rad/s), tau_j (s) on a log-spaced grid of kModesPerDecade per decade that reaches
// kGridExtension decades beyond 1/w_max and 1/w_min (the loss inside the window also comes from modes
// just outside it). Units: those of the input (N/m^2 for k_eq and k_loss = w c_eq per unit length, or
// Pa for moduli). The weights are fitted to the STORAGE PART ONLY: non-negative least squares of the
// relative residuals (K'_model - K'_measured) / K'_measured, with a light smoothness penalty on the
// second differences of the weights along ln tau (zero beyond the grid), chosen by the discrepancy
// principle: the largest weight of kSmoothingLadder whose storage residuals stay within the noise
// (mean square <= 1 noise unit), so that the spectrum between grid points and at the window's edges
// is the smoothest one the storage allows (non-negative least squares, Lawson and Hanson). Its loss
// part is then the prediction.
//
// The test. One non-negative spectrum (no smoothing) is fitted to BOTH parts, relative residuals in
// noise units (sigma_k for the storage, sigma_c for the loss). If the two parts are the transforms of
// each other, it fits both to their noise. Reported: the RMS relative deviations of the measured
// storage and loss from the fitted ones, and z = sqrt((dev_storage^2 / sigma_k^2 + dev_loss^2 /
// sigma_c^2) / 2), noise units. A series is flagged NOT consistent when z > kMaxZ AND the larger
// deviation exceeds kMinDeviation (what the grid represents, for nearly noise-free data): e.g. instrument
// inertia or a resonance near the top of the window, a phase offset (a wrong phase sign or a calibration
// offset adds a loss that is not the storage's transform), or an amplitude-dependent (rate-independent)
// hysteresis that no linear response gives. The classic transform is reported too: the loss predicted from
// the storage part ALONE (spectrum fitted to the storage with the smoothing above), with the spread of that
// prediction under the storage noise (a parametric bootstrap: kBootstrap refits of the fitted storage plus
// seeded noise sigma_k). It is not the test: it amplifies the storage noise where the loss is small against
// the storage (on Zener data with 1 % noise its RMS deviation is 15-24 % of the loss, median of 40 draws at
// each of three relaxation times), so it cannot judge at the resolution of the noise; its spread says how
// much of its deviation the noise explains.
//

// Series. In a diagnosed table a series is the frequency sweep at one level of every other variable
// (diagnose::variables_of); one with kMinFrequencies distinct frequencies or more is checked. The
// same deviation is reported for the fitted baseline's and the final model's own K* (which, for a
// linear law, are consistent by construction): where the law misses the loss by far more than the
// spectrum does, the misfit is the law's, not the data's.
#pragma once

#include "diagnose/diagnose.hpp"

#include <array>
#include <span>
#include <string>
#include <vector>

namespace trackdyn::diagnose {

inline constexpr int kModesPerDecade = 5;
inline constexpr double kGridExtension = 1.0;  ///< decades beyond the window on each side
/// Penalty weights of the second differences (noise units), tried from the largest down.
inline constexpr std::array<double, 8> kSmoothingLadder{1.0, 0.3, 0.1, 0.03, 0.01, 0.003, 0.001, 0.0};
inline constexpr int kBootstrap = 24;
inline constexpr double kMaxZ = 3.0;
inline constexpr double kMinDeviation = 0.02;
inline constexpr int kMinFrequencies = 5;

/// A discrete relaxation spectrum (generalised Maxwell body), units of the fitted data.
struct RelaxationSpectrum {
  double equilibrium = 0.0;                          ///< K_e >= 0
  std::vector<double> tau;                           ///< s
  std::vector<double> weight;                        ///< g_j >= 0
  double smoothing = 0.0;                            ///< the penalty weight chosen (kSmoothingLadder)
  [[nodiscard]] double storage(double omega) const;  ///< K'(w), w in rad/s
  [[nodiscard]] double loss(double omega) const;     ///< K''(w)
};

/// Non-negative spectrum fitted to the storage part only (see above). `omega` rad/s ascending or
/// not, `storage` > 0, `sigma_storage` the relative noise of the storage (sets the smoothing).
[[nodiscard]] RelaxationSpectrum fit_storage_spectrum(std::span<const double> omega,
                                                      std::span<const double> storage, double sigma_storage);

struct ConsistencyCheck {
  std::size_t points = 0;
  double omega_min = 0.0, omega_max = 0.0;  ///< rad/s
  // The test: one non-negative spectrum fitted to both parts.
  RelaxationSpectrum joint;
  double storage_rms = 0.0;         ///< RMS relative deviation of the measured storage from the joint fit
  double loss_rms = 0.0;            ///< RMS relative deviation of the measured loss from the joint fit
  double z = 0.0;                   ///< loss_rms / sigma_loss: noise units
  bool consistent = true;           ///< false: z > kMaxZ and loss_rms > kMinDeviation
  std::vector<double> fitted_loss;  ///< per point, the joint fit's loss
  // The classic transform: the loss predicted from the storage alone.
  RelaxationSpectrum storage_spectrum;
  double predicted_rms = 0.0;          ///< RMS relative deviation of the measured loss from that prediction
  double predicted_spread = 0.0;       ///< RMS spread of the prediction under the storage noise (bootstrap)
  std::vector<double> predicted_loss;  ///< per point
};

/// Kramers–Kronig check of one frequency sweep. `sigma_storage`, `sigma_loss`: relative noise
/// (e.g. the diagnosis' sigma_k, sigma_c); `seed` for the bootstrap. Throws std::invalid_argument
/// for fewer than 3 points or a non-positive value.
[[nodiscard]] ConsistencyCheck storage_loss_consistency(std::span<const double> omega,
                                                        std::span<const double> storage,
                                                        std::span<const double> loss, double sigma_storage,
                                                        double sigma_loss, unsigned long long seed = 1);

/// One series of a diagnosed table.
struct SeriesConsistency {
  std::string label;                 ///< e.g. "temperature 20 deg C" ("all points" for a single sweep)
  std::vector<std::size_t> members;  ///< table indices, ascending frequency
  ConsistencyCheck check;
  double baseline_loss_rms = 0.0, baseline_storage_rms = 0.0;  ///< the baseline's own K*
  double final_loss_rms = 0.0, final_storage_rms = 0.0;        ///< the final model's
};

struct TableConsistency {
  bool applicable = false;  ///< false: no series with kMinFrequencies frequencies
  std::string reason;       ///< why not, or "" when applicable
  std::vector<SeriesConsistency> series;
  [[nodiscard]] std::size_t flagged() const;
};

/// Every series of `table` against the diagnosis' noise and models.
[[nodiscard]] TableConsistency kramers_kronig_check(const lab::MeasuredTable& table, const Diagnosis& d);

}  // namespace trackdyn::diagnose
