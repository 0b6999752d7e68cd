#include "run/in_memory_run.hpp"

#include <stdexcept>
#include <string>
#include <utility>

#include "io/ensemble_writers.hpp"
#include "io/event_writers.hpp"
#include "io/output_writers.hpp"
#include "run/auto_proposal.hpp"
#include "run/provenance.hpp"
#include "run/replay.hpp"
#include "run/run_outputs.hpp"
#include "run/statistics.hpp"

namespace dtraj {

InMemoryRun::InMemoryRun(Case c, RunScenarioOptions opt) : case_(std::make_unique<Case>(std::move(c))) {
  AdaptProposals(case_.get(), opt.threads);  // [monte_carlo] auto_proposal: as dtraj run finds them
  const std::vector<std::vector<double>> references = PrepareEnvelopes(case_.get());
  source_ = std::make_unique<CaseSampleSource>(*case_);
  opt.sink = &collected_;
  const std::size_t n = source_->size();
  const bool whole = opt.begin == 0 && opt.end >= n;
  if (!case_->targets.empty() && whole) {
    precision_ = RunToPrecision(
        *case_, *source_, collected_,
        [&](std::size_t a, std::size_t b, SampleSink& sink, const ProgressFn& progress) {
          RunScenarioOptions o = opt;
          o.begin = a, o.end = b, o.sink = &sink, o.progress = progress;
          return RunScenario(*case_, *source_, o);
        },
        opt.cancel, opt.progress, &report_);
    // stopped at a look: the ensemble is the samples flown (a fixed-size run of them)
    if (!report_.cancelled) case_->monte_carlo.samples = report_.end;
  } else {
    report_ = RunScenario(*case_, *source_, opt);
  }
  if (case_->statistics.enabled) {
    statistics_ = RunStatistics(*case_, *source_, collected_.result(), references, report_.begin,
                                case_->statistics.shadow_3dof ? &collected_.shadow() : nullptr);
    // the id `dtraj run` gives the same flights (run/provenance.hpp); a part of an ensemble has none
    if (whole) statistics_->run_id = RunId(*case_, source_->size());
  }
}

ColumnTable InMemoryRun::Summary() const {
  return EnsembleSummaryTable(MakeEnsembleSummary(*case_, *source_, collected_.result(), report_.begin, &collected_.shadow()));
}

ColumnTable InMemoryRun::Events() const {
  return EventColumnTable(MakeEventTable(*case_, *source_, collected_.result().contacts));
}

ColumnTable InMemoryRun::Replay(std::size_t k) const {
  if (k >= source_->size()) {
    std::string what = "sample ";
    what += std::to_string(k);
    what += ": the case has ";
    what += std::to_string(source_->size());
    what += " samples";
    throw std::out_of_range(what);
  }
  const TrajectoryResult t = dtraj::Replay(*case_, *source_, k);
  return HistoryTable(case_->model.env, t.history, case_->units, case_->output.history_coefficients);
}

}  // namespace dtraj
