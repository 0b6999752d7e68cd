// What every fuzz target shares (README.md, "Fuzzing"): a private folder for the
// files a reader takes by path, and the rule that an InputError is the
// reader's documented answer to bad input. Anything else that leaves a
// target (another exception, a crash, a sanitizer report, a hang, memory
// over -rss_limit_mb) is a finding.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>

#include "io/input_error.hpp"

namespace dtraj::fuzz {

// A folder of this process only (libFuzzer's -jobs and -fork run several),
// made on first use under $TMPDIR (else /dev/shm, else /tmp) and removed at exit.
inline const std::filesystem::path& WorkDir() {
  // never destroyed, so the exit handler can still read it
  static const std::filesystem::path* const dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string base = tmp && *tmp ? tmp : std::filesystem::is_directory("/dev/shm") ? "/dev/shm" : "/tmp";
    std::string templ = base + "/dtraj-fuzz-XXXXXX";
    if (!mkdtemp(templ.data())) {
      std::perror("dtraj fuzz: mkdtemp");
      std::abort();
    }
    return new std::filesystem::path(templ);
  }();
  static const bool cleanup = std::atexit([] {
    std::error_code ec;
    std::filesystem::remove_all(*dir, ec);
  }) == 0;
  (void)cleanup;
  return *dir;
}

// Writes `bytes` to WorkDir()/name (replacing it) and returns the path.
inline std::string WriteWorkFile(const std::string& name, std::string_view bytes) {
  const std::string path = (WorkDir() / name).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) {
    std::fprintf(stderr, "dtraj fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path;
}

inline std::string_view AsText(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Runs `read`; true when the input was accepted, false when the reader
// refused it with an InputError. Every other exception propagates, which
// libFuzzer reports as a crash (std::terminate). With DTRAJ_FUZZ_VERBOSE set
// the refusals are printed (to check that seeds get past the first checks).
template <class Read>
bool Accepts(Read&& read) {
  try {
    read();
    return true;
  } catch (const InputError& e) {
    static const bool verbose = std::getenv("DTRAJ_FUZZ_VERBOSE") != nullptr;
    if (verbose) std::fprintf(stderr, "dtraj fuzz: refused: %s\n", e.what());
    return false;
  }
}

}  // namespace dtraj::fuzz
