// Temperature–frequency isotherms: free shifts of the isotherms onto each other, starting shift
// factors from them, and the check of thermorheological simplicity (van Gurp–Palmen).
//
// Free shifts. Each isotherm is a curve y = ln|K*| (per unit length) against x = ln(2 pi f). With
// the isotherm nearest the median temperature as reference (shift 0), the others are placed one
// after another outward, each onto its already placed neighbour: its shift D = ln a_T minimises the
// mean squared difference of y between the two curves where they overlap in reduced log frequency
// x + D (piecewise-linear interpolation; both directions), by a grid search over +-30 (13 decades)
// refined with Brent's method. log10 a_T = D / ln 10, a_T > 1 below the reference.
// Starting shift factors: WLF from the linearisation (T - T_ref) / log10 a_T = -C2/C1 - (T - T_ref)/C1
// (least squares; the universal C1 = 8.86, C2 = 101.6 K when that gives a non-positive constant),
// Arrhenius from log10 a_T = E_a / (R ln 10) (1/T - 1/T_ref) (least squares through the origin).
// Van Gurp–Palmen: the loss angle delta = atan(k''/k') against ln|K*| of neighbouring isotherms must
// lie on one curve if the isotherms superpose by a horizontal (and vertical) shift; where their
// |K*| ranges overlap, delta of one is interpolated at the other's points. The RMS difference is
// compared with the noise of delta, sin(delta) cos(delta) sqrt(sigma_k^2 + sigma_c^2) per point
// (times sqrt 2 for a difference): within 3 times that, the isotherms superpose.
#pragma once

#include "diagnose/diagnose.hpp"

#include <string>
#include <vector>

namespace trackdyn::diagnose {

struct FreeShift {
  double temperature = 0.0;  ///< deg C (the level's value)
  double log10_a = 0.0;      ///< log10 a_T relative to the reference isotherm
  int points = 0;
  bool placed = true;  ///< false: no overlap with its neighbour (shift unknown, left at the neighbour's)
};

struct FreeShifts {
  double reference = 20.0;        ///< T_ref, deg C: the isotherm nearest the median temperature
  std::vector<FreeShift> shifts;  ///< one per temperature level, ascending
};

[[nodiscard]] FreeShifts free_shifts(const lab::MeasuredTable& table, const VariableLevels& temperature);

/// A shift with T_ref from `free` and constants fitted to its shifts (see above); beta = 0.
[[nodiscard]] temperature::Shift starting_shift(const FreeShifts& free, temperature::Horizontal horizontal,
                                                temperature::Vertical vertical);

struct SimplicityCheck {
  bool checked = false;  ///< false: fewer than two isotherms overlap in |K*|
  bool simple = true;
  double rms_deg = 0.0;    ///< RMS loss-angle difference, degrees
  double noise_deg = 0.0;  ///< its expected value from the noise, degrees
  int compared = 0;        ///< points compared
  std::string verdict;
};

[[nodiscard]] SimplicityCheck van_gurp_palmen(const lab::MeasuredTable& table,
                                              const VariableLevels& temperature, const NoiseEstimate& noise);

}  // namespace trackdyn::diagnose
