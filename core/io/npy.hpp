// NumPy .npy files of a result table (format version 1.0, NumPy's "NEP 1: A simple file format
// for NumPy arrays"): little-endian float64 ('<f8'), C order, shape (rows, columns). numpy reads
// one with numpy.load(file); MATLAB with readNPY from the npy-matlab package. The header has a
// fixed length of 128 bytes (the data start at byte 128, 64-aligned), so the row count can be
// written when the file is closed; until then the header says 0 rows.
//
// Column names and units go in a sidecar FILE.json (FILE with ".json" appended):
//   {"format": "npy 1.0", "dtype": "<f8", "shape": [rows, columns],
//    "columns": ["time_s", "deflection_m", ...], "units": ["s", "m", ...]}
// where units[i] is the SI unit that the suffix of columns[i] names (column_unit below).
#pragma once

#include "io/buffered_file.hpp"
#include "io/table_writer.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace trackdyn::io {

class NpyWriter final : public TableWriter {
 public:
  /// Opens FILE (written only when close() succeeds completely: FILE.json last).
  NpyWriter(const std::filesystem::path& file, const std::vector<std::string>& columns);
  using TableWriter::row;
  /// Throws std::logic_error if values.size() is not the number of columns.
  void row(std::span<const double> values) override;
  /// Writes the pending rows, the row count into the header, closes FILE and writes FILE.json.
  void close() override;

 private:
  std::vector<std::string> columns_;
  BufferedFile file_;
  std::uint64_t rows_ = 0;
};

/// A whole .npy file of float64 in C order, as read back: data[r * columns + c].
struct NpyTable {
  std::size_t rows = 0, columns = 0;
  std::vector<double> data;
};

/// Reads a version 1.0 .npy file of '<f8' with a 2-D shape and fortran_order False (what
/// NpyWriter writes); throws std::runtime_error naming the file and what is not understood.
[[nodiscard]] NpyTable read_npy(const std::filesystem::path& file);

/// The SI unit named by a column's suffix: "time_s" -> "s", "velocity_m_per_s" -> "m/s",
/// "acceleration_m_per_s2" -> "m/s^2", "force_N" -> "N", "x_12.3000_m_N" -> "N", pitch "_rad",
/// "_rad_per_s", "_rad_per_s2"; "-" when the name ends in no unit this table knows.
[[nodiscard]] std::string column_unit(const std::string& column);

}  // namespace trackdyn::io
