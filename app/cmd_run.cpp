// `dtraj run CASE`: read and validate the case, fly its samples (every
// release, or the Monte Carlo ensemble of [monte_carlo]) with the ensemble
// engine, write the summary (CSV and HDF5) and the requested histories, which
// are replays of those samples on the scalar path. With --sample K, replay
// sample K alone: its one-row summary and its full history.
//
// Ctrl-C stops the ensemble: no new samples start, the ones that finished
// are written, and the exit status is 130. A second Ctrl-C ends at once.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <mutex>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "app/commands.hpp"
#include "app/run_console.hpp"
#include "app/run_memory.hpp"
#include "io/atomic_file.hpp"
#include "io/case_reader.hpp"
#include "io/dispersions.hpp"
#include "io/ensemble_writers.hpp"
#include "io/event_writers.hpp"
#include "io/output_writers.hpp"
#include "io/statistics_writers.hpp"
#include "io/vtk_writers.hpp"
#include "kernel/ensemble.hpp"
#include "kernel/euler.hpp"
#include "run/replay.hpp"
#include "run/run_outputs.hpp"
#include "run/run_scenario.hpp"
#include "run/statistics.hpp"

namespace dtraj::cli {
namespace fs = std::filesystem;

namespace {

// Exit status of a run stopped by SIGINT (128 + 2, as shells report it).
constexpr int kExitInterrupted = 130;

void MakeDirs(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw std::runtime_error(dir.string() + ": exists and is not a folder");
  }
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create the folder: " + ec.message());
}

// --- histories ----------------------------------------------------------------------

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

// --sample K: the engine's outcome of sample K alone (the same numbers as its
// row of the ensemble summary) and its history from the scalar path.
int ReplaySample(const Case& c, const CaseSampleSource& source, const RunOptions& opt, const fs::path& out,
                 bool history) {
  const std::size_t n = source.size();
  if (opt.sample < 0 || static_cast<std::uint64_t>(opt.sample) >= n) {
    throw std::runtime_error("--sample " + std::to_string(opt.sample) + ": the case has " + std::to_string(n) +
                             (n == 1 ? " sample (number 0)" : " samples, numbered 0 to " + std::to_string(n - 1)));
  }
  const std::size_t k = static_cast<std::size_t>(opt.sample);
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
  s.rows.push_back(MakeEnsembleRow(c, source, k, r.outcomes[0]));
  const std::string id = source.SampleId(k);
  const fs::path summary = out / ("summary_" + id + ".csv");
  WriteEnsembleSummaryCsvFile(summary.string(), s);
  if (c.facility) {
    WriteEventsCsvFile((out / ("events_" + id + ".csv")).string(), MakeEventTable(c, source, r.contacts));
  }
  if (history) WriteHistories(c, source, {k}, traj_dir, 1, nullptr);

  std::cout << DescribeCase(c, n) << "\n";
  std::cout << "sample " << k << " (" << id << ", release '" << s.rows[0].release << "', debris '"
            << s.rows[0].debris << "'): " << LaneStatusName(s.rows[0].outcome.status) << " at t = "
            << FormatNumber(s.rows[0].outcome.t_s) << " s\n";
  std::cout << "summary: " << summary.string() << "\n";
  if (history) std::cout << "history: " << HistoryPath(traj_dir, source, k) << "\n";
  return 0;
}

}  // namespace

