#include "commands/plugin_commands.hpp"

#include "input/input_error.hpp"
#include "io/text.hpp"
#include "template_files.hpp"

#include <trackdyn/sdk/contract.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

#ifndef TRACKDYN_EXAMPLES_DIR
#define TRACKDYN_EXAMPLES_DIR ""
#endif
#ifndef TRACKDYN_EXAMPLE_SCENARIOS_DIR
#define TRACKDYN_EXAMPLE_SCENARIOS_DIR ""
#endif

namespace trackdyn::app {

namespace fs = std::filesystem;

namespace {

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void replace_all(std::string& s, const std::string& from, const std::string& to) {
  for (std::size_t pos = 0; (pos = s.find(from, pos)) != std::string::npos; pos += to.size())
    s.replace(pos, from.size(), to);
}

}  // namespace

namespace {

/// share/trackdyn/examples of an installed trackdyn, or "" in the build tree.
fs::path installed_examples() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "trackdyn" / "examples";
    if (fs::is_directory(installed, ec)) return installed;
  }
  return {};
}

}  // namespace

fs::path examples_folder() {
  const fs::path installed = installed_examples();
  return installed.empty() ? fs::path(TRACKDYN_EXAMPLES_DIR) : installed;
}

void new_plugin_project(const std::string& name, const fs::path& dir, const std::string& from) {
  const bool valid = !name.empty() && name.size() <= 64 &&
                     std::islower(static_cast<unsigned char>(name[0])) &&
                     std::all_of(name.begin(), name.end(), [](char c) {
                       return std::islower(static_cast<unsigned char>(c)) ||
                              std::isdigit(static_cast<unsigned char>(c)) || c == '_';
                     });
  if (!valid)
    throw input::InputError(
        "plugins new: '" + name +
        "' is not a law name: use lower-case letters, digits and '_', starting with a letter");
  std::error_code ec;
  if (fs::exists(dir, ec))
    throw input::InputError("plugins new: '" + dir.string() + "' exists; name a new folder with --dir");
  // The files: the template's, or (--from) the example's source, README and scenarios with the
  // template's CMakeLists.txt.
  std::vector<std::pair<std::string, std::string>> files;
  for (const auto& [file, text] : kTemplateFiles) {
    std::string out(text), fname(file);
    replace_all(out, "my_law", name);
    replace_all(fname, "my_law", name);
    if (from.empty() || fname == "CMakeLists.txt") files.emplace_back(fname, out);
  }
  if (!from.empty()) {
    const fs::path example = examples_folder() / from;
    if (!fs::is_regular_file(example / (from + ".cpp"), ec)) {
      std::string available;
      for (const auto& entry : fs::directory_iterator(examples_folder(), ec))
        if (fs::is_regular_file(entry.path() / (entry.path().filename().string() + ".cpp"), ec))
          available += " " + entry.path().filename().string();
      throw input::InputError("plugins new --from " + from + ": no example law '" + from + "' in " +
                              examples_folder().string() +
                              " (available:" + (available.empty() ? std::string(" none") : available) + ")");
    }
    const auto renamed = [&](std::string text) {
      replace_all(text, "trackdyn." + from, "example." + name);
      replace_all(text, from, name);
      return text;
    };
    files.emplace_back(name + ".cpp", renamed(read_text(example / (from + ".cpp"))));
    // Installed, the law's lab protocol and passage sit next to its source; in the build tree
    // they are in scenarios/laws/<law>/.
    const fs::path scenarios =
        installed_examples().empty() ? fs::path(TRACKDYN_EXAMPLE_SCENARIOS_DIR) / from : example;
    for (const auto& [source, target] : {std::pair<fs::path, std::string>{example / "README.md", "README.md"},
                                         {scenarios / "lab.toml", "lab.toml"},
                                         {scenarios / "passage.toml", "scenario.toml"}})
      if (fs::is_regular_file(source, ec)) files.emplace_back(target, renamed(read_text(source)));
  }
  const fs::path tmp = dir.string() + ".tmp-new";
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp);
  for (const auto& [fname, out] : files) {
    std::ofstream o(tmp / fname, std::ios::binary);
    o << out;
    o.close();
    if (!o) {
      fs::remove_all(tmp, ec);
      throw std::runtime_error("plugins new: cannot write " + (tmp / fname).string());
    }
  }
  fs::rename(tmp, dir);
}

