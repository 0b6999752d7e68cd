// The project's own documents are the reference: every docs/NAME.md that the
// README, docs/, the examples and the fuzz seeds name exists, and none of
// them points outside the repository or to the documents docs/ replaced
// (issue 14 item 8: a fuzz seed still cited "PHYSICS.md 8").
#include <doctest/doctest.h>

#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "support/temp_dir.hpp"

namespace dtraj::test {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = DTRAJ_SOURCE_DIR;

// The text files of README.md, docs/, examples/ and fuzz/corpus/ (files with a NUL are data).
std::vector<fs::path> Documents() {
  std::vector<fs::path> files{kSource / "README.md"};
  for (const char* dir : {"docs", "examples", "fuzz/corpus"}) {
    for (const fs::directory_entry& e : fs::recursive_directory_iterator(kSource / dir)) {
      if (!e.is_regular_file() || e.file_size() > (1u << 20)) continue;
      const std::string ext = e.path().extension().string();
      for (const char* text : {".md", ".toml", ".aero", ".csv", ".py", ".sh", ".json", ".p3d", ".txt", ".obj"})
        if (ext == text) files.push_back(e.path());
    }
  }
  return files;
}

}  // namespace

TEST_CASE("docs: the documents the project names exist, and none lies outside it") {
  const std::regex doc_ref(R"(docs/([A-Za-z0-9_]+\.md))");
  const std::regex outside(R"(PHYSICS\.md|DESIGN\.md|\.\./shared|\bshared/)");
  std::size_t files = 0, refs = 0;
  for (const fs::path& p : Documents()) {
    const std::string text = ReadText(p.string());
    if (text.find('\0') != std::string::npos) continue;
    ++files;
    CAPTURE(p.string());
    std::smatch m;
    const bool found = std::regex_search(text, m, outside);
    CHECK_MESSAGE(!found, m.str());
    for (auto it = std::sregex_iterator(text.begin(), text.end(), doc_ref); it != std::sregex_iterator(); ++it) {
      ++refs;
      CHECK_MESSAGE(fs::exists(kSource / "docs" / (*it)[1].str()), (*it)[0].str());
    }
  }
  CHECK(files > 50);
  CHECK(refs > 50);
}

}  // namespace dtraj::test
