#include "temperature/shift.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace trackdyn::temperature {

const char* to_string(Horizontal h) {
  switch (h) {
    case Horizontal::none:
      return "none";
    case Horizontal::wlf:
      return "wlf";
    case Horizontal::arrhenius:
      return "arrhenius";
  }
  return "?";
}

const char* to_string(Vertical v) {
  switch (v) {
    case Vertical::none:
      return "none";
    case Vertical::density:
      return "density";
    case Vertical::fitted:
      return "fitted";
  }
  return "?";
}

double Shift::log10_a(double t) const {
  switch (horizontal) {
    case Horizontal::none:
      return 0.0;
    case Horizontal::wlf: {
      const double d = t - reference;
      if (!(c2 + d > 0.0)) {
        char text[200];
        std::snprintf(text, sizeof text,
                      "WLF shift diverges at %g C: T - T_ref = %g K is not above -C2 = %g K (T_ref = %g C)",
                      t, d, -c2, reference);
        throw std::domain_error(text);
      }
      return -c1 * d / (c2 + d);
    }
    case Horizontal::arrhenius:
      return activation_energy / (kGasConstant * std::log(10.0)) *
             (1.0 / (t + kKelvinOffset) - 1.0 / (reference + kKelvinOffset));
  }
  return 0.0;
}

double Shift::a(double t) const { return std::pow(10.0, log10_a(t)); }

double Shift::b(double t) const {
  switch (vertical) {
    case Vertical::none:
      return 1.0;
    case Vertical::density:
      return (t + kKelvinOffset) / (reference + kKelvinOffset);
    case Vertical::fitted:
      return std::exp(beta * (t - reference));
  }
  return 1.0;
}

double Shift::get(ShiftParameter p) const {
  switch (p) {
    case ShiftParameter::c1_or_activation:
      return horizontal == Horizontal::arrhenius ? activation_energy : c1;
    case ShiftParameter::c2:
      return c2;
    case ShiftParameter::beta:
      return beta;
  }
  return 0.0;
}

void Shift::set(ShiftParameter p, double value) {
  switch (p) {
    case ShiftParameter::c1_or_activation:
      (horizontal == Horizontal::arrhenius ? activation_energy : c1) = value;
      return;
    case ShiftParameter::c2:
      c2 = value;
      return;
    case ShiftParameter::beta:
      beta = value;
      return;
  }
}

std::vector<ShiftParameter> Shift::parameters() const {
  std::vector<ShiftParameter> out;
  if (horizontal == Horizontal::wlf) out = {ShiftParameter::c1_or_activation, ShiftParameter::c2};
  if (horizontal == Horizontal::arrhenius) out = {ShiftParameter::c1_or_activation};
  if (vertical == Vertical::fitted) out.push_back(ShiftParameter::beta);
  return out;
}

std::string Shift::name(ShiftParameter p) const {
  switch (p) {
    case ShiftParameter::c1_or_activation:
      return horizontal == Horizontal::arrhenius ? "arrhenius_Ea" : "wlf_C1";
    case ShiftParameter::c2:
      return "wlf_C2";
    case ShiftParameter::beta:
      return "vertical_beta";
  }
  return "?";
}

std::string Shift::unit(ShiftParameter p, Horizontal h) {
  switch (p) {
    case ShiftParameter::c1_or_activation:
      return h == Horizontal::arrhenius ? "J/mol" : "-";
    case ShiftParameter::c2:
      return "K";
    case ShiftParameter::beta:
      return "1/K";
  }
  return "";
}

std::string Shift::describe() const {
  char text[256];
  const char* vert = vertical == Vertical::none      ? "b_T = 1"
                     : vertical == Vertical::density ? "b_T = (T + 273.15)/(T_ref + 273.15)"
                                                     : "b_T = exp(beta (T - T_ref))";
  switch (horizontal) {
    case Horizontal::none:
      std::snprintf(text, sizeof text, "no horizontal shift, T_ref = %g C; %s", reference, vert);
      break;
    case Horizontal::wlf:
      std::snprintf(text, sizeof text, "WLF, T_ref = %g C, C1 = %.4g, C2 = %.4g K; %s", reference, c1, c2,
                    vert);
      break;
    case Horizontal::arrhenius:
      std::snprintf(text, sizeof text, "Arrhenius, T_ref = %g C, E_a = %.4g kJ/mol; %s", reference,
                    activation_energy / 1e3, vert);
      break;
  }
  std::string s = text;
  if (vertical == Vertical::fitted) {
    std::snprintf(text, sizeof text, ", beta = %.4g 1/K", beta);
    s += text;
  }
  return s;
}

}  // namespace trackdyn::temperature
