#include "run/run_scenario.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>

namespace dtraj {
namespace {

// Samples [begin, begin + n) of another source, numbered from 0.
class RangeSource final : public SampleSource {
 public:
  RangeSource(const SampleSource& source, std::size_t begin, std::size_t n) : source_(source), begin_(begin), n_(n) {}
  std::size_t size() const override { return n_; }
  BodyInit Make(std::size_t k) const override { return source_.Make(begin_ + k); }

 private:
  const SampleSource& source_;
  std::size_t begin_, n_;
};

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

SimulationModel ShadowModel(const SimulationModel& model) {
  SimulationModel m3 = model;
  m3.dynamics.dof = Dof::k3;
  m3.stations = {};
  return m3;
}

RunReport RunScenario(const Case& c, const CaseSampleSource& source, const RunScenarioOptions& opt) {
  if (opt.batch_samples == 0) throw std::invalid_argument("RunScenario: batch_samples must be >= 1");
  const std::size_t n = source.size();
  if (opt.begin > n) {
    throw std::invalid_argument("RunScenario: the range begins at sample " + std::to_string(opt.begin) +
                                " of an ensemble of " + std::to_string(n));
  }
  RunReport report;
  report.begin = opt.begin;
  report.end = std::max(opt.begin, std::min(opt.end, n));
  const std::size_t total = report.end - report.begin;
  const Clock::time_point t0 = Clock::now();

  const bool shadow = c.statistics.shadow_3dof;
  const SimulationModel m3 = shadow ? ShadowModel(c.model) : SimulationModel{};
  const std::thread::id caller = std::this_thread::get_id();
  Clock::time_point last_report = t0;
  auto progress = [&](std::size_t done) {
    if (opt.progress) opt.progress({done, total, Since(t0)});
  };
  for (std::size_t b = report.begin; b < report.end; b += opt.batch_samples) {
    if (opt.cancel && opt.cancel->load()) {
      report.cancelled = true;
      break;
    }
    const std::size_t count = std::min(opt.batch_samples, report.end - b);
    const RangeSource range(source, b, count);
    EnsembleOptions eo;
    eo.threads = opt.threads;
    eo.cancel = opt.cancel;
    // The engine reports from whichever thread retires a sample; only the
    // calling thread's reports go on (it flies a share of every batch, as
    // the arena's master), so the callback runs where its caller is (e.g.
    // under Python's GIL) and no thread is kept from the flight to report.
    const std::size_t before = report.finished;
    // with the shadow a batch is two flights: each counts half its samples
    // (the count is exact again once the batch is handed over)
    auto flight_progress = [&](std::size_t first, std::size_t weight) {
      return [&, first, weight](std::size_t done, std::size_t) {
        if (!opt.progress || std::this_thread::get_id() != caller) return;
        if (Since(last_report) < opt.progress_interval_s) return;
        progress(before + first + done / weight);
        last_report = Clock::now();
      };
    };
    eo.progress = flight_progress(0, shadow ? 2 : 1);
    EnsembleResult r = RunEnsemble(c.model, range, eo);
    report.finished += r.finished;
    SampleBatch batch;
    batch.begin = b;
    batch.end = b + count;
    batch.outcomes = std::move(r.outcomes);
    batch.contacts = std::move(r.contacts);
    for (SampleContact& x : batch.contacts) x.sample += static_cast<std::int64_t>(b);
    batch.station_count = r.station_count;
    batch.stations = std::move(r.stations);
    if (shadow) {  // the same samples as point masses (no progress of its own: it follows the batch's)
      EnsembleOptions so;
      so.threads = opt.threads;
      so.cancel = opt.cancel;
      so.progress = flight_progress(count / 2, 2);
      EnsembleResult s3 = RunEnsemble(m3, range, so);
      batch.shadow = true;
      batch.shadow_outcomes = std::move(s3.outcomes);
      batch.shadow_contacts = std::move(s3.contacts);
      for (SampleContact& x : batch.shadow_contacts) x.sample += static_cast<std::int64_t>(b);
      r.cancelled = r.cancelled || s3.cancelled;
    }
    if (opt.sink) opt.sink->Consume(batch);
    // between batches too (a run of short batches reports, and can be cancelled, as it goes)
    if (opt.progress && Since(last_report) >= opt.progress_interval_s) {
      progress(report.finished);
      last_report = Clock::now();
    }
    if (r.cancelled) {
      report.cancelled = true;
      break;
    }
  }
  report.seconds = Since(t0);
  progress(report.finished);
  return report;
}

void ResultCollector::Consume(const SampleBatch& batch) {
  if (!started_) {
    begin_ = batch.begin;
    result_.station_count = batch.station_count;
    started_ = true;
  }
  if (batch.begin != begin_ + result_.outcomes.size()) {
    throw std::logic_error("ResultCollector: batches out of order");
  }
  result_.outcomes.insert(result_.outcomes.end(), batch.outcomes.begin(), batch.outcomes.end());
  result_.stations.insert(result_.stations.end(), batch.stations.begin(), batch.stations.end());
  result_.contacts.insert(result_.contacts.end(), batch.contacts.begin(), batch.contacts.end());
  if (batch.shadow) {
    shadow_.outcomes.insert(shadow_.outcomes.end(), batch.shadow_outcomes.begin(), batch.shadow_outcomes.end());
    shadow_.contacts.insert(shadow_.contacts.end(), batch.shadow_contacts.begin(), batch.shadow_contacts.end());
    for (const SampleOutcome& o : batch.shadow_outcomes) shadow_.finished += o.status != LaneStatus::kRunning;
    shadow_.cancelled = shadow_.finished < shadow_.outcomes.size();
  }
  for (const SampleOutcome& o : batch.outcomes) result_.finished += o.status != LaneStatus::kRunning;
  result_.cancelled = result_.finished < result_.outcomes.size();
}

}  // namespace dtraj
