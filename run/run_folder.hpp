// `dtraj run` as a library function: a case's ensemble flown into an output
// folder (summary and events streamed as samples finish, then the replayed
// histories, the statistics and the ParaView files), or one sample replayed
// alone. The CLI only parses its arguments, calls these and prints the
// report; a program that wants the same folder calls them too (one that
// wants no files uses RunScenario and its own sink, run/run_scenario.hpp).
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "analysis/statistics.hpp"
#include "io/case_reader.hpp"
#include "run/auto_proposal.hpp"
#include "run/precision.hpp"
#include "run/run_scenario.hpp"

namespace dtraj {

struct FolderRunOptions {
  int threads = 0;                      // engine and replay threads (oneTBB); 0: all cores
  bool history = true;                  // false: no trajectories/<id>.csv whatever the case asks
  std::uint64_t memory_bytes = 0;       // > 0: refuse a run that cannot fit (run/run_memory.hpp)
  std::atomic<bool>* cancel = nullptr;  // set to stop: what finished is written, histories are cut short
  std::function<void(const RunProgress&)> progress;  // on the calling thread, throttled; may be empty
  std::size_t batch_samples = 8192;     // samples flown per batch: what a checkpoint part holds
  bool checkpoint = true;               // RunIntoFolder keeps DIR/checkpoint/ while it flies
};

// What a folder run wrote and found. Paths are "" for files not written.
struct FolderRunReport {
  std::size_t samples = 0;              // in the ensemble
  double seconds = 0;                   // wall time of the flight
  bool cancelled = false;
  std::uint64_t finished = 0;           // samples flown to their end
  std::uint64_t contacts = 0;           // surface contacts (events rows)
  std::uint64_t out_of_table = 0;       // samples that left the aero table's range
  std::vector<std::uint64_t> by_status; // finished samples by end reason (index: LaneStatus)
  std::size_t histories = 0;            // trajectories/<id>.csv written
  std::size_t histories_wanted = 0;     // ... of these
  std::optional<EnsembleStatistics> statistics;
  std::optional<PrecisionReport> precision;  // a precision-driven run ([monte_carlo] target): where it stopped, and why
  std::optional<AdaptReport> adapt;          // [monte_carlo] auto_proposal: the pilots and the proposals they found
  std::string summary_csv, summary_h5, events_csv, events_h5;
  std::string trajectories_dir, statistics_dir, paraview_dir;
  std::string manifest;                 // DIR/manifest.json: what the result set rests on (run/provenance.hpp)
  std::string run_id;                   // the id the manifest and the statistics files carry
  std::vector<std::string> warnings;    // a resume's damaged parts, flown again
};

// Flies every sample of `c` into `dir` (made if missing, locked against a
// concurrent run while it is written; every file appears whole or not at
// all); a precision-driven case ([monte_carlo] target) flies look by look
// until its targets are met (run/precision.hpp) and its result set is that
// of a fixed run of the samples flown. Throws before anything is written
// when the case cannot be run there.
// (Shards and merges need a fixed size: RunShard and MergeIntoFolder refuse
// a precision-driven case with std::invalid_argument.)
// With opt.checkpoint, each finished batch is also written to
// DIR/checkpoint/ (a manifest and part files, run/shards.hpp) as it comes,
// and the folder is removed once the result set is whole: a run that is
// interrupted (Ctrl-C, a crash, SIGKILL) leaves what ResumeIntoFolder needs.
FolderRunReport RunIntoFolder(Case c, const std::string& dir, const FolderRunOptions& opt);

// The run of `c` into `dir` that an interrupted RunIntoFolder left there:
// flies only the samples no part of DIR/checkpoint/ holds (a damaged part,
// checked whole, is not trusted: it is removed, named in the report's
// warnings, and its samples are flown again), then writes the result set
// from the parts, equal to an uninterrupted run's. The ensemble
// size is the checkpoint's; InputError when the case or an input it reads
// has changed since (the manifest's digest) or another build wrote it.
FolderRunReport ResumeIntoFolder(Case c, const std::string& dir, const FolderRunOptions& opt);

// A shard: the samples [begin, end) of `c` flown as part files into `dir`
// with a manifest (for a batch scheduler's job array; MergeIntoFolder makes
// the result set). A folder that already holds parts of the same shard
// keeps them and flies only what is missing. Throws std::out_of_range for a
// range outside the ensemble, InputError for a folder of another shard.
struct ShardReport {
  std::size_t begin = 0, end = 0;
  std::size_t flown = 0;  // samples flown now (not those found done)
  bool cancelled = false;
  double seconds = 0;
  std::vector<std::pair<std::size_t, std::size_t>> missing;  // ranges still to fly (empty: done)
  std::vector<std::string> warnings;  // damaged parts found, flown again
};
ShardReport RunShard(Case c, std::size_t begin, std::size_t end, const std::string& dir, const FolderRunOptions& opt);

// The result set of `c` in `out` from the shards' parts: checks that every
// shard is of this case, its inputs and this build (the manifests) and that
// together they cover the ensemble once (std::runtime_error listing the
// missing ranges; InputError naming overlapping parts), then writes what
// one RunIntoFolder of the whole ensemble writes, statistics and histories
// included. The ensemble size is the shards'.
FolderRunReport MergeIntoFolder(Case c, const std::vector<std::string>& shards, const std::string& out,
                                const FolderRunOptions& opt);

// What the replay of one sample wrote.
struct SampleRunReport {
  std::size_t sample = 0;
  std::string id;                       // its id (names its files)
  std::string release, debris;
  SampleOutcome outcome;                // the ensemble's outcome of it, bit for bit
  std::string summary_csv, events_csv, history_csv;  // "" when not written
};

// Sample k of `c` alone: summary_<id>.csv (its row of the ensemble summary),
// events_<id>.csv with surfaces, and with `history` trajectories/<id>.csv.
// Throws std::out_of_range naming the ensemble's size for a k past its end.
SampleRunReport RunSampleIntoFolder(const Case& c, std::size_t k, const std::string& dir, bool history);

}  // namespace dtraj
