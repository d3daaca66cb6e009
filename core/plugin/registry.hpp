// Loading foundation-law plugins (shared libraries) with Boost.DLL, checking their ABI, and
// finding laws by name.
//
// Search order: the built-in plugin folder, then each folder of TRACKDYN_PLUGIN_PATH
// (':'-separated), then folders named on the command line. Only files named trackdyn_*.so in
// those folders are considered: a scenario names a law, never a path, so it cannot make
// trackdyn load a library of its choosing. The first folder that provides a law name wins.
//
// Checks at load, beyond the ABI: a schema that contradicts itself, extensions and relations that
// name parameters the schema lacks, and (ABI 1.2 by-name laws) a parameter the law declares but
// never reads for any combination of its CHOICE values (trackdyn/sdk/schema_checks.hpp) are
// refused, naming the parameter. The host's log callback is given to every law (abi.h set_log):
// a plugin's messages go to trackdyn's logger (spdlog), prefixed by the law's name.
//
// Ownership: every Law and LawInstance holds a shared_ptr to its library, so the library stays
// loaded as long as anything it made is alive.
#pragma once

#include <trackdyn/abi.h>
#include <trackdyn/sdk/schema_checks.hpp>

#include <complex>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace trackdyn::plugin {

/// A plugin could not be loaded, or a law could not be found or created. what() is the whole
/// user-facing message (file, what was found, what was expected).
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class LoadedLibrary;  // opaque: the Boost.DLL handle

/// A plugin file that passed every check.
struct PluginInfo {
  std::filesystem::path file;
  std::string id;
  std::string version;
  std::string description;
  unsigned abi_major = 0, abi_minor = 0;
  std::string file_hash;  ///< FNV-1a 64 of the file bytes, hex
};

class LawInstance;

/// One extension a law declares (ABI 1.2, abi.h td_extension), parsed.
struct Extension {
  std::string effect;  ///< "frequency_dependence", ..., or "baseline"
  std::string id, doc;
  std::string varies;                               ///< baseline extensions: the condition that must vary
  std::vector<std::string> parameters;              ///< schema names it frees
  std::vector<std::pair<std::string, double>> off;  ///< values that switch it off
};

/// A law offered by a loaded plugin (cheap to copy).
class Law {
 public:
  /// `law`: a host-sized copy of the plugin's descriptor (members an older plugin lacks are null).
  Law(std::shared_ptr<const LoadedLibrary> library, std::shared_ptr<const td_law> law,
      std::shared_ptr<const PluginInfo> info);
  [[nodiscard]] std::string name() const { return law_->name; }
  [[nodiscard]] std::string summary() const { return law_->summary ? law_->summary : ""; }
  [[nodiscard]] std::string equations() const { return law_->equations ? law_->equations : ""; }
  [[nodiscard]] std::span<const td_param_spec> schema() const {
    return {law_->params, static_cast<std::size_t>(law_->param_count)};
  }
  [[nodiscard]] bool has_complex_stiffness() const { return law_->complex_stiffness != nullptr; }
  /// The law's amplitude-dependent first-harmonic stiffness (ABI 1.1), or nullptr (a 1.0 plugin or
  /// a law without it).
  [[nodiscard]] decltype(td_law::harmonic_stiffness) harmonic_stiffness_fn() const {
    return law_->harmonic_stiffness;
  }
  /// True when the law states how its first-harmonic stiffness depends on the amplitude.
  [[nodiscard]] bool has_harmonic_stiffness() const { return harmonic_stiffness_fn() != nullptr; }
  /// The extensions the law declares (ABI 1.2; empty for older plugins).
  [[nodiscard]] std::vector<Extension> extensions() const;
  /// Choice values (name, word) the law allows a fit through K* to use (ABI 1.2 fit_choices).
  [[nodiscard]] std::vector<std::pair<std::string, std::string>> fit_choices() const;
  /// Names of the laws this law contains (ABI 1.2; empty for older plugins).
  [[nodiscard]] std::vector<std::string> nested_laws() const;
  /// Values of this law (schema order) reproducing `nested` (a law in nested_laws()) with its
  /// values `nested_values`. `values` holds this law's values on entry (its extension parameters
  /// as the caller chose them); the law's from_nested completes them, or, without one, every
  /// parameter the two schemas share by name is copied. Throws PluginError when `nested` is not
  /// contained or the law reports a failure.
  void from_nested(const Law& nested, std::span<const double> nested_values, std::span<double> values) const;
  [[nodiscard]] const PluginInfo& plugin() const { return *info_; }
  [[nodiscard]] const td_law& raw() const { return *law_; }
  /// The relations between parameters the law declares (ABI 1.2, abi.h td_relation; parsed and
  /// checked at load): sum_i a_i v_i + b <= 0 (< 0 when strict), with their text.
  [[nodiscard]] const std::vector<sdk::Relation>& relations() const { return *relations_; }
  /// The first relation `values` (schema order) violates, as "relation 'gamma <= beta' does not
  /// hold: gamma = 300 1/m, beta = 200 1/m (why)"; nullopt when every relation holds.
  [[nodiscard]] std::optional<std::string> violated_relation(std::span<const double> values) const;
  /// Move `values` into the set the relations allow by changing only the entries marked in
  /// `adjustable` (free parameters of a fit), staying within the schema bounds: repeated
  /// projections onto each violated relation, in variables scaled by each value's magnitude, to a
  /// point just inside (1e-12 relative; 1e-9 for a strict relation). Values that already satisfy
  /// every relation are left unchanged. Returns false when it cannot (no adjustable parameter in a
  /// violated relation, or bounds and relations that exclude each other).
  bool move_inside(std::span<double> values, const std::vector<bool>& adjustable) const;
  /// Create an instance from values in schema order; throws PluginError naming plugin and law (a
  /// violated relation is refused with its text before the plugin is asked).
  [[nodiscard]] std::shared_ptr<LawInstance> create(std::span<const double> values) const;

