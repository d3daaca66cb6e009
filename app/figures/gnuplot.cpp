#include "figures/gnuplot.hpp"

#include "io/text.hpp"

#include <spdlog/spdlog.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace trackdyn::figures {

bool render_gnuplot(const std::filesystem::path& dir, const std::string& name, const std::string& script,
                    bool render, bool quiet) {
  io::write_text_file(dir / (name + ".gp"), script);
  if (!render) return false;
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) {
    if (!quiet) spdlog::warn("gnuplot not found; {}.gp written, the figure is not drawn", name);
    return false;
  }
  const std::filesystem::path log = dir / (name + ".gnuplot.log");
  const std::string cmd =
      "cd '" + dir.string() + "' && gnuplot '" + name + ".gp' > '" + log.filename().string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  std::ostringstream output;
  output << std::ifstream(log).rdbuf();
  std::filesystem::remove(log);
  if (status != 0)
    throw std::runtime_error("gnuplot failed on " + (dir / (name + ".gp")).string() + ": " + output.str());
  return true;
}

}  // namespace trackdyn::figures
