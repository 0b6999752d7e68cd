// The wind table CSV ([environment.wind] model = "table", file = ...,
// docs/case_format.md) through the case reader.
#include "fuzz/case_files.hpp"
#include "io/case_reader.hpp"

namespace {
constexpr const char* kCase =
    "[debris]\n"
    "aero = \"block.aero\"\n"
    "mass = 2.0\n"
    "inertia = [0.01, 0.02, 0.025]\n"
    "[environment.wind]\n"
    "model = \"table\"\n"
    "file = \"fuzz_wind.csv\"\n"
    "[initial]\n"
    "position = [0.0, 0.0, 100.0]\n";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dtraj;
  const std::string case_path = fuzz::CaseWorkFiles();
  fuzz::WriteWorkFile("fuzz_wind.csv", fuzz::AsText(data, size));
  fuzz::Accepts([&] { (void)ParseCase(kCase, case_path); });
  return 0;
}
