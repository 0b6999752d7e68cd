// Running the `dtraj` program from tests: captured output, exit status, and
// small text helpers for the CSV files it writes.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <sstream>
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

// Runs `dtraj ARGS` with stdout and stderr captured in files of `dir`.
inline Result Dtraj(const TempDir& dir, const std::string& args) {
  const std::string out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = Quote(kCli) + " " + args + " >" + Quote(out) + " 2>" + Quote(err);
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

}  // namespace dtraj::test
