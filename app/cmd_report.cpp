// `dtraj report OUTDIR`: the plots and the HTML page of a run, drawn by the
// matplotlib script report/dtraj_report.py from the run's tables (summary,
// events, statistics/, trajectories/, paraview/scene.vtp). The script lives
// in the source tree (DTRAJ_REPORT_SCRIPT, or the environment variable of
// that name) and runs as a child process without a shell, while this process
// holds the folder's lock (io/atomic_file.hpp).
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "io/atomic_file.hpp"

extern char** environ;

namespace dtraj::cli {
namespace fs = std::filesystem;

namespace {

// DTRAJ_REPORT_SCRIPT from the environment, else the installed copy
// (share/dtraj/ beside the installed bin/dtraj), else the source tree's.
std::string ScriptPath() {
  if (const char* env = std::getenv("DTRAJ_REPORT_SCRIPT"); env && *env) return env;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = self.parent_path() / DTRAJ_INSTALLED_REPORT_SCRIPT;
    if (fs::is_regular_file(installed, ec)) return installed.lexically_normal().string();
  }
  return DTRAJ_REPORT_SCRIPT;
}

}  // namespace

int Report(const ReportOptions& opt) {
  const fs::path out(opt.out_dir);
  std::error_code ec;
  if (!fs::is_directory(out, ec)) throw std::runtime_error(opt.out_dir + ": not a folder (expected a run's output folder)");
  if (!fs::is_regular_file(out / "summary.csv", ec))
    throw std::runtime_error(opt.out_dir + ": no summary.csv here; run `dtraj run CASE` first (its output folder)");
  const std::string script = ScriptPath();
  if (!fs::is_regular_file(script, ec))
    throw std::runtime_error(script + ": the report script is missing (set DTRAJ_REPORT_SCRIPT to report/dtraj_report.py)");

  // a run still writing into the folder would be drawn half-done, and two
  // reports would write report/ together
  const FolderLock lock(opt.out_dir, "dtraj report");

  std::string python = opt.python;
  if (python.empty()) python = fs::exists("/usr/bin/python3", ec) ? "/usr/bin/python3" : "python3";
  std::vector<std::string> args = {python, script, opt.out_dir};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ);
  if (rc != 0)
    throw std::runtime_error("cannot start " + python + ": " + std::strerror(rc) +
                             " (the report needs Python 3 with matplotlib: scripts/setup.sh installs python3-matplotlib)");
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error(std::string("waiting for the report script: ") + std::strerror(errno));
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status) == 0 ? 0 : 1;
  std::cerr << "dtraj: error: the report script ended abnormally\n";
  return 1;
}

}  // namespace dtraj::cli
