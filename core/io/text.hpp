// Small text helpers shared by the readers and writers: trimming, splitting CSV lines and
// '|'-separated choice lists (a plugin schema's `choices`), writing a whole text file.
#pragma once

#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace trackdyn::io {

/// `s` without leading and trailing blanks, tabs and carriage returns.
[[nodiscard]] std::string trim(std::string_view s);
/// Cells of one CSV line (no quoting), each trimmed; a trailing ',' gives a last empty cell.
[[nodiscard]] std::vector<std::string> split_csv(std::string_view line);
/// Items of `s` separated by `sep` (an empty string gives no items).
[[nodiscard]] std::vector<std::string> split(std::string_view s, char sep);
/// The error of a failed write to `file`: "write failed for FILE: <errno text> (disk full or not
/// writable?)" (errno as the failed call left it).
[[nodiscard]] std::runtime_error write_failed(const std::filesystem::path& file);
/// Write `text` to `file` (replacing it); throws write_failed(file) on failure.
void write_text_file(const std::filesystem::path& file, std::string_view text);
/// Text of a number for CSV, reports and messages: %.<significant_digits>g (nan, inf, -inf).
/// The one formatter of numbers in text: messages use 4 or 6 digits, files 10.
[[nodiscard]] std::string number_text(double v, int significant_digits = 10);
/// The most characters number_chars writes (sign, 17 digits, point, exponent "e-308").
inline constexpr std::size_t max_number_chars = 32;
/// The text of printf's %.<significant_digits>g (1 <= significant_digits <= 17) written to
/// [first, last) by std::to_chars without allocating (NaN as "nan" or "-nan", "inf", "-inf", as
/// glibc's printf); returns the end of the text. Needs last - first >= max_number_chars.
char* number_chars(char* first, char* last, double v, int significant_digits);
/// The shortest text that reads back to the same double (std::to_chars; valid TOML for finite v).
[[nodiscard]] std::string round_trip_text(double v);

}  // namespace trackdyn::io
