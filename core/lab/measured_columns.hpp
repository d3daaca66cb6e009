// The names and units the measured-data readers recognise, in one place: the column names of
// measured tables (trackdyn's SI names and the headers DMA and servo-hydraulic software write) and
// of time histories, and the units people write, each with its factor to SI. The README section
// "Recognised column names and units" is this table in words (a test checks that every name and
// unit here appears there).
//
// A header cell is read as NAME + UNIT in one of three spellings, case-insensitive in the name:
//   "Storage modulus (MPa)", "E' [MPa]"   unit in parentheses or brackets
//   "k_eq_N_per_m2", "preload_kN"         trackdyn's SI style: NAME_UNIT, "_per_" for "/"
//   "Angular Frequency", "tan(delta)"     no unit: the name's default (Hz, rad/s, tan delta: 1) or none
// Names are compared after lower-casing and folding '_', '-' and runs of blanks into one blank
// (so "Storage_Modulus" = "storage modulus"); primes may be ', ′, '' or ″ or "; δ and ω may be
// written as such or as delta, omega. Units are compared after dropping blanks, '_', '*', '^',
// '·', '.', '°' and "deg" before C or F, with "_per_" read as '/', ² as 2 and µ or μ as u
// ("N·s/m" = "Ns/m", "°C" = "C", "N/m^2" = "N/m2"); exactly first, then ignoring case when that
// is unambiguous ("mpa" = MPa; "mn" is refused: mN or MN?).
//
// SI value = factor x value + offset (offset only for temperatures, to deg C).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace trackdyn::lab {

/// What a unit measures; the SI unit of each is in si_unit().
enum class Dimension {
  time,                  ///< s
  frequency,             ///< Hz (rad/s converts with 1/(2 pi))
  temperature,           ///< deg C
  force,                 ///< N
  length,                ///< m
  strain,                ///< m/m
  ratio,                 ///< 1 (tan delta)
  stress,                ///< Pa (moduli, stress amplitudes)
  stiffness,             ///< N/m (per sample)
  stiffness_per_length,  ///< N/m^2
  damping,               ///< N s/m (per sample)
  damping_per_length,    ///< N s/m^2
};

struct Unit {
  Dimension dimension;
  const char* name;  ///< the spelling listed (normalised: see above)
  double factor;     ///< SI = factor x value + offset
  double offset = 0.0;
};

/// Every unit recognised.
[[nodiscard]] const std::vector<Unit>& units();
/// The SI unit of a dimension, as written in messages ("N/m^2").
[[nodiscard]] const char* si_unit(Dimension d);
/// What a dimension is, in words ("a stiffness per sample").
[[nodiscard]] const char* dimension_name(Dimension d);
/// The normalised spelling of a unit text (see above).
[[nodiscard]] std::string normalise_unit(std::string_view text);

/// The unit `text` names among `dimensions`; on failure, nullopt and `why` says what is wrong
/// ("'mn' is ambiguous: mN or MN", "'furlong' is not a unit of a force; known: N, kN, ...").
[[nodiscard]] std::optional<Unit> find_unit(std::string_view text, std::span<const Dimension> dimensions,
                                            std::string* why = nullptr);
/// "N, kN, MN, ..." of a dimension, for messages.
[[nodiscard]] std::string unit_list(Dimension d);
/// "x 1000", "x 0.001", "/ (2 pi)", "- 273.15", "(F - 32) x 5/9": the conversion to SI in words.
[[nodiscard]] std::string conversion_text(const Unit& u);

/// The quantities of measured tables and time histories.
enum class Quantity {
  frequency,
  temperature,
  preload,             ///< the static force on the sample as the lab labelled it
  measured_preload,    ///< the mean force measured
  nominal_preload,     ///< a label, besides a measured preload column
  amplitude,           ///< force (N) or displacement (m) amplitude, by its unit
  measured_amplitude,  ///< the amplitude measured
  nominal_amplitude,   ///< a label
  strain_amplitude,
  stress_amplitude,
  k_eq,
  c_eq,
  k_storage,
  k_loss,
  storage_modulus,
  loss_modulus,
  complex_modulus,  ///< |E*| or |G*|
  tan_delta,
  time,          ///< histories
  force,         ///< histories
  displacement,  ///< histories
};

/// Where a name is recognised.
enum class Context { table, history };

struct ColumnName {
  Context context;
  Quantity quantity;
  const char* name;  ///< normalised (lower case, single blanks)
  std::vector<Dimension> dimensions;
  const char* default_unit;  ///< when the header names none; nullptr: the unit must be stated or declared
  char mode = 0;             ///< moduli: 'E' (normal), 'G' (shear), 0 (not said)
};

/// Every column name recognised.
[[nodiscard]] const std::vector<ColumnName>& column_names();
/// trackdyn's own SI names of a context (the names "did you mean" proposes first).
[[nodiscard]] const std::vector<std::string>& si_column_names(Context c);
/// The normalised spelling of a column name.
[[nodiscard]] std::string normalise_name(std::string_view text);
/// What a quantity is, in words ("storage modulus").
[[nodiscard]] const char* quantity_name(Quantity q);

/// A header cell split into a recognised name and its unit.
struct HeaderCell {
  std::string text;  ///< as written
  const ColumnName* column = nullptr;
  std::string unit_text;      ///< as written ("" when none)
  std::optional<Unit> unit;   ///< resolved from the header, or the name's default
  bool unit_default = false;  ///< the unit is the name's default (the header named none)
  std::string unit_problem;   ///< why unit_text was not recognised ("" when fine or absent)
};

/// Read a header cell; column == nullptr when no spelling names a known quantity of `context`.
[[nodiscard]] HeaderCell parse_header_cell(std::string_view text, Context context);

}  // namespace trackdyn::lab
