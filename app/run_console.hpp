// What `dtraj run` shows on the terminal and how it takes Ctrl-C: the
// progress line, the case's one-line description, the hit probabilities,
// and the SIGINT handler that turns Ctrl-C into the run layer's cancel flag.
#pragma once

#include <atomic>
#include <cstddef>
#include <ostream>
#include <signal.h>
#include <string>

#include "analysis/statistics.hpp"
#include "model/model.hpp"
#include "run/run_folder.hpp"
#include "run/run_scenario.hpp"

namespace dtraj::cli {

// Set by the SIGINT handler; the run layer polls it (RunScenarioOptions::cancel).
extern std::atomic<bool> g_cancel;

// Installs the handler for its lifetime. SA_RESETHAND restores the default
// action on delivery, so a second Ctrl-C ends the program at once.
class SigintGuard {
 public:
  SigintGuard();
  ~SigintGuard();
  SigintGuard(const SigintGuard&) = delete;
  SigintGuard& operator=(const SigintGuard&) = delete;

 private:
  struct sigaction old_ {};
  bool installed_ = false;
};

// "dtraj: 1234/100000 samples (1%), 812/s, 2m02s left", redrawn in place;
// RunScenario calls Update on the calling thread, throttled.
class ProgressDisplay {
 public:
  explicit ProgressDisplay(bool enabled) : enabled_(enabled) {}
  void Update(const RunProgress& p);
  void Clear();

 private:
  bool enabled_;
  bool printed_ = false;
};

// "dtraj: case 'NAME' (PATH): Monte Carlo, N samples of R releases, seed S, 6-DOF, rk4"
std::string DescribeCase(const Case& c, std::size_t samples);

// The probabilities an analyst looks for first: every surface and zone hit,
// over all samples, with the 95 % Wilson interval.
void PrintProbabilities(const EnsembleStatistics& st, std::ostream& os);
// With the 3-DOF shadow: per facility surface, P(hit) in both modes, the
// samples that hit it in one mode only and McNemar's exact p-value.
void PrintShadow(const EnsembleStatistics& st, std::ostream& os);

// Where a precision-driven run stopped and why, with each target's interval.
void PrintPrecision(const PrecisionReport& r, std::ostream& os);

// The folder-run options of a command run from a terminal: its threads and
// histories, this machine's memory for the fit check, Ctrl-C as the cancel
// flag, progress on `progress`.
FolderRunOptions ConsoleFolderOptions(int threads, bool no_history, ProgressDisplay* progress);

// What a folder run (dtraj run, dtraj merge) wrote and found, on stdout.
void PrintReport(const Case& c, const FolderRunReport& r, const std::string& out);

}  // namespace dtraj::cli
