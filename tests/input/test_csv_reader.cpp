// The one CSV reader (input/csv_reader.hpp): numbers of a cell, line numbers of the file as written
// (comments and blank lines counted), the separator, and the message of a file that cannot be read.
#include "input/csv_reader.hpp"
#include "input/input_error.hpp"
#include "support/temp_dir.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>

using namespace trackdyn;

TEST_CASE("csv reader: a cell is a number only when the whole cell is one, and subnormals are numbers") {
  // 4.9e-324 is the smallest subnormal double (2^-1074): std::stod throws on it (ERANGE), the
  // reader keeps it. A decimal comma, a unit after the value or an empty cell is not a number.
  CHECK(input::parse_number("1.5e3") == 1500.0);
  CHECK(input::parse_number("-0.25") == -0.25);
  CHECK(input::parse_number("4.9e-324") == std::numeric_limits<double>::denorm_min());
  CHECK(input::parse_number("2.2250738585072009e-308") ==
        std::nextafter(std::numeric_limits<double>::min(), 0.0));
  CHECK_FALSE(input::parse_number("1,5").has_value());
  CHECK_FALSE(input::parse_number("12 mm").has_value());
  CHECK_FALSE(input::parse_number("").has_value());
  CHECK_FALSE(input::parse_number("abc").has_value());
  CHECK(std::isinf(*input::parse_number("inf")));  // a number, refused as non-finite by the callers
}

TEST_CASE("csv reader: lines keep their numbers in the file while comments, blank lines and CR are skipped") {
  // Line 1 comment, 2 header, 3 blank, 4 data, 5 comment, 6 data (CRLF): data on lines 4 and 6.
  testing::TempDir dir;
  const auto file = dir.write("t.csv", "# a comment\r\ntime_s, force_N\r\n\r\n0, 1.5\r\n# again\r\n1,2\r\n");
  input::CsvReader csv(file, "cannot read");
  input::CsvLine line;
  REQUIRE(csv.header(line));
  CHECK(line.number == 2);
  CHECK(line.cells == std::vector<std::string>{"time_s", "force_N"});
  REQUIRE(csv.preamble().size() == 1);
  CHECK(csv.preamble()[0].number == 1);
  REQUIRE(csv.next(line));
  CHECK(line.number == 4);
  CHECK(line.cells == std::vector<std::string>{"0", "1.5"});
  REQUIRE(csv.next(line));
  CHECK(line.number == 6);
  CHECK(line.cells == std::vector<std::string>{"1", "2"});
  CHECK(csv.at(line.number) == file.string() + ":6: ");
  CHECK_FALSE(csv.next(line));
  CHECK(input::column_index({"time_s", "force_N"}, "force_N") == 1u);
  CHECK_FALSE(input::column_index({"time_s", "force_N"}, "force").has_value());
}

TEST_CASE("csv reader: a header with a tab makes the tab the separator (when asked)") {
  testing::TempDir dir;
  const auto file = dir.write("t.tsv", "a (Hz)\tb, with comma\n1\t2\n");
  input::CsvReader csv(file, "cannot read");
  input::CsvLine line;
  REQUIRE(csv.header(line, true));
  CHECK(csv.separator() == '\t');
  CHECK(line.cells == std::vector<std::string>{"a (Hz)", "b, with comma"});
  REQUIRE(csv.next(line));
  CHECK(line.cells == std::vector<std::string>{"1", "2"});
}

TEST_CASE("csv reader: a file that cannot be opened is an input error naming the file") {
  testing::TempDir dir;
  const auto missing = dir.path() / "missing.csv";
  CHECK_THROWS_WITH_AS(
      input::CsvReader(missing, "cannot read the force signal: the file could not be opened"),
      (missing.string() + ": cannot read the force signal: the file could not be opened").c_str(),
      input::InputError);
}
