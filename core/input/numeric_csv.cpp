#include "input/numeric_csv.hpp"

#include "input/csv_reader.hpp"
#include "input/input_error.hpp"
#include "io/text.hpp"

#include <algorithm>
#include <cmath>

namespace trackdyn::input {

std::map<std::string, std::vector<double>> read_numeric_csv(const std::filesystem::path& file,
                                                            const std::vector<std::string>& required,
                                                            const std::vector<std::string>& optional,
                                                            const std::string& what, std::size_t min_rows) {
  CsvReader csv(file, "cannot read the " + what + ": the file could not be opened");
  const std::string& f = csv.file();
  std::string allowed;
  for (const auto& c : required) allowed += (allowed.empty() ? "" : ",") + c;
  for (const auto& c : optional) allowed += "[," + c + "]";
  CsvLine line;
  if (!csv.header(line))
    throw InputError(f + ": the " + what + " has no header line (expected " + allowed + ")");
  const std::vector<std::string> header = line.cells;
  const std::string at_header = csv.at(line.number);
  for (const auto& h : header)
    if (std::find(required.begin(), required.end(), h) == required.end() &&
        std::find(optional.begin(), optional.end(), h) == optional.end())
      throw InputError(at_header + "column '" + h + "' is not one of the " + what + "'s columns " + allowed +
                       " (SI units, named as listed)");
  for (const auto& r : required)
    if (std::find(header.begin(), header.end(), r) == header.end())
      throw InputError(at_header + "the " + what + " needs a column '" + r + "' (columns: " + allowed + ")");
  std::map<std::string, std::vector<double>> out;
  for (const auto& h : header) {
    if (out.count(h)) throw InputError(at_header + "column '" + h + "' appears twice");
    out[h];
  }
  const std::string& key = required.front();
  while (csv.next(line)) {
    const auto& cells = line.cells;
    const std::string at = csv.at(line.number);
    if (cells.size() != header.size())
      throw InputError(at + std::to_string(cells.size()) + " values, expected " +
                       std::to_string(header.size()) + " (" + allowed + ")");
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const auto v = parse_number(cells[c]);
      if (!v) throw InputError(at + "column '" + header[c] + "': '" + cells[c] + "' is not a number");
      if (!std::isfinite(*v))
        throw InputError(at + "column '" + header[c] + "': '" + cells[c] + "' is not finite");
      auto& col = out[header[c]];
      if (header[c] == key && !col.empty() && !(*v > col.back()))
        throw InputError(at + "column '" + key + "': " + cells[c] + " does not increase (previous row " +
                         io::number_text(col.back()) + "); the values must be strictly increasing");
      col.push_back(*v);
    }
  }
  if (out[key].size() < min_rows)
    throw InputError(f + ": the " + what + " has " + std::to_string(out[key].size()) + " rows; at least " +
                     std::to_string(min_rows) + " are needed");
  return out;
}

}  // namespace trackdyn::input
