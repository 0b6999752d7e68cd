// A run whose results stay in memory, for programs that consume them
// without files (a pipeline, a notebook: the Python package is a thin layer
// over this): the samples of a range flown through the run layer into a
// ResultCollector, kept with the model so that the summary, the events and
// the statistics can be had afterwards as the column tables `dtraj run`
// writes (io/column_table.hpp: the CSV and HDF5 writers consume the same
// tables), and any sample replayed with its history.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include "analysis/statistics.hpp"
#include "io/case_reader.hpp"
#include "io/column_table.hpp"
#include "io/dispersions.hpp"
#include "run/precision.hpp"
#include "run/run_scenario.hpp"

namespace dtraj {

// One run of a model: flown by the constructor, immutable after.
class InMemoryRun {
 public:
  // Takes its own copy of the model (the envelope set-up changes it) and
  // flies opt.begin .. opt.end with opt's threads, batch size, progress and
  // cancel flag (opt.sink is not used: the run keeps every batch). A cancel
  // keeps the samples that finished. A precision-driven case ([monte_carlo]
  // target) flown whole (the default range) stops as `dtraj run` does, at
  // the first look where its targets are met (run/precision.hpp).
  InMemoryRun(Case c, RunScenarioOptions opt);
  InMemoryRun(const InMemoryRun&) = delete;
  InMemoryRun& operator=(const InMemoryRun&) = delete;

  const Case& model() const { return *case_; }
  const CaseSampleSource& source() const { return *source_; }
  const RunReport& report() const { return report_; }
  // Outcomes, contacts and stations of the range (outcomes[k - report().begin]).
  const EnsembleResult& result() const { return collected_.result(); }
  std::size_t samples() const { return source_->size(); }  // of the whole ensemble
  bool interrupted() const { return report_.cancelled || report_.finished < report_.end - report_.begin; }

  // The tables of summary.csv and events.csv over the run's finished
  // samples (events: no rows without [[surfaces]]).
  ColumnTable Summary() const;
  ColumnTable Events() const;
  // Those of the range's samples (an ensemble of end - begin); nullopt
  // without [statistics]. Tables: ProbabilityTable, EnvelopeTable, ...
  // (io/statistics_writers.hpp).
  const std::optional<EnsembleStatistics>& Statistics() const { return statistics_; }
  // A precision-driven run: where it stopped and why (TargetTable gives targets.csv); else nullopt.
  const std::optional<PrecisionReport>& Precision() const { return precision_; }

  // Sample k (a global id of the ensemble) flown again alone with its time
  // history (trajectories/<id>.csv's columns). std::out_of_range past the ensemble.
  ColumnTable Replay(std::size_t k) const;

 private:
  std::unique_ptr<Case> case_;  // the source refers to it: never moves
  std::unique_ptr<CaseSampleSource> source_;
  ResultCollector collected_;
  RunReport report_;
  std::optional<EnsembleStatistics> statistics_;
  std::optional<PrecisionReport> precision_;
};

}  // namespace dtraj
