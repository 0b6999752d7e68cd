// The wind table CSV ([environment.wind] model = "table", file = ...,
// docs/case_format.md) through the case reader.
#include "fuzz/case_files.hpp"

namespace {
constexpr const char* kCase =  // after kCaseDebris (fuzz/case_files.hpp)
    "[environment.wind]\n"
    "model = \"table\"\n"
    "file = \"fuzz_wind.csv\"\n"
    "[initial]\n"
    "position = [0.0, 0.0, 100.0]\n";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dtraj::fuzz::ReadCaseNaming(kCase, "fuzz_wind.csv", data, size, [](const dtraj::Case&) {});
  return 0;
}
