// The project's own documents are the reference: every docs/NAME.md that the
// README, docs/, the examples and the fuzz seeds name exists, and none of
// them points outside the repository or to the documents docs/ replaced
// (issue 14 item 8: a fuzz seed still cited "PHYSICS.md 8").
#include <doctest/doctest.h>

#include <cctype>
#include <filesystem>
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

// The places `needle` occurs in text where `ok_before` accepts the character before it (or the start).
template <class Before>
std::vector<std::size_t> Occurrences(const std::string& text, const std::string& needle, Before ok_before) {
  std::vector<std::size_t> at;
  for (std::size_t i = text.find(needle); i != std::string::npos; i = text.find(needle, i + 1))
    if (i == 0 || ok_before(text[i - 1])) at.push_back(i);
  return at;
}

TEST_CASE("docs: the documents the project names exist, and none lies outside it") {
  // (plain string search: GCC 12's <regex> warns under the sanitizer build's -Werror)
  auto any = [](char) { return true; };
  auto word_start = [](char c) { return !(std::isalnum(static_cast<unsigned char>(c)) || c == '_'); };
  std::size_t files = 0, refs = 0;
  for (const fs::path& p : Documents()) {
    const std::string text = ReadText(p.string());
    if (text.find('\0') != std::string::npos) continue;
    ++files;
    CAPTURE(p.string());
    for (const char* bad : {"PHYSICS.md", "DESIGN.md", "../shared"})
      CHECK_MESSAGE(Occurrences(text, bad, any).empty(), bad);
    CHECK_MESSAGE(Occurrences(text, "shared/", word_start).empty(), "shared/");
    // docs/NAME.md with NAME of letters, digits and underscores
    for (std::size_t i : Occurrences(text, "docs/", any)) {
      std::size_t j = i + 5;
      while (j < text.size() && (std::isalnum(static_cast<unsigned char>(text[j])) || text[j] == '_')) ++j;
      if (j == i + 5 || text.compare(j, 3, ".md") != 0) continue;
      ++refs;
      const std::string name = text.substr(i + 5, j + 3 - (i + 5)), cited = "docs/" + name;
      CHECK_MESSAGE(fs::exists(kSource / "docs" / name), cited);
    }
  }
  CHECK(files > 50);
  CHECK(refs > 50);
}

}  // namespace dtraj::test
