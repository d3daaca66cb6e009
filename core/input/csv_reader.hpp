// The one reader of delimited text files (CSV, tab-separated): lines with their numbers, cells
// trimmed, '#' comment and blank lines skipped, and the one parser of a number in a cell. The
// readers of each file kind (measured tables and histories, irregularity profiles, force signals,
// result files) keep their own column checks and messages on top of it; every message starts with
// "FILE:LINE: " (at()), the convention of CSV data in docs/bad-inputs.md, and names the column.
#pragma once

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace trackdyn::input {

/// The number that the whole of `cell` is (strtod: locale "C" as the program runs it, decimal
/// point '.', exponents, "inf"/"nan"; subnormals are kept, never an exception), or nullopt for an
/// empty cell or one with anything after the number. The value may be non-finite: callers refuse
/// NaN/Inf with their own message.
[[nodiscard]] std::optional<double> parse_number(std::string_view cell);

/// One line of the file that is not blank and not a '#' comment.
struct CsvLine {
  std::size_t number = 0;          // 1-based line number in the file
  std::string text;                // the line, trimmed
  std::vector<std::string> cells;  // split at the separator, each trimmed
};

/// Reads `file` line by line (a '\r' before the newline is dropped). Owns its stream; not copyable.
class CsvReader {
 public:
  /// Opens `file`; `unreadable` is the message thrown (InputError) when it cannot be
  /// opened, "FILE: " + unreadable.
  CsvReader(const std::filesystem::path& file, std::string_view unreadable);
  CsvReader(const CsvReader&) = delete;
  CsvReader& operator=(const CsvReader&) = delete;

  /// The next line that is not blank and not a '#' comment, split at the separator; false at the end.
  bool next(CsvLine& line);
  /// The header: the first line that next() gives. Sets the separator: a tab when the header
  /// holds one (and detect_tab), else ','. False for a file without such a line. The '#' comment
  /// lines before it are kept in preamble().
  bool header(CsvLine& line, bool detect_tab = false);
  /// The '#' comment lines (trimmed) before the header, with their numbers; no cells.
  [[nodiscard]] const std::vector<CsvLine>& preamble() const { return preamble_; }

  [[nodiscard]] char separator() const { return separator_; }
  [[nodiscard]] const std::string& file() const { return file_; }
  /// Number of the last line read (blank and comment lines included; 0 before the first).
  [[nodiscard]] std::size_t line_number() const { return number_; }
  /// "FILE:LINE: ", the prefix of every message about line `line`.
  [[nodiscard]] std::string at(std::size_t line) const;

 private:
  std::string file_;
  std::ifstream in_;
  std::size_t number_ = 0;
  char separator_ = ',';
  std::vector<CsvLine> preamble_;
  bool read(CsvLine& line, bool keep_comments);
};

/// The column index of `name` in `header` (as written), or nullopt.
[[nodiscard]] std::optional<std::size_t> column_index(const std::vector<std::string>& header,
                                                      std::string_view name);

}  // namespace trackdyn::input
