// The recognised column names and units: header cells split into name and unit in every documented
// spelling, unit factors equal to their definitions, ambiguous and unknown units refused with the
// reason, and the README's table lists every name and unit of the code's table.
#include "lab/measured_columns.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <set>
#include <string>

using namespace trackdyn;
using lab::Context;
using lab::Dimension;
using lab::Quantity;

namespace {

// SI value of `value` in the unit of `cell` (history or table context).
double si(const std::string& cell, double value, Context c = Context::table) {
  const auto h = lab::parse_header_cell(cell, c);
  REQUIRE(h.column != nullptr);
  REQUIRE(h.unit.has_value());
  return h.unit->factor * value + h.unit->offset;
}

// The backticked tokens of the README section `title` (up to the next heading).
std::set<std::string> readme_tokens(const std::string& title) {
  std::ifstream in(TRACKDYN_SOURCE_DIR "/README.md");
  std::string line, text;
  bool inside = false;
  while (std::getline(in, line)) {
    if (line.rfind("#", 0) == 0) {
      if (inside) break;
      inside = line.find(title) != std::string::npos;
      continue;
    }
    if (inside) text += line + "\n";
  }
  std::set<std::string> tokens;
  for (std::size_t a = text.find('`'); a != std::string::npos; a = text.find('`', a + 1)) {
    const std::size_t b = text.find('`', a + 1);
    if (b == std::string::npos) break;
    std::string t = text.substr(a + 1, b - a - 1);
    for (std::size_t p = t.find("\\|"); p != std::string::npos; p = t.find("\\|")) t.erase(p, 1);
    tokens.insert(t);
    a = b;
  }
  return tokens;
}

}  // namespace

TEST_CASE("measured columns: header cells are read in the three spellings, units in SI") {
  // Parentheses, brackets, the SI style after an underscore, and the name alone (its default).
  {
    const auto h = lab::parse_header_cell("Storage modulus (MPa)", Context::table);
    REQUIRE(h.column);
    CHECK(h.column->quantity == Quantity::storage_modulus);
    CHECK(h.column->mode == 0);
    CHECK(h.unit->factor == 1e6);
  }
  {
    const auto h = lab::parse_header_cell("E' [MPa]", Context::table);
    REQUIRE(h.column);
    CHECK(h.column->quantity == Quantity::storage_modulus);
    CHECK(h.column->mode == 'E');
  }
  {
    const auto h = lab::parse_header_cell("G'' (Pa)", Context::table);
    REQUIRE(h.column);
    CHECK(h.column->quantity == Quantity::loss_modulus);
    CHECK(h.column->mode == 'G');
    CHECK(lab::parse_header_cell("E\" (kPa)", Context::table).column->quantity == Quantity::loss_modulus);
    CHECK(lab::parse_header_cell("E\xE2\x80\xB3 (kPa)", Context::table).column->quantity ==
          Quantity::loss_modulus);
  }
  {
    const auto h = lab::parse_header_cell("tan(delta)", Context::table);
    REQUIRE(h.column);
    CHECK(h.column->quantity == Quantity::tan_delta);
    CHECK(h.unit_default);
    CHECK(lab::parse_header_cell("tan \xCE\xB4", Context::table).column->quantity == Quantity::tan_delta);
  }
  // Angular frequency: 2 pi rad/s is 1 Hz, with or without the unit in the header.
  CHECK(si("Angular Frequency (rad/s)", 2.0 * M_PI) == doctest::Approx(1.0).epsilon(1e-15));
  CHECK(si("Angular Frequency", 2.0 * M_PI) == doctest::Approx(1.0).epsilon(1e-15));
  CHECK(lab::parse_header_cell("Angular Frequency", Context::table).unit_default);
  CHECK(si("Frequency (Hz)", 3.0) == 3.0);
  CHECK(si("frequency_Hz", 3.0) == 3.0);
  // Temperatures to deg C: water boils at 100 C = 373.15 K = 212 F.
  CHECK(si("Temperature (\xC2\xB0"
           "C)",
           100.0) == 100.0);
  CHECK(si("Temperature (K)", 373.15) == doctest::Approx(100.0).epsilon(1e-14));
  CHECK(si("Temp [degF]", 212.0) == doctest::Approx(100.0).epsilon(1e-14));
  CHECK(si("temperature_C", -10.0) == -10.0);
  // Strain in % and m/m; a strain named without a unit has none (it must be stated).
  CHECK(si("Oscillation strain (%)", 0.5) == doctest::Approx(0.005).epsilon(1e-15));
  CHECK(si("strain_amplitude_m_per_m", 0.005) == 0.005);
  CHECK_FALSE(lab::parse_header_cell("Strain", Context::table).unit.has_value());
  // Stiffness and damping per sample or per unit length, by the unit.
  {
    const auto h = lab::parse_header_cell("k_eq_N_per_m2", Context::table);
    REQUIRE(h.column);
    CHECK(h.column->quantity == Quantity::k_eq);
    CHECK(h.unit->dimension == Dimension::stiffness_per_length);
    CHECK(lab::parse_header_cell("k_eq_N_per_m", Context::table).unit->dimension == Dimension::stiffness);
    CHECK(lab::parse_header_cell("c_eq_Ns_per_m2", Context::table).unit->dimension ==
          Dimension::damping_per_length);
    CHECK(lab::parse_header_cell("c_eq (N\xC2\xB7s/m)", Context::table).unit->dimension ==
          Dimension::damping);
  }
  CHECK(si("k_eq_kN_per_mm", 1.0) == 1e6);
  CHECK(si("preload_kN", 6.0) == 6000.0);
  CHECK(si("Static Load (lbf)", 1.0) == 4.4482216152605);  // the pound-force, exactly
  CHECK(si("amplitude_mm", 0.1) == doctest::Approx(1e-4).epsilon(1e-15));
  CHECK(lab::parse_header_cell("amplitude_mm", Context::table).unit->dimension == Dimension::length);
  CHECK(lab::parse_header_cell("amplitude_kN", Context::table).unit->dimension == Dimension::force);
  CHECK(si("Mean force (kip)", 1.0) == doctest::Approx(4448.2216152605).epsilon(1e-15));
  // Histories: the same spellings, history names only.
  CHECK(si("Force [lbf]", 2.0, Context::history) == 2.0 * 4.4482216152605);
  CHECK(si("Displacement (in)", 1.0, Context::history) == 0.0254);
  CHECK(si("time_ms", 5.0, Context::history) == doctest::Approx(5e-3).epsilon(1e-15));
  CHECK(si("Stroke (\xC2\xB5m)", 7.0, Context::history) == doctest::Approx(7e-6).epsilon(1e-15));
  CHECK(lab::parse_header_cell("force_N", Context::table).column == nullptr);
  CHECK(lab::parse_header_cell("frequency_Hz", Context::history).column == nullptr);
}

