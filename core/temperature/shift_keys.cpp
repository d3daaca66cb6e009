#include "temperature/shift_keys.hpp"

#include "io/text.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace trackdyn::temperature {

const input::Table& keys() {
  using namespace input::declare;
  static const input::Table table{
      "temperature",
      "[....temperature] (in a law's table)",
      "the support's temperature and the time-temperature shift (the law's parameters are at reference)",
      {real("value", "deg C", "the support's temperature", required, -100.0, 300.0),
       word("shift", "horizontal shift a_T", {"wlf", "arrhenius", "none"}, "wlf"),
       real("reference", "deg C", "T_ref: the temperature of the law's parameters", required, -100.0, 300.0),
       word("vertical", "vertical shift b_T", {"none", "density", "fitted"}, "none"),
       real("C1", "-", "WLF constant C1", required, 1e-6, 1e3).only({"wlf"}),
       real("C2", "K", "WLF constant C2", required, 1e-6, 1e4).only({"wlf"}),
       real("activation_energy", "J/mol", "Arrhenius activation energy E_a", required, 1e-3, 1e7)
           .only({"arrhenius"}),
       real("beta", "1/K", "b_T = exp(beta (T - T_ref))", required, -1.0, 1.0).only({"fitted"})}};
  return table;
}

const input::Key& table_key() {
  static const input::Key key =
      input::declare::table("temperature", "the support's temperature and the time-temperature shift",
                            "temperature", input::declare::optional);
  return key;
}

std::optional<Setting> read_setting(input::Reader& law_table) {
  auto t = law_table.table(table_key());
  if (!t) return std::nullopt;
  const input::Table& k = keys();
  Setting s;
  s.value = t->real(k.key("value"));
  const std::string h = t->word(k.key("shift"));
  t->select(h);
  s.shift.horizontal = h == "wlf"         ? Horizontal::wlf
                       : h == "arrhenius" ? Horizontal::arrhenius
                                          : Horizontal::none;
  s.shift.reference = t->real(k.key("reference"));
  if (s.shift.horizontal == Horizontal::wlf) {
    s.shift.c1 = t->real(k.key("C1"));
    s.shift.c2 = t->real(k.key("C2"));
    if (!(s.value - s.shift.reference > -s.shift.c2))
      throw input::InputError(t->where("value") + "key '" + t->path("value") +
                              "' = " + io::number_text(s.value) +
                              " deg C: the WLF shift diverges at T <= reference - C2 = " +
                              io::number_text(s.shift.reference - s.shift.c2) +
                              " deg C; a temperature above that, or another shift (arrhenius)");
  } else if (s.shift.horizontal == Horizontal::arrhenius) {
    s.shift.activation_energy = t->real(k.key("activation_energy"));
  }
  const std::string v = t->word(k.key("vertical"));
  t->select(v);
  s.shift.vertical = v == "none" ? Vertical::none : v == "density" ? Vertical::density : Vertical::fitted;
  if (s.shift.vertical == Vertical::fitted) {
    s.shift.beta = t->real(k.key("beta"));
  }
  if (t->declaration() != nullptr)
    t->finish();
  else
    t->finish(k.names({h, v}));  // an undeclared law table (lab, frf, campaign)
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
