// libFuzzer target: the measured-data readers on arbitrary bytes, chosen by the first byte (mod 3):
// 0 a measured table (comma- or tab-separated, SI or DMA headers), 1 a time-history record, 2 an
// index (.toml: a tables index or a histories index, through read_measured_data) beside a fixed
// table t.tsv and a fixed history h.csv it may name. Every input must either read or be refused
// with input::InputError; anything else (a crash, a sanitizer report, another exception) is a bug.
//   build-fuzz/fuzz/fuzz_measured fuzz/corpus/measured -max_total_time=60
#include "fuzz_file.hpp"
#include "input/input_error.hpp"
#include "lab/measured_data.hpp"
#include "lab/measured_histories.hpp"
#include "lab/measured_table.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

namespace {

// The files an index may name, written once next to the scratch index.
void write_neighbours(const std::filesystem::path& dir) {
  std::ofstream table(dir / "t.tsv");
  table << "Angular Frequency (rad/s)\tStorage Modulus\tLoss Modulus\tOscillation strain (%)\n"
           "0.3\t55.6\t7.0\t0.1\n3.0\t65.2\t5.5\t0.1\n30.0\t72.3\t4.1\t0.1\n";
  std::ofstream history(dir / "h.csv");
  history << "time_s,force_N,displacement_m\n";
  for (int i = 0; i < 400; ++i) {
    const double t = i / 100.0, w = 2.0 * M_PI;
    history << t << ',' << 6000.0 + 1000.0 * std::sin(w * t) << ',' << 1e-4 + 2e-5 * std::sin(w * t - 0.1)
            << '\n';
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const trackdyn::fuzz::ScratchFile table("measured.csv");
  static const trackdyn::fuzz::ScratchFile index("index.toml");
  static const bool neighbours = (write_neighbours(index.path().parent_path()), true);
  (void)neighbours;
  if (size == 0) return 0;
  const int mode = data[0] % 3;
  const trackdyn::fuzz::ScratchFile& file = mode == 2 ? index : table;
  file.write(data + 1, size - 1);
  try {
    if (mode == 0)
      (void)trackdyn::lab::read_measured_table(file.path());
    else if (mode == 1)
      (void)trackdyn::lab::read_history(file.path());
    else
      (void)trackdyn::lab::read_measured_data(file.path());
  } catch (const trackdyn::input::InputError&) {
  }
  return 0;
}
