// Plugin loader: every broken plugin is refused with a message that names the file, what was
// found and what was expected; a missing law lists what is available and where it was looked
// for; TRACKDYN_PLUGIN_PATH adds folders; instances keep their library alive.
//
// The broken plugins live in tests/plugins/, one per subfolder of TRACKDYN_TEST_PLUGIN_DIR.
#include <doctest/doctest.h>

#include "support/temp_dir.hpp"

#include "plugin/registry.hpp"

#include <trackdyn/abi.h>

#include <unistd.h>
#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using trackdyn::plugin::Law;
using trackdyn::plugin::LawInstance;
using trackdyn::plugin::PluginError;
using trackdyn::plugin::Registry;

#include "support/message_checks.hpp"

namespace {

fs::path test_plugin_dir(const std::string& name) { return fs::path(TRACKDYN_TEST_PLUGIN_DIR) / name; }
fs::path test_plugin_file(const std::string& name) {
  return test_plugin_dir(name) / ("trackdyn_" + name + ".so");
}
fs::path builtin_dir() { return fs::path(TRACKDYN_BUILTIN_PLUGIN_DIR); }

/// The PluginError message of load_file(file); fails the test if it loads or throws another type.
std::string plugin_load_error(const fs::path& file) {
  REQUIRE_MESSAGE(fs::exists(file), "test plugin not built: " << file.string());
  try {
    (void)Registry::load_file(file);
  } catch (const PluginError& e) {
    return e.what();
  } catch (const std::exception& e) {
    FAIL("load_file(" << file.string() << ") threw a non-PluginError: " << e.what());
  }
  FAIL("load_file(" << file.string() << ") accepted a broken plugin");
  return {};
}

/// A Registry over the folder of one broken plugin offers no law and keeps one rejection whose
/// reason is the load_file message. Returns that reason.
std::string rejected_by_registry(const std::string& name) {
  Registry reg({test_plugin_dir(name)});
  CHECK(reg.laws().empty());
  REQUIRE(reg.rejected().size() == 1);
  CHECK(reg.rejected()[0].file.filename() == test_plugin_file(name).filename());
  CHECK(reg.rejected()[0].reason == plugin_load_error(test_plugin_file(name)));
  return reg.rejected()[0].reason;
}

/// Sets (or unsets) an environment variable for one scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::optional<std::string>& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value)
      ::setenv(name, value->c_str(), 1);
    else
      ::unsetenv(name);
  }
  ~ScopedEnv() {
    if (old_)
      ::setenv(name_, old_->c_str(), 1);
    else
      ::unsetenv(name_);
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

/// A fresh empty folder for one test.
class TempDir : public trackdyn::testing::TempDir {
 public:
  TempDir() : trackdyn::testing::TempDir("trackdyn_loader_test") {}
};

/// Is `file` currently mapped into this process (i.e. loaded)?
bool is_mapped(const fs::path& file) {
  const std::string canon = fs::weakly_canonical(file).string();
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line))
    if (line.find(canon) != std::string::npos) return true;
  return false;
}

/// One batch evaluation of a stateless law at deflections `u` on supports of `length`.
struct Batch {
  std::vector<double> u, v, length, force, dfdu, dfdv;
  std::vector<double> committed, trial;
  td_batch raw{};
  td_message message{};
  Batch(std::vector<double> u_in, std::vector<double> length_in, int state_size)
      : u(std::move(u_in)),
        v(u.size(), 0.0),
        length(std::move(length_in)),
        force(u.size(), -1.0),
        dfdu(u.size(), -1.0),
        dfdv(u.size(), -1.0),
        committed(u.size() * static_cast<std::size_t>(state_size) + 1, 0.0),
        trial(u.size() * static_cast<std::size_t>(state_size) + 1, 0.0) {
    raw.count = static_cast<int64_t>(u.size());
    raw.state_size = state_size;
    raw.committed = committed.data();
    raw.trial = trial.data();
    raw.u = u.data();
    raw.v = v.data();
    raw.length = length.data();
    raw.dt = 1e-4;
    raw.force = force.data();
    raw.dfdu = dfdu.data();
    raw.dfdv = dfdv.data();
    raw.failed_index = -7;
  }
};

}  // namespace

// ---------------------------------------------------------------------------------------------
// Broken plugins

