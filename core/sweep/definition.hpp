// Parameter sweeps: the [sweep] table of a scenario file and the cases it defines.
//
//   [sweep]
//   mode = "grid"            # "grid": every combination of the axes' values; "zip": the i-th
//                            # value of every axis (equal lengths); "random": `draws` cases
//   draws = 16               # random: number of cases (required)
//   seed = 1                 # random: generator seed (each axis draws from its own stream,
//                            # seeded by seed and its key, so reordering axes keeps the draws)
//   history = ["wheelset_0.csv:contact_force_N"]   # time histories overlaid in the figures
//   history_cases = [1, 4]   # 1-based case numbers (rows of summary.csv) shown there
//                            # (default: up to 6 cases evenly spread over the sweep)
//   [[sweep.axes]]
//   key = "vehicle.speed"    # key path of any scenario value ("foundation.parameters.x")
//   values = [20.0, 40.0]    # a list (any TOML values), or a range:
//   from = 20.0  to = 80.0  steps = 4  scale = "linear"   # ("log": geometric spacing)
//   lower = 20.0  upper = 80.0  # random mode: uniform draw ("log": log-uniform), or `values`
//   variants = ["nonlinear"] # only in these [[variants]] (default: all)
//
// A case is the base scenario, its variant (every [[variants]] entry is crossed with the axes)
// and an override layer holding one value per axis (scenario::load_case). Values keep the source
// positions of the sweep file, so a value outside its key's range or an unknown key path is
// reported at the sweep file's line:column with the key's own message. The case id is a content
// hash of the resolved scenario only (no axis names, order or variant name): renaming or
// reordering axes keeps finished cases, and two cases that resolve equal are run once.
#pragma once

#include "plugin/registry.hpp"
#include "scenario/scenario.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace trackdyn::sweep {

enum class Mode { grid, zip, random };

struct Axis {
  std::string key;                    ///< key path, e.g. "vehicle.speed"
  std::vector<std::string> variants;  ///< variants it applies to (empty: every variant)
  std::string unit;                   ///< SI unit of the key ("" when not a real value)
  std::string column;                 ///< summary.csv column: key + "_" + unit text
  [[nodiscard]] bool applies_to(const std::string& variant) const;
};

struct Case {
  std::size_t number = 0;  ///< 1-based, in definition order (the row of summary.csv)
  std::string variant;     ///< "" when the file has no variants
  nlohmann::json axes;     ///< axis key -> value, for the axes that apply to the variant
  std::string id;          ///< case_id() of the resolved scenario; "input-<hash>" when it did not load
  std::string error;       ///< the input error of this case's values ("" when it loaded)
  std::optional<scenario::Scenario> scenario;  ///< the validated scenario (when it loaded)
  double cost = 0.0;                           ///< estimated relative run time
};

struct History {
  std::string file;    ///< recorder file of a case, e.g. "probe_midspan.csv"
  std::string column;  ///< its column, e.g. "deflection_m"
};

struct Definition {
  std::filesystem::path file;
  std::string file_hash;  ///< FNV-1a 64 of the file's bytes
  Mode mode = Mode::grid;
  std::vector<Axis> axes;
  std::vector<std::string> variants;  ///< [[variants]] names (empty: none)
  std::vector<Case> cases;            ///< one per distinct id, in definition order
  std::size_t duplicates = 0;         ///< generated cases dropped as equal to an earlier one
  std::vector<History> history;
  std::vector<std::size_t> history_cases;  ///< 1-based case numbers
};

/// Parse the file, validate [sweep] and load every case (laws instantiated). Throws
/// input::InputError for a bad [sweep] table, and for case errors when no case of some
/// variant loads (its first error: a wrong key path, say); otherwise a case that does not load
/// (one bad value) keeps its error in Case::error and the others run.
[[nodiscard]] Definition load_definition(const std::filesystem::path& file, const plugin::Registry& registry);

/// The id of a case: 16 hex digits, FNV-1a 64 of the resolved scenario without its description
/// (free text) and variant name.
[[nodiscard]] std::string case_id(const scenario::Scenario& s);

/// "m/s" -> "m_per_s", "N/m^2" -> "N_per_m2", "-" or "" -> "" (for CSV column names).
[[nodiscard]] std::string unit_suffix(const std::string& unit);

/// The definition as stored in DIR/sweep.json (everything `--collect` needs).
[[nodiscard]] nlohmann::json to_json(const Definition& d);

}  // namespace trackdyn::sweep
