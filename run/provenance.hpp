// What a result folder rests on (its manifest.json): this build, the case
// and a SHA-256 of every input it read, the seed, the samples flown, the
// stopping rule and whether it was met, the wall time and the machine. The
// statistics files carry the run's id (`run_id`), which the manifest holds
// too: equal ids mean the same flights (same build, case, inputs, seed and
// samples), so one-process, resumed, merged and MPI runs of an ensemble
// share it, while the manifests differ only in when, where and how long.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/case_reader.hpp"
#include "run/auto_proposal.hpp"
#include "run/precision.hpp"

namespace dtraj {

// SHA-256 (FIPS 180-4, through OpenSSL) as 64 lower-case hex digits.
std::string Sha256Hex(std::string_view bytes);
// Of a file's bytes; InputError naming it when it cannot be read.
std::string Sha256OfFile(const std::string& path);

struct InputHash {
  std::string path;         // as the case named it (a folder's files: the folder/relative path)
  std::uint64_t bytes = 0;
  std::string sha256;
};
// Every file the case read (Case::inputs; a folder, a Loci output: each file
// in it, in name order).
std::vector<InputHash> HashInputs(const Case& c);

// The id of a run's flights: 16 hex digits of the SHA-256 of this build's
// version, the case text, every input's hash, the seed and the `samples`.
std::string RunId(const Case& c, std::uint64_t samples, const std::vector<InputHash>& inputs);
std::string RunId(const Case& c, std::uint64_t samples);  // hashing the inputs

// The build: version (and git), build type, compiler, -march and the SIMD target.
struct BuildInfo {
  std::string version, build_type, compiler, arch, simd_target;
};
BuildInfo ThisBuild();

// This machine: its CPU (/proc/cpuinfo's model name), logical cores and host name.
struct MachineInfo {
  std::string cpu, host;
  unsigned cores = 0;
};
MachineInfo ThisMachine();

// A result folder's manifest.json (format "dtraj-run 1").
struct RunManifest {
  std::string run_id;
  BuildInfo build;
  std::string case_path, case_name, case_sha256;
  std::vector<InputHash> inputs;
  bool monte_carlo = false;
  std::uint64_t seed = 0;
  std::uint64_t samples = 0;    // the ensemble of the result set
  std::uint64_t finished = 0;   // samples flown to their end
  bool interrupted = false;
  std::string how;              // "run", "resume" or "merge"
  // the stopping rule: "fixed" (a set size) or "precision" ([monte_carlo] target)
  std::string stopping = "fixed";
  std::optional<PrecisionReport> precision;
  // importance sampling: the proposals drawn from, the weights' Kish size, the pilots of an automatic proposal
  bool weighted = false;
  std::vector<std::string> proposals;
  double ess = 0;
  std::optional<AdaptReport> adapt;
  std::string started_utc, finished_utc;  // ISO 8601
  double wall_time_s = 0;       // from the start to the last file written
  double flight_s = 0;          // of which flying (or reading parts)
  int threads = 0;              // engine threads used
  MachineInfo machine;
};

// "2026-12-24T06:33:43Z" of a system_clock time.
std::string UtcTimestamp(std::int64_t unix_seconds);

// Writes DIR/manifest.json atomically. Throws std::runtime_error on failure.
void WriteRunManifest(const std::string& dir, const RunManifest& m);
// The JSON text it writes (for an embedder, and the tests).
std::string RunManifestJson(const RunManifest& m);

}  // namespace dtraj
