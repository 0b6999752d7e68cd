#include "run/precision.hpp"

#include <algorithm>
#include <chrono>

#include "io/statistics_writers.hpp"
#include "run/shards.hpp"
#include "run/statistics.hpp"

namespace dtraj {

std::vector<PrecisionTarget> PrecisionTargets(const Case& c) {
  std::vector<PrecisionTarget> out;
  for (const PrecisionTargetSpec& t : c.targets) out.push_back({t.event, t.name, {t.half_width, t.rel_half_width}});
  return out;
}

ColumnTable TargetTable(const PrecisionReport& r, const std::string& run_id) {
  std::vector<std::string> event, name, goal;
  std::vector<double> value, k, n, p, lo, hi, per_look, overall, met;
  for (const TargetStatus& t : r.targets) {
    event.push_back(t.target.event);
    name.push_back(t.target.name);
    const bool abs = t.target.goal.half_width > 0;
    goal.push_back(abs ? "half_width" : "rel_half_width");
    value.push_back(abs ? t.target.goal.half_width : t.target.goal.rel_half_width);
    k.push_back(static_cast<double>(t.k));
    n.push_back(static_cast<double>(t.n));
    p.push_back(t.interval.p), lo.push_back(t.interval.lo), hi.push_back(t.interval.hi);
    per_look.push_back(1.0 - r.plan.look_alpha());
    overall.push_back(1.0 - r.plan.alpha);
    met.push_back(t.met ? 1.0 : 0.0);
  }
  ColumnTable table;
  table.AddText("event", event);
  table.AddText("name", name);
  table.AddText("goal", goal);
  table.AddNumbers("goal_value", value);
  table.AddNumbers("count", k);
  table.AddNumbers("samples", n);
  table.AddNumbers("p", p);
  table.AddNumbers("lo", lo);
  table.AddNumbers("hi", hi);
  table.AddNumbers("confidence_per_look", per_look);
  table.AddNumbers("confidence", overall);
  table.AddNumbers("met", met);
  return WithRunId(std::move(table), run_id);
}

TargetMonitor::TargetMonitor(const Case& c, const CaseSampleSource& source, PrecisionRule* rule)
    : c_(c), source_(source), rule_(rule) {}

void TargetMonitor::Consume(const SampleBatch& batch) {
  // the batch's events as the statistics count them (records numbered within the batch)
  StatisticsCollector collector(c_, source_, batch.size());
  collector.Consume(batch);
  const EventMatrix m = collector.Events();
  if (m.records != batch.size()) return;  // unfinished samples (a cancel): the look is not reached, the run is interrupted
  std::vector<std::uint64_t> has;
  for (const TargetStatus& s : rule_->status()) {
    const int col = m.Find(s.target.event, s.target.name);
    std::uint64_t k = 0;
    if (col >= 0)
      for (std::size_t r = 0; r < m.records; ++r) k += m.Has(r, static_cast<std::size_t>(col));
    has.push_back(k);
  }
  rule_->Add(batch.size(), has);
}

PrecisionReport RunToPrecision(const Case& c, const CaseSampleSource& source, SampleSink& sink, const RangeFlight& fly,
                               const std::atomic<bool>* cancel, const ProgressFn& progress, RunReport* run) {
  PrecisionRule rule(PrecisionTargets(c), PlanLooks(source.size()));
  TargetMonitor monitor(c, source, &rule);
  TeeSink tee({&sink, &monitor});
  PrecisionReport report;
  report.plan = rule.plan();
  *run = RunReport{};
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t at = 0;
  bool interrupted = false;
  for (const std::uint64_t look : rule.plan().looks) {
    if (cancel && cancel->load()) {
      interrupted = true;
      break;
    }
    // the flight's progress over the whole run, to the next look, with the targets as of the last one
    ProgressFn look_progress;
    if (progress)
      look_progress = [&, at, look](const RunProgress& q) {
        RunProgress p = q;
        p.done = at + q.done;
        p.total = static_cast<std::size_t>(look);
        p.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        p.targets = &rule.status();
        progress(p);
      };
    const RunReport r = fly(at, static_cast<std::size_t>(look), tee, look_progress);
    run->finished += r.finished;
    if (r.cancelled || rule.samples() != look) {  // a batch left unfinished: no look here
      interrupted = true;
      break;
    }
    at = static_cast<std::size_t>(look);
    ++report.looks;
    if (progress) {
      RunProgress p;
      p.done = p.total = at;
      p.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      p.targets = &rule.status();
      progress(p);
    }
    if (rule.AllMet()) break;
  }
  run->begin = 0;
  run->end = interrupted ? source.size() : at;
  run->cancelled = interrupted;
  run->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report.targets = rule.status();
  report.samples = at;
  report.met = !interrupted && rule.AllMet();
  report.stopped_by = interrupted ? "interrupted" : report.met ? "targets" : "max_samples";
  return report;
}

}  // namespace dtraj
