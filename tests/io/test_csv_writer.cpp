// The CSV writer's numbers (io/csv_writer.hpp, io/text.hpp number_chars): std::to_chars with a
// precision writes the text printf's %.10g writes (C++20 [charconv.to.chars]), so the result
// files are byte-identical to the printf writer's; checked here against snprintf itself.
#include "io/csv_writer.hpp"
#include "io/text.hpp"
#include "support/temp_dir.hpp"

#include <doctest/doctest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>

using namespace trackdyn;

namespace {
std::string csv_printf_text(double v, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}
std::string csv_chars_text(double v, int digits) {
  char b[io::max_number_chars];
  return {b, io::number_chars(b, b + sizeof b, v, digits)};
}
}  // namespace

TEST_CASE("number_chars writes printf's %.Ng for every kind of double") {
  // Independent reference: glibc's snprintf. Edge cases: signed zero, subnormals, the largest and
  // smallest normals, the switch between fixed and exponent notation at 1e-5 and 1e10, values
  // that round up to a new decade (9.9999999995 -> 10), inf and NaN of both signs.
  const double edge[] = {0.0,
                         -0.0,
                         1.0,
                         -1.0,
                         0.1,
                         1e-5,
                         9.9999999999e-5,
                         1e10,
                         9999999999.5,
                         9.9999999995,
                         0.00012345678905,
                         std::numeric_limits<double>::denorm_min(),
                         std::numeric_limits<double>::min(),
                         std::numeric_limits<double>::max(),
                         -std::numeric_limits<double>::max(),
                         std::numeric_limits<double>::infinity(),
                         -std::numeric_limits<double>::infinity(),
                         std::numeric_limits<double>::quiet_NaN(),
                         -std::numeric_limits<double>::quiet_NaN()};
  for (const double v : edge)
    for (const int digits : {4, 6, 10, 17}) CHECK(csv_chars_text(v, digits) == csv_printf_text(v, digits));
  // Random bit patterns cover every exponent; random values of a simulation's magnitudes cover
  // the ties of the 10th digit.
  std::mt19937_64 bits(21);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-12, 12);
  int mismatches = 0;
  for (int i = 0; i < 50000; ++i) {
    const double a = std::bit_cast<double>(bits());
    const double b = std::ldexp(mantissa(bits), exponent(bits) * 3);
    for (const double v : {a, b})
      if (csv_chars_text(v, 10) != csv_printf_text(v, 10)) ++mismatches;
  }
  CHECK(mismatches == 0);
}

TEST_CASE("csv writer: header, comments and rows as %.10g text, one line per row") {
  // The file a printf writer wrote: "# " comments, the header, then %.10g values with ',' and '\n'.
  testing::TempDir dir;
  const auto file = dir.path() / "t.csv";
  {
    io::CsvWriter csv(file, {"time_s", "force_N"}, {"sample_length_m = 0.75"});
    csv.row({0.0, 1.0 / 3.0});
    csv.row({2e-5, -55e3});
    csv.close();
  }
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  CHECK(text.str() ==
        "# sample_length_m = 0.75\ntime_s,force_N\n0," + csv_printf_text(1.0 / 3.0, 10) + "\n2e-05,-55000\n");
}

TEST_CASE("csv writer: a row wider than its buffer and many rows are written whole") {
  // 10 000 values of 17 characters in one row (more than the 64 KiB buffer), then 5 000 short
  // rows crossing the buffer boundary: every line reads back with its values.
  testing::TempDir dir;
  const auto file = dir.path() / "wide.csv";
  std::vector<double> wide(10000, -1.234567891e-300);
  {
    io::CsvWriter csv(file, {"a"});
    csv.row(wide);
    for (int i = 0; i < 5000; ++i) csv.row({static_cast<double>(i) * 0.1});
    csv.close();
  }
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  CHECK(line.size() == 10000 * 18 - 1);
  int rows = 0;
  while (std::getline(in, line)) {
    CHECK(line == csv_printf_text(static_cast<double>(rows) * 0.1, 10));
    ++rows;
  }
  CHECK(rows == 5000);
}
