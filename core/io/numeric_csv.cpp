#include "io/numeric_csv.hpp"

#include "io/text.hpp"
#include "scenario/input_error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>

namespace trackdyn::io {

std::map<std::string, std::vector<double>> read_numeric_csv(const std::filesystem::path& file,
                                                            const std::vector<std::string>& required,
                                                            const std::vector<std::string>& optional,
                                                            const std::string& what, std::size_t min_rows) {
  const std::string f = file.string();
  std::ifstream in(file);
  if (!in) throw scenario::InputError(f + ": cannot read the " + what + ": the file could not be opened");
  auto at = [&](long row) { return f + ":" + std::to_string(row) + ": "; };
  std::string allowed;
  for (const auto& c : required) allowed += (allowed.empty() ? "" : ",") + c;
  for (const auto& c : optional) allowed += "[," + c + "]";
  std::string line;
  long row = 0;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++row;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    header = split_csv(t);
    break;
  }
  if (header.empty())
    throw scenario::InputError(f + ": the " + what + " has no header line (expected " + allowed + ")");
  for (const auto& h : header)
    if (std::find(required.begin(), required.end(), h) == required.end() &&
        std::find(optional.begin(), optional.end(), h) == optional.end())
      throw scenario::InputError(at(row) + "column '" + h + "' is not one of the " + what + "'s columns " +
                                 allowed + " (SI units, named as listed)");
  for (const auto& r : required)
    if (std::find(header.begin(), header.end(), r) == header.end())
      throw scenario::InputError(at(row) + "the " + what + " needs a column '" + r +
                                 "' (columns: " + allowed + ")");
  std::map<std::string, std::vector<double>> out;
  for (const auto& h : header) {
    if (out.count(h)) throw scenario::InputError(at(row) + "column '" + h + "' appears twice");
    out[h];
  }
  const std::string& key = required.front();
  while (std::getline(in, line)) {
    ++row;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const auto cells = split_csv(t);
    if (cells.size() != header.size())
      throw scenario::InputError(at(row) + std::to_string(cells.size()) + " values, expected " +
                                 std::to_string(header.size()) + " (" + allowed + ")");
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const char* b = cells[c].c_str();
      char* e = nullptr;
      const double v = std::strtod(b, &e);
      if (e == b || *e != '\0')
        throw scenario::InputError(at(row) + "column '" + header[c] + "': '" + cells[c] +
                                   "' is not a number");
      if (!std::isfinite(v))
        throw scenario::InputError(at(row) + "column '" + header[c] + "': '" + cells[c] + "' is not finite");
      auto& col = out[header[c]];
      if (header[c] == key && !col.empty() && !(v > col.back()))
        throw scenario::InputError(at(row) + "column '" + key + "': " + cells[c] +
                                   " does not increase (previous row " + number_text(col.back()) +
                                   "); the values must be strictly increasing");
      col.push_back(v);
    }
  }
  if (out[key].size() < min_rows)
    throw scenario::InputError(f + ": the " + what + " has " + std::to_string(out[key].size()) +
                               " rows; at least " + std::to_string(min_rows) + " are needed");
  return out;
}

}  // namespace trackdyn::io
