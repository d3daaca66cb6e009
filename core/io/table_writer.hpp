// A streaming writer of a table of doubles with named columns (a result file): the CSV writer
// (io/csv_writer.hpp), the .npy writer (io/npy.hpp) and the recorders' anti-alias decimation
// (recorder/anti_alias.hpp) all take rows through this one interface. Column names carry their SI
// unit as a suffix (deflection_m, contact_force_N). A writer throws std::runtime_error naming its
// file on any write failure.
#pragma once

#include <initializer_list>
#include <span>

namespace trackdyn::io {

class TableWriter {
 public:
  virtual ~TableWriter() = default;
  /// One row: as many values as there are columns.
  virtual void row(std::span<const double> values) = 0;
  void row(std::initializer_list<double> values) {
    row(std::span<const double>(values.begin(), values.size()));
  }
  /// Write what is pending and close the file; throws if anything failed. Idempotent.
  virtual void close() = 0;
};

}  // namespace trackdyn::io
