#include "lab/measured_columns.hpp"

#include "io/text.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

namespace trackdyn::lab {

namespace {

using D = Dimension;

constexpr double kLbf = 4.4482216152605;  // N (exact by definition of the pound-force)
constexpr double kInch = 0.0254;          // m
constexpr double kPsi = kLbf / (kInch * kInch);

std::string lower(std::string_view s) {
  std::string out(s);
  for (auto& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

void replace_all(std::string& s, std::string_view from, std::string_view to) {
  for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
    s.replace(p, from.size(), to);
}

}  // namespace

const std::vector<Unit>& units() {
  static const std::vector<Unit> u{
      {D::time, "s", 1.0},
      {D::time, "sec", 1.0},
      {D::time, "ms", 1e-3},
      {D::time, "us", 1e-6},
      {D::time, "min", 60.0},
      {D::time, "h", 3600.0},
      {D::frequency, "Hz", 1.0},
      {D::frequency, "kHz", 1e3},
      {D::frequency, "rad/s", 0.5 / M_PI},
      {D::temperature, "C", 1.0},
      {D::temperature, "K", 1.0, -273.15},
      {D::temperature, "F", 5.0 / 9.0, -32.0 * 5.0 / 9.0},
      {D::force, "N", 1.0},
      {D::force, "kN", 1e3},
      {D::force, "MN", 1e6},
      {D::force, "mN", 1e-3},
      {D::force, "daN", 10.0},
      {D::force, "lbf", kLbf},
      {D::force, "lb", kLbf},
      {D::force, "kip", 1e3 * kLbf},
      {D::force, "kips", 1e3 * kLbf},
      {D::force, "kgf", 9.80665},
      {D::length, "m", 1.0},
      {D::length, "cm", 1e-2},
      {D::length, "mm", 1e-3},
      {D::length, "um", 1e-6},
      {D::length, "micron", 1e-6},
      {D::length, "nm", 1e-9},
      {D::length, "in", kInch},
      {D::length, "inch", kInch},
      {D::length, "ft", 0.3048},
      {D::strain, "m/m", 1.0},
      {D::strain, "mm/mm", 1.0},
      {D::strain, "in/in", 1.0},
      {D::strain, "-", 1.0},
      {D::strain, "1", 1.0},
      {D::strain, "%", 0.01},
      {D::ratio, "-", 1.0},
      {D::ratio, "1", 1.0},
      {D::stress, "Pa", 1.0},
      {D::stress, "kPa", 1e3},
      {D::stress, "MPa", 1e6},
      {D::stress, "GPa", 1e9},
      {D::stress, "N/m2", 1.0},
      {D::stress, "kN/m2", 1e3},
      {D::stress, "MN/m2", 1e6},
      {D::stress, "N/mm2", 1e6},
      {D::stress, "psi", kPsi},
      {D::stress, "ksi", 1e3 * kPsi},
      {D::stiffness, "N/m", 1.0},
      {D::stiffness, "kN/m", 1e3},
      {D::stiffness, "MN/m", 1e6},
      {D::stiffness, "N/mm", 1e3},
      {D::stiffness, "kN/mm", 1e6},
      {D::stiffness, "lbf/in", kLbf / kInch},
      {D::stiffness, "lb/in", kLbf / kInch},
      {D::stiffness, "kip/in", 1e3 * kLbf / kInch},
      {D::stiffness_per_length, "N/m2", 1.0},
      {D::stiffness_per_length, "N/m/m", 1.0},
      {D::stiffness_per_length, "kN/m2", 1e3},
      {D::stiffness_per_length, "MN/m2", 1e6},
      {D::stiffness_per_length, "N/mm/m", 1e3},
      {D::stiffness_per_length, "kN/mm/m", 1e6},
      {D::damping, "Ns/m", 1.0},
      {D::damping, "kNs/m", 1e3},
      {D::damping, "MNs/m", 1e6},
      {D::damping, "Ns/mm", 1e3},
      {D::damping, "kNs/mm", 1e6},
      {D::damping, "lbfs/in", kLbf / kInch},
      {D::damping_per_length, "Ns/m2", 1.0},
      {D::damping_per_length, "Ns/m/m", 1.0},
      {D::damping_per_length, "kNs/m2", 1e3},
      {D::damping_per_length, "MNs/m2", 1e6},
  };
  return u;
}

const char* si_unit(Dimension d) {
  switch (d) {
    case D::time:
      return "s";
    case D::frequency:
      return "Hz";
    case D::temperature:
      return "deg C";
    case D::force:
      return "N";
    case D::length:
      return "m";
    case D::strain:
      return "m/m";
    case D::ratio:
      return "1";
    case D::stress:
      return "Pa";
    case D::stiffness:
      return "N/m";
    case D::stiffness_per_length:
      return "N/m^2";
    case D::damping:
      return "N s/m";
    case D::damping_per_length:
      return "N s/m^2";
  }
  return "";
}

const char* dimension_name(Dimension d) {
  switch (d) {
    case D::time:
      return "a time";
    case D::frequency:
      return "a frequency";
    case D::temperature:
      return "a temperature";
    case D::force:
      return "a force";
    case D::length:
      return "a length";
    case D::strain:
      return "a strain";
    case D::ratio:
      return "a ratio";
    case D::stress:
      return "a modulus or stress";
    case D::stiffness:
      return "a stiffness per sample";
    case D::stiffness_per_length:
      return "a stiffness per unit length";
    case D::damping:
      return "a damping per sample";
    case D::damping_per_length:
      return "a damping per unit length";
  }
  return "";
}

std::string normalise_unit(std::string_view text) {
  std::string s = io::trim(text);
  replace_all(s, "_per_", "/");
  replace_all(s, " per ", "/");
  for (const auto& [from, to] : std::vector<std::pair<std::string_view, std::string_view>>{
           {"\xC2\xB2", "2"},         // superscript two
           {"\xC2\xB3", "3"},         // superscript three
           {"\xC2\xB5", "u"},         // micro sign
           {"\xCE\xBC", "u"},         // Greek mu
           {"\xE2\x84\x83", "C"},     // degree Celsius sign
           {"\xE2\x84\x89", "F"},     // degree Fahrenheit sign
           {"\xC2\xB0", ""},          // degree sign
           {"\xC2\xB7", ""},          // middle dot
           {"\xE2\x8B\x85", ""},      // dot operator
           {"\xE2\x88\x92", "-"}}) {  // minus sign
    replace_all(s, from, to);
  }
  std::string out;
  for (char c : s)
    if (c != ' ' && c != '_' && c != '*' && c != '^' && c != '.' && c != '\t') out += c;
  const std::string l = lower(out);
  if ((l == "degc" || l == "degf")) out = out.substr(3);
  return out;
}

std::optional<Unit> find_unit(std::string_view text, std::span<const Dimension> dimensions,
                              std::string* why) {
  const std::string key = normalise_unit(text);
  auto allowed = [&](const Unit& u) {
    return std::find(dimensions.begin(), dimensions.end(), u.dimension) != dimensions.end();
  };
  for (const Unit& u : units())
    if (allowed(u) && key == u.name) return u;
  std::vector<const Unit*> folded;
  for (const Unit& u : units())
    if (allowed(u) && lower(key) == lower(u.name)) {
      bool same = false;
      for (const Unit* f : folded) same = same || f->factor == u.factor;
      if (!same) folded.push_back(&u);
    }
  if (folded.size() == 1) return *folded.front();
  if (why) {
    std::string kinds;
    for (std::size_t i = 0; i < dimensions.size(); ++i)
      kinds += (i == 0                       ? ""
                : i + 1 == dimensions.size() ? " or "
                                             : ", ") +
               std::string(dimension_name(dimensions[i]));
    if (folded.size() > 1) {
      std::string options;
      for (std::size_t i = 0; i < folded.size(); ++i)
        options += (i == 0 ? "" : " or ") + std::string(folded[i]->name);
      *why = "unit '" + std::string(text) + "' is ambiguous: " + options + "? (units are case-sensitive)";
    } else {
      std::string known;
      for (Dimension d : dimensions) known += (known.empty() ? "" : "; ") + unit_list(d);
      *why = "unit '" + std::string(text) + "' is not a unit of " + kinds + " (known: " + known + ")";
      if (lower(key) == "kg" && std::find(dimensions.begin(), dimensions.end(), D::force) != dimensions.end())
        *why += "; kg is a mass: a force in kgf is kgf x 9.80665 N (name the unit 'kgf')";
    }
  }
  return std::nullopt;
}

std::string unit_list(Dimension d) {
  std::string out;
  for (const Unit& u : units())
    if (u.dimension == d) out += (out.empty() ? "" : ", ") + std::string(u.name);
  return out;
}

std::string conversion_text(const Unit& u) {
  char b[64];
  if (u.dimension == D::frequency && u.factor != 1.0 && std::string_view(u.name) == "rad/s")
    return "/ (2 pi)";
  if (u.dimension == D::temperature && u.offset != 0.0) {
    if (std::string_view(u.name) == "F") return "(F - 32) x 5/9";
    std::snprintf(b, sizeof b, "%+.6g", u.offset);
    return std::string(b);
  }
  std::snprintf(b, sizeof b, "x %.10g", u.factor);
  return b;
}

// ---- column names -------------------------------------------------------------------------------

const std::vector<ColumnName>& column_names() {
  using Q = Quantity;
  constexpr auto T = Context::table;
  constexpr auto H = Context::history;
  const std::vector<D> fq{D::frequency}, tp{D::temperature}, fo{D::force}, fl{D::force, D::length},
      le{D::length}, st{D::strain}, ss{D::stress}, ks{D::stiffness, D::stiffness_per_length},
      cs{D::damping, D::damping_per_length}, ra{D::ratio}, ti{D::time};
  static const std::vector<ColumnName> n{
      {T, Q::frequency, "frequency", fq, "Hz"},
      {T, Q::frequency, "freq", fq, "Hz"},
      {T, Q::frequency, "oscillation frequency", fq, "Hz"},
      {T, Q::frequency, "test frequency", fq, "Hz"},
      {T, Q::frequency, "angular frequency", fq, "rad/s"},
      {T, Q::frequency, "angular freq", fq, "rad/s"},
      {T, Q::frequency, "circular frequency", fq, "rad/s"},
      {T, Q::frequency, "omega", fq, "rad/s"},
      {T, Q::temperature, "temperature", tp, nullptr},
      {T, Q::temperature, "temp", tp, nullptr},
      {T, Q::temperature, "sample temperature", tp, nullptr},
      {T, Q::temperature, "specimen temperature", tp, nullptr},
      {T, Q::preload, "preload", fo, nullptr},
      {T, Q::preload, "pre load", fo, nullptr},
      {T, Q::preload, "static load", fo, nullptr},
      {T, Q::preload, "static force", fo, nullptr},
      {T, Q::measured_preload, "mean force", fo, nullptr},
      {T, Q::measured_preload, "mean load", fo, nullptr},
      {T, Q::measured_preload, "measured preload", fo, nullptr},
      {T, Q::nominal_preload, "nominal preload", fo, nullptr},
      {T, Q::nominal_preload, "nominal static load", fo, nullptr},
      {T, Q::amplitude, "amplitude", fl, nullptr},
      {T, Q::amplitude, "dynamic amplitude", fl, nullptr},
      {T, Q::amplitude, "force amplitude", fo, nullptr},
      {T, Q::amplitude, "dynamic force", fo, nullptr},
      {T, Q::amplitude, "dynamic load", fo, nullptr},
      {T, Q::amplitude, "displacement amplitude", le, nullptr},
      {T, Q::amplitude, "dynamic displacement", le, nullptr},
      {T, Q::measured_amplitude, "measured amplitude", fl, nullptr},
      {T, Q::nominal_amplitude, "nominal amplitude", fl, nullptr},
      {T, Q::strain_amplitude, "strain amplitude", st, nullptr},
      {T, Q::strain_amplitude, "strain", st, nullptr},
      {T, Q::strain_amplitude, "oscillation strain", st, nullptr},
      {T, Q::strain_amplitude, "dynamic strain", st, nullptr},
      {T, Q::stress_amplitude, "stress amplitude", ss, nullptr},
      {T, Q::stress_amplitude, "stress", ss, nullptr},
      {T, Q::stress_amplitude, "oscillation stress", ss, nullptr},
      {T, Q::stress_amplitude, "dynamic stress", ss, nullptr},
      {T, Q::k_eq, "k eq", ks, nullptr},
      {T, Q::k_eq, "equivalent stiffness", ks, nullptr},
      {T, Q::c_eq, "c eq", cs, nullptr},
      {T, Q::c_eq, "equivalent damping", cs, nullptr},
      {T, Q::k_storage, "k storage", ks, nullptr},
      {T, Q::k_storage, "storage stiffness", ks, nullptr},
      {T, Q::k_storage, "k'", ks, nullptr},
      {T, Q::k_loss, "k loss", ks, nullptr},
      {T, Q::k_loss, "loss stiffness", ks, nullptr},
      {T, Q::k_loss, "k''", ks, nullptr},
      {T, Q::storage_modulus, "storage modulus", ss, nullptr},
      {T, Q::storage_modulus, "e'", ss, nullptr, 'E'},
      {T, Q::storage_modulus, "tensile storage modulus", ss, nullptr, 'E'},
      {T, Q::storage_modulus, "young's storage modulus", ss, nullptr, 'E'},
      {T, Q::storage_modulus, "g'", ss, nullptr, 'G'},
      {T, Q::storage_modulus, "shear storage modulus", ss, nullptr, 'G'},
      {T, Q::loss_modulus, "loss modulus", ss, nullptr},
      {T, Q::loss_modulus, "e''", ss, nullptr, 'E'},
      {T, Q::loss_modulus, "tensile loss modulus", ss, nullptr, 'E'},
      {T, Q::loss_modulus, "young's loss modulus", ss, nullptr, 'E'},
      {T, Q::loss_modulus, "g''", ss, nullptr, 'G'},
      {T, Q::loss_modulus, "shear loss modulus", ss, nullptr, 'G'},
      {T, Q::complex_modulus, "complex modulus", ss, nullptr},
      {T, Q::complex_modulus, "dynamic modulus", ss, nullptr},
      {T, Q::complex_modulus, "|e*|", ss, nullptr, 'E'},
      {T, Q::complex_modulus, "e*", ss, nullptr, 'E'},
      {T, Q::complex_modulus, "complex tensile modulus", ss, nullptr, 'E'},
      {T, Q::complex_modulus, "|g*|", ss, nullptr, 'G'},
      {T, Q::complex_modulus, "g*", ss, nullptr, 'G'},
      {T, Q::complex_modulus, "complex shear modulus", ss, nullptr, 'G'},
      {T, Q::tan_delta, "tan delta", ra, "-"},
      {T, Q::tan_delta, "tan(delta)", ra, "-"},
      {T, Q::tan_delta, "tandelta", ra, "-"},
      {T, Q::tan_delta, "loss tangent", ra, "-"},
      {H, Q::time, "time", ti, nullptr},
      {H, Q::time, "t", ti, nullptr},
      {H, Q::force, "force", fo, nullptr},
      {H, Q::force, "load", fo, nullptr},
      {H, Q::displacement, "displacement", le, nullptr},
      {H, Q::displacement, "disp", le, nullptr},
      {H, Q::displacement, "deflection", le, nullptr},
      {H, Q::displacement, "stroke", le, nullptr},
      {H, Q::displacement, "u", le, nullptr},
      {H, Q::displacement, "x", le, nullptr},
  };
  return n;
}

const std::vector<std::string>& si_column_names(Context c) {
  static const std::vector<std::string> table{"frequency_Hz",
                                              "preload_N",
                                              "mean_force_N",
                                              "nominal_preload_N",
                                              "amplitude_N",
                                              "amplitude_m",
                                              "measured_amplitude_N",
                                              "measured_amplitude_m",
                                              "nominal_amplitude_N",
                                              "nominal_amplitude_m",
                                              "temperature_C",
                                              "strain_amplitude_m_per_m",
                                              "stress_amplitude_Pa",
                                              "k_eq_N_per_m",
                                              "c_eq_Ns_per_m",
                                              "k_storage_N_per_m",
                                              "k_loss_N_per_m",
                                              "k_eq_N_per_m2",
                                              "c_eq_Ns_per_m2",
                                              "k_storage_N_per_m2",
                                              "k_loss_N_per_m2",
                                              "storage_modulus_Pa",
                                              "loss_modulus_Pa",
                                              "complex_modulus_Pa",
                                              "tan_delta"};
  static const std::vector<std::string> history{"time_s", "force_N", "displacement_m"};
  return c == Context::table ? table : history;
}

std::string normalise_name(std::string_view text) {
  std::string s = lower(io::trim(text));
  for (const auto& [from, to] : std::vector<std::pair<std::string_view, std::string_view>>{
           {"\xE2\x80\xB3", "''"},    // double prime
           {"\xE2\x80\xB2", "'"},     // prime
           {"\xE2\x80\x99", "'"},     // right single quotation mark
           {"\"", "''"},              // a double quote for a double prime
           {"\xCE\xB4", "delta"},     // delta
           {"\xCF\x89", "omega"}}) {  // omega
    replace_all(s, from, to);
  }
  std::string out;
  for (char c : s) {
    const bool blank = c == ' ' || c == '_' || c == '-' || c == '\t';
    if (blank) {
      if (!out.empty() && out.back() != ' ') out += ' ';
    } else {
      out += c;
    }
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

const char* quantity_name(Quantity q) {
  switch (q) {
    case Quantity::frequency:
      return "frequency";
    case Quantity::temperature:
      return "temperature";
    case Quantity::preload:
      return "preload";
    case Quantity::measured_preload:
      return "measured mean force";
    case Quantity::nominal_preload:
      return "nominal preload";
    case Quantity::amplitude:
      return "amplitude";
    case Quantity::measured_amplitude:
      return "measured amplitude";
    case Quantity::nominal_amplitude:
      return "nominal amplitude";
    case Quantity::strain_amplitude:
      return "strain amplitude";
    case Quantity::stress_amplitude:
      return "stress amplitude";
    case Quantity::k_eq:
      return "k_eq";
    case Quantity::c_eq:
      return "c_eq";
    case Quantity::k_storage:
      return "storage stiffness";
    case Quantity::k_loss:
      return "loss stiffness";
    case Quantity::storage_modulus:
      return "storage modulus";
    case Quantity::loss_modulus:
      return "loss modulus";
    case Quantity::complex_modulus:
      return "complex modulus |E*|";
    case Quantity::tan_delta:
      return "tan delta";
    case Quantity::time:
      return "time";
    case Quantity::force:
      return "force";
    case Quantity::displacement:
      return "displacement";
  }
  return "";
}

namespace {

const ColumnName* find_name(std::string_view text, Context context) {
  const std::string key = normalise_name(text);
  if (key.empty()) return nullptr;
  for (const ColumnName& c : column_names())
    if (c.context == context && key == c.name) return &c;
  return nullptr;
}

}  // namespace

HeaderCell parse_header_cell(std::string_view text, Context context) {
  HeaderCell h;
  h.text = io::trim(text);
  const std::string& t = h.text;
  h.column = find_name(t, context);
  if (!h.column && !t.empty() && (t.back() == ')' || t.back() == ']')) {
    const char open = t.back() == ')' ? '(' : '[';
    const auto p = t.rfind(open);
    if (p != std::string::npos && p > 0) {
      h.column = find_name(t.substr(0, p), context);
      if (h.column) h.unit_text = io::trim(t.substr(p + 1, t.size() - p - 2));
    }
  }
  if (!h.column)
    for (auto p = t.rfind('_'); p != std::string::npos && p > 0; p = t.rfind('_', p - 1)) {
      if ((h.column = find_name(t.substr(0, p), context))) {
        h.unit_text = t.substr(p + 1);
        break;
      }
      if (p == 0) break;
    }
  if (!h.column) return h;
  if (h.unit_text.empty()) {
    if (h.column->default_unit) {
      h.unit = find_unit(h.column->default_unit, h.column->dimensions);
      h.unit_default = true;
    }
  } else {
    h.unit = find_unit(h.unit_text, h.column->dimensions, &h.unit_problem);
  }
  return h;
}

}  // namespace trackdyn::lab
