// The summary of a sweep, from its results folder alone (DIR/sweep.json and the cases on
// disk), so it can be built by the process that ran the cases or afterwards by `--collect`:
//
//   DIR/summary.csv   one row per case in definition order: case (number), id, status ("ok",
//                     "failed" or "missing": not run yet), variant (when the file has variants),
//                     the axis values (columns named key path + SI unit, e.g.
//                     vehicle.speed_m_per_s; empty where an axis does not apply), every metric of
//                     the cases' summary.json (SI units in the names), then error (the message of
//                     a failed case). Written atomically.
//   DIR/figures/      metrics_vs_<axis>.png: every metric against each numeric axis, one line per
//                     combination of the other axes (and variant); history_<file>_<column>.png:
//                     the chosen time histories of the chosen cases overlaid against time. Each
//                     with its gnuplot script (.gp) and data (.dat): `gnuplot NAME.gp` in that
//                     folder redraws it.
#pragma once

#include <filesystem>
#include <string>

namespace trackdyn::sweep {

struct CollectResult {
  std::size_t ok = 0, failed = 0, missing = 0;
  std::size_t figures = 0;  ///< PNG files drawn
};

/// Build summary.csv and the figures (drawn with gnuplot when `render`; scripts always written).
/// Throws std::runtime_error when DIR holds no sweep (no readable sweep.json).
CollectResult collect(const std::filesystem::path& dir, bool render, bool quiet);

}  // namespace trackdyn::sweep
