#include "plugin/registry.hpp"

#include "io/fnv1a.hpp"
#include "io/text.hpp"

#include <spdlog/spdlog.h>
#include <boost/dll/library_info.hpp>
#include <boost/dll/shared_library.hpp>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#ifndef TRACKDYN_BUILTIN_PLUGIN_DIR
#define TRACKDYN_BUILTIN_PLUGIN_DIR ""
#endif
#ifndef TRACKDYN_INSTALLED_PLUGIN_SUBDIR
#define TRACKDYN_INSTALLED_PLUGIN_SUBDIR "lib/trackdyn/plugins"
#endif

namespace trackdyn::plugin {

namespace fs = std::filesystem;

class LoadedLibrary {
 public:
  explicit LoadedLibrary(boost::dll::shared_library lib) : lib_(std::move(lib)) {}
  boost::dll::shared_library lib_;
};

namespace {

// Entry i of a plugin's law table: the stride is the plugin's td_law size (smaller for ABI 1.0).
const td_law* law_entry(const td_plugin* desc, int i) {
  return reinterpret_cast<const td_law*>(reinterpret_cast<const unsigned char*>(desc->laws) +
                                         static_cast<std::size_t>(i) * desc->law_struct_size);
}

// A host-sized copy of a (possibly shorter, older) td_law: members the plugin does not have are
// null, so the host reads only what the plugin wrote.
std::shared_ptr<const td_law> host_copy(const td_law& law) {
  auto copy = std::make_shared<td_law>();
  std::memcpy(copy.get(), &law, std::min<std::size_t>(law.struct_size, sizeof(td_law)));
  return copy;
}

// Non-empty, trimmed items of a `sep`-separated list.
std::vector<std::string> split_list(const char* text, char sep) {
  std::vector<std::string> out;
  if (text == nullptr) return out;
  for (const auto& item : io::split(text, sep))
    if (!io::trim(item).empty()) out.push_back(io::trim(item));
  return out;
}

std::vector<std::string> split_choices(const char* choices) {
  std::vector<std::string> out;
  if (choices == nullptr) return out;
  std::stringstream ss(choices);
  std::string item;
  while (std::getline(ss, item, '|')) out.push_back(item);
  return out;
}

/// A schema that contradicts itself is refused at load time, so every later error message can
/// trust it.
void check_schema(const fs::path& file, const td_law& law) {
  auto fail = [&](const std::string& what) {
    throw PluginError("plugin " + file.string() + ": law '" + law.name + "' has an invalid schema: " + what);
  };
  if (law.param_count < 0 || (law.param_count > 0 && law.params == nullptr))
    fail("param_count " + std::to_string(law.param_count) + " with no table");
  std::set<std::string> names;
  for (int i = 0; i < law.param_count; ++i) {
    const td_param_spec& p = law.params[i];
    if (p.name == nullptr || *p.name == '\0') fail("parameter " + std::to_string(i) + " has no name");
    const std::string n = p.name;
    if (!names.insert(n).second) fail("parameter '" + n + "' is declared twice");
    if (p.unit == nullptr || p.doc == nullptr) fail("parameter '" + n + "' has no unit or doc");
    if (p.kind == TD_PARAM_REAL) {
      if (std::isnan(p.lower) || std::isnan(p.upper) || p.lower > p.upper)
        fail("parameter '" + n + "' has bounds [" + io::number_text(p.lower, 6) + ", " +
             io::number_text(p.upper, 6) + "]");
      if (!p.required && !(p.default_value >= p.lower && p.default_value <= p.upper))
        fail("parameter '" + n + "' default " + io::number_text(p.default_value, 6) +
             " lies outside its bounds [" + io::number_text(p.lower, 6) + ", " + io::number_text(p.upper, 6) +
             "]");
    } else if (p.kind == TD_PARAM_CHOICE) {
      const auto words = split_choices(p.choices);
      if (words.empty()) fail("choice parameter '" + n + "' lists no choices");
      const double d = p.default_value;
      if (!(d >= 0 && d < static_cast<double>(words.size())) || d != std::floor(d))
        fail("choice parameter '" + n + "' default index " + io::number_text(d, 6) + " out of range");
    } else {
      fail("parameter '" + n + "' has unknown kind " + std::to_string(p.kind));
    }
  }
  const auto known = [&](const std::string& name) { return names.count(name) > 0; };
  if (law.extension_count < 0 || (law.extension_count > 0 && law.extensions == nullptr))
    fail("extension_count " + std::to_string(law.extension_count) + " with no table");
  if (law.nesting_count < 0 || (law.nesting_count > 0 && law.nestings == nullptr))
    fail("nesting_count " + std::to_string(law.nesting_count) + " with no table");
  for (int i = 0; i < law.extension_count; ++i) {
    const td_extension& e = law.extensions[i];
    if (e.effect == nullptr || e.id == nullptr || e.parameters == nullptr || e.off == nullptr ||
        e.varies == nullptr || e.doc == nullptr)
      fail("extension " + std::to_string(i) + " has a NULL string");
    const std::string id = e.id, effect = e.effect, varies = e.varies;
    static const std::set<std::string> effects{"frequency_dependence", "amplitude_dependence",
                                               "preload_dependence", "temperature_dependence", "baseline"};
    if (!effects.count(effect))
      fail("extension '" + id + "' has effect '" + effect +
           "' (allowed: frequency_dependence, amplitude_dependence, preload_dependence, "
           "temperature_dependence, baseline)");
    static const std::set<std::string> variables{"frequency", "preload", "amplitude", "temperature"};
    if (effect == "baseline" ? !(varies.empty() || variables.count(varies)) : !varies.empty())
      fail("extension '" + id + "': varies = '" + varies +
           "' (a baseline extension names frequency, preload, amplitude, temperature or nothing (always "
           "free); others leave it empty)");
    const auto params = split_list(e.parameters, ',');
    if (params.empty()) fail("extension '" + id + "' frees no parameter");
    for (const auto& n : params) {
      if (!known(n)) fail("extension '" + id + "' names parameter '" + n + "', which the schema lacks");
      for (int k = 0; k < law.param_count; ++k)
        if (n == law.params[k].name && law.params[k].kind != TD_PARAM_REAL)
          fail("extension '" + id + "' frees choice parameter '" + n + "' (only real parameters are fitted)");
    }
    for (const auto& pair : split_list(e.off, ',')) {
      const auto eq = pair.find('=');
      const std::string n = pair.substr(0, eq);
      if (eq == std::string::npos || !known(n))
        fail("extension '" + id + "': off entry '" + pair + "' is not name=value with a schema name");
      char* end = nullptr;
      const std::string v = pair.substr(eq + 1);
      std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0') fail("extension '" + id + "': off value '" + v + "' is not a number");
    }
  }
  for (const auto& pair : split_list(law.fit_choices, ',')) {
    const auto eq = pair.find('=');
    const std::string n = pair.substr(0, eq);
    bool ok = false;
    for (int k = 0; k < law.param_count && eq != std::string::npos; ++k)
      if (n == law.params[k].name && law.params[k].kind == TD_PARAM_CHOICE) {
        const auto words = split_choices(law.params[k].choices);
        ok = std::find(words.begin(), words.end(), pair.substr(eq + 1)) != words.end();
      }
    if (!ok) fail("fit_choices entry '" + pair + "' is not choice=word of the schema");
  }
  for (int i = 0; i < law.nesting_count; ++i)
    if (law.nestings[i].law == nullptr || *law.nestings[i].law == '\0' || law.nestings[i].doc == nullptr)
      fail("nesting " + std::to_string(i) + " has no law name or doc");
  std::string relation_error;
  if (!sdk::law_relations(law, relation_error)) fail(relation_error);
  if (law.create == nullptr || law.destroy == nullptr || law.state_size == nullptr ||
      law.init_state == nullptr || law.evaluate == nullptr)
    fail("a required function pointer is NULL");
}

/// A by-name law (ABI 1.2 parameter_use) that declares a parameter it never reads, for any
/// combination of its CHOICE values, is refused naming it (trackdyn/sdk/schema_checks.hpp). The
/// law is made from its defaults (required parameters: a value in their bounds), moved inside its
/// relations; combinations it refuses give no evidence.
void check_parameter_use(const fs::path& file, const Law& law) {
  std::vector<double> values = sdk::placeholder_values(law.schema());
  std::vector<bool> adjustable;
  for (const auto& p : law.schema()) adjustable.push_back(p.kind == TD_PARAM_REAL);
  (void)law.move_inside(values, adjustable);
  const sdk::ParameterUse use = sdk::parameter_use(law.raw(), values);
  if (use.decided() && !use.never_read.empty())
    throw PluginError("plugin " + file.string() + ": " + use.message(law.raw()));
}

/// The host's log callback (abi.h td_log_fn): a plugin's line through spdlog, thread safe.
void host_log(void* /*context*/, int32_t level, const char* law, const char* text) {
  const auto lvl = level <= TD_LOG_DEBUG     ? spdlog::level::debug
                   : level == TD_LOG_INFO    ? spdlog::level::info
                   : level == TD_LOG_WARNING ? spdlog::level::warn
                                             : spdlog::level::err;
  spdlog::log(lvl, "law '{}': {}", law != nullptr ? law : "?", text != nullptr ? text : "");
}

}  // namespace

Law::Law(std::shared_ptr<const LoadedLibrary> library, std::shared_ptr<const td_law> law,
         std::shared_ptr<const PluginInfo> info)
    : library_(std::move(library)), law_(std::move(law)), info_(std::move(info)) {
  std::string error;
  auto parsed = sdk::law_relations(*law_, error);  // checked at load: it parses
  relations_ = std::make_shared<const std::vector<sdk::Relation>>(parsed ? std::move(*parsed)
                                                                         : std::vector<sdk::Relation>{});
}

std::optional<std::string> Law::violated_relation(std::span<const double> values) const {
  for (const auto& r : *relations_)
    if (!r.holds(values)) return r.violation(schema(), values);
  return std::nullopt;
}

bool Law::move_inside(std::span<double> values, const std::vector<bool>& adjustable) const {
  if (relations_->empty()) return true;
  const auto spec = schema();
  std::vector<double> scale(values.size(), 1.0);
  for (std::size_t i = 0; i < values.size(); ++i)
    if (std::abs(values[i]) > 0.0 && std::isfinite(values[i])) scale[i] = std::abs(values[i]);
  for (int sweep = 0; sweep < 200; ++sweep) {
    bool all = true;
    for (const auto& r : *relations_) {
      if (r.holds(values)) continue;
      all = false;
      // Project onto sum a_i v_i + b = -margin along the adjustable entries, in v_i / scale_i.
      double magnitude = std::abs(r.constant), gg = 0.0;
      for (std::size_t i = 0; i < values.size(); ++i) {
        magnitude += std::abs(r.coefficients[i] * values[i]);
        if (i < adjustable.size() && adjustable[i] && spec[i].kind == TD_PARAM_REAL)
          gg += r.coefficients[i] * r.coefficients[i] * scale[i] * scale[i];
      }
      if (!(gg > 0.0)) return false;
      const double margin = (r.strict ? 1e-9 : 1e-12) * magnitude;
      const double t = (r.value(values) + margin) / gg;
      for (std::size_t i = 0; i < values.size(); ++i)
        if (i < adjustable.size() && adjustable[i] && spec[i].kind == TD_PARAM_REAL)
          values[i] = std::clamp(values[i] - t * r.coefficients[i] * scale[i] * scale[i], spec[i].lower,
                                 spec[i].upper);
    }
    if (all) return true;
  }
  return violated_relation(values) == std::nullopt;
}

std::pair<std::shared_ptr<const LoadedLibrary>, PluginInfo> Registry::load_file(const fs::path& file) {
  const std::string f = file.string();
  boost::dll::shared_library lib;
  try {
    lib.load(boost::dll::fs::path(f), boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local);
  } catch (const std::exception& e) {
    throw PluginError("cannot load plugin file " + f + ": " + e.what() +
                      " (expected a shared library built with the trackdyn SDK)");
  }
  if (!lib.has(TRACKDYN_ENTRY_SYMBOL)) {
    // Look for an entry of another ABI major to say what was found.
    std::string found;
    try {
      boost::dll::library_info info(boost::dll::fs::path(f), false);
      for (const auto& s : info.symbols())
        if (s.rfind(TRACKDYN_ENTRY_PREFIX, 0) == 0) found = s;
    } catch (const std::exception&) {
    }
    if (!found.empty())
      throw PluginError(
          "plugin " + f + " has ABI major " + found.substr(std::string(TRACKDYN_ENTRY_PREFIX).size()) +
          " (entry '" + found + "'); this trackdyn expects ABI major " + std::to_string(TRACKDYN_ABI_MAJOR) +
          " (entry '" TRACKDYN_ENTRY_SYMBOL "'): rebuild the plugin against this trackdyn's SDK");
    throw PluginError("file " + f +
                      " is not a trackdyn plugin: it does not export '" TRACKDYN_ENTRY_SYMBOL "'");
  }
  const td_plugin* desc = lib.get<const td_plugin*()>(TRACKDYN_ENTRY_SYMBOL)();
  if (desc == nullptr) throw PluginError("plugin " + f + ": entry point returned NULL");
  auto mismatch = [&](const std::string& what, const std::string& found, const std::string& expected) {
    return PluginError("plugin " + f + ": " + what + " is " + found + ", expected " + expected +
                       ": rebuild the plugin against this trackdyn's SDK");
  };
  if (desc->abi_major != TRACKDYN_ABI_MAJOR)
    throw mismatch("ABI major", std::to_string(desc->abi_major), std::to_string(TRACKDYN_ABI_MAJOR));
  if (desc->abi_minor > TRACKDYN_ABI_MINOR)
    throw mismatch("ABI minor", std::to_string(desc->abi_minor),
                   "<= " + std::to_string(TRACKDYN_ABI_MINOR) + " (the plugin is newer than trackdyn)");
  if (desc->struct_size != sizeof(td_plugin))
    throw mismatch("td_plugin struct size", std::to_string(desc->struct_size) + " bytes",
                   std::to_string(sizeof(td_plugin)) + " bytes");
  // ABI 1.0 laws end before harmonic_stiffness (appended in 1.1), 1.1 laws before extension_count
  // (appended in 1.2); never read beyond a law's size.
  constexpr std::size_t law_size_1_0 = offsetof(td_law, harmonic_stiffness);
  constexpr std::size_t law_size_1_1 = offsetof(td_law, extension_count);
  const auto law_size_ok = [&](std::size_t size) {
    return size == sizeof(td_law) || size == law_size_1_1 || size == law_size_1_0;
  };
  const std::string law_sizes = std::to_string(sizeof(td_law)) + " bytes (ABI 1.2), " +
                                std::to_string(law_size_1_1) + " bytes (ABI 1.1) or " +
                                std::to_string(law_size_1_0) + " bytes (ABI 1.0)";
  if (!law_size_ok(desc->law_struct_size))
    throw mismatch("td_law struct size", std::to_string(desc->law_struct_size) + " bytes", law_sizes);
  if (desc->plugin_id == nullptr || desc->plugin_version == nullptr)
    throw PluginError("plugin " + f + ": missing plugin id or version");
  if (desc->law_count < 1 || desc->laws == nullptr)
    throw PluginError("plugin " + f + " (" + desc->plugin_id + ") declares no laws");
  for (int i = 0; i < desc->law_count; ++i) {
    const td_law& law = *law_entry(desc, i);
    if (!law_size_ok(law.struct_size) || law.struct_size != desc->law_struct_size)
      throw mismatch("td_law[" + std::to_string(i) + "] struct size",
                     std::to_string(law.struct_size) + " bytes",
                     std::to_string(desc->law_struct_size) + " bytes (the plugin's law_struct_size)");
    if (law.name == nullptr || *law.name == '\0')
      throw PluginError("plugin " + f + ": law " + std::to_string(i) + " has no name");
    const auto copy = host_copy(law);  // members beyond the plugin's size read as absent
    check_schema(file, *copy);
    check_parameter_use(file, Law(nullptr, copy, nullptr));
  }
  PluginInfo info;
  info.file = fs::absolute(file);
  info.id = desc->plugin_id;
  info.version = desc->plugin_version;
  info.description = desc->description ? desc->description : "";
  info.abi_major = desc->abi_major;
  info.abi_minor = desc->abi_minor;
  info.file_hash = io::fnv1a64_file_hex(file);
  return {std::make_shared<const LoadedLibrary>(std::move(lib)), std::move(info)};
}

fs::path Registry::builtin_folder() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / TRACKDYN_INSTALLED_PLUGIN_SUBDIR;
    if (fs::is_directory(installed, ec)) return installed;
  }
  return fs::path(TRACKDYN_BUILTIN_PLUGIN_DIR);
}

