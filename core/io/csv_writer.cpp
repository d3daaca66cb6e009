#include "io/csv_writer.hpp"

#include "io/text.hpp"

namespace trackdyn::io {

CsvWriter::CsvWriter(const std::filesystem::path& file, const std::vector<std::string>& columns,
                     const std::vector<std::string>& comments)
    : file_(file) {
  std::string header;
  for (const auto& c : comments) header += "# " + c + "\n";
  for (std::size_t i = 0; i < columns.size(); ++i) header += (i ? "," : "") + columns[i];
  header += '\n';
  file_.write(header.data(), header.size());
}

void CsvWriter::row(std::span<const double> values) {
  // At most max_number_chars + 1 bytes per value ("-1.234567891e-300,").
  char* const start = file_.reserve(values.size() * (max_number_chars + 1));
  char* const end = start + values.size() * (max_number_chars + 1);
  char* p = start;
  for (std::size_t i = 0; i < values.size(); ++i) {
    p = number_chars(p, end, values[i], 10);
    *p++ = i + 1 < values.size() ? ',' : '\n';
  }
  file_.commit(static_cast<std::size_t>(p - start));
}

}  // namespace trackdyn::io