TEST_CASE("measured columns: unit factors are their definitions") {
  // psi = lbf / in^2 = 4.4482216152605 N / (0.0254 m)^2 = 6894.757293168361 Pa (NIST SP 811).
  const Dimension stress[] = {Dimension::stress};
  CHECK(lab::find_unit("psi", stress)->factor == doctest::Approx(6894.757293168361).epsilon(1e-15));
  CHECK(lab::find_unit("N/mm^2", stress)->factor == 1e6);  // = MPa
  CHECK(lab::find_unit("N/mm\xC2\xB2", stress)->factor == 1e6);
  const Dimension stiffness[] = {Dimension::stiffness};
  CHECK(lab::find_unit("lbf/in", stiffness)->factor == doctest::Approx(175.1268352464).epsilon(1e-12));
  CHECK(lab::find_unit("kN/mm", stiffness)->factor == 1e6);
  const Dimension damping[] = {Dimension::damping};
  CHECK(lab::find_unit("kN s/mm", damping)->factor == 1e6);
  CHECK(lab::find_unit("N*s/m", damping)->factor == 1.0);
  // Case is folded only when unambiguous.
  CHECK(lab::find_unit("mpa", stress)->factor == 1e6);
  const Dimension force[] = {Dimension::force};
  std::string why;
  CHECK_FALSE(lab::find_unit("mn", force, &why).has_value());
  CHECK(why.find("ambiguous: MN or mN") != std::string::npos);
  CHECK(lab::find_unit("MN", force)->factor == 1e6);
  CHECK(lab::find_unit("mN", force)->factor == 1e-3);
  CHECK_FALSE(lab::find_unit("furlong", force, &why).has_value());
  CHECK(why.find("not a unit of a force (known: N, kN") != std::string::npos);
  CHECK_FALSE(lab::find_unit("kg", force, &why).has_value());
  CHECK(why.find("kg is a mass") != std::string::npos);
}

TEST_CASE("measured columns: the README table lists every recognised name and unit") {
  const auto tokens = readme_tokens("Recognised column names and units");
  REQUIRE(tokens.size() > 50);
  std::set<std::string> names, units;
  for (const auto& t : tokens) names.insert(lab::normalise_name(t)), units.insert(lab::normalise_unit(t));
  for (const auto& c : lab::column_names()) {
    CAPTURE(c.name);
    CHECK(names.count(c.name) == 1);
  }
  for (const auto& u : lab::units()) {
    CAPTURE(u.name);
    CHECK(units.count(u.name) == 1);
  }
}