std::vector<fs::path> Registry::default_folders(const std::vector<fs::path>& extra) {
  std::vector<fs::path> out{builtin_folder()};
  if (const char* env = std::getenv("TRACKDYN_PLUGIN_PATH")) {
    std::stringstream ss(env);
    std::string item;
    while (std::getline(ss, item, ':'))
      if (!item.empty()) out.emplace_back(item);
  }
  out.insert(out.end(), extra.begin(), extra.end());
  return out;
}

Registry::Registry(std::vector<fs::path> folders) : folders_(std::move(folders)) {
  std::set<std::string> seen_files;
  for (const auto& folder : folders_) {
    std::error_code ec;
    if (!fs::is_directory(folder, ec)) continue;
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(folder, ec)) {
      const std::string n = entry.path().filename().string();
      if (n.rfind("trackdyn_", 0) == 0 && entry.path().extension() == ".so") files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    for (const auto& file : files) {
      const std::string canon = fs::weakly_canonical(file, ec).string();
      if (!seen_files.insert(canon).second) continue;
      try {
        auto [lib, info] = load_file(file);
        infos_.push_back(std::make_shared<const PluginInfo>(std::move(info)));
        const auto& pi = infos_.back();
        const td_plugin* desc = lib->lib_.get<const td_plugin*()>(TRACKDYN_ENTRY_SYMBOL)();
        for (int i = 0; i < desc->law_count; ++i) {
          const td_law* law = law_entry(desc, i);
          const bool duplicate =
              std::any_of(laws_.begin(), laws_.end(), [&](const Law& l) { return l.name() == law->name; });
          if (duplicate) continue;
          laws_.emplace_back(lib, host_copy(*law), pi);
          if (laws_.back().raw().set_log != nullptr) laws_.back().raw().set_log(&host_log, nullptr);
        }
      } catch (const PluginError& e) {
        rejected_.push_back({file, e.what()});
      }
    }
  }
}

