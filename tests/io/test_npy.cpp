// The .npy writer (io/npy.hpp): NEP 1 version 1.0 layout byte by byte, the data read back bit for
// bit (including NaN payloads, signed zeros and subnormals), the sidecar's columns and units, and
// numpy's own reading of the file when python3-numpy is installed (skipped otherwise).
#include "io/npy.hpp"
#include "support/temp_dir.hpp"

#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <bit>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

using namespace trackdyn;

namespace {
std::vector<unsigned char> npy_bytes_of(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
}  // namespace

TEST_CASE("npy writer: the version 1.0 header names '<f8', C order and the final shape") {
  // NEP 1: "\x93NUMPY", major 1, minor 0, a little-endian uint16 header length, a Python dict
  // literal ended by '\n', data starting at a multiple of 64 bytes; 3 rows x 2 columns of float64.
  testing::TempDir dir;
  const auto file = dir.path() / "t.npy";
  io::NpyWriter npy(file, {"time_s", "force_N"});
  npy.row({0.0, 1.0});
  npy.row({1.0, 2.0});
  npy.row({2.0, 3.0});
  npy.close();
  const auto b = npy_bytes_of(file);
  REQUIRE(b.size() == 128 + 3 * 2 * 8);
  CHECK(std::string(b.begin(), b.begin() + 6) == "\x93NUMPY");
  CHECK(b[6] == 1);
  CHECK(b[7] == 0);
  const std::size_t length = b[8] + 256u * b[9];
  CHECK((10 + length) % 64 == 0);
  const std::string dict(b.begin() + 10, b.begin() + 10 + static_cast<std::ptrdiff_t>(length));
  CHECK(dict.rfind("{'descr': '<f8', 'fortran_order': False, 'shape': (3, 2), }", 0) == 0);
  CHECK(dict.back() == '\n');
  // The first value after the header is 0.0, the second 1.0 = 0x3ff0000000000000 little-endian.
  CHECK(b[128 + 8 + 7] == 0x3f);
  CHECK(b[128 + 8 + 6] == 0xf0);
}

TEST_CASE("npy writer: what is written reads back bit for bit, with its columns and SI units") {
  // 2 000 rows of random bit patterns (every exponent, NaN payloads, -0, subnormals) over the
  // 64 KiB buffer: read_npy returns the identical bits; FILE.json names columns, units and shape.
  testing::TempDir dir;
  const auto file = dir.path() / "probe_midspan.npy";
  const std::vector<std::string> columns{"time_s", "deflection_m", "velocity_m_per_s",
                                         "acceleration_m_per_s2", "foundation_force_N"};
  std::mt19937_64 gen(7);
  std::vector<std::uint64_t> written;
  {
    io::NpyWriter npy(file, columns);
    std::vector<double> row(columns.size());
    for (int r = 0; r < 2000; ++r) {
      for (auto& v : row) {
        written.push_back(gen());
        v = std::bit_cast<double>(written.back());
      }
      npy.row(row);
    }
    npy.close();
  }
  const io::NpyTable t = io::read_npy(file);
  CHECK(t.rows == 2000);
  CHECK(t.columns == 5);
  REQUIRE(t.data.size() == written.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < written.size(); ++i)
    differ += std::bit_cast<std::uint64_t>(t.data[i]) != written[i];
  CHECK(differ == 0);
  std::ifstream side(dir.path() / "probe_midspan.npy.json");
  const auto j = nlohmann::json::parse(side);
  CHECK(j["columns"] == columns);
  CHECK(j["units"] == std::vector<std::string>{"s", "m", "m/s", "m/s^2", "N"});
  CHECK(j["shape"] == std::vector<std::size_t>{2000, 5});
  CHECK(j["dtype"] == "<f8");
}

TEST_CASE("npy writer: a row of the wrong width is refused, and an empty table has shape (0, n)") {
  testing::TempDir dir;
  io::NpyWriter npy(dir.path() / "e.npy", {"time_s", "x_m"});
  CHECK_THROWS_AS(npy.row({1.0}), std::logic_error);
  npy.close();
  const auto t = io::read_npy(dir.path() / "e.npy");
  CHECK(t.rows == 0);
  CHECK(t.columns == 2);
}

TEST_CASE("npy writer: numpy.load reads the file with the values written (skipped without numpy)") {
  // An independent reader: numpy's own. Values 0.5 * (r + 1) * (c + 1) are exact in binary.
  if (std::system("python3 -c 'import numpy' >/dev/null 2>&1") != 0) {
    MESSAGE("python3-numpy is not installed: numpy.load not tried");
    return;
  }
  testing::TempDir dir;
  const auto file = dir.path() / "n.npy";
  io::NpyWriter npy(file, {"a_m", "b_N", "c_s"});
  for (int r = 0; r < 4; ++r) npy.row({0.5 * (r + 1), 1.0 * (r + 1), 1.5 * (r + 1)});
  npy.close();
  const std::string cmd =
      "python3 -c \"import numpy as n, sys; a = n.load(sys.argv[1]); "
      "e = n.outer(n.arange(1, 5), [0.5, 1.0, 1.5]); "
      "sys.exit(0 if a.dtype == n.float64 and a.shape == (4, 3) and (a == e).all() else 1)\" " +
      file.string();
  CHECK(std::system(cmd.c_str()) == 0);
}
