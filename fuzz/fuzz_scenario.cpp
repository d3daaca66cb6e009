// libFuzzer target: the scenario reader (TOML syntax, keys, types, ranges, laws, variants) on
// arbitrary bytes. Every input must either load or be refused with input::InputError /
// plugin::PluginError; anything else (a crash, a sanitizer report, another exception) is a bug.
//   build-fuzz/fuzz/fuzz_scenario fuzz/corpus/scenario -max_total_time=60
#include "fuzz_file.hpp"
#include "input/input_error.hpp"
#include "plugin/registry.hpp"
#include "scenario/scenario.hpp"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const trackdyn::plugin::Registry registry(trackdyn::plugin::Registry::default_folders());
  static const trackdyn::fuzz::ScratchFile file("scenario.toml");
  file.write(data, size);
  try {
    (void)trackdyn::scenario::load_study(file.path(), registry);
  } catch (const trackdyn::input::InputError&) {
  } catch (const trackdyn::plugin::PluginError&) {
  }
  return 0;
}