std::vector<Extension> Law::extensions() const {
  std::vector<Extension> out;
  for (int i = 0; i < law_->extension_count; ++i) {
    const td_extension& e = law_->extensions[i];
    Extension x;
    x.effect = e.effect;
    x.id = e.id;
    x.doc = e.doc;
    x.varies = e.varies;
    x.parameters = split_list(e.parameters, ',');
    for (const auto& pair : split_list(e.off, ',')) {
      const auto eq = pair.find('=');
      x.off.emplace_back(pair.substr(0, eq), std::strtod(pair.c_str() + eq + 1, nullptr));
    }
    out.push_back(std::move(x));
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> Law::fit_choices() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& pair : split_list(law_->fit_choices, ',')) {
    const auto eq = pair.find('=');
    out.emplace_back(pair.substr(0, eq), pair.substr(eq + 1));
  }
  return out;
}

std::vector<std::string> Law::nested_laws() const {
  std::vector<std::string> out;
  for (int i = 0; i < law_->nesting_count; ++i) out.emplace_back(law_->nestings[i].law);
  return out;
}

void Law::from_nested(const Law& nested, std::span<const double> nested_values,
                      std::span<double> values) const {
  const auto names = nested_laws();
  const auto it = std::find(names.begin(), names.end(), nested.name());
  if (it == names.end())
    throw PluginError("law '" + name() + "' (plugin " + plugin().id + ") does not contain law '" +
                      nested.name() + "'");
  const auto mine = schema(), theirs = nested.schema();
  if (values.size() != mine.size() || nested_values.size() != theirs.size())
    throw PluginError("from_nested: value counts do not match the schemas of '" + name() + "' and '" +
                      nested.name() + "'");
  if (law_->from_nested != nullptr) {
    td_message message{};
    const int32_t status = law_->from_nested(static_cast<int32_t>(it - names.begin()), nested_values.data(),
                                             values.data(), &message);
    if (status != TD_OK)
      throw PluginError("law '" + name() + "' (plugin " + plugin().id + ") cannot reproduce '" +
                        nested.name() + "': " + message.text);
    return;
  }
  for (std::size_t i = 0; i < mine.size(); ++i)
    for (std::size_t j = 0; j < theirs.size(); ++j) {
      if (std::string(mine[i].name) != theirs[j].name) continue;
      if (mine[i].kind != TD_PARAM_CHOICE || theirs[j].kind != TD_PARAM_CHOICE) {
        values[i] = nested_values[j];
        continue;
      }
      // A choice by its word: the two schemas may list their words in another order.
      const auto words = split_choices(theirs[j].choices), here = split_choices(mine[i].choices);
      const auto k = static_cast<std::size_t>(nested_values[j]);
      const auto w = k < words.size() ? std::find(here.begin(), here.end(), words[k]) : here.end();
      if (w == here.end())
        throw PluginError("law '" + name() + "' has no choice '" + (k < words.size() ? words[k] : "?") +
                          "' for parameter '" + mine[i].name + "' of '" + nested.name() + "'");
      values[i] = static_cast<double>(w - here.begin());
    }
}

