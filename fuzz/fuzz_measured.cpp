// libFuzzer target: the measured-data readers on arbitrary bytes — a measured table (CSV) and a
// time-history record (CSV), chosen by the first byte. Every input must either read or be refused
// with scenario::InputError; anything else (a crash, a sanitizer report, another exception) is a bug.
//   build-fuzz/fuzz/fuzz_measured fuzz/corpus/measured -max_total_time=60
#include "fuzz_file.hpp"
#include "lab/measured_histories.hpp"
#include "lab/measured_table.hpp"
#include "scenario/input_error.hpp"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const trackdyn::fuzz::ScratchFile file("measured.csv");
  if (size == 0) return 0;
  const bool history = (data[0] & 1) != 0;
  file.write(data + 1, size - 1);
  try {
    if (history)
      (void)trackdyn::lab::read_history(file.path());
    else
      (void)trackdyn::lab::read_measured_table(file.path());
  } catch (const trackdyn::scenario::InputError&) {
  }
  return 0;
}
