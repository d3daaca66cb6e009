#include "io/text.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace trackdyn::io {

std::string trim(std::string_view s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string_view::npos) return "";
  const auto b = s.find_last_not_of(" \t\r");
  return std::string(s.substr(a, b - a + 1));
}

std::vector<std::string> split(std::string_view s, char sep) {
  std::vector<std::string> out;
  if (s.empty()) return out;
  std::size_t start = 0;
  while (true) {
    const auto end = s.find(sep, start);
    out.emplace_back(s.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return out;
}

std::vector<std::string> split_csv(std::string_view line) {
  std::vector<std::string> out = split(line, ',');
  for (auto& cell : out) cell = trim(cell);
  return out;
}

void write_text_file(const std::filesystem::path& file, std::string_view text) {
  std::ofstream o(file);
  o << text;
  o.close();
  if (!o) throw write_failed(file);
}

std::runtime_error write_failed(const std::filesystem::path& file) {
  const int e = errno;
  return std::runtime_error("write failed for " + file.string() + ": " +
                            (e ? std::strerror(e) : "I/O error") + " (disk full or not writable?)");
}

std::string number_text(double v, int significant_digits) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char b[max_number_chars];
  return {b, number_chars(b, b + sizeof b, v, significant_digits)};
}

char* number_chars(char* first, char* last, double v, int significant_digits) {
  // C++20 [charconv.to.chars]: with a precision, the text is printf's in the "C" locale.
  const auto r = std::to_chars(first, last, v, std::chars_format::general, significant_digits);
  if (r.ec != std::errc()) throw std::logic_error("number_chars: the buffer is too small");
  return r.ptr;
}

std::string round_trip_text(double v) {
  char b[40];
  const auto r = std::to_chars(b, b + sizeof b, v);
  return {b, r.ptr};
}

}  // namespace trackdyn::io
