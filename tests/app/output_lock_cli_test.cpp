// Two commands on one output folder (io/atomic_file.hpp): while a run holds the
// folder's lock, a second `dtraj run` or a `dtraj report` into it is refused
// with one line naming the folder, and the first run's files stay as they were.
#include <doctest/doctest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "io/atomic_file.hpp"
#include "support/cli.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::test {
namespace {

namespace fs = std::filesystem;

const std::string kSourceDir = DTRAJ_SOURCE_DIR;

// Every file under `dir` but the lock with its bytes, in path order.
std::vector<std::pair<std::string, std::string>> Snapshot(const std::string& dir) {
  std::vector<std::pair<std::string, std::string>> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().filename() != FolderLock::kFileName) {
      files.emplace_back(e.path().string(), ReadText(e.path().string()));
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST_CASE("app run: a folder another run holds is refused by name, and its files stay intact") {
  TempDir tmp("dtraj-lock");
  const std::string out = tmp / "out";
  const std::string run = "run " + Quote(kSourceDir + "/examples/default/case.toml") + " --out " + Quote(out);
  REQUIRE(Dtraj(tmp, run).status == 0);
  const auto before = Snapshot(out);
  REQUIRE(before.size() > 3);

  {
    // stands for a first run still writing (the lock a run holds from its
    // output folder's creation to its last file)
    const FolderLock first(out, "test");
    const Result second = Dtraj(tmp, run);
    INFO("stderr: " << second.err);
    CHECK(second.status == 1);
    REQUIRE(Lines(second.err).size() == 1);
    CHECK(second.err.rfind("dtraj: error: " + out + ": another dtraj process (pid " + std::to_string(::getpid()) +
                               ") is writing into this folder",
                           0) == 0);
    CHECK(second.err.find("dtraj run refuses to share it") != std::string::npos);
    CHECK(Snapshot(out) == before);  // nothing written, nothing torn

    const Result sample = Dtraj(tmp, run + " --sample 1");
    CHECK(sample.status == 1);
    CHECK(Lines(sample.err).size() == 1);

    const Result report = Dtraj(tmp, "report " + Quote(out));
    CHECK(report.status == 1);
    REQUIRE(Lines(report.err).size() == 1);
    CHECK(report.err.rfind("dtraj: error: " + out + ": another dtraj process", 0) == 0);
    CHECK(report.err.find("dtraj report refuses to share it") != std::string::npos);
    CHECK_FALSE(fs::exists(out + "/report"));
    CHECK(Snapshot(out) == before);
  }
  // released with its holder: the next run goes ahead
  const Result again = Dtraj(tmp, run);
  CHECK(again.status == 0);
  for (const auto& e : fs::recursive_directory_iterator(out)) CHECK(e.path().extension() != ".tmp");
}

}  // namespace
}  // namespace dtraj::test
