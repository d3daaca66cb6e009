// Wheel and rail irregularities: track-irregularity spectra, seeded random profiles, measured
// profiles, deterministic defects, and their samples at each contact for the engine.
//
// SIGN CONVENTION (shared with the engine, core/engine/simulation.hpp): an irregularity r > 0
// OPENS the wheel-rail gap (rail surface lower, or wheel radius smaller), so the contact
// compression of wheel j is  delta_j = z_j - w(x_j) - r_j  (z, w positive downward, m).
//
// SPECTRA (vertical profile, one-sided in the spatial angular frequency Omega, rad/m):
//   S(Omega) in m^2/(rad/m), variance of the profile  sigma^2 = int_0^inf S(Omega) dOmega.
//   Wavelength lambda = 2 pi / Omega.
//
//  FRA classes 1..6 (US Federal Railroad Administration; Garg & Dukkipati, "Dynamics of Railway
//  Vehicle Systems", 1984; used by e.g. Lei, "High Speed Railway Track Dynamics", Springer 2017,
//  ch. 5):
//     S_v(Omega) = k A_v Omega_c^2 / (Omega^2 (Omega^2 + Omega_c^2)),   k = 0.25,
//     Omega_c = 0.8245 rad/m, A_v in cm^2 rad/m as tabulated:
//        class   1       2       3       4       5       6
//        A_v   1.2107  1.0181  0.6816  0.5376  0.2095  0.0339   cm^2 rad/m
//     converted here to m^2 rad/m (x 1e-4): the formula then gives m^2/(rad/m). Class 1 is the
//     roughest (lowest permitted speed), class 6 the smoothest. Valid band 1.5 m <= lambda <= 300 m.
//  German low / high disturbance (DB spectra for high-speed lines; ORE B176 form; same sources):
//     S_v(Omega) = A_v Omega_c^2 / ((Omega^2 + Omega_r^2)(Omega^2 + Omega_c^2)),
//     Omega_c = 0.8246 rad/m, Omega_r = 0.0206 rad/m, A_v = 4.032e-7 (low) / 1.080e-6 (high)
//     m rad. Valid band 0.5 m <= lambda <= 80 m (as the cited generators use it).
//  Checked (trackdyn `search`, 2026-12-13): the code corpus has several independent generators
//  (Python and MATLAB track-irregularity scripts, a bridge-dynamics tutorial) with exactly these
//  constants and bands, all using amplitudes a_k = sqrt(2 S(Omega_k) dOmega), i.e. S one-sided
//  per rad/m as above; one MATLAB script converts to per cycle/m with the factor 1/(2 pi). The
//  pages corpus confirms the units m^2/(rad/m) and the cm -> m factor 1e-4 for the FRA form.
//  No conversion was needed: every formula here is the published one-sided, per-rad/m form.
//
// RANDOM PROFILE (random_profile): a sum of N harmonics with random phases,
//     r(x) = scale * sum_k a_k cos(Omega_k x + phi_k),  a_k = sqrt(2 int_cell_k S dOmega)
//     (~ sqrt(2 S(Omega_k) dOmega); the exact cell integral keeps the variance right where S
//     is steep, e.g. FRA ~ Omega^-4 at the long-wavelength end),
//     Omega_k = Omega_min + (k + 1/2) dOmega,  dOmega = (Omega_max - Omega_min) / N,
//     Omega_min = 2 pi / lambda_max, Omega_max = 2 pi / lambda_min,
//     phi_k = 2 pi u_k, u_k = (g() >> 11) 2^-53 from std::mt19937_64 seeded with `seed` (the
//     same numbers on every standard library). Its variance is scale^2 int S over the band
//     (exactly, up to the harmonics' cross terms); it repeats every 2 pi / dOmega metres.
//     It is tabulated on a uniform grid (spacing <= lambda_min / 32) and evaluated by linear
//     interpolation (amplitude error < 0.5 % at lambda_min).
//
// DEFECTS (all lengths m, depth m, r >= 0):
//  cosine_dip    r(x) = d/2 (1 + cos(2 pi (x - x_c) / L)) for |x - x_c| <= L/2, else 0
//                (depth d at the centre x_c, length L) - the ORE/Lyon cosine-dip representation.
//  dipped_joint  r(x) = d (1 - |x - x_c| / l) for |x - x_c| <= l, else 0: the two-sided angled
//                dip of Jenkins et al. (1974, "The effect of track and vehicle parameters on
//                wheel/rail vertical dynamic forces", Railway Eng. J. 3(1)): the rail ends at
//                the joint x_c dip by d over a half-length l each side, total dip angle
//                2 alpha = 2 d / l (rad). The slope jump at x_c is what excites the P1 and P2
//                forces; no smoothing.
//  wheel_flat    a rounded (worn) flat of length L on a wheel of radius R, depth d = L^2/(16R)
//                (new flat: chord depth L^2/(8R); rounded-flat model of Newton & Clark 1979 /
//                Wu & Thompson 2002): r(s) = d/2 (1 + cos(2 pi (s - s_k) / L)) for
//                |s - s_k| <= L/2 with s the distance the WHEEL has travelled (it moves with the
//                wheel, not with the rail), s_k = s_0 + k 2 pi R, k = 0, 1, 2, ...
//
// Thread safety: every type here is a value; const member functions may be called concurrently.
#pragma once

#include "vehicle/vehicle.hpp"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace trackdyn::irregularity {

