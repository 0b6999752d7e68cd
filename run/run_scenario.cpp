#include "run/run_scenario.hpp"

#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <string>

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

// Runs `fly` on a oneTBB worker while the calling thread reports progress
// every `interval_s` (so that the callback runs where its caller is, e.g.
// under Python's GIL). Where no worker can take the task (one core), the
// calling thread flies it and progress waits for its end.
template <class Fly, class Report>
void FlyReporting(const Fly& fly, const Report& report, double interval_s) {
  if (tbb::this_task_arena::max_concurrency() < 2) {
    fly();
    return;
  }
  std::mutex m;
  std::condition_variable cv;
  bool started = false, finished = false;
  tbb::task_group tasks;
  tasks.run([&] {
    {
      const std::lock_guard<std::mutex> lock(m);
      started = true;
    }
    fly();
    {
      const std::lock_guard<std::mutex> lock(m);
      finished = true;
    }
    cv.notify_all();
  });
  const auto interval = std::chrono::duration<double>(interval_s);
  const Clock::time_point t0 = Clock::now();
  std::unique_lock<std::mutex> lock(m);
  while (!finished) {
    cv.wait_for(lock, interval);
    if (finished) break;
    // a task no worker has taken within a second: fly it here (wait() below)
    if (!started && Since(t0) > 1.0) break;
    lock.unlock();
    report();
    lock.lock();
  }
  lock.unlock();
  tasks.wait();
}

}  // namespace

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

  std::atomic<std::size_t> in_batch{0};  // finished samples of the batch in flight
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
    in_batch.store(0);
    eo.progress = [&](std::size_t done, std::size_t) { in_batch.store(done, std::memory_order_relaxed); };
    EnsembleResult r;
    const std::size_t before = report.finished;
    auto fly = [&] { r = RunEnsemble(c.model, range, eo); };
    if (opt.progress) {
      FlyReporting(fly, [&] { progress(before + in_batch.load(std::memory_order_relaxed)); },
                   opt.progress_interval_s);
    } else {
      fly();
    }
    report.finished += r.finished;
    SampleBatch batch;
    batch.begin = b;
    batch.end = b + count;
    batch.outcomes = std::move(r.outcomes);
    batch.contacts = std::move(r.contacts);
    for (SampleContact& x : batch.contacts) x.sample += static_cast<std::int64_t>(b);
    batch.station_count = r.station_count;
    batch.stations = std::move(r.stations);
    if (opt.sink) opt.sink->Consume(batch);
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
  for (const SampleOutcome& o : batch.outcomes) result_.finished += o.status != LaneStatus::kRunning;
  result_.cancelled = result_.finished < result_.outcomes.size();
}

}  // namespace dtraj
