// Running the `dtraj` program from tests: captured output, exit status, and
// small text helpers for the CSV files it writes.
#pragma once

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/temp_dir.hpp"

namespace dtraj::test {

inline const std::string kCli = DTRAJ_CLI_PATH;

inline std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct Result {
  int status = -1;  // exit status
  std::string out, err;
};

// Starts `dtraj ARGS...` in the background, stdout and stderr going to
// dir/stdout.txt and dir/stderr.txt; returns its pid (-1 if it could not start).
inline pid_t SpawnDtraj(const TempDir& dir, std::vector<std::string> args) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, (dir / "stdout.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, (dir / "stderr.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  args.insert(args.begin(), kCli);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, kCli.c_str(), &actions, nullptr, argv.data(), environ) != 0) pid = -1;
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

// Runs `dtraj ARGS` with stdout and stderr captured in files of `dir`; a
// `shell_prefix` runs first in the same shell (e.g. "ulimit -v N && ").
inline Result Dtraj(const TempDir& dir, const std::string& args, const std::string& shell_prefix = "") {
  const std::string out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = shell_prefix + Quote(kCli) + " " + args + " >" + Quote(out) + " 2>" + Quote(err);
  const int raw = std::system(cmd.c_str());
  Result r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = ReadText(out);
  r.err = ReadText(err);
  return r;
}

inline std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The comma-separated fields of a CSV line (dtraj's outputs quote nothing).
inline std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> f;
  std::istringstream in(line);
  for (std::string x; std::getline(in, x, ',');) f.push_back(x);
  return f;
}

inline std::string Join(const std::vector<std::string>& cols) {
  std::string s;
  for (const std::string& c : cols) s += (s.empty() ? "" : ",") + c;
  return s;
}

// A statistics CSV without its last column when that is run_id (the run's
// id, which differs between cases that fly the same samples from other files).
inline std::string WithoutRunId(const std::string& csv) {
  const std::vector<std::string> lines = Lines(csv);
  if (lines.empty() || lines[0].size() < 7 || lines[0].compare(lines[0].size() - 7, 7, ",run_id") != 0) return csv;
  std::string out;
  for (const std::string& line : lines) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

// The "run_id" of a result folder's manifest.json text ("" if none).
inline std::string ManifestRunId(const std::string& json) {
  const std::string key = "\"run_id\": \"";
  const std::size_t at = json.find(key);
  if (at == std::string::npos) return "";
  return json.substr(at + key.size(), json.find('"', at + key.size()) - at - key.size());
}

// The pad demo with [statistics] shadow_3dof, written into `tmp` (its inputs
// named by absolute path, so that the copy reads the demo's files); its path.
inline std::string ShadowPadCase(const TempDir& tmp) {
  const std::string dir = std::string(DTRAJ_SOURCE_DIR) + "/examples/pad/";
  std::string text = ReadText(dir + "case.toml");
  for (const std::string name : {"../default/sphere.aero", "foam_plate.aero", "flow.xyz", "flow.q", "deck.obj",
                                 "tower.obj", "vehicle.obj", "releases.csv"}) {
    const std::string quoted = "\"" + name + "\"";
    for (std::size_t at = text.find(quoted); at != std::string::npos; at = text.find(quoted, at + 1))
      text.replace(at, quoted.size(), "\"" + dir + name + "\"");
  }
  const std::size_t at = text.find("[statistics]\n");
  if (at == std::string::npos) throw std::runtime_error("examples/pad/case.toml: no [statistics] section");
  text.insert(at + 13, "shadow_3dof = true\n");
  return tmp.Write("pad_shadow.toml", text);
}

// A sphere dropped from rest in still air from 5 m falls straight down, so it
// lands at its drawn x offset, uniform on [-1, 1] m: in the ground zone "east"
// (x in [0.5, 2] m) with probability 1/4 exactly. `size` is "samples = N", or
// "max_samples = N" and the targets of a precision-driven run.
inline std::string QuarterDropCase(const std::string& size) {
  return "name = \"drop\"\n"
         "[debris]\naero = \"" + std::string(DTRAJ_SOURCE_DIR) + "/examples/default/sphere.aero\"\nmass = 0.5\n"
         "inertia = [5e-4, 5e-4, 5e-4]\n"
         "[environment]\natmosphere = \"uniform\"\n"
         "[integrator]\nmethod = \"rk4\"\ndt = 0.02\n[end]\nt_max = 10.0\n"
         "[initial]\nposition = [0.0, 0.0, 5.0]\n"
         "[monte_carlo]\nseed = 11\n" + size + "\n"
         "[dispersions]\nposition = { x = { dist = \"uniform\", min = -1.0, max = 1.0 } }\n"
         "[statistics]\nenvelope = false\n"
         "[[statistics.zones]]\nname = \"east\"\nsurface = \"ground\"\nmin = [0.5, -1, -1]\nmax = [2, 1, 1]\n"
         "[output]\nhistory = false\nparaview = false\n";
}

}  // namespace dtraj::test