int RunCase(const RunOptions& opt) {
  // everything is read and checked before anything is written
  Case c = ReadCase(opt.case_path);
  for (const std::string& w : c.warnings) std::cerr << "dtraj: warning: " << w << "\n";
  if (opt.samples > 0) {
    if (!c.monte_carlo.enabled) throw std::runtime_error("--samples: the case has no [monte_carlo] ensemble");
    c.monte_carlo.samples = static_cast<std::uint64_t>(opt.samples);
  }
  const fs::path out = opt.out_dir.empty() ? fs::path(c.output.dir) : fs::path(opt.out_dir);
  const bool history = c.output.history && !opt.no_history;
  if (opt.sample >= 0) {
    const CaseSampleSource source(c);
    return ReplaySample(c, source, opt, out, history);
  }
  const std::vector<std::vector<double>> references = PrepareEnvelopes(&c);
  const CaseSampleSource source(c);
  // the ensemble holds every sample until it ends: refuse what cannot fit, before any output is made
  CheckEnsembleFits(c, source.size(), PhysicalMemoryBytes());

  const std::size_t n = source.size();
  const std::size_t n_history = history ? static_cast<std::size_t>(std::min<std::uint64_t>(c.output.history_samples, n)) : 0;
  const fs::path traj_dir = out / "trajectories";
  MakeDirs(out);  // before the flight, so that a bad folder fails at once
  const FolderLock lock(out.string(), "dtraj run");  // held until the last file is written

  const SigintGuard sigint;
  ProgressDisplay progress(isatty(fileno(stderr)) != 0);
  RunFolderWriter folder(c, source, n, out.string());  // summary and events streamed as samples finish
  folder.ListFinishedBelow(n_history);
  RunScenarioOptions ro;
  ro.threads = opt.threads;
  ro.cancel = &g_cancel;
  ro.progress = [&progress](const RunProgress& p) { progress.Update(p); };
  ro.sink = &folder;
  const RunReport report = RunScenario(c, source, ro);
  const double seconds = report.seconds;
  progress.Clear();
  folder.Finish();

  std::size_t histories = 0;
  std::vector<TrackHistory> tracks;
  if (n_history > 0 && !g_cancel.load()) {
    MakeDirs(traj_dir);
    histories = WriteHistories(c, source, folder.finished_below(), traj_dir, opt.threads, &g_cancel,
                               c.output.paraview ? &tracks : nullptr);
  }

  std::optional<EnsembleStatistics> stats;
  const fs::path stats_dir = out / "statistics";
  if (folder.statistics()) {
    stats = folder.statistics()->Compute(references);
    MakeDirs(stats_dir);
    WriteStatistics(stats_dir.string(), c.name, *stats);
  }
  const fs::path vtk_dir = out / "paraview";
  if (c.output.paraview) WriteParaView(c, folder.impact_points(), tracks, vtk_dir.string());

  std::cout << DescribeCase(c, n) << "\n";
  std::cout << "finished: " << folder.finished() << " of " << n << " in "
            << FormatNumber(std::round(seconds * 1e3) / 1e3) << " s\n";
  std::cout << "end reasons:\n";
  std::map<std::string, std::uint64_t> by_reason;  // by name, as listed before
  for (int i = 0; i < kNumLaneStatus; ++i) {
    const std::uint64_t count = folder.by_status()[static_cast<std::size_t>(i)];
    if (count > 0) by_reason[LaneStatusName(static_cast<LaneStatus>(i))] = count;
  }
  for (const auto& [reason, count] : by_reason) std::cout << "  " << reason << ": " << count << "\n";
  const std::uint64_t out_of_table = folder.out_of_table();
  if (out_of_table > 0)
    std::cout << "out of table: " << out_of_table << (out_of_table == 1 ? " sample" : " samples")
              << " left the aero table's range (clamped; summary column out_of_table_steps)\n";
  if (stats) PrintProbabilities(*stats, std::cout);
  std::cout << "summary: " << folder.summary_csv << ", " << folder.summary_h5 << "\n";
  if (c.facility)
    std::cout << "events: " << folder.events_csv << ", " << folder.events_h5 << " (" << folder.contacts()
              << " surface contacts)\n";
  if (histories > 0) {
    std::cout << "histories: " << traj_dir.string() << "/<id>.csv (" << histories
              << (histories == 1 ? " trajectory" : " trajectories") << ")\n";
  }
  if (stats) std::cout << "statistics: " << stats_dir.string() << "/ (probabilities, envelopes, impact densities)\n";
  if (c.output.paraview) std::cout << "ParaView: " << vtk_dir.string() << "/ (scene.vtp, impacts.vtp, trajectories.vtp, bodies.pvd)\n";
  std::cout << "plots: dtraj report " << out.string() << "\n";
  if (g_cancel.load()) {
    std::cerr << "dtraj: interrupted: " << folder.finished() << " of " << n << " samples finished; the summary lists those"
              << (histories < n_history ? " (histories were not all written)" : "") << "\n";
    return kExitInterrupted;
  }
  return 0;
}

}  // namespace dtraj::cli