TEST_CASE("loader: a plugin exporting the ABI 2 entry point is refused naming both majors") {
  const fs::path file = test_plugin_file("wrong_abi_major");
  const std::string msg = plugin_load_error(file);
  CHECK_CONTAINS(msg, file.string());
  CHECK_CONTAINS(msg, "has ABI major 2");
  CHECK_CONTAINS(msg, "'trackdyn_plugin_abi2'");
  CHECK_CONTAINS(msg, "expects ABI major 1");
  CHECK_CONTAINS(msg, "'" TRACKDYN_ENTRY_SYMBOL "'");
  CHECK_CONTAINS(msg, "rebuild the plugin");
  rejected_by_registry("wrong_abi_major");
}

TEST_CASE("loader: abi_major = 2 behind the abi1 entry point is refused naming found and expected") {
  const fs::path file = test_plugin_file("wrong_abi_major_field");
  const std::string msg = plugin_load_error(file);
  CHECK_CONTAINS(msg, file.string());
  CHECK_CONTAINS(msg, "ABI major is 2");
  CHECK_CONTAINS(msg, "expected " + std::to_string(TRACKDYN_ABI_MAJOR));
  rejected_by_registry("wrong_abi_major_field");
}

TEST_CASE("loader: a plugin built for a newer ABI minor is refused") {
  const fs::path file = test_plugin_file("wrong_abi_minor");
  const std::string msg = plugin_load_error(file);
  CHECK_CONTAINS(msg, file.string());
  CHECK_CONTAINS(msg, "ABI minor is " + std::to_string(TRACKDYN_ABI_MINOR + 1));
  CHECK_CONTAINS(msg, "expected <= " + std::to_string(TRACKDYN_ABI_MINOR));
  CHECK_CONTAINS(msg, "newer than trackdyn");
  rejected_by_registry("wrong_abi_minor");
}

TEST_CASE("loader: a td_plugin struct size mismatch is refused with both sizes in bytes") {
  const fs::path file = test_plugin_file("wrong_struct_size");
  const std::string msg = plugin_load_error(file);
  CHECK_CONTAINS(msg, file.string());
  CHECK_CONTAINS(msg, "td_plugin struct size is " + std::to_string(sizeof(td_plugin) + 8) + " bytes");
  CHECK_CONTAINS(msg, "expected " + std::to_string(sizeof(td_plugin)) + " bytes");
  rejected_by_registry("wrong_struct_size");
}

TEST_CASE("loader: a shared library without an entry point is not a trackdyn plugin") {
  const fs::path file = test_plugin_file("not_a_plugin");
  const std::string msg = plugin_load_error(file);
  CHECK_CONTAINS(msg, file.string());
  CHECK_CONTAINS(msg, "is not a trackdyn plugin");
  CHECK_CONTAINS(msg, "does not export '" TRACKDYN_ENTRY_SYMBOL "'");
  rejected_by_registry("not_a_plugin");
}

TEST_CASE("loader: a file named like a plugin that is not a shared library is refused") {
  TempDir dir;
  const fs::path file = dir.path() / "trackdyn_garbage.so";
  std::ofstream(file) << "this is not an ELF file\n";
  const std::string msg = plugin_load_error(file);
  CHECK_CONTAINS(msg, "cannot load plugin file " + file.string());
  CHECK_CONTAINS(msg, "expected a shared library built with the trackdyn SDK");
  Registry reg({dir.path()});
  CHECK(reg.laws().empty());
  REQUIRE(reg.rejected().size() == 1);
  CHECK(reg.rejected()[0].reason == msg);
}

TEST_CASE("loader: a schema default outside its bounds is an invalid schema naming the parameter") {
  const fs::path file = test_plugin_file("bad_schema_default");
  const std::string msg = plugin_load_error(file);
  CHECK_CONTAINS(msg, file.string());
  CHECK_CONTAINS(msg, "law 'bad_default_law'");
  CHECK_CONTAINS(msg, "invalid schema");
  CHECK_CONTAINS(msg, "parameter 'k_bad'");
  CHECK_CONTAINS(msg, "lies outside its bounds");
  rejected_by_registry("bad_schema_default");
}

TEST_CASE("loader: a parameter declared twice is an invalid schema naming the parameter") {
  const fs::path file = test_plugin_file("bad_schema_duplicate");
  const std::string msg = plugin_load_error(file);
  CHECK_CONTAINS(msg, file.string());
  CHECK_CONTAINS(msg, "law 'duplicate_param_law'");
  CHECK_CONTAINS(msg, "invalid schema");
  CHECK_CONTAINS(msg, "parameter 'k_twice' is declared twice");
  rejected_by_registry("bad_schema_duplicate");
}

