// A precision-driven run (`[monte_carlo] target`): the ensemble flown look
// by look (analysis/sequential.hpp) until every target's interval is narrow
// enough or the largest ensemble is flown. The samples flown are always
// samples 0 .. N-1 of the fixed-size ensemble, N a planned look, so a run
// stopped at N is a fixed-size run of N: the same summary, events and
// statistics.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "analysis/sequential.hpp"
#include "io/case_reader.hpp"
#include "io/column_table.hpp"
#include "run/run_scenario.hpp"

namespace dtraj {

// The targets of a case's [monte_carlo] (PrecisionTargetSpec) as the rule takes them.
std::vector<PrecisionTarget> PrecisionTargets(const Case& c);

// What a precision-driven run found.
struct PrecisionReport {
  LookPlan plan;
  std::vector<TargetStatus> targets;  // at the last look reached (intervals at level 1 - plan.look_alpha())
  std::size_t looks = 0;              // looks reached
  std::uint64_t samples = 0;          // flown to the last look reached: the ensemble's size
  bool met = false;                   // every target met at that look
  std::string stopped_by;             // "targets", "max_samples" or "interrupted"
};

// statistics/targets.csv: per target its event, name, goal (goal: "half_width"
// or "rel_half_width", goal_value), count, samples, p, lo, hi (the interval
// of the last look reached), confidence_per_look, confidence (of the
// interval wherever the run stopped), met (0/1); then run_id when given.
ColumnTable TargetTable(const PrecisionReport& r, const std::string& run_id = "");

// Counts the targets' events of each batch it is given (the same events the
// probabilities count: analysis' EventMatrix) into a PrecisionRule.
class TargetMonitor final : public SampleSink {
 public:
  TargetMonitor(const Case& c, const CaseSampleSource& source, PrecisionRule* rule);
  void Consume(const SampleBatch& batch) override;

 private:
  const Case& c_;
  const CaseSampleSource& source_;
  PrecisionRule* rule_;
};

// Flies the samples [a, b) into `sink` (a flight, or parts read back) and
// reports it, with its progress (counted over the whole run) to `progress`.
using ProgressFn = std::function<void(const RunProgress&)>;
using RangeFlight = std::function<RunReport(std::size_t a, std::size_t b, SampleSink& sink, const ProgressFn& progress)>;

// Runs the looks of c's targets in order: each look's range by `fly`, its
// batches to `sink` and to the rule; stops after the first look where every
// target is met, at the last look, or when `cancel` is set. `progress` (may
// be empty) gets each flight's progress over the whole run, with the
// targets. `run` receives the flights' report: its end is the ensemble's
// size N when the run stopped (not when it was interrupted).
PrecisionReport RunToPrecision(const Case& c, const CaseSampleSource& source, SampleSink& sink, const RangeFlight& fly,
                               const std::atomic<bool>* cancel, const ProgressFn& progress, RunReport* run);

}  // namespace dtraj
