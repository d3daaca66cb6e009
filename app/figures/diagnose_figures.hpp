// Figures and tables of a diagnosis that show the data as measured (written by `trackdyn diagnose`):
//
//   series.csv / data.png      every point against the variable that varies most (log axis where it
//                              spans a decade or more), one colour per series (the levels of the
//                              other variables: isotherm, amplitude, preload): measured points,
//                              the baseline and the final model through them
//   shift_factors.csv / .png   isotherm data: the free shifts log10 a_T of the isotherms onto each
//                              other, and the fitted shift (WLF or Arrhenius) when temperature is a
//                              named cause
//   master_curve.csv / .png    isotherm data: k' and k'' against the reduced frequency a_T f
//                              (reduced by b_T), one colour per isotherm, with the final model at
//                              T_ref when it has a shift; from the free shifts otherwise
// Units: frequencies Hz, stiffness per unit length N/m^2 (moduli of a unit specimen: Pa).
#pragma once

#include "diagnose/diagnose.hpp"

#include <filesystem>

namespace trackdyn::diagnose {

/// Write the files above into `dir` (figures rendered when `render`); returns the names of the
/// figures written (for the report).
std::vector<std::string> write_data_figures(const std::filesystem::path& dir, const Diagnosis& d,
                                            const lab::MeasuredTable& table, const plugin::Registry& registry,
                                            bool render, bool quiet);

/// gnuplot "set logscale x" when the variable's values span a decade or more (positive), else
/// "unset logscale x".
[[nodiscard]] std::string log_axis(const VariableLevels& v, char axis = 'x');

}  // namespace trackdyn::diagnose
