// `trackdyn plugins new NAME --dir DIR [--from LAW]` (a plugin project from the SDK template, or
// from the source of a built-in law) and `trackdyn plugins check NAME [--set KEY=VALUE ...]
// [--cycles N --amplitudes A,... --preloads P,... --static-deflections U,... --frequencies F,...]`
// (the law contract suite, trackdyn/sdk/contract.hpp, on a loaded law).
#pragma once

#include "plugin/registry.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace trackdyn::app {

/// Write the template into `dir` (which must not exist) with `my_law` renamed to `name`
/// ([a-z][a-z0-9_]*). With `from` (a built-in law, e.g. "bouc_wen"): its source and README from the
/// installed examples (share/trackdyn/examples/<law>/, or plugins/<law>/ of the source tree) with
/// the law renamed to `name` and its plugin id to "example.<name>", the template's CMakeLists.txt,
/// and the law's lab protocol and passage when it has them. Throws input::InputError for a bad
/// name, an existing folder or an unknown example.
void new_plugin_project(const std::string& name, const std::filesystem::path& dir,
                        const std::string& from = "");

/// The folder of the installed law examples (next to the executable when installed, else the
/// source tree's plugins/).
[[nodiscard]] std::filesystem::path examples_folder();

/// What `plugins check` runs (see contract.hpp ContractOptions): lengths in m, forces in N.
struct CheckRequest {
  std::vector<std::string> settings;       ///< "key=value", a CHOICE by its word
  double u_scale = 1e-3;                   ///< m
  int cycles = 0;                          ///< max cycles per harmonic run (0: the default)
  std::vector<double> amplitudes;          ///< m; the first is the base run (default: 1e-3 u_scale, and
                                           ///< for a law with harmonic_stiffness 0.05, 0.3, 1 u_scale too)
  std::vector<double> preloads;            ///< N on the support (force-controlled static states)
  std::vector<double> static_deflections;  ///< m (default 0, 1, 2.5 u_scale unless preloads are given)
  std::vector<double> frequencies;         ///< Hz (default 1, 10, 100)
  int precondition_cycles = -1;            ///< -1: the default
};

/// Run sdk::check_law on the law `name` with its defaults overridden by the request's settings.
/// Values outside the schema or violating a relation are refused (input::InputError). Prints the
/// notes and failures; returns 0 when the law passes, 3 when a check fails.
int check_plugin_law(const plugin::Registry& registry, const std::string& name, const CheckRequest& request);

}  // namespace trackdyn::app