TEST_CASE("loader: a rejected plugin's law is not offered and find() says why") {
  Registry reg({builtin_dir(), test_plugin_dir("wrong_abi_major")});
  CHECK(reg.laws().size() == TRACKDYN_BUILTIN_LAW_COUNT);
  try {
    (void)reg.find("abi2_law");
    FAIL("find() found a law of a rejected plugin");
  } catch (const PluginError& e) {
    const std::string msg = e.what();
    CHECK_CONTAINS(msg, "unknown foundation law 'abi2_law'");
    CHECK_CONTAINS(msg, "rejected " + test_plugin_file("wrong_abi_major").string());
    CHECK_CONTAINS(msg, "has ABI major 2");
  }
}

// ---------------------------------------------------------------------------------------------
// Finding laws

TEST_CASE("loader: a missing law lists the available laws and the searched folders") {
  const fs::path nowhere = fs::temp_directory_path() / "trackdyn_no_such_plugin_folder";
  Registry reg({builtin_dir(), test_plugin_dir("good_extra"), nowhere});
  try {
    (void)reg.find("no_such_law");
    FAIL("find(\"no_such_law\") did not throw");
  } catch (const PluginError& e) {
    const std::string msg = e.what();
    CHECK_CONTAINS(msg, "unknown foundation law 'no_such_law'");
    CHECK_CONTAINS(msg, "available: " TRACKDYN_BUILTIN_LAWS " test_spring");
    CHECK_CONTAINS(msg, "searched: " + builtin_dir().string() + " " + test_plugin_dir("good_extra").string() +
                            " " + nowhere.string());
    CHECK_CONTAINS(msg, "TRACKDYN_PLUGIN_PATH");
    CHECK_CONTAINS(msg, "--plugin-dir");
  }
}

TEST_CASE("loader: an empty search path says that no law is available") {
  const fs::path nowhere = fs::temp_directory_path() / "trackdyn_no_such_plugin_folder";
  Registry reg({nowhere});
  CHECK(reg.laws().empty());
  CHECK(reg.rejected().empty());
  try {
    (void)reg.find("kelvin_voigt");
    FAIL("find() did not throw");
  } catch (const PluginError& e) {
    CHECK_CONTAINS(std::string(e.what()), "available: (none)");
    CHECK_CONTAINS(std::string(e.what()), "searched: " + nowhere.string());
  }
}

TEST_CASE("loader: the built-in folder offers kelvin_voigt and zener_preload with ids and versions") {
  Registry reg({builtin_dir()});
  CHECK(reg.rejected().empty());
  REQUIRE(reg.laws().size() == TRACKDYN_BUILTIN_LAW_COUNT);

  const Law& kv = reg.find("kelvin_voigt");
  CHECK(kv.plugin().id == "trackdyn.kelvin_voigt");
  CHECK(kv.plugin().version == "1.1.0");
  CHECK(kv.plugin().abi_major == TRACKDYN_ABI_MAJOR);
  CHECK(kv.plugin().abi_minor == TRACKDYN_ABI_MINOR);
  CHECK(kv.plugin().file.filename() == "trackdyn_kelvin_voigt.so");
  CHECK(kv.plugin().file.is_absolute());
  CHECK(kv.plugin().file_hash.size() == 16);
  CHECK(kv.has_complex_stiffness());
  REQUIRE(kv.schema().size() == 2);
  CHECK(std::string(kv.schema()[0].name) == "k");
  CHECK(kv.schema()[0].required == 1);
  CHECK(std::string(kv.schema()[1].name) == "c");

  const Law& zp = reg.find("zener_preload");
  CHECK(zp.plugin().id == "trackdyn.zener_preload");
  CHECK(zp.plugin().version == "1.1.0");
  CHECK(zp.plugin().file.filename() == "trackdyn_zener_preload.so");
  CHECK(zp.plugin().file_hash != kv.plugin().file_hash);
  std::vector<std::string> names;
  for (const auto& p : zp.schema()) names.emplace_back(p.name);
  CHECK(names == std::vector<std::string>{"k1_0", "k2_0", "c2_0", "P0", "x", "preload_measure",
                                          "reference_length", "form"});
  CHECK(zp.schema()[4].lower == -1.0);
  CHECK(zp.schema()[4].upper == 1.0);
  CHECK(!zp.equations().empty());
}

