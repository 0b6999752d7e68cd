#include "session.hpp"

#include <stdexcept>
#include <utility>

#include "io/ensemble_writers.hpp"
#include "io/event_writers.hpp"
#include "io/output_writers.hpp"
#include "run/replay.hpp"
#include "run/run_outputs.hpp"
#include "run/statistics.hpp"

namespace dtraj::python {

RunSession::RunSession(Case c, const RunRequest& request,
                       const std::function<void(const RunProgress&)>& progress, std::atomic<bool>* cancel)
    : case_(std::make_unique<Case>(std::move(c))) {
  const std::vector<std::vector<double>> references = PrepareEnvelopes(case_.get());
  source_ = std::make_unique<CaseSampleSource>(*case_);
  RunScenarioOptions ro;
  ro.threads = request.threads;
  ro.begin = request.begin;
  ro.end = request.end;
  ro.batch_samples = request.batch_samples;
  ro.progress = progress;
  ro.cancel = cancel;
  ro.sink = &collected_;
  report_ = RunScenario(*case_, *source_, ro);
  // RunStatistics counts a range's samples from 0 (its StatisticsInput::samples is
  // the range's size, the records keep global ids): a range that starts past 0
  // is refused by ComputeStatistics, so it has no statistics until run/ renumbers.
  if (case_->statistics.enabled) {
    statistics_ = RunStatistics(*case_, *source_, collected_.result(), references, report_.begin);
  }
}

ColumnTable RunSession::Summary() const {
  return EnsembleSummaryTable(MakeEnsembleSummary(*case_, *source_, collected_.result(), report_.begin));
}

ColumnTable RunSession::Events() const {
  return EventColumnTable(MakeEventTable(*case_, *source_, collected_.result().contacts));
}

ColumnTable RunSession::Replay(std::size_t k) const {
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

std::string InputErrorMessage(const InputError& e) {
  std::string prefix = e.loc().file;
  if (e.loc().line > 0) {  // appends only: GCC 12's false -Wrestrict on "..." + string&&
    prefix += ':';
    prefix += std::to_string(e.loc().line);
  }
  prefix += ": ";
  const std::string what = e.what();
  return what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what;
}

}  // namespace dtraj::python
