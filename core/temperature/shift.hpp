// Time–temperature superposition: the host mechanism by which every law depends on temperature.
//
// A thermorheologically simple material at temperature T behaves as at a reference temperature
// T_ref with its time scale divided by the horizontal shift factor a_T and its forces multiplied by
// the vertical shift factor b_T:
//   K*(w; T) = b_T K*_ref(a_T w)            (frequency domain: the reduced frequency a_T w)
//   F(t; T)  = b_T F_ref(law time t / a_T)  (time domain: the law sees the time step dt / a_T,
//                                            the velocity a_T v, and its force is scaled by b_T)
// a_T > 1 below T_ref (the material is slower, stiffer), a_T(T_ref) = 1, b_T(T_ref) = 1.
//
// Horizontal shift, log10 a_T:
//   WLF (Williams, Landel & Ferry 1955):  log10 a_T = -C1 (T - T_ref) / (C2 + T - T_ref),
//     C1 (-) > 0, C2 (K) > 0; valid for T > T_ref - C2 (the shift diverges at T = T_ref - C2).
//   Arrhenius:                            log10 a_T = (E_a / (R ln 10)) (1/T - 1/T_ref),
//     E_a in J/mol, T in K (T_celsius + 273.15), R = 8.314462618 J/(mol K).
// Vertical shift b_T:
//   none:    b_T = 1
//   density: b_T = (T + 273.15) / (T_ref + 273.15) — the entropic (rubber-elasticity) factor with a
//            constant density; no parameter. (Moduli measured at T are divided by b_T to reduce
//            them to T_ref; a modulus from entropy rises with absolute temperature.)
//   fitted:  b_T = exp(beta (T - T_ref)), beta in 1/K.
// Units: temperatures in deg C at the interface; differences in K.
#pragma once

#include <string>
#include <vector>

namespace trackdyn::temperature {

enum class Horizontal { none, wlf, arrhenius };
enum class Vertical { none, density, fitted };

[[nodiscard]] const char* to_string(Horizontal h);  ///< "none", "wlf", "arrhenius"
[[nodiscard]] const char* to_string(Vertical v);    ///< "none", "density", "fitted"

/// Parameter of a shift by position: 0 C1 (WLF) or E_a (Arrhenius), 1 C2 (WLF), 2 beta (fitted b_T).
enum class ShiftParameter { c1_or_activation, c2, beta };

struct Shift {
  Horizontal horizontal = Horizontal::none;
  Vertical vertical = Vertical::none;
  double reference = 20.0;           ///< T_ref, deg C
  double c1 = 8.86, c2 = 101.6;      ///< WLF constants (-, K)
  double activation_energy = 100e3;  ///< J/mol (Arrhenius)
  double beta = 0.0;                 ///< 1/K (vertical = fitted)

  [[nodiscard]] bool active() const { return horizontal != Horizontal::none || vertical != Vertical::none; }
  /// log10 a_T at `t_celsius`; throws std::domain_error where WLF diverges (T <= T_ref - C2).
  [[nodiscard]] double log10_a(double t_celsius) const;
  [[nodiscard]] double a(double t_celsius) const;  ///< a_T
  [[nodiscard]] double b(double t_celsius) const;  ///< b_T
  /// Value and name of a parameter (see ShiftParameter); set() writes it.
  [[nodiscard]] double get(ShiftParameter p) const;
  void set(ShiftParameter p, double value);
  /// The parameters this shift has ("C1", "C2" | "E_a"; "beta" with vertical = fitted).
  [[nodiscard]] std::vector<ShiftParameter> parameters() const;
  /// Name and unit of a parameter for reports: "wlf_C1" "-", "wlf_C2" "K", "arrhenius_Ea" "J/mol",
  /// "vertical_beta" "1/K".
  [[nodiscard]] std::string name(ShiftParameter p) const;
  [[nodiscard]] static std::string unit(ShiftParameter p, Horizontal h);
  /// One line: "WLF, T_ref = 20 C, C1 = 8.86, C2 = 101.6 K; b_T = 1".
  [[nodiscard]] std::string describe() const;
};

constexpr double kKelvinOffset = 273.15;
constexpr double kGasConstant = 8.314462618;  ///< J/(mol K)

}  // namespace trackdyn::temperature
