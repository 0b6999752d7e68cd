#include "run/run_folder.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <system_error>
#include <thread>
#include <utility>

#include "io/atomic_file.hpp"
#include "io/input_error.hpp"
#include "io/dispersions.hpp"
#include "io/ensemble_writers.hpp"
#include "io/event_writers.hpp"
#include "io/output_writers.hpp"
#include "io/statistics_writers.hpp"
#include "io/vtk_writers.hpp"
#include "kernel/euler.hpp"
#include "run/auto_proposal.hpp"
#include "run/provenance.hpp"
#include "run/replay.hpp"
#include "run/run_memory.hpp"
#include "run/run_outputs.hpp"
#include "run/shards.hpp"
#include "run/statistics.hpp"

namespace dtraj {
namespace fs = std::filesystem;

namespace {

void MakeDirs(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw std::runtime_error(dir.string() + ": exists and is not a folder");
  }
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create the folder: " + ec.message());
}

std::string HistoryPath(const fs::path& traj_dir, const CaseSampleSource& source, std::size_t k) {
  return (traj_dir / (source.SampleId(k) + ".csv")).string();
}

// Replays the samples `ks` with histories and writes trajectories/<id>.csv
// for each; with `tracks`, keeps the histories too (in sample order).
// Returns how many were written (fewer once `cancel` is set).
std::size_t WriteHistories(const Case& c, const CaseSampleSource& source, const std::vector<std::size_t>& ks,
                           const fs::path& traj_dir, int threads, const std::atomic<bool>* cancel,
                           std::vector<TrackHistory>* tracks = nullptr) {
  std::mutex tracks_mutex;
  const std::size_t written = ReplayMany(c, source, ks, threads, cancel, [&](std::size_t k, TrajectoryResult&& t) {
    WriteHistoryFile(HistoryPath(traj_dir, source, k), c.model.env, t.history, c.units, c.output.history_coefficients);
    if (tracks) {
      const std::lock_guard<std::mutex> lock(tracks_mutex);
      tracks->push_back({static_cast<std::int64_t>(k), std::move(t.history)});
    }
  });
  if (tracks) {
    std::sort(tracks->begin(), tracks->end(),
              [](const TrackHistory& a, const TrackHistory& b) { return a.sample < b.sample; });
  }
  return written;
}


const char* const kCheckpoint = "checkpoint";  // DIR/checkpoint/: the parts of a run in DIR

// How a folder's batches are made: flown (and checkpointed), or read from
// part files. Called with the folder locked and its writer ready; hands the
// batches to `folder` in sample order. A precision-driven run sets
// `precision`, and its report's end is the ensemble's size when it stopped.
using Producer = std::function<RunReport(const Case& c, const CaseSampleSource& source, SampleSink& folder,
                                         std::optional<PrecisionReport>* precision)>;

// The result set of `c` in `dir` from the batches `produce` gives: the
// summary and events streamed, then the replayed histories, the statistics
// and the ParaView files.
FolderRunReport WriteFolder(Case c, const std::string& dir, const FolderRunOptions& opt, const char* how,
                            const Producer& produce) {
  const auto started = std::chrono::system_clock::now();
  const auto t0 = std::chrono::steady_clock::now();
  const AdaptReport adapt = AdaptProposals(&c, opt.threads);  // [monte_carlo] auto_proposal: pilots first
  const std::vector<std::vector<double>> references = PrepareEnvelopes(&c);
  const CaseSampleSource source(c);
  const std::size_t n = source.size();
  // the statistics hold every sample until the run ends: refuse what cannot fit, before any output is made
  CheckEnsembleFits(c, n, opt.memory_bytes);
  const bool history = c.output.history && opt.history;
  const std::size_t n_history =
      history ? static_cast<std::size_t>(std::min<std::uint64_t>(c.output.history_samples, n)) : 0;
  const fs::path out(dir);
  MakeDirs(out);  // before the flight, so that a bad folder fails at once
  const FolderLock lock(out.string(), "dtraj run");  // held until the last file is written
  // what a run killed in this folder left half-written (never renamed into place)
  for (const char* sub : {"", "statistics", "trajectories", "paraview", kCheckpoint}) {
    std::error_code ec;
    if (fs::is_directory(out / sub, ec)) RemoveStaleTemporaries((out / sub).string());
  }

  // the inputs as they are when the run starts, for its manifest and id
  const std::vector<InputHash> inputs = HashInputs(c);
  RunFolderWriter folder(c, source, n, out.string());  // summary and events streamed as samples finish
  folder.ListFinishedBelow(n_history);
  std::optional<PrecisionReport> precision;
  const RunReport run = produce(c, source, folder, &precision);
  // a precision-driven run that stopped: the ensemble is the samples flown (a fixed run of that size)
  if (precision && !run.cancelled) folder.SetEnsembleSize(run.end);
  folder.Finish();

  FolderRunReport report;
  report.samples = precision && !run.cancelled ? run.end : n;
  report.precision = std::move(precision);
  if (c.auto_proposal) report.adapt = adapt;
  report.seconds = run.seconds;
  report.finished = folder.finished();
  report.contacts = folder.contacts();
  report.out_of_table = folder.out_of_table();
  report.by_status = folder.by_status();
  report.histories_wanted = n_history;
  report.summary_csv = folder.summary_csv;
  report.summary_h5 = folder.summary_h5;
  report.events_csv = folder.events_csv;
  report.events_h5 = folder.events_h5;
  const auto cancelled = [&] { return opt.cancel != nullptr && opt.cancel->load(); };

  std::vector<TrackHistory> tracks;
  if (n_history > 0 && !cancelled()) {
    const fs::path traj_dir = out / "trajectories";
    MakeDirs(traj_dir);
    report.histories = WriteHistories(c, source, folder.finished_below(), traj_dir, opt.threads, opt.cancel,
                                      c.output.paraview ? &tracks : nullptr);
    report.trajectories_dir = traj_dir.string();
  }
  const std::string run_id = RunId(c, report.samples, inputs);
  if (folder.statistics()) {
    report.statistics = folder.statistics()->Compute(references);
    report.statistics->run_id = run_id;
    const EnsembleStatistics& st = *report.statistics;
    if (st.weighted && st.ess < 0.1 * static_cast<double>(st.finished))  // a proposal far from the nominal
      report.warnings.push_back("importance sampling: the weights' effective sample size is " +
                                std::to_string(static_cast<long long>(std::llround(st.ess))) + " of " +
                                std::to_string(st.finished) +
                                " samples; the estimates of events the proposal does not aim at rest on few "
                                "samples (probabilities.csv's ess column gives each one's)");
    const fs::path stats_dir = out / "statistics";
    MakeDirs(stats_dir);
    WriteStatistics(stats_dir.string(), c.name, *report.statistics);
    report.statistics_dir = stats_dir.string();
  }
  if (report.precision) {
    const fs::path stats_dir = out / "statistics";
    MakeDirs(stats_dir);
    WriteCsvFile((stats_dir / "targets.csv").string(), TargetTable(*report.precision, run_id));
  }
  if (c.output.paraview) {
    const fs::path vtk_dir = out / "paraview";
    WriteParaView(c, folder.impact_points(), tracks, vtk_dir.string());
    report.paraview_dir = vtk_dir.string();
  }
  report.cancelled = run.cancelled || cancelled();

  // last, what the result set rests on (the manifest names the files above)
  RunManifest m;
  m.run_id = run_id;
  m.build = ThisBuild();
  m.case_path = c.path;
  m.case_name = c.name;
  m.case_sha256 = Sha256Hex(c.text);
  m.inputs = inputs;
  m.monte_carlo = c.monte_carlo.enabled;
  m.seed = c.monte_carlo.seed;
  m.samples = report.samples;
  m.finished = report.finished;
  m.interrupted = report.cancelled;
  m.how = how;
  if (report.precision) {
    m.stopping = "precision";
    m.precision = report.precision;
  }
  m.weighted = source.weighted();
  if (m.weighted) {
    m.proposals = DescribeProposals(c);
    m.ess = report.statistics ? report.statistics->ess : 0.0;
    m.adapt = report.adapt;
  }
  m.started_utc = UtcTimestamp(std::chrono::duration_cast<std::chrono::seconds>(started.time_since_epoch()).count());
  m.finished_utc = UtcTimestamp(
      std::chrono::duration_cast<std::chrono::seconds>(std::chrono::system_clock::now().time_since_epoch()).count());
  m.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  m.flight_s = run.seconds;
  m.threads = opt.threads > 0 ? opt.threads : static_cast<int>(std::thread::hardware_concurrency());
  m.machine = ThisMachine();
  WriteRunManifest(out.string(), m);
  report.manifest = (out / "manifest.json").string();
  report.run_id = run_id;
  return report;
}

RunScenarioOptions FlightOptions(const FolderRunOptions& opt, std::size_t begin, std::size_t end, SampleSink* sink) {
  RunScenarioOptions ro;
  ro.threads = opt.threads;
  ro.begin = begin;
  ro.end = end;
  ro.batch_samples = opt.batch_samples;
  ro.cancel = opt.cancel;
  ro.progress = opt.progress;
  ro.sink = sink;
  return ro;
}

// Flies the samples of [begin, end) that no part in `dir` holds, as parts
// there; returns the report of the flights (seconds summed, finished counted).
RunReport FillParts(const Case& c, const CaseSampleSource& source, const std::string& dir, std::size_t begin,
                    std::size_t end, std::uint64_t digest, const FolderRunOptions& opt) {
  RunReport total;
  total.begin = begin;
  total.end = end;
  PartWriter parts(dir, digest);
  for (const auto& [a, b] : MissingRanges(ListParts(dir), begin, end)) {
    if (opt.cancel && opt.cancel->load()) {
      total.cancelled = true;
      break;
    }
    const RunReport r = RunScenario(c, source, FlightOptions(opt, a, b, &parts));
    total.seconds += r.seconds;
    total.finished += r.finished;
    total.cancelled = total.cancelled || r.cancelled;
  }
  return total;
}

// Checks every part in `dir` (the whole file: checksum, digest, range,
// stations) and removes the damaged ones, whose samples are then missing
// and flown again; says so in `warnings`.
void DropDamagedParts(const std::string& dir, std::uint64_t digest, int station_count,
                      std::vector<std::string>* warnings) {
  for (const PartRange& p : ListParts(dir)) {
    try {
      const PartFile part = ReadPartFile(p.path);
      if (part.case_digest != digest || part.batch.begin != p.begin || part.batch.end != p.end ||
          part.batch.station_count != station_count)
        throw InputError(FileLoc{p.path, 0}, "a part of another case, or its name and contents disagree");
    } catch (const InputError& e) {
      std::error_code ec;
      fs::remove(p.path, ec);
      warnings->push_back(std::string(e.what()) + ": removed; its samples " + std::to_string(p.begin) + ".." +
                          std::to_string(p.end - 1) + " are flown again");
    }
  }
}

// Reads the parts in order and hands their batches to `sink`, checking each
// against the case; progress as a flight's.
void FeedParts(const std::vector<PartRange>& parts, std::uint64_t digest, int station_count, SampleSink& sink,
               const FolderRunOptions& opt, std::size_t total) {
  std::size_t done = 0;
  const auto start = std::chrono::steady_clock::now();
  for (const PartRange& p : parts) {
    PartFile part;
    try {
      part = ReadPartFile(p.path);
    } catch (const InputError& e) {
      throw std::runtime_error(std::string(e.what()) +
                               "; run the command that made it again (dtraj run --shard/--range, or --resume): it "
                               "keeps the sound parts and flies this one's samples anew");
    }
    if (part.case_digest != digest)
      throw InputError(FileLoc{p.path, 0}, "this part is of another case or of other inputs (digest " +
                                               DigestHex(part.case_digest) + ", the case's " + DigestHex(digest) + ")");
    if (part.batch.begin != p.begin || part.batch.end != p.end)
      throw InputError(FileLoc{p.path, 0}, "its name says samples " + std::to_string(p.begin) + ".." +
                                               std::to_string(p.end - 1) + ", it holds " + std::to_string(part.batch.begin) +
                                               ".." + std::to_string(part.batch.end - 1));
    if (part.batch.station_count != station_count)
      throw InputError(FileLoc{p.path, 0}, "it holds " + std::to_string(part.batch.station_count) +
                                               " envelope stations per sample, the case " + std::to_string(station_count));
    sink.Consume(part.batch);
    done += part.batch.size();
    if (opt.progress)
      opt.progress(RunProgress{done, total, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
  }
}

}  // namespace

FolderRunReport RunIntoFolder(Case c, const std::string& dir, const FolderRunOptions& opt) {
  const fs::path checkpoint = fs::path(dir) / kCheckpoint;
  FolderRunReport report = WriteFolder(std::move(c), dir, opt, "run", [&](const Case& m, const CaseSampleSource& source,
                                                                   SampleSink& folder,
                                                                   std::optional<PrecisionReport>* precision) {
    std::optional<PartWriter> parts;
    std::vector<SampleSink*> sinks{&folder};
    if (opt.checkpoint) {  // a fresh start: an earlier run's parts are not this one's
      std::error_code ec;
      fs::remove_all(checkpoint, ec);
      MakeDirs(checkpoint);
      const ShardManifest manifest = MakeManifest(m, source.size(), 0, source.size());
      WriteManifest(checkpoint.string(), manifest);
      parts.emplace(checkpoint.string(), manifest.digest);
      sinks.push_back(&*parts);
    }
    TeeSink tee(sinks);
    if (m.targets.empty()) return RunScenario(m, source, FlightOptions(opt, 0, source.size(), &tee));
    // look by look: the checkpoint's parts (and a flight's batches) never straddle a look
    RunReport run;
    *precision = RunToPrecision(
        m, source, tee,
        [&](std::size_t a, std::size_t b, SampleSink& sink, const ProgressFn& progress) {
          RunScenarioOptions ro = FlightOptions(opt, a, b, &sink);
          ro.progress = progress;
          return RunScenario(m, source, ro);
        },
        opt.cancel, opt.progress, &run);
    return run;
  });
  if (opt.checkpoint && !report.cancelled) {
    std::error_code ec;
    fs::remove_all(checkpoint, ec);  // the result set is whole: nothing to resume
  }
  return report;
}

FolderRunReport ResumeIntoFolder(Case c, const std::string& dir, const FolderRunOptions& opt) {
  const fs::path checkpoint = fs::path(dir) / kCheckpoint;
  const ShardManifest m = CheckedManifest(checkpoint.string(), &c);
  std::vector<std::string> warnings;
  FolderRunReport report = WriteFolder(std::move(c), dir, opt, "resume", [&](const Case& model, const CaseSampleSource& source,
                                                                   SampleSink& folder,
                                                                   std::optional<PrecisionReport>* precision) {
    const int stations = model.model.stations.count;
    DropDamagedParts(checkpoint.string(), m.digest, stations, &warnings);
    // the parts of [a, b), flown where missing, then read back in order
    const auto fill_and_feed = [&](std::size_t a, std::size_t b, SampleSink& sink, const FolderRunOptions& o) {
      RunReport run = FillParts(model, source, checkpoint.string(), a, b, m.digest, o);
      std::vector<PartRange> parts;
      for (PartRange& p : ListParts(checkpoint.string()))
        if (p.begin >= a && p.end <= b) parts.push_back(std::move(p));
      // what is there, in order: the whole range unless the resume was cancelled too
      FeedParts(parts, m.digest, stations, sink, o, b);
      return run;
    };
    if (model.targets.empty()) return fill_and_feed(0, source.size(), folder, opt);
    // a precision-driven run goes on look by look, deciding each stop again from the samples
    RunReport run;
    *precision = RunToPrecision(
        model, source, folder,
        [&](std::size_t a, std::size_t b, SampleSink& sink, const ProgressFn& progress) {
          FolderRunOptions o = opt;
          o.progress = progress;
          RunReport r = fill_and_feed(a, b, sink, o);
          r.cancelled = r.cancelled || MissingRanges(ListParts(checkpoint.string()), a, b).size() > 0;
          return r;
        },
        opt.cancel, opt.progress, &run);
    return run;
  });
  if (!report.cancelled) {
    std::error_code ec;
    fs::remove_all(checkpoint, ec);
  }
  report.warnings.insert(report.warnings.begin(), warnings.begin(), warnings.end());  // the damaged parts first
  return report;
}

namespace {

// Shards and merges need a fixed ensemble: where a precision-driven run stops
// depends on every sample before it.
void RequireFixedSize(const Case& c, const char* what) {
  if (!c.targets.empty())
    throw std::invalid_argument(std::string(what) + ": " + c.path +
                                " is a precision-driven run ([monte_carlo] target): where it stops depends on every "
                                "sample before, so it flies in one process (interrupted, --resume goes on); give it a "
                                "fixed size (samples) to shard it");
}

}  // namespace

ShardReport RunShard(Case c, std::size_t begin, std::size_t end, const std::string& dir, const FolderRunOptions& opt) {
  RequireFixedSize(c, "shard");
  AdaptProposals(&c, opt.threads);  // the proposals every shard finds alike
  PrepareEnvelopes(&c);  // the stations the parts carry, as the merged run's
  const CaseSampleSource source(c);
  const std::size_t n = source.size();
  if (begin >= end || end > n)
    throw std::out_of_range("range " + std::to_string(begin) + ":" + std::to_string(end) + ": expected 0 <= A < B <= " +
                            std::to_string(n) + " (the case's samples)");
  MakeDirs(dir);
  const FolderLock lock(dir, "dtraj run --shard");
  RemoveStaleTemporaries(dir);
  const ShardManifest m = MakeManifest(c, n, begin, end);
  std::error_code ec;
  if (fs::is_regular_file(fs::path(dir) / "manifest.json", ec)) {  // a shard run again: keep its parts if they are this one's
    const ShardManifest old = ReadManifest(dir);
    if (old.digest != m.digest || old.dtraj_version != m.dtraj_version || old.begin != begin || old.end != end)
      throw InputError(FileLoc{(fs::path(dir) / "manifest.json").string(), 0},
                       "this folder holds another shard (samples " + std::to_string(old.begin) + ":" +
                           std::to_string(old.end) + " of digest " + DigestHex(old.digest) + "); use an empty folder");
  } else {
    WriteManifest(dir, m);
  }
  ShardReport r;
  DropDamagedParts(dir, m.digest, c.model.stations.count, &r.warnings);
  const RunReport run = FillParts(c, source, dir, begin, end, m.digest, opt);
  r.begin = begin;
  r.end = end;
  r.seconds = run.seconds;
  r.flown = run.finished;
  r.cancelled = run.cancelled;
  r.missing = MissingRanges(ListParts(dir), begin, end);
  return r;
}

FolderRunReport MergeIntoFolder(Case c, const std::vector<std::string>& shards, const std::string& out,
                                const FolderRunOptions& opt) {
  if (shards.empty()) throw std::invalid_argument("merge: no shard folders given");
  RequireFixedSize(c, "merge");
  std::vector<PartRange> parts;
  std::uint64_t digest = 0;
  for (const std::string& s : shards) {
    const ShardManifest m = CheckedManifest(s, &c);
    digest = m.digest;
    for (PartRange& p : ListParts(s)) {
      if (p.begin < m.begin || p.end > m.end)
        throw InputError(FileLoc{p.path, 0}, "outside its shard's range " + std::to_string(m.begin) + ":" + std::to_string(m.end));
      parts.push_back(std::move(p));
    }
  }
  const std::size_t n = CaseSampleSource(c).size();
  const std::vector<std::pair<std::size_t, std::size_t>> missing = MissingRanges(parts, 0, n);  // also refuses overlaps
  if (!missing.empty()) {
    std::string list;
    for (std::size_t i = 0; i < missing.size() && i < 8; ++i)
      list += (i ? ", " : "") + std::to_string(missing[i].first) + ":" + std::to_string(missing[i].second);
    if (missing.size() > 8) list += ", ... (" + std::to_string(missing.size()) + " ranges)";
    throw std::runtime_error("merge: the shards do not cover the ensemble of " + std::to_string(n) +
                             " samples: missing " + list + " (run those ranges, or finish their shards)");
  }
  std::sort(parts.begin(), parts.end(), [](const PartRange& a, const PartRange& b) { return a.begin < b.begin; });
  return WriteFolder(std::move(c), out, opt, "merge", [&](const Case& model, const CaseSampleSource& source, SampleSink& folder,
                                                 std::optional<PrecisionReport>*) {
    RunReport run;
    run.end = source.size();
    FeedParts(parts, digest, model.model.stations.count, folder, opt, source.size());
    run.finished = source.size();
    return run;
  });
}

SampleRunReport RunSampleIntoFolder(const Case& c, std::size_t k, const std::string& dir, bool history) {
  const CaseSampleSource source(c);
  const std::size_t n = source.size();
  if (k >= n) {
    throw std::out_of_range("sample " + std::to_string(k) + ": the case has " + std::to_string(n) +
                            (n == 1 ? " sample (number 0)" : " samples, numbered 0 to " + std::to_string(n - 1)));
  }
  const fs::path out(dir);
  const fs::path traj_dir = out / "trajectories";
  MakeDirs(history ? traj_dir : out);
  const FolderLock lock(out.string(), "dtraj run");

  RunScenarioOptions ro;
  ro.threads = 1;
  ro.begin = k;
  ro.end = k + 1;
  ResultCollector collected;
  ro.sink = &collected;
  RunScenario(c, source, ro);
  const EnsembleResult& r = collected.result();
  EnsembleSummary s;
  s.case_name = c.name;
  s.monte_carlo = c.monte_carlo.enabled;
  s.seed = c.monte_carlo.seed;
  s.samples = 1;
  s.q_WL = LevelFrameFromGravity(c.model.env.gravity.g_W);
  s.earth = c.model.env.earth;
  s.units = c.units;
  s.parameter_names = source.ParameterNames();
  s.shadow = c.statistics.shadow_3dof;
  s.weighted = source.weighted();
  s.rows.push_back(MakeEnsembleRow(c, source, k, r.outcomes[0],
                                   collected.shadow().outcomes.empty() ? nullptr : &collected.shadow().outcomes[0]));

  SampleRunReport report;
  report.sample = k;
  report.id = source.SampleId(k);
  report.release = s.rows[0].release;
  report.debris = s.rows[0].debris;
  report.outcome = s.rows[0].outcome;
  report.summary_csv = (out / ("summary_" + report.id + ".csv")).string();
  WriteEnsembleSummaryCsvFile(report.summary_csv, s);
  if (c.facility) {
    report.events_csv = (out / ("events_" + report.id + ".csv")).string();
    WriteEventsCsvFile(report.events_csv, MakeEventTable(c, source, r.contacts));
  }
  if (history) {
    WriteHistories(c, source, {k}, traj_dir, 1, nullptr);
    report.history_csv = HistoryPath(traj_dir, source, k);
  }
  return report;
}

}  // namespace dtraj
