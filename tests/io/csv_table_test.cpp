// The CSV reader's messages (io/csv_table.hpp) quote a bad field safely: control
// bytes as \xNN, never raw (they would drive the terminal or break the one-line
// message), and a long field cut short; UTF-8 text stays readable.
#include <doctest/doctest.h>

#include <string>

#include "io/csv_table.hpp"
#include "support/errors.hpp"

namespace dtraj::test {
namespace {

bool HasControlByte(const std::string& s) {
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) return true;
  }
  return false;
}

TEST_CASE("csv table: a bad number is quoted with its control bytes escaped") {
  const CsvTable t = CsvTable::Parse(std::string("mach,cd\n0.5,1\x01\x1b[31m\x7f\n", 21), "cd.csv");
  const std::string e = ErrorOf([&] { t.Number(t.rows()[0], 1); });
  CHECK(e == "cd.csv:2: column 'cd': expected a finite number, got '1\\x01\\x1b[31m\\x7f'");
  CHECK_FALSE(HasControlByte(e));
}

TEST_CASE("csv table: a long field is cut in the message, at a character boundary") {
  const std::string junk(5000, 'x');
  const CsvTable t = CsvTable::Parse("mach,cd\n0.5," + junk + "\n", "cd.csv");
  const std::string e = ErrorOf([&] { t.Number(t.rows()[0], 1); });
  CHECK(e == "cd.csv:2: column 'cd': expected a finite number, got '" + std::string(40, 'x') + "'...");

  // 39 ASCII bytes, then a two-byte character across the cut: left out whole
  const std::string text = std::string(39, 'a') + "\xc3\xa9" + "b";
  CHECK(Quoted(text) == "'" + std::string(39, 'a') + "'...");
  CHECK(Quoted("d\xc3\xa9j\xc3\xa0") == "'d\xc3\xa9j\xc3\xa0'");  // UTF-8 as it is
}

TEST_CASE("csv table: header and quoting errors escape the names too") {
  CHECK(ErrorOf([] { CsvTable::Parse("a\x02,A\x02\n", "t.csv"); }) ==
        "t.csv:1: header: column 'A\\x02' appears twice (columns 1 and 2)");
  const CsvTable t = CsvTable::Parse("mach,c\x1b" "d\n1,2\n", "t.csv");
  const std::string e = ErrorOf([&] { t.CheckColumns({"mach", "cd"}); });
  CHECK(Has(e, "t.csv:1: unknown column 'c\\x1bd'; expected columns among: mach, cd"));
  CHECK_FALSE(HasControlByte(e));
  CHECK(ErrorOf([] { CsvTable::Parse("a\n\"x\"y\x03\"\n", "t.csv"); }) ==
        "t.csv:2: quoted fields may not contain commas or quotes: 'x\"y\\x03'");
}

}  // namespace
}  // namespace dtraj::test
