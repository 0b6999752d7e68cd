// `dtraj run CASE`: read and validate the case, then run it into its output
// folder with the run layer (run/run_folder.hpp: the ensemble's summary,
// events, statistics, replayed histories and ParaView files), and print what
// was written. With --sample K, replay sample K alone: its one-row summary
// and its full history.
//
// Ctrl-C stops the ensemble: no new samples start, the ones that finished
// are written, and the exit status is 130. A second Ctrl-C ends at once.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>

#include "app/commands.hpp"
#include "app/run_console.hpp"
#include "io/case_reader.hpp"
#include "io/output_writers.hpp"
#include "run/run_folder.hpp"
#include "run/run_memory.hpp"

namespace dtraj::cli {
namespace {

// Exit status of a run stopped by SIGINT (128 + 2, as shells report it).
constexpr int kExitInterrupted = 130;

int ReplaySample(const Case& c, const RunOptions& opt, const std::string& out, bool history) {
  SampleRunReport r;
  try {
    r = RunSampleIntoFolder(c, static_cast<std::size_t>(opt.sample), out, history);
  } catch (const std::out_of_range& e) {
    throw std::runtime_error(std::string("--") + e.what());  // as the option names it
  }
  std::cout << DescribeCase(c, CaseSampleSource(c).size()) << "\n";
  std::cout << "sample " << r.sample << " (" << r.id << ", release '" << r.release << "', debris '" << r.debris
            << "'): " << LaneStatusName(r.outcome.status) << " at t = " << FormatNumber(r.outcome.t_s) << " s\n";
  std::cout << "summary: " << r.summary_csv << "\n";
  if (!r.history_csv.empty()) std::cout << "history: " << r.history_csv << "\n";
  return 0;
}

void PrintReport(const Case& c, const FolderRunReport& r, const std::string& out) {
  std::cout << DescribeCase(c, r.samples) << "\n";
  std::cout << "finished: " << r.finished << " of " << r.samples << " in "
            << FormatNumber(std::round(r.seconds * 1e3) / 1e3) << " s\n";
  std::cout << "end reasons:\n";
  std::map<std::string, std::uint64_t> by_reason;  // by name, as listed before
  for (int i = 0; i < kNumLaneStatus; ++i) {
    const std::uint64_t count = r.by_status[static_cast<std::size_t>(i)];
    if (count > 0) by_reason[LaneStatusName(static_cast<LaneStatus>(i))] = count;
  }
  for (const auto& [reason, count] : by_reason) std::cout << "  " << reason << ": " << count << "\n";
  if (r.out_of_table > 0)
    std::cout << "out of table: " << r.out_of_table << (r.out_of_table == 1 ? " sample" : " samples")
              << " left the aero table's range (clamped; summary column out_of_table_steps)\n";
  if (r.statistics) PrintProbabilities(*r.statistics, std::cout);
  std::cout << "summary: " << r.summary_csv << ", " << r.summary_h5 << "\n";
  if (!r.events_csv.empty())
    std::cout << "events: " << r.events_csv << ", " << r.events_h5 << " (" << r.contacts << " surface contacts)\n";
  if (r.histories > 0) {
    std::cout << "histories: " << r.trajectories_dir << "/<id>.csv (" << r.histories
              << (r.histories == 1 ? " trajectory" : " trajectories") << ")\n";
  }
  if (r.statistics) std::cout << "statistics: " << r.statistics_dir << "/ (probabilities, envelopes, impact densities)\n";
  if (!r.paraview_dir.empty())
    std::cout << "ParaView: " << r.paraview_dir << "/ (scene.vtp, impacts.vtp, trajectories.vtp, bodies.pvd)\n";
  std::cout << "plots: dtraj report " << out << "\n";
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
  const std::string out = opt.out_dir.empty() ? c.output.dir : opt.out_dir;
  const bool history = c.output.history && !opt.no_history;
  if (opt.sample >= 0) return ReplaySample(c, opt, out, history);

  const SigintGuard sigint;
  ProgressDisplay progress(isatty(fileno(stderr)) != 0);
  FolderRunOptions fo;
  fo.threads = opt.threads;
  fo.history = !opt.no_history;
  fo.memory_bytes = PhysicalMemoryBytes();
  fo.cancel = &g_cancel;
  fo.progress = [&progress](const RunProgress& p) { progress.Update(p); };
  const FolderRunReport r = RunIntoFolder(c, out, fo);
  progress.Clear();
  PrintReport(c, r, out);
  if (r.cancelled) {
    std::cerr << "dtraj: interrupted: " << r.finished << " of " << r.samples << " samples finished; the summary lists those"
              << (r.histories < r.histories_wanted ? " (histories were not all written)" : "") << "\n";
    return kExitInterrupted;
  }
  return 0;
}

}  // namespace dtraj::cli
