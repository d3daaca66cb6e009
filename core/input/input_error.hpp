// Errors in user input: one message that says where (file:line:column or file:row), the key,
// what was found and what is allowed. what() is the whole message.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace trackdyn::input {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "file:line:column: " (or "file: " when the position is unknown).
[[nodiscard]] std::string location(const std::string& file, long line, long column);

/// Edit distance, for "did you mean".
[[nodiscard]] std::size_t edit_distance(std::string_view a, std::string_view b);
/// The closest candidate (distance <= max(2, |word|/3)), or "".
[[nodiscard]] std::string closest(std::string_view word, const std::vector<std::string>& candidates);

}  // namespace trackdyn::input
