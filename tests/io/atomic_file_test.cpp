// The atomic file writer and the output-folder lock (io/atomic_file.hpp): a
// temporary file of its own per write (two writers of one path never share
// one), none left behind on success or failure, the usual permissions; a
// second lock on a folder refused by name, and a lock released by the kernel
// when its holder is killed.
#include <doctest/doctest.h>

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/atomic_file.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::test {
namespace {

namespace fs = std::filesystem;

bool Has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

std::vector<std::string> Names(const fs::path& dir) {
  std::vector<std::string> v;
  for (const auto& e : fs::directory_iterator(dir)) v.push_back(e.path().filename().string());
  return v;
}

std::vector<std::string> Temps(const fs::path& dir) {
  std::vector<std::string> v;
  for (const std::string& n : Names(dir)) {
    if (n.size() > 4 && n.compare(n.size() - 4, 4, ".tmp") == 0) v.push_back(n);
  }
  return v;
}

std::string Error(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST_CASE("atomic file: each write has a temporary file of its own, gone after the rename") {
  TempDir dir("atomic");
  const std::string path = dir / "summary.csv";
  std::vector<std::string> seen;
  WriteFileAtomically(path, [&](std::ostream& outer) {
    outer << "outer\n";
    seen = Temps(dir.path());
    // a second writer of the same path while the first is open (two runs, or
    // two threads): under a fixed NAME.tmp it would truncate the first's file
    WriteFileAtomically(path, [&](std::ostream& inner) {
      inner << "inner\n";
      const std::vector<std::string> both = Temps(dir.path());
      CHECK(both.size() == 2);
    });
    CHECK(ReadText(path) == "inner\n");
    outer << "more\n";
  });
  REQUIRE(seen.size() == 1);
  CHECK(seen[0].rfind(".summary.csv.", 0) == 0);  // hidden, beside the target, ending .tmp
  CHECK(ReadText(path) == "outer\nmore\n");       // whole: the last rename wins, nothing torn
  CHECK(Names(dir.path()) == std::vector<std::string>{"summary.csv"});
}

TEST_CASE("atomic file: a failing writer leaves the old file and no temporary file") {
  TempDir dir("atomic");
  const std::string path = dir.Write("events.csv", "old\n");
  CHECK_THROWS_AS(WriteFileAtomically(path,
                                      [](std::ostream& os) {
                                        os << "half";
                                        throw std::runtime_error("stop");
                                      }),
                  std::runtime_error);
  CHECK(ReadText(path) == "old\n");
  CHECK(Names(dir.path()) == std::vector<std::string>{"events.csv"});

  // a folder that does not exist: an error naming the path, nothing made
  const std::string missing = dir / "nothere/x.csv";
  CHECK(Has(Error([&] { WriteFileAtomically(missing, [](std::ostream& os) { os << "x"; }); }), missing));
  CHECK_FALSE(fs::exists(dir / "nothere"));
}

TEST_CASE("atomic file: a new file has the permissions of any new file (0666 less the umask)") {
  TempDir dir("atomic");
  const mode_t mask = ::umask(022);
  const std::string path = dir / "a.csv";
  WriteFileAtomically(path, [](std::ostream& os) { os << "x\n"; });
  ::umask(mask);
  struct stat st {};
  REQUIRE(::stat(path.c_str(), &st) == 0);
  CHECK((st.st_mode & 0777) == 0644);
}

TEST_CASE("folder lock: a second holder is refused by name, and the lock ends with its holder") {
  TempDir dir("atomic");
  const std::string folder = dir.path().string();
  {
    const FolderLock first(folder, "dtraj run");
    const std::string msg = Error([&] { const FolderLock second(folder, "dtraj run"); });
    INFO(msg);
    CHECK(msg.rfind(folder + ": another dtraj process (pid " + std::to_string(::getpid()) + ")", 0) == 0);
    CHECK(Has(msg, "dtraj run refuses to share it"));
  }
  { const FolderLock again(folder, "dtraj run"); }  // released with its holder

  // a holder killed with SIGKILL leaves no stale lock: the kernel drops it
  int ready[2];
  REQUIRE(::pipe(ready) == 0);
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    try {
      const FolderLock held(folder, "child");
      const char c = 1;
      if (::write(ready[1], &c, 1) != 1) ::_exit(2);
      ::pause();
    } catch (...) {
    }
    ::_exit(1);
  }
  ::close(ready[1]);
  char c = 0;
  REQUIRE(::read(ready[0], &c, 1) == 1);
  ::close(ready[0]);
  CHECK(Has(Error([&] { const FolderLock refused(folder, "dtraj run"); }), "(pid " + std::to_string(child) + ")"));
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  CHECK(Error([&] { const FolderLock after(folder, "dtraj run"); }) == "(no error)");
  CHECK(fs::exists(dir / FolderLock::kFileName));
}

TEST_CASE("folder lock: a folder that does not exist is an error naming it") {
  TempDir dir("atomic");
  const std::string missing = dir / "nothere";
  CHECK(Has(Error([&] { const FolderLock lock(missing, "dtraj run"); }), missing + ": cannot create the lock file"));
}

}  // namespace
}  // namespace dtraj::test
