#include "run/run_folder.hpp"

#include <algorithm>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "io/atomic_file.hpp"
#include "io/dispersions.hpp"
#include "io/ensemble_writers.hpp"
#include "io/event_writers.hpp"
#include "io/output_writers.hpp"
#include "io/statistics_writers.hpp"
#include "io/vtk_writers.hpp"
#include "kernel/euler.hpp"
#include "run/replay.hpp"
#include "run/run_memory.hpp"
#include "run/run_outputs.hpp"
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

}  // namespace

FolderRunReport RunIntoFolder(Case c, const std::string& dir, const FolderRunOptions& opt) {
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

  RunFolderWriter folder(c, source, n, out.string());  // summary and events streamed as samples finish
  folder.ListFinishedBelow(n_history);
  RunScenarioOptions ro;
  ro.threads = opt.threads;
  ro.cancel = opt.cancel;
  ro.progress = opt.progress;
  ro.sink = &folder;
  const RunReport run = RunScenario(c, source, ro);
  folder.Finish();

  FolderRunReport report;
  report.samples = n;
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
  if (folder.statistics()) {
    report.statistics = folder.statistics()->Compute(references);
    const fs::path stats_dir = out / "statistics";
    MakeDirs(stats_dir);
    WriteStatistics(stats_dir.string(), c.name, *report.statistics);
    report.statistics_dir = stats_dir.string();
  }
  if (c.output.paraview) {
    const fs::path vtk_dir = out / "paraview";
    WriteParaView(c, folder.impact_points(), tracks, vtk_dir.string());
    report.paraview_dir = vtk_dir.string();
  }
  report.cancelled = run.cancelled || cancelled();
  return report;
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
  s.rows.push_back(MakeEnsembleRow(c, source, k, r.outcomes[0]));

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
