#include "input/csv_reader.hpp"

#include "input/input_error.hpp"
#include "io/text.hpp"

#include <algorithm>
#include <cstdlib>

namespace trackdyn::input {

std::optional<double> parse_number(std::string_view cell) {
  if (cell.empty()) return std::nullopt;
  const std::string text(cell);  // strtod needs the terminating '\0'
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return std::nullopt;
  return v;
}

CsvReader::CsvReader(const std::filesystem::path& file, std::string_view unreadable)
    : file_(file.string()), in_(file) {
  if (!in_) throw InputError(file_ + ": " + std::string(unreadable));
}

std::string CsvReader::at(std::size_t line) const { return file_ + ":" + std::to_string(line) + ": "; }

bool CsvReader::read(CsvLine& line, bool keep_comments) {
  std::string raw;
  while (std::getline(in_, raw)) {
    ++number_;
    std::string t = io::trim(raw);
    if (t.empty()) continue;
    if (t[0] == '#') {
      if (keep_comments) preamble_.push_back({number_, std::move(t), {}});
      continue;
    }
    line.number = number_;
    line.cells = io::split(t, separator_);
    for (auto& c : line.cells) c = io::trim(c);
    line.text = std::move(t);
    return true;
  }
  return false;
}

bool CsvReader::next(CsvLine& line) { return read(line, false); }

bool CsvReader::header(CsvLine& line, bool detect_tab) {
  if (!read(line, true)) return false;
  if (detect_tab && line.text.find('\t') != std::string::npos) {
    separator_ = '\t';
    line.cells = io::split(line.text, separator_);
    for (auto& c : line.cells) c = io::trim(c);
  }
  return true;
}

std::optional<std::size_t> column_index(const std::vector<std::string>& header, std::string_view name) {
  const auto it = std::find(header.begin(), header.end(), name);
  if (it == header.end()) return std::nullopt;
  return static_cast<std::size_t>(it - header.begin());
}

}  // namespace trackdyn::input