/// A one-sided vertical track-irregularity spectrum S(Omega), m^2/(rad/m), Omega in rad/m.
struct Spectrum {
  enum class Form { fra, german };
  std::string name;  ///< "fra_class_1" ... "fra_class_6", "german_low", "german_high"
  Form form = Form::german;
  double A = 0.0;           ///< A_v: m^2 rad/m (FRA, converted from cm^2 rad/m) or m rad (German)
  double omega_c = 0.0;     ///< rad/m
  double omega_r = 0.0;     ///< rad/m (German only)
  double k = 1.0;           ///< FRA safety factor 0.25 (1 for German)
  double lambda_min = 0.0;  ///< m, shortest wavelength of the published validity band
  double lambda_max = 0.0;  ///< m, longest wavelength of the band
  [[nodiscard]] double operator()(double omega) const;  ///< S(Omega), m^2/(rad/m)
  /// int_{2pi/lambda_max}^{2pi/lambda_min} S dOmega, m^2 (closed form).
  [[nodiscard]] double band_variance(double lambda_min_m, double lambda_max_m) const;
};

/// The spectrum of that name; throws std::invalid_argument naming the allowed ones.
[[nodiscard]] Spectrum spectrum(std::string_view name);
[[nodiscard]] std::vector<std::string> spectrum_names();

/// A profile tabulated on a uniform grid x_i = x0 + i dx, linear interpolation in between; 0
/// outside [x0, x0 + (n-1) dx].
struct Profile {
  double x0 = 0.0, dx = 1.0;  ///< m
  std::vector<double> r;      ///< m
  [[nodiscard]] double at(double x) const;
  [[nodiscard]] double x_end() const { return r.empty() ? x0 : x0 + dx * static_cast<double>(r.size() - 1); }
};

struct RandomOptions {
  double lambda_min = 1.0, lambda_max = 80.0;  ///< m, the band
  std::size_t harmonics = 2048;
  std::uint64_t seed = 1;
  double scale = 1.0;                   ///< multiplies r (1: the spectrum as published)
  double x_start = 0.0, x_end = 100.0;  ///< m, range to tabulate
};
/// A seeded random profile of `s` on the band (see header). Throws std::invalid_argument for an
/// empty band, zero harmonics or an empty range.
[[nodiscard]] Profile random_profile(const Spectrum& s, const RandomOptions& o);

/// A measured profile, CSV with header `x_m,irregularity_m`, strictly increasing finite x and
/// finite values, at least 2 rows; '#' comment and blank lines are skipped (input/csv_reader.hpp).
/// Throws input::InputError "FILE:LINE: ..." (LINE: the line in the file).
/// Resampled by linear interpolation onto a uniform grid of the mean spacing; when
/// lambda_max > lambda_min > 0 it is band-pass filtered to [lambda_min, lambda_max] (mean
/// removed, FFT bins outside the band set to zero; the ends wrap, so keep a margin).
[[nodiscard]] Profile read_measured(const std::filesystem::path& file, double lambda_min = 0.0,
                                    double lambda_max = 0.0);

/// Write a profile as a measured file (x_m,irregularity_m) with `digits` significant digits
/// (17: exact round trip).
void write_measured(const std::filesystem::path& file, const Profile& p, int digits = 17);

struct Defect {
  enum class Type { cosine_dip, dipped_joint, wheel_flat };
  Type type = Type::cosine_dip;
  double depth = 0.0;          ///< m (wheel_flat: L^2/(16R), derived)
  double length = 0.0;         ///< m: cosine_dip L, dipped_joint half-length l, wheel_flat flat length L
  double position = 0.0;       ///< m: rail position x_c (dips), or wheel travel s_0 to the first flat contact
  double wheel_radius = 0.46;  ///< m (wheel_flat)
  std::size_t wheel = 0;       ///< contact index carrying the flat (wheel_flat)
  /// r at rail position x (dips) or at wheel travel s (wheel_flat), m.
  [[nodiscard]] double at(double x_or_s) const;
};
[[nodiscard]] Defect wheel_flat(double flat_length, double wheel_radius, double first_contact,
                                std::size_t wheel);

/// Everything the scenario asks for: r_j(t) = taper(x_j) profile(x_j) + sum rail defects(x_j) + sum
/// flats of wheel j(s_j), x_j = start_j + v t, s_j = v t.
struct Model {
  Profile profile;  ///< random or measured (empty: none)
  /// The profile fades in over [taper_start, taper_start + taper_length] by the raised cosine
  /// (1 - cos(pi (x - taper_start) / taper_length)) / 2 (0 before), so a wheel that starts at rest
  /// with zero compression at taper_start meets no step; defects are not tapered.
  double taper_start = 0.0, taper_length = 0.0;  ///< m
  std::vector<Defect> defects;
  [[nodiscard]] bool empty() const { return profile.r.empty() && defects.empty(); }
  [[nodiscard]] double at(std::size_t wheel, double x, double travelled) const;
};

/// The engine's input (SimulationSetup::contact_irregularity): [contact j][step 0..steps], m,
/// for the vehicle's contact points moving at its speed, t = step dt. Empty when `m` is empty.
[[nodiscard]] std::vector<std::vector<double>> sample_contacts(const Model& m, const vehicle::Vehicle& v,
                                                               double dt, std::size_t steps);

}  // namespace trackdyn::irregularity
