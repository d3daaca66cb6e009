#include "temperature/shift_keys.hpp"

#include "io/text.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace trackdyn::temperature {

std::optional<Setting> read_setting(input::Reader& law_table) {
  auto t = law_table.table("temperature", false, "the support's temperature and the time-temperature shift");
  if (!t) return std::nullopt;
  Setting s;
  s.value = t->real("value", "deg C", "the support's temperature", std::nullopt, -100.0, 300.0);
  const std::string h = t->word("shift", "horizontal shift a_T", {"wlf", "arrhenius", "none"}, "wlf");
  s.shift.horizontal = h == "wlf"         ? Horizontal::wlf
                       : h == "arrhenius" ? Horizontal::arrhenius
                                          : Horizontal::none;
  s.shift.reference = t->real("reference", "deg C", "T_ref: the temperature of the law's parameters",
                              std::nullopt, -100.0, 300.0);
  std::vector<std::string> known{"value", "shift", "reference", "vertical"};
  if (s.shift.horizontal == Horizontal::wlf) {
    s.shift.c1 = t->real("C1", "-", "WLF constant C1", std::nullopt, 1e-6, 1e3);
    s.shift.c2 = t->real("C2", "K", "WLF constant C2", std::nullopt, 1e-6, 1e4);
    known.insert(known.end(), {"C1", "C2"});
    if (!(s.value - s.shift.reference > -s.shift.c2))
      throw input::InputError(t->where("value") + "key '" + t->path("value") +
                              "' = " + io::number_text(s.value) +
                              " deg C: the WLF shift diverges at T <= reference - C2 = " +
                              io::number_text(s.shift.reference - s.shift.c2) +
                              " deg C; a temperature above that, or another shift (arrhenius)");
  } else if (s.shift.horizontal == Horizontal::arrhenius) {
    s.shift.activation_energy =
        t->real("activation_energy", "J/mol", "Arrhenius activation energy E_a", std::nullopt, 1e-3, 1e7);
    known.push_back("activation_energy");
  }
  const std::string v = t->word("vertical", "vertical shift b_T", {"none", "density", "fitted"}, "none");
  s.shift.vertical = v == "none" ? Vertical::none : v == "density" ? Vertical::density : Vertical::fitted;
  if (s.shift.vertical == Vertical::fitted) {
    s.shift.beta = t->real("beta", "1/K", "b_T = exp(beta (T - T_ref))", std::nullopt, -1.0, 1.0);
    known.push_back("beta");
  }
  t->finish(known);
  law_table.resolved["temperature"] = t->resolved;
  return s;
}

std::string setting_toml(const Setting& s) {
  std::ostringstream o;
  const auto num = [](double x) { return io::round_trip_text(x); };
  o << "value = " << num(s.value) << "  # deg C\n"
    << "shift = \"" << to_string(s.shift.horizontal) << "\"\n"
    << "reference = " << num(s.shift.reference) << "  # deg C\n";
  if (s.shift.horizontal == Horizontal::wlf)
    o << "C1 = " << num(s.shift.c1) << "\nC2 = " << num(s.shift.c2) << "  # K\n";
  if (s.shift.horizontal == Horizontal::arrhenius)
    o << "activation_energy = " << num(s.shift.activation_energy) << "  # J/mol\n";
  o << "vertical = \"" << to_string(s.shift.vertical) << "\"\n";
  if (s.shift.vertical == Vertical::fitted) o << "beta = " << num(s.shift.beta) << "  # 1/K\n";
  return o.str();
}

}  // namespace trackdyn::temperature