const Law& Registry::find(const std::string& name) const {
  for (const auto& law : laws_)
    if (law.name() == name) return law;
  std::string msg = "unknown foundation law '" + name + "'; available:";
  if (laws_.empty()) msg += " (none)";
  for (const auto& law : laws_) msg += " " + law.name();
  msg += "; searched:";
  for (const auto& f : folders_) msg += " " + f.string();
  for (const auto& r : rejected_) msg += "; rejected " + r.file.string() + ": " + r.reason;
  msg += " (add a folder with TRACKDYN_PLUGIN_PATH or --plugin-dir)";
  throw PluginError(msg);
}

std::shared_ptr<LawInstance> Law::create(std::span<const double> values) const {
  const std::string who = "law '" + name() + "' (plugin " + info_->id + " " + info_->version + ") ";
  if (const auto violated = violated_relation(values))
    throw PluginError(who + "refused its parameters: " + *violated);
  td_message message{};
  void* instance = nullptr;
  const int32_t status = law_->create(values.data(), &instance, &message);
  message.text[TD_MESSAGE_CAPACITY - 1] = '\0';
  if (status != TD_OK || instance == nullptr)
    throw PluginError(who +
                      (status == TD_ERROR_INVALID_PARAMETER || status == TD_OK
                           ? "refused its parameters: "
                           : "failed to create an instance (status " + std::to_string(status) + "): ") +
                      message.text);
  return std::make_shared<LawInstance>(*this, instance, std::vector<double>(values.begin(), values.end()));
}

