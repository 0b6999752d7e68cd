// The aero database text reader (io/aero_db_io.hpp, docs/aero_format.md).
// A database the reader accepts must describe, write and read back to the
// same text: the writer documents that it refuses only what the reader would.
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "fuzz/fuzz_support.hpp"
#include "io/aero_db_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dtraj;
  AeroDatabase db;
  if (!fuzz::Accepts([&] { db = ParseAeroDatabase(fuzz::AsText(data, size), "fuzz.aero"); })) return 0;
  (void)DescribeAeroDatabase(db);
  std::ostringstream first;
  WriteAeroDatabase(db, first);  // std::invalid_argument here is a finding: the reader took it
  const AeroDatabase again = ParseAeroDatabase(first.str(), "written.aero");
  std::ostringstream second;
  WriteAeroDatabase(again, second);
  if (first.str() != second.str()) {
    std::fprintf(stderr, "dtraj fuzz: the aero database does not round-trip\n--- first\n%s\n--- second\n%s\n",
                 first.str().c_str(), second.str().c_str());
    std::abort();
  }
  return 0;
}
