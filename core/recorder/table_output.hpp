// How a recorder writes its table ([output] of a scenario): the file format, the steps between
// rows (record_every) and the anti-alias decimation of sample_rate (recorder/anti_alias.hpp).
//   format      csv (default): FILE.csv, 10 significant digits (io/csv_writer.hpp)
//               npy: FILE.npy, float64, with FILE.npy.json naming columns and units (io/npy.hpp)
//   every       a row every n-th step, the step's values as they are (no filter)
//   decimation  M >= 2: every step's row goes through the anti-alias FIR filter and every M-th
//               filtered row is written (then every = 1); 1: no filter
#pragma once

#include "io/table_writer.hpp"

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace trackdyn::recorder {

enum class FileFormat { csv, npy };

struct TableOutput {
  TableOutput() = default;
  /// Plain subsampling in CSV (what a recorder's `every` argument always meant).
  TableOutput(std::size_t every_steps) : every(every_steps) {}  // NOLINT(google-explicit-constructor)
  TableOutput(FileFormat file_format, std::size_t every_steps, std::size_t decimation_factor)
      : format(file_format), every(every_steps), decimation(decimation_factor) {}
  FileFormat format = FileFormat::csv;
  std::size_t every = 1;
  std::size_t decimation = 1;
};

/// The file extension of `format`: ".csv" or ".npy".
[[nodiscard]] const char* extension(FileFormat format);

/// Opens DIR/STEM<extension> for `columns` as `output` says (decimated when decimation > 1).
[[nodiscard]] std::unique_ptr<io::TableWriter> open_table(const std::filesystem::path& dir,
                                                          const std::string& stem,
                                                          const std::vector<std::string>& columns,
                                                          const TableOutput& output);

}  // namespace trackdyn::recorder