int check_plugin_law(const plugin::Registry& registry, const std::string& name, const CheckRequest& request) {
  const plugin::Law& law = registry.find(name);
  const auto schema = law.schema();
  std::vector<double> values;
  std::vector<bool> given(schema.size(), false);
  for (const auto& s : schema) values.push_back(s.default_value);
  for (const auto& setting : request.settings) {
    const auto eq = setting.find('=');
    const std::string key = io::trim(setting.substr(0, eq)),
                      value = eq == std::string::npos ? "" : io::trim(setting.substr(eq + 1));
    std::size_t k = 0;
    while (k < schema.size() && key != schema[k].name) ++k;
    if (eq == std::string::npos || k == schema.size())
      throw input::InputError("--set '" + setting + "': expected KEY=VALUE with KEY a parameter of law '" +
                              name + "' (see `trackdyn plugins describe " + name + "`)");
    if (schema[k].kind == TD_PARAM_CHOICE) {
      const auto words = io::split(schema[k].choices ? schema[k].choices : "", '|');
      const auto it = std::find(words.begin(), words.end(), value);
      if (it == words.end())
        throw input::InputError("--set " + key + ": '" + value + "' is not one of " + schema[k].choices);
      values[k] = static_cast<double>(it - words.begin());
    } else {
      char* end = nullptr;
      values[k] = std::strtod(value.c_str(), &end);
      if (value.empty() || *end != '\0' || !std::isfinite(values[k]) || values[k] < schema[k].lower ||
          values[k] > schema[k].upper)
        throw input::InputError("--set " + key + ": '" + value + "' is not a number in [" +
                                std::to_string(schema[k].lower) + ", " + std::to_string(schema[k].upper) +
                                "] " + schema[k].unit);
    }
    given[k] = true;
  }
  for (std::size_t k = 0; k < schema.size(); ++k)
    if (schema[k].required && !given[k])
      throw input::InputError("law '" + name + "' needs a value for '" + schema[k].name + "' (" +
                              schema[k].unit + "): --set " + schema[k].name + "=VALUE");
  if (const auto violated = law.violated_relation(values))
    throw input::InputError("plugins check " + name + ": the values given " + *violated +
                            " (change them with --set)");
  sdk::ContractOptions options;
  const double us = request.u_scale;
  options.u_scale = us;
  if (request.cycles > 0) options.max_cycles = request.cycles;
  if (request.precondition_cycles >= 0) options.precondition_cycles = request.precondition_cycles;
  if (!request.frequencies.empty()) options.frequencies = request.frequencies;
  if (!request.static_deflections.empty() || !request.preloads.empty()) {
    options.static_deflections.clear();
    for (const double u0 : request.static_deflections) options.static_deflections.push_back(u0 / us);
    options.static_forces = request.preloads;
  }
  if (!request.amplitudes.empty()) {
    options.amplitude = request.amplitudes.front() / us;
    options.harmonic_amplitudes.clear();
    for (std::size_t i = 1; i < request.amplitudes.size(); ++i)
      options.harmonic_amplitudes.push_back(request.amplitudes[i] / us);
  } else if (law.has_harmonic_stiffness()) {
    options.harmonic_amplitudes = {0.05, 0.3, 1.0};  // the working range of an amplitude-dependent law
  }
  const sdk::ContractReport r = sdk::check_law(law.raw(), values, options);
  std::cout << "contract suite on law '" << name << "' (" << law.plugin().id << " " << law.plugin().version
            << ", " << law.plugin().file.filename().string() << "), u_scale = " << us << " m\n";
  std::cout << "  harmonic runs: amplitudes " << options.amplitude * us << " m";
  for (const double a : options.harmonic_amplitudes) std::cout << ", " << a * us << " m";
  if (!law.has_harmonic_stiffness() && !options.harmonic_amplitudes.empty())
    std::cout << " (the law has no harmonic_stiffness: only the first is run)";
  std::cout << "; frequencies";
  for (const double f : options.frequencies) std::cout << " " << f;
  std::cout << " Hz; static deflections";
  for (const double u0 : options.static_deflections) std::cout << " " << u0 * us;
  std::cout << " m; preloads";
  for (const double P : options.static_forces) std::cout << " " << P;
  std::cout << " N; up to " << options.max_cycles << " cycles per run after " << options.precondition_cycles
            << " preconditioning cycles\n";
  for (const auto& n : r.notes) std::cout << "  note: " << n << "\n";
  for (const auto& f : r.failures) std::cout << "  FAIL: " << f << "\n";
  std::cout << (r.ok() ? "PASS" : "FAIL") << ": " << r.failures.size() << " failed check(s)\n";
  return r.ok() ? 0 : 3;
}

}  // namespace trackdyn::app
