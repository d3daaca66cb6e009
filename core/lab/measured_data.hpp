// Measured data in, whatever the form: one table (.csv, .tsv, .txt: lab/measured_table.hpp), a
// tables index (.toml with [[table]] entries: one file per isotherm, as DMA software exports
// them) or a time-histories index (.toml with [[test]] entries: lab/measured_histories.hpp).
//
// Tables index (paths relative to the index; errors name file:line:column, the key, the allowed
// range, "did you mean" for unknown keys):
//
//   description = "free text"
//   [measured]
//   modulus_unit = "MPa"      # unit of every modulus column whose header names none
//   units = { "Loss Modulus" = "MPa" }   # unit of a column (header as written), over its header's
//   sample_length = 0.75      # m, optional: per unit length = per sample / sample_length
//   [measured.specimen]       # optional: how moduli become a stiffness (else the unit specimen)
//   mode = "compression"      # "shear" (thickness), "compression" or "tension" (length)
//   area = "2500 mm^2"        # m^2
//   length = "10 mm"          # m (compression, tension); thickness = ... for shear
//   shape_factor = 1.25       # optional, compression: S, with shape_factor_k = k: x (1 + 2 k S^2)
//   [[table]]
//   file = "foam_dma_-10C.csv"
//   temperature = -10.0       # deg C, when the file has no temperature column (optional)
//   preload = 6000.0          # N, when the file has no preload column (optional)
//
// Values with a dimension are a number in SI or a string "value unit" ("10 mm", "263.15 K",
// "6 kN", "4 in^2"), converted by the units of lab/measured_columns.hpp. A declaration given for
// one [[table]] is given for every one or for none (the table has one column per condition).
// Every file gives the same kind of columns (stiffness or moduli) and the same conditions; a
// row identical to a row of another file is refused as a copy. A unit declared in `units` or
// `modulus_unit` overrides the plausibility bounds of its column (kept, with a warning).
#pragma once

#include "input/reader.hpp"
#include "lab/measured_columns.hpp"
#include "lab/measured_table.hpp"

#include <filesystem>
#include <optional>
#include <string_view>

namespace trackdyn::lab {

/// Read a tables index and every table it names, into one table (points in file order; each
/// point's `source` is the index of its file in `sources`).
[[nodiscard]] MeasuredTable read_tables_index(const std::filesystem::path& file);

/// A measured table from `file`: ".csv", ".tsv", ".txt" a table (read_measured_table); ".toml"
/// a tables index ([[table]]) or a histories index ([[test]], extract_histories(file).table).
/// Anything else is an InputError.
[[nodiscard]] MeasuredTable read_measured_data(const std::filesystem::path& file);

/// Whether `file` is a time-histories index (a ".toml" with [[test]] entries, for
/// extract_histories): a caller that also wants the histories (loops) asks this first. Throws
/// input::InputError on a TOML syntax error.
[[nodiscard]] bool is_histories_index(const std::filesystem::path& file);

/// A value of an index with a dimension: a number in SI, or a string "value unit" in any unit of
/// `dimension` (power 2: an area, "mm^2" = (mm)^2), within [lower, upper] (SI). Absent: `fallback`
/// when given, else a missing-key error. Recorded in r.resolved as the SI value.
[[nodiscard]] double index_quantity(input::Reader& r, std::string_view key, Dimension dimension, int power,
                                    std::string_view doc, std::optional<double> fallback, double lower,
                                    double upper);

}  // namespace trackdyn::lab
