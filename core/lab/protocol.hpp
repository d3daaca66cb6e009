// Lab protocols: `trackdyn lab FILE --out DIR`. A TOML file names a law and a test matrix; every
// (preload, amplitude, frequency) combination is run on the virtual bench and the extracted
// quantities are written to DIR/table.csv (per unit length; the sample length in a header
// comment; readable by `trackdyn fit` as a measured table) with run.json. Its model_* columns are
// the law's own prediction of each test: harmonic_stiffness at the test's displacement amplitude
// when the law has one, else K* about the preload. Every key: sdk/README.md ("Lab and FRF keys").
//
//   [law]        law = "zener_preload", [law.parameters] ... (the law's schema)
//   [sample]     length (m, 0.75), mass (kg, 0: no rigid mass on top)
//   [protocol]   control ("force" | "displacement"), preloads (N), amplitudes (N or m),
//                frequencies (Hz), cycles (4), settle_cycles (6), steps_per_cycle (400),
//                preload_ramp (s, 1), preload_hold (s, 2)
#pragma once

#include "lab/harmonic_test.hpp"
#include "plugin/registry.hpp"
#include "scenario/scenario.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace trackdyn::lab {

struct LabProtocol {
  std::filesystem::path file;
  scenario::LawChoice law;
  HarmonicTest base;  ///< sample, control and numerics (preload/amplitude/frequency per case)
  std::vector<double> preloads, amplitudes, frequencies;
  nlohmann::json resolved;
};

/// Parse and validate; every error names file:line:column, key, value and the allowed range.
[[nodiscard]] LabProtocol load_lab_protocol(const std::filesystem::path& file,
                                            const plugin::Registry& registry);

/// Run every case into `out` (atomically) and return the number of cases.
std::size_t run_lab(const LabProtocol& protocol, const std::filesystem::path& out,
                    const std::string& command_line, bool quiet);

}  // namespace trackdyn::lab
