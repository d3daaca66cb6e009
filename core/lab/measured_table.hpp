// Measured lab tables in: one row per test condition, with the equivalent stiffness and damping,
// the storage and loss stiffness, or the moduli a lab (or DMA software) exported. Comma- or
// tab-separated text (the header's separator), '#' lines are comments:
//
//   # sample_length_m = 0.75          (required for per-sample columns)
//   frequency_Hz,preload_N,amplitude_N,k_eq_N_per_m,c_eq_Ns_per_m
//   1,6000,5000,4.86e7,4.42e5
//
//   Angular Frequency (rad/s)<TAB>Storage Modulus (MPa)<TAB>Loss Modulus (MPa)<TAB>Temperature (°C)
//   0.3<TAB>55.6<TAB>7.0<TAB>-10
//
// Column names and units: lab/measured_columns.hpp (trackdyn's SI names, DMA headers such as
// "E' [MPa]", "tan(delta)", "Oscillation strain (%)", and units N, kN, lbf, kip, mm, in, Pa, MPa,
// psi, ...), each converted to SI and the conversion recorded in MeasuredTable::conversions. A
// line right after the header whose cells are all units (no numbers) gives the units of the
// columns whose header names none.
//
// Conditions: a frequency (required: Hz or an angular frequency in rad/s); optionally a
// temperature, a preload (or a measured mean force, and a nominal label), an amplitude of force or
// displacement (or a strain or stress amplitude; measured and nominal as for the preload).
// Responses, one pair: k_eq + c_eq, k_storage + k_loss (c_eq = k_loss / w), storage + loss
// modulus, |E*| + tan delta (E' = |E*| cos delta, E'' = |E*| sin delta), or storage modulus + tan
// delta (E'' = E' tan delta). A modulus table that gives more of E', E'', |E*| and tan delta uses
// the first pair in that order; each further modulus column must agree with it on every row within
// 1 % of |E*| (else InputError naming the row), and MeasuredTable::conversions says it was checked.
//
// Everything becomes per unit length, SI: k_eq (N/m^2), c_eq = k_loss / w (N s/m^2), per unit
// length = per sample / sample_length. A modulus M (Pa) becomes a sample stiffness K = M A / t
// with a declared specimen (shear: K = G A / h; compression or tension: K = E A / l, compression
// times the shape-factor correction 1 + 2 k S^2 of Gent and Lindley, "The compression of bonded
// rubber blocks", when declared), then per unit length K / sample_length (default 1 m). Without a
// specimen the "unit specimen" convention holds (A = 1 m^2, thickness 1 m, sample length 1 m: k_eq
// in N/m^2 equals the modulus in Pa), and MeasuredTable::geometry says so. A strain amplitude
// becomes a displacement amplitude strain x thickness (m, force_amplitude = false), a stress
// amplitude a force amplitude stress x A (N).
//
// Measured and nominal conditions: `preload` and `amplitude` hold the measured mean force and
// amplitude wherever a column gives them (mean_force_N, measured_amplitude_N/_m), else the
// labelled value; `nominal_preload` / `nominal_amplitude` hold the labels (preload_N, amplitude_N,
// nominal_* columns, or an index's declaration) when the table gives both.
//
// Errors (input::InputError) name file:line, the column, the value and the fix: an empty
// file, a missing, unknown or repeated column (with "did you mean"), a unit that is not known or
// not stated where it must be (a modulus column whose unit is neither in its header nor declared
// is refused: moduli are never guessed), non-numeric, NaN/Inf, a non-positive frequency,
// duplicated rows (replicates of a condition with other values are kept) and implausible
// magnitudes, which name the likely unit mistake. Plausible: per unit length 1e5 < k_eq < 1e11
// N/m^2, 0 <= c_eq < 1e10 N s/m^2; moduli 1e3 < E', |E*| < 1e11 Pa, 0 <= E'' < 1e11 Pa, 0 <= tan
// delta < 10; conditions (when non-zero): 10 N <= |preload| <= 1e7 N (a measured mean force may be
// smaller), 1 N <= force amplitude <= 1e7 N, 1e-9 m <= displacement amplitude <= 0.05 m, 1e-7 <=
// strain <= 1, -100 <= temperature <= 200 deg C. A unit declared explicitly (TableDeclarations::
// units or modulus_unit) overrides a bound: the values are kept and MeasuredTable::warnings says so.
#pragma once

#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace trackdyn::lab {

struct MeasuredPoint {
  double frequency = 0.0;           ///< Hz
  std::optional<double> preload;    ///< N: the measured mean force where the data give it, else the label
  std::optional<double> amplitude;  ///< N (force_amplitude) or m: measured where given, else the label
  bool force_amplitude = true;
  std::optional<double> temperature;  ///< deg C
  double k_eq = 0.0;                  ///< N/m^2 (per unit length)
  double c_eq = 0.0;                  ///< N s/m^2 (per unit length)
  std::size_t row = 0;                ///< file row (1-based, header = 1); histories: the [[test]] index
  /// The labels a lab wrote (index or nominal column) where the data also give measured values.
  std::optional<double> nominal_preload, nominal_amplitude;
  std::size_t source = 0;  ///< index into MeasuredTable::sources: the file this row came from
};

struct MeasuredTable {
  std::filesystem::path file;
  std::optional<double> sample_length;  ///< m, when declared
  std::vector<MeasuredPoint> points;
  std::vector<std::filesystem::path> sources;  ///< every file read (one per isotherm with an index)
  std::string quantity = "stiffness";          ///< "stiffness" or "modulus": what the raw columns were
  std::string geometry;                        ///< how the columns became k_eq, c_eq per unit length
  std::vector<std::string> conversions;        ///< every unit conversion and derived column, in words
  std::vector<std::string> trimmed;            ///< histories: the window chosen per record and why
  std::vector<std::string> rejected;           ///< records or rows left out, with the reason
  std::vector<std::string> warnings;           ///< e.g. a harmonic fit of poor quality that was kept
};

/// How a modulus becomes a sample stiffness: K = M area / thickness x correction (N/m).
struct Specimen {
  std::string mode;        ///< "shear", "compression" or "tension"
  double area = 1.0;       ///< m^2, loaded area A
  double thickness = 1.0;  ///< m: shear thickness h, or the length l in compression or tension
  std::optional<double> shape_factor, shape_factor_k;  ///< S and k (compression): correction 1 + 2 k S^2
  [[nodiscard]] double correction() const {
    return shape_factor ? 1.0 + 2.0 * *shape_factor_k * *shape_factor * *shape_factor : 1.0;
  }
};

/// What is declared about a table besides its own text (by a tables index, lab/measured_data.hpp).
/// Each `*_at` is the "file:line:column: " of the declaration, for messages.
struct TableDeclarations {
  std::optional<double> sample_length;  ///< m
  std::string sample_length_at;
  std::optional<std::string> modulus_unit;  ///< of every modulus column whose header names no unit
  std::string modulus_unit_at;
  std::map<std::string, std::string> units;  ///< header cell as written -> unit; overrides the header
  std::map<std::string, std::string> units_at;
  std::optional<Specimen> specimen;
  std::string specimen_at;
  std::optional<double> temperature, preload;  ///< deg C, N: a condition of every row of the file
  std::string temperature_at, preload_at;
};

/// Read and validate a table; throws input::InputError with file:row and the fix.
[[nodiscard]] MeasuredTable read_measured_table(const std::filesystem::path& file,
                                                const TableDeclarations& declarations = {});

/// Append `text` to `list` unless it is there already (conversions repeat per file).
void add_unique(std::vector<std::string>& list, const std::string& text);

}  // namespace trackdyn::lab