TEST_CASE("loader: the built-in folder of this build is the default first folder") {
  ScopedEnv env("TRACKDYN_PLUGIN_PATH", std::nullopt);
  CHECK(fs::weakly_canonical(Registry::builtin_folder()) == fs::weakly_canonical(builtin_dir()));
  const auto folders = Registry::default_folders({"/extra/a"});
  REQUIRE(folders.size() == 2);
  CHECK(folders[1] == fs::path("/extra/a"));
}

TEST_CASE("loader: TRACKDYN_PLUGIN_PATH adds folders between the built-in folder and --plugin-dir") {
  const fs::path good = test_plugin_dir("good_extra");
  {
    ScopedEnv env("TRACKDYN_PLUGIN_PATH", std::nullopt);
    Registry reg(Registry::default_folders());
    CHECK_THROWS_AS((void)reg.find("test_spring"), PluginError);
  }
  ScopedEnv env("TRACKDYN_PLUGIN_PATH", "/nonexistent/trackdyn_a::" + good.string());
  const auto folders = Registry::default_folders({"/extra/b"});
  REQUIRE(folders.size() == 4);
  CHECK(fs::weakly_canonical(folders[0]) == fs::weakly_canonical(builtin_dir()));
  CHECK(folders[1] == fs::path("/nonexistent/trackdyn_a"));
  CHECK(folders[2] == good);
  CHECK(folders[3] == fs::path("/extra/b"));

  Registry reg(folders);
  CHECK(reg.rejected().empty());
  const Law& law = reg.find("test_spring");
  CHECK(law.plugin().id == "trackdyn.test.good_extra");
  CHECK(law.plugin().version == "0.3.1");
  CHECK(law.plugin().file == fs::absolute(test_plugin_file("good_extra")));
  CHECK(law.summary() == "linear spring k per unit length (test plugin)");
  CHECK(reg.find("kelvin_voigt").plugin().id == "trackdyn.kelvin_voigt");
}

TEST_CASE("loader: the first folder that provides a law name wins") {
  TempDir dir;
  const fs::path copy = dir.path() / "trackdyn_good_extra_copy.so";
  fs::copy_file(test_plugin_file("good_extra"), copy);
  {
    Registry reg({test_plugin_dir("good_extra"), dir.path()});
    CHECK(reg.laws().size() == 1);
    CHECK(reg.find("test_spring").plugin().file == fs::absolute(test_plugin_file("good_extra")));
  }
  {
    Registry reg({dir.path(), test_plugin_dir("good_extra")});
    CHECK(reg.laws().size() == 1);
    CHECK(reg.find("test_spring").plugin().file == fs::absolute(copy));
  }
}

// ---------------------------------------------------------------------------------------------
// Instances

TEST_CASE("loader: a law instance keeps its library loaded after the Registry is destroyed") {
  const fs::path file = test_plugin_file("good_extra");
  std::shared_ptr<LawInstance> instance;
  {
    auto reg = std::make_unique<Registry>(std::vector<fs::path>{test_plugin_dir("good_extra")});
    const Law& law = reg->find("test_spring");
    const std::vector<double> values{2e7};
    instance = law.create(values);
    REQUIRE(is_mapped(file));
  }  // the Registry, its Law table and its own library handle are gone
  CHECK(is_mapped(file));
  CHECK(instance->law().name() == "test_spring");
  CHECK(instance->state_size() == 0);
  REQUIRE(instance->values().size() == 1);
  CHECK(instance->values()[0] == 2e7);

  Batch b({1e-3, -2e-3}, {0.5, 0.25}, instance->state_size());
  CHECK(instance->evaluate(b.raw, b.message) == TD_OK);
  CHECK(b.raw.failed_index == -1);
  CHECK(b.force[0] == doctest::Approx(0.5 * 2e7 * 1e-3));
  CHECK(b.force[1] == doctest::Approx(0.25 * 2e7 * -2e-3));
  CHECK(b.dfdu[0] == doctest::Approx(0.5 * 2e7));

  // The last owner lets go: the library is unloaded (so the check above can fail).
  instance.reset();
  CHECK_FALSE(is_mapped(file));
}

