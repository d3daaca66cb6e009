// Buffered CSV writer: a header line, then rows of doubles, each with 10 significant digits
// (the text of printf's %.10g, written by std::to_chars; nan, inf, -inf as printf writes them).
// Throws std::runtime_error naming the file on any write failure (disk full, unwritable).
#pragma once

#include "io/buffered_file.hpp"
#include "io/table_writer.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace trackdyn::io {

class CsvWriter final : public TableWriter {
 public:
  /// `comments` are written first, each as a line starting with "# " (e.g. sample_length_m = 0.75).
  CsvWriter(const std::filesystem::path& file, const std::vector<std::string>& columns,
            const std::vector<std::string>& comments = {});
  using TableWriter::row;
  void row(std::span<const double> values) override;
  /// Flush and close; throws if anything failed.
  void close() override { file_.close(); }

 private:
  BufferedFile file_;
};

}  // namespace trackdyn::io
