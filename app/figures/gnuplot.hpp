// Drawing a figure from a gnuplot script written next to its data: results stay reproducible
// (the .gp file is kept; `gnuplot NAME.gp` in that folder redraws it) and gnuplot stays optional.
#pragma once

#include <filesystem>
#include <string>

namespace trackdyn::figures {

/// Write `script` to DIR/NAME.gp and, when `render` is set and gnuplot is installed, run it in
/// DIR. Returns true when gnuplot ran; false (with a warning unless `quiet`) when it is not
/// installed. Throws std::runtime_error (with gnuplot's output) when gnuplot fails.
bool render_gnuplot(const std::filesystem::path& dir, const std::string& name, const std::string& script,
                    bool render, bool quiet);

}  // namespace trackdyn::figures
