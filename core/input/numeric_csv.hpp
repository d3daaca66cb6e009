// A small numeric CSV table as the scenario's side files use it (a measured force signal, given
// initial fields): a header naming the columns, '#' comment lines, one row of finite numbers per
// line, the first column strictly increasing.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace trackdyn::input {

/// Columns by name. `required` must all be present (the first of them is the increasing key),
/// `optional` may be; any other column is refused, as are non-numeric or non-finite cells, rows of
/// the wrong width, a key that does not increase and fewer than `min_rows` rows. Errors are
/// InputError "FILE:LINE: ..." naming the column and the fix; `what` names the file's
/// purpose ("force signal").
[[nodiscard]] std::map<std::string, std::vector<double>> read_numeric_csv(
    const std::filesystem::path& file, const std::vector<std::string>& required,
    const std::vector<std::string>& optional, const std::string& what, std::size_t min_rows = 2);

}  // namespace trackdyn::input
