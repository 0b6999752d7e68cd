// What the Python package runs, in plain C++ (no Python types), so that the
// bindings (module.cpp) only convert types and a port to another binding
// library is mechanical: a run of a case through the run layer, as the CLI
// does it (envelope references, RunScenario into a ResultCollector), kept
// with its case so that its tables and replays can be built afterwards.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "analysis/statistics.hpp"
#include "io/case_reader.hpp"
#include "io/column_table.hpp"
#include "io/dispersions.hpp"
#include "run/run_scenario.hpp"

namespace dtraj::python {

struct RunRequest {
  int threads = 0;  // 0: all cores
  std::size_t begin = 0, end = std::numeric_limits<std::size_t>::max();  // global sample ids
  std::size_t batch_samples = std::size_t{1} << 16;
};

// One run of a case: flown by the constructor, immutable after.
class RunSession {
 public:
  // Takes its own copy of the case (the envelope set-up changes the model)
  // and flies the samples of `request`. `progress` is called on this thread (RunScenario's
  // throttle); setting `cancel` stops the run, keeping the finished samples.
  RunSession(Case c, const RunRequest& request, const std::function<void(const RunProgress&)>& progress,
             std::atomic<bool>* cancel);
  RunSession(const RunSession&) = delete;
  RunSession& operator=(const RunSession&) = delete;

  const Case& scenario() const { return *case_; }
  const RunReport& report() const { return report_; }
  std::size_t samples() const { return source_->size(); }  // of the whole ensemble
  bool interrupted() const { return report_.cancelled || report_.finished < report_.end - report_.begin; }

  // The tables the CLI writes (summary.csv, events.csv, statistics/*.csv),
  // over the run's finished samples. Events: none without [[surfaces]].
  ColumnTable Summary() const;
  ColumnTable Events() const;
  // Without [statistics] (enabled = false), or for a range that does not
  // start at sample 0 (see the constructor): nullopt.
  const std::optional<EnsembleStatistics>& Statistics() const { return statistics_; }

  // Sample k (a global id of the ensemble) flown again alone with its time
  // history (trajectories/<id>.csv's columns). std::out_of_range past the ensemble.
  ColumnTable Replay(std::size_t k) const;

 private:
  std::unique_ptr<Case> case_;  // the source refers to it: never moves
  std::unique_ptr<CaseSampleSource> source_;
  ResultCollector collected_;
  RunReport report_;
  std::optional<EnsembleStatistics> statistics_;
};

// An InputError's message without its "FILE:LINE: " prefix.
std::string InputErrorMessage(const InputError& e);

}  // namespace dtraj::python
