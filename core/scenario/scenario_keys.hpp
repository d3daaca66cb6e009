// The scenario keys, declared once (input/keys.hpp): every table of a scenario file with its keys'
// types, SI units, defaults, ranges and docs. The scenario reader (scenario.cpp) reads by these
// declarations, `trackdyn scenario-keys` lists them and docs/keys.md is generated from them.
#pragma once

#include "input/keys.hpp"

#include <cstddef>

namespace trackdyn::scenario {

/// The most cases a [sweep] may have (its `draws`, a grid's product of axis lengths).
inline constexpr std::size_t sweep_max_cases = 100000;

/// The scenario schema (kind "scenario"; the root table is the file's top level).
[[nodiscard]] const input::Schema& scenario_keys();

/// The keys of a table that holds a foundation law: law (plugin name), parameters (declared by
/// the law's plugin schema), temperature (temperature/shift_keys.hpp).
[[nodiscard]] const input::Key& law_key();
[[nodiscard]] const input::Key& parameters_key();

}  // namespace trackdyn::scenario
