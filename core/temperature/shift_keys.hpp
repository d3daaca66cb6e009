// The scenario and lab-protocol keys of the host's time–temperature shift (temperature/shift.hpp):
// a `temperature` table inside a law table ([foundation], a zone, a protocol's [law]):
//
//   [foundation.temperature]
//   value = -10.0               # deg C: the support's temperature
//   shift = "wlf"               # "wlf" | "arrhenius" | "none" (default "wlf")
//   reference = 20.0            # deg C: T_ref of the law's parameters (required)
//   C1 = 8.86                   # - (wlf, required)
//   C2 = 101.6                  # K (wlf, required)
//   activation_energy = 1.2e5   # J/mol (arrhenius, required)
//   vertical = "none"           # "none" | "density" | "fitted" (default "none")
//   beta = 0.0                  # 1/K (vertical = "fitted", required)
//
// The law's parameters are those at T_ref; at `value` the law runs at reduced time t / a_T with its
// force scaled by b_T. Errors name file:line:column, the key and the allowed range; a WLF shift
// that diverges at `value` (value <= reference - C2) is refused at `value`.
#pragma once

#include "input/reader.hpp"
#include "temperature/shift.hpp"

#include <optional>
#include <string>

namespace trackdyn::temperature {

struct Setting {
  double value = 20.0;  ///< deg C
  Shift shift;
  [[nodiscard]] double a() const { return shift.a(value); }
  [[nodiscard]] double b() const { return shift.b(value); }
};

/// The declaration of the `temperature` table (input/keys.hpp; variants: the words of shift and
/// vertical) and of the key that holds it in a law table.
[[nodiscard]] const input::Table& keys();
[[nodiscard]] const input::Key& table_key();

/// Read `law_table`'s optional `temperature` sub-table; nullopt when absent.
[[nodiscard]] std::optional<Setting> read_setting(input::Reader& law_table);

/// The TOML text of a `temperature` table for `setting` (keys as above), without the header.
[[nodiscard]] std::string setting_toml(const Setting& setting);

}  // namespace trackdyn::temperature