 private:
  std::shared_ptr<const LoadedLibrary> library_;
  std::shared_ptr<const td_law> law_;
  std::shared_ptr<const PluginInfo> info_;  // shared: outlives the Registry
  std::shared_ptr<const std::vector<sdk::Relation>> relations_;
};

/// An instance of a law with fixed parameter values. Thread safe for concurrent evaluate().
class LawInstance {
 public:
  LawInstance(Law law, void* instance, std::vector<double> values)
      : law_(std::move(law)), instance_(instance), values_(std::move(values)) {}
  ~LawInstance();
  LawInstance(const LawInstance&) = delete;
  LawInstance& operator=(const LawInstance&) = delete;

  [[nodiscard]] const Law& law() const { return law_; }
  [[nodiscard]] std::span<const double> values() const { return values_; }
  /// Doubles of state per point; throws PluginError naming the law when the plugin reports a failure.
  [[nodiscard]] int state_size() const;
  /// Virgin state for points of the given lengths; throws PluginError.
  void init_state(std::span<const double> lengths, std::span<double> state) const;
  /// One batch update; returns the plugin's status and fills `message` on failure.
  int32_t evaluate(td_batch& batch, td_message& message) const {
    return law_.raw().evaluate(instance_, &batch, &message);
  }
  /// "z (state double 1)" for a law that names its state doubles (ABI 1.2), else "state double 1".
  [[nodiscard]] std::string state_name(int index) const;
  /// K*(omega) of one support of `length` about `static_force`; nullopt if the law lacks it.
  [[nodiscard]] std::optional<std::complex<double>> complex_stiffness(double omega, double static_force,
                                                                      double length) const;
  /// First-harmonic stiffness F1/U1 (N/m) of one support of `length` about `static_force` under
  /// u = u0 + a sin(omega t), a = `amplitude` (m): the law's harmonic_stiffness when it has one,
  /// else complex_stiffness (amplitude independent); nullopt when it has neither.
  [[nodiscard]] std::optional<std::complex<double>> harmonic_stiffness(double omega, double static_force,
                                                                       double amplitude, double length) const;

 private:
  Law law_;
  void* instance_;
  std::vector<double> values_;
};

/// A parameter value as scenario TOML text: a choice as its quoted word, a number in the shortest
/// text that reads back to the same double.
[[nodiscard]] std::string value_text(const td_param_spec& spec, double value);

class Registry {
 public:
  /// Scan `folders` in order. Files that fail the checks are kept as `rejected` entries.
  explicit Registry(std::vector<std::filesystem::path> folders);

  /// Built-in folder, then TRACKDYN_PLUGIN_PATH, then `extra`.
  [[nodiscard]] static std::vector<std::filesystem::path> default_folders(
      const std::vector<std::filesystem::path>& extra = {});
  /// The built-in plugin folder (next to the executable when installed, else the build tree).
  [[nodiscard]] static std::filesystem::path builtin_folder();

  /// Load one file and check it; throws PluginError with the documented message.
  [[nodiscard]] static std::pair<std::shared_ptr<const LoadedLibrary>, PluginInfo> load_file(
      const std::filesystem::path& file);

  /// The law named `name`; throws PluginError listing what is available and what was rejected.
  [[nodiscard]] const Law& find(const std::string& name) const;
  [[nodiscard]] const std::vector<Law>& laws() const { return laws_; }
  [[nodiscard]] const std::vector<std::filesystem::path>& folders() const { return folders_; }
  struct Rejected {
    std::filesystem::path file;
    std::string reason;
  };
  [[nodiscard]] const std::vector<Rejected>& rejected() const { return rejected_; }

 private:
  std::vector<std::filesystem::path> folders_;
  std::vector<std::shared_ptr<const PluginInfo>> infos_;
  std::vector<Law> laws_;
  std::vector<Rejected> rejected_;
};

}  // namespace trackdyn::plugin
