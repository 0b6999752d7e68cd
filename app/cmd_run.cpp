// `dtraj run CASE`: read and validate the case, then run it into its output
// folder with the run layer (run/run_folder.hpp: the ensemble's summary,
// events, statistics, replayed histories and ParaView files), and print what
// was written. With --sample K, replay sample K alone: its one-row summary
// and its full history; with --resume DIR, finish an interrupted run; with
// --range A:B or --shard i/N, fly a shard for `dtraj merge` (cmd_merge.cpp).
//
// Ctrl-C stops the ensemble: no new samples start, the ones that finished
// are written, and the exit status is 130. A second Ctrl-C ends at once.
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>

#include "app/commands.hpp"
#include "app/run_console.hpp"
#include "io/case_reader.hpp"
#include "io/output_writers.hpp"
#include "run/run_folder.hpp"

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

// "A:B" or "i/N" (part i of N of `n` samples, i from 0) as [begin, end).
std::pair<std::size_t, std::size_t> ShardRange(const RunOptions& opt, std::size_t n) {
  const bool by_range = !opt.range.empty();
  const std::string& text = by_range ? opt.range : opt.shard;
  const std::size_t sep = text.find(by_range ? ':' : '/');
  std::size_t a = 0, b = 0;
  const auto num = [](const std::string& s, std::size_t* v) {
    const auto r = std::from_chars(s.data(), s.data() + s.size(), *v);
    return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size();
  };
  if (sep == std::string::npos || !num(text.substr(0, sep), &a) || !num(text.substr(sep + 1), &b))
    throw std::runtime_error(by_range ? "--range " + text + ": expected A:B (samples A to B-1)"
                                      : "--shard " + text + ": expected i/N (part i of N, i from 0)");
  if (by_range) return {a, b};
  if (b == 0 || a >= b) throw std::runtime_error("--shard " + text + ": expected 0 <= i < N");
  // n = q N + r: the first r parts hold q + 1 samples, the others q
  const auto at = [&](std::size_t i) { return (n / b) * i + std::min(i, n % b); };
  return {at(a), at(a + 1)};
}

int RunShardCase(const Case& c, const RunOptions& opt, const FolderRunOptions& fo, ProgressDisplay* progress) {
  const std::size_t n = CaseSampleSource(c).size();
  const auto [begin, end] = ShardRange(opt, n);
  const std::string dir = opt.out_dir.empty()
                              ? c.output.dir + "/shard_" + std::to_string(begin) + "_" + std::to_string(end)
                              : opt.out_dir;
  ShardReport r;
  try {
    r = RunShard(c, begin, end, dir, fo);
  } catch (const std::out_of_range& e) {
    throw std::runtime_error(std::string("--") + e.what());
  }
  progress->Clear();
  for (const std::string& w : r.warnings) std::cerr << "dtraj: warning: " << w << "\n";
  std::cout << DescribeCase(c, n) << "\n";
  std::cout << "shard: samples " << begin << " to " << end - 1 << " of " << n << ", " << r.flown << " flown now in "
            << FormatNumber(std::round(r.seconds * 1e3) / 1e3) << " s\n";
  std::cout << "parts: " << dir << "/ (merge: dtraj merge OUT " << dir << " ...)\n";
  if (!r.missing.empty()) {
    std::cerr << "dtraj: interrupted: the shard misses " << r.missing.size()
              << " range(s) of samples; run the same command again to fly them\n";
    return kExitInterrupted;
  }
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
  const std::string out = !opt.resume_dir.empty() ? opt.resume_dir : opt.out_dir.empty() ? c.output.dir : opt.out_dir;
  const bool history = c.output.history && !opt.no_history;
  if (opt.sample >= 0) return ReplaySample(c, opt, out, history);

  const SigintGuard sigint;
  ProgressDisplay progress(isatty(fileno(stderr)) != 0);
  FolderRunOptions fo = ConsoleFolderOptions(opt.threads, opt.no_history, &progress);
  if (opt.batch > 0) fo.batch_samples = static_cast<std::size_t>(opt.batch);
  fo.checkpoint = !opt.no_checkpoint;
  if (!opt.range.empty() || !opt.shard.empty()) return RunShardCase(c, opt, fo, &progress);
  const FolderRunReport r = opt.resume_dir.empty() ? RunIntoFolder(c, out, fo) : ResumeIntoFolder(c, out, fo);
  progress.Clear();
  for (const std::string& w : r.warnings) std::cerr << "dtraj: warning: " << w << "\n";
  PrintReport(c, r, out);
  if (r.cancelled) {
    std::cerr << "dtraj: interrupted: " << r.finished << " of " << r.samples << " samples finished; the summary lists those"
              << (r.histories < r.histories_wanted ? " (histories were not all written)" : "")
              << "; `dtraj run CASE --resume " << out << "` flies the rest\n";
    return kExitInterrupted;
  }
  return 0;
}

}  // namespace dtraj::cli
