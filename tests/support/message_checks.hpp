// Assertions on message text shared by the bad-input tests.
#pragma once

#include "input/input_error.hpp"

#include <doctest/doctest.h>

#include <functional>
#include <string>

// The operands are evaluated once, before the assertion: doctest stringifies the message lazily,
// and a helper that fails an assertion while being stringified would deadlock doctest's reporter.
#define CHECK_CONTAINS(text, part)                                                      \
  do {                                                                                  \
    const std::string td_text_ = (text);                                                \
    const std::string td_part_ = (part);                                                \
    CHECK_MESSAGE(td_text_.find(td_part_) != std::string::npos,                         \
                  "message:\n  " << td_text_ << "\ndoes not contain:\n  " << td_part_); \
  } while (false)
#define CHECK_STARTS_WITH(text, prefix)                                                      \
  do {                                                                                       \
    const std::string td_text_ = (text);                                                     \
    const std::string td_prefix_ = (prefix);                                                 \
    CHECK_MESSAGE(td_text_.rfind(td_prefix_, 0) == 0,                                        \
                  "message:\n  " << td_text_ << "\ndoes not start with:\n  " << td_prefix_); \
  } while (false)

namespace trackdyn::testing {

/// The message of the input::InputError that `f` throws, or "(no error)".
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const input::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace trackdyn::testing
