// The pieces a distributed or resumed run is made of (README, "Distributed
// runs"): part files, each the raw results of a range of samples exactly as
// the run's sinks consume them (a SampleBatch whose every sample finished),
// the digest that ties them to one case and its inputs, and the manifest of
// a folder of parts (a shard, a checkpoint). A result set assembled from
// parts that cover an ensemble is the one-process run's, because it is made
// by the same sink from the same batches (run/run_folder.hpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "io/case_reader.hpp"
#include "run/run_scenario.hpp"

namespace dtraj {

// FNV-1a (64 bit) of the case text and the bytes of every input it names
// (Case::inputs, in order; a folder's files in name order), then of the
// ensemble size and seed: equal digests mean the same flights. Throws
// InputError naming an input that cannot be read.
std::uint64_t CaseDigest(const Case& c);
std::string DigestHex(std::uint64_t digest);  // 16 lower-case hex digits

// A part file: "dtrjpart" and its format version (3), the digest of its
// case, the range, its outcomes, contacts and stations, the shadow run's
// outcomes and contacts when the batch has them, and an FNV-1a checksum of
// all of it. Another version is refused (parts are read by the build that
// wrote them).
// Written atomically (a reader never sees half a file). Throws
// std::invalid_argument for a batch with an unfinished sample.
void WritePartFile(const std::string& path, const SampleBatch& batch, std::uint64_t case_digest);

struct PartFile {
  std::uint64_t case_digest = 0;
  SampleBatch batch;
};

// The same in memory (what dtraj-mpi sends between ranks): the bytes of a
// part file, their checks (`name` names them in messages), and their
// atomic write. The file of samples [begin, end) is named PartName(begin, end).
std::string EncodePart(const SampleBatch& batch, std::uint64_t case_digest);
PartFile DecodePart(const std::string& bytes, const std::string& name);
void WritePartBytes(const std::string& path, const std::string& bytes);
std::string PartName(std::size_t begin, std::size_t end);
// The checksum a part file ends with: FNV-1a (64 bit) of every byte before it.
std::uint64_t PartChecksum(std::string_view bytes_before);

// Reads and checks a part file (magic, version, sizes against the file's
// length, checksum, every status finished, contacts inside the range and in
// order). Throws InputError naming the file and what is wrong.
PartFile ReadPartFile(const std::string& path);

// The parts in `dir` (files part_<begin>_<end>.bin; other names are ignored),
// by range: only their names are read.
struct PartRange {
  std::size_t begin = 0, end = 0;
  std::string path;
};
std::vector<PartRange> ListParts(const std::string& dir);

// What a folder of parts belongs to (DIR/manifest.json).
struct ShardManifest {
  std::string dtraj_version;         // kVersionString and kGitDescribe
  std::string case_path, case_name;  // the case file as the run was given it
  std::uint64_t digest = 0;          // CaseDigest
  std::uint64_t samples = 0;         // of the whole ensemble
  std::uint64_t seed = 0;
  std::size_t begin = 0, end = 0;    // the range this folder was to hold
  std::vector<std::string> inputs;   // Case::inputs, for the user
};

ShardManifest MakeManifest(const Case& c, std::size_t samples, std::size_t begin, std::size_t end);
std::string CurrentVersion();  // what ShardManifest::dtraj_version holds for this build
void WriteManifest(const std::string& dir, const ShardManifest& m);
ShardManifest ReadManifest(const std::string& dir);  // InputError naming the file
// The manifest of DIR, checked against the case `c`, whose ensemble size is
// set to the manifest's first: this build's version and the same digest
// (InputError naming the manifest otherwise).
ShardManifest CheckedManifest(const std::string& dir, Case* c);

// The ranges of [begin, end) that no part covers, in order. Throws
// InputError naming the two files when parts overlap.
std::vector<std::pair<std::size_t, std::size_t>> MissingRanges(std::vector<PartRange> parts, std::size_t begin,
                                                               std::size_t end);

// A sink that writes every batch it is given as a part file into a folder
// (a batch with unfinished samples, the last one of a cancelled run, is
// left out: a resume flies it again).
class PartWriter final : public SampleSink {
 public:
  PartWriter(std::string dir, std::uint64_t case_digest) : dir_(std::move(dir)), digest_(case_digest) {}
  void Consume(const SampleBatch& batch) override;
  std::size_t written() const { return written_; }

 private:
  std::string dir_;
  std::uint64_t digest_;
  std::size_t written_ = 0;
};

// Hands a batch to each of its sinks in turn.
class TeeSink final : public SampleSink {
 public:
  explicit TeeSink(std::vector<SampleSink*> sinks) : sinks_(std::move(sinks)) {}
  void Consume(const SampleBatch& batch) override {
    for (SampleSink* s : sinks_) s->Consume(batch);
  }

 private:
  std::vector<SampleSink*> sinks_;
};

}  // namespace dtraj
