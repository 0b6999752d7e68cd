// The release CSV (docs/case_format.md, "Release CSV") through the case
// reader: the input is releases.csv of a fixed case, so the CSV splitter
// (io/csv_table.hpp) and the release columns' checks both see it.
#include "fuzz/case_files.hpp"
#include "io/csv_table.hpp"

namespace {
constexpr const char* kCase =  // after kCaseDebris (fuzz/case_files.hpp)
    "[initial]\n"
    "releases = \"fuzz_releases.csv\"\n";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dtraj;
  const std::string_view text = fuzz::AsText(data, size);
  // the splitter alone, and every field as a number
  fuzz::Accepts([&] {
    const CsvTable t = CsvTable::Parse(text, "fuzz.csv");
    for (const CsvTable::Row& row : t.rows()) {
      for (std::size_t c = 0; c < t.columns().size(); ++c) fuzz::Accepts([&] { (void)t.Number(row, static_cast<int>(c)); });
    }
  });
  fuzz::ReadCaseNaming(kCase, "fuzz_releases.csv", data, size, [](const Case&) {});
  return 0;
}