TEST_CASE("loader: a law instance's plugin information stays valid after the Registry is destroyed") {
  // run.json provenance reads instance->law().plugin() (id, version, file, hash) from the
  // scenario's law instance; the instance must not depend on the Registry for it.
  std::shared_ptr<LawInstance> instance;
  {
    Registry reg({test_plugin_dir("good_extra")});
    instance = reg.find("test_spring").create(std::vector<double>{1e7});
  }
  // Make the outcome deterministic instead of depending on what freed memory still holds: new
  // PluginInfo objects take the place of any the Registry freed (malloc reuses the most recently
  // freed block of a size first), so a dangling reference reads "clobbered".
  std::vector<std::unique_ptr<trackdyn::plugin::PluginInfo>> clobber;
  for (int i = 0; i < 8; ++i) {
    clobber.push_back(std::make_unique<trackdyn::plugin::PluginInfo>());
    clobber.back()->id = "clobbered";
    clobber.back()->version = "clobbered";
  }
  CHECK(instance->law().plugin().id == "trackdyn.test.good_extra");
  CHECK(instance->law().plugin().version == "0.3.1");
}

TEST_CASE("loader: a law constructor's InvalidParameter becomes a PluginError naming law and plugin") {
  Registry reg({test_plugin_dir("throwing")});
  REQUIRE(reg.rejected().empty());
  const Law& law = reg.find("test_throwing");
  try {
    (void)law.create(std::vector<double>{1e7, 1.0, 1.0, 1e30, 0.0, 0.0});
    FAIL("create() accepted refuse = 1");
  } catch (const PluginError& e) {
    const std::string msg = e.what();
    CHECK_CONTAINS(msg, "law 'test_throwing'");
    CHECK_CONTAINS(msg, "plugin trackdyn.test.throwing 1.2.0");
    CHECK_CONTAINS(msg, "refused its parameters");
    CHECK_CONTAINS(msg, "refuse = 1: test_throwing refuses to be created");
  }
  // The same law with acceptable values is created normally.
  CHECK_NOTHROW((void)law.create(std::vector<double>{1e7, 1.0, 0.0, 1e30, 0.0, 0.0}));
}

TEST_CASE("loader: a failing evaluate() reports TD_ERROR_NUMERICAL with the point and the law") {
  Registry reg({test_plugin_dir("throwing")});
  const auto instance = reg.find("test_throwing").create(std::vector<double>{1e7, 1e-3, 0.0, 1e30, 0.0, 0.0});
  Batch ok({1e-4, 5e-4}, {1.0, 1.0}, instance->state_size());
  CHECK(instance->evaluate(ok.raw, ok.message) == TD_OK);
  CHECK(ok.raw.failed_index == -1);

  Batch bad({1e-4, 2e-3, 3e-3}, {1.0, 1.0, 1.0}, instance->state_size());
  CHECK(instance->evaluate(bad.raw, bad.message) == TD_ERROR_NUMERICAL);
  CHECK(bad.raw.failed_index == 1);
  const std::string msg = bad.message.text;
  CHECK_CONTAINS(msg, "test_throwing: update failed at point 1");
  CHECK_CONTAINS(msg, "u = 0.002 m");
}

TEST_CASE("loader: a plugin built against ABI 1.0 (shorter td_law) loads, and has no harmonic stiffness") {
  Registry reg({test_plugin_dir("abi_1_0")});
  REQUIRE(reg.rejected().empty());
  REQUIRE(reg.laws().size() == 2);  // the table is walked with the plugin's own stride
  const Law& a = reg.find("abi10_law");
  const Law& b = reg.find("abi10_law_b");
  CHECK(a.plugin().abi_minor == 0);
  CHECK(!a.has_harmonic_stiffness());  // the bytes after a 1.0 entry are never read
  CHECK(!b.has_harmonic_stiffness());
  const double k = 1.0;
  const auto instance = b.create(std::span<const double>(&k, 1));
  CHECK(!instance->harmonic_stiffness(1.0, 0.0, 1e-4, 1.0).has_value());  // no K* either
}

TEST_CASE("loader: an amplitude-dependent law states its harmonic stiffness, the others fall back to K*") {
  Registry reg({builtin_dir()});
  const Law& kv = reg.find("kelvin_voigt");
  CHECK(!kv.has_harmonic_stiffness());
  const std::vector<double> values{2e6, 3e3};
  const auto instance = kv.create(values);
  const auto K = instance->harmonic_stiffness(10.0, 0.0, 1e-3, 0.5);
  REQUIRE(K.has_value());
  CHECK(K->real() == doctest::Approx(1e6));
  CHECK(K->imag() == doctest::Approx(0.5 * 10.0 * 3e3));
}