LawInstance::~LawInstance() {
  if (instance_ != nullptr) law_.raw().destroy(instance_);
}

std::string LawInstance::state_name(int index) const {
  const char* n = law_.raw().state_name != nullptr ? law_.raw().state_name(instance_, index) : nullptr;
  const std::string number = "state double " + std::to_string(index);
  return n != nullptr && *n != '\0' ? std::string(n) + " (" + number + ")" : number;
}

int LawInstance::state_size() const {
  const int32_t n = law_.raw().state_size(instance_);
  if (n < 0)
    throw PluginError("law '" + law_.name() + "' (plugin " + law_.plugin().id + " " + law_.plugin().version +
                      "): state_size failed (returned " + std::to_string(n) + ")");
  return n;
}

void LawInstance::init_state(std::span<const double> lengths, std::span<double> state) const {
  td_message message{};
  const int32_t status = law_.raw().init_state(instance_, static_cast<int64_t>(lengths.size()),
                                               lengths.data(), state.data(), &message);
  if (status != TD_OK)
    throw PluginError("law '" + law_.name() + "' (plugin " + law_.plugin().id + " " + law_.plugin().version +
                      "): init_state failed: " + message.text);
}

std::optional<std::complex<double>> LawInstance::complex_stiffness(double omega, double static_force,
                                                                   double length) const {
  if (law_.raw().complex_stiffness == nullptr) return std::nullopt;
  td_message message{};
  double re = 0, im = 0;
  const int32_t status =
      law_.raw().complex_stiffness(instance_, omega, static_force, length, &re, &im, &message);
  if (status != TD_OK)
    throw PluginError("law '" + law_.name() + "' (plugin " + law_.plugin().id +
                      "): complex stiffness failed: " + message.text);
  return std::complex<double>(re, im);
}

std::string value_text(const td_param_spec& spec, double value) {
  if (spec.kind == TD_PARAM_CHOICE)
    return "\"" + io::split(spec.choices ? spec.choices : "", '|')[static_cast<std::size_t>(value)] + "\"";
  return io::round_trip_text(value);
}

std::optional<std::complex<double>> LawInstance::harmonic_stiffness(double omega, double static_force,
                                                                    double amplitude, double length) const {
  const auto fn = law_.harmonic_stiffness_fn();
  if (fn == nullptr) return complex_stiffness(omega, static_force, length);
  td_message message{};
  double re = 0, im = 0;
  const int32_t status = fn(instance_, omega, static_force, amplitude, length, &re, &im, &message);
  if (status != TD_OK)
    throw PluginError("law '" + law_.name() + "' (plugin " + law_.plugin().id +
                      "): harmonic stiffness failed: " + message.text);
  return std::complex<double>(re, im);
}

}  // namespace trackdyn::plugin
