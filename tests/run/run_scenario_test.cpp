// The run layer (run/): sample ranges and batches give the outcomes of the
// whole ensemble bit for bit, batches reach the sink in order and bounded,
// progress runs on the calling thread, a cancel keeps the finished samples.
#include <doctest/doctest.h>

#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "run/replay.hpp"
#include "run/run_scenario.hpp"

namespace dtraj {
namespace {

// The launch-pad demo (CFD plume, deck, tower and vehicle: contacts and
// envelope stations), cut to `samples`.
Case PadCase(std::uint64_t samples) {
  Case c = ReadCase(std::string(DTRAJ_SOURCE_DIR) + "/examples/pad/case.toml");
  c.monte_carlo.samples = samples;
  c.model.stations = {2.0, 8};  // envelope stations, so that the batches carry them
  return c;
}

bool Bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
// field by field (the struct has padding)
bool Same(const SampleOutcome& a, const SampleOutcome& b) {
  bool same = a.status == b.status && Bits(a.t_s, b.t_s) && Bits(a.steps, b.steps) && Bits(a.rejected, b.rejected) &&
              Bits(a.evals, b.evals) && Bits(a.out_of_table_steps, b.out_of_table_steps) &&
              Bits(a.max_cross_range_m, b.max_cross_range_m);
  for (int i = 0; i < BodyState<double>::kSize; ++i) same = same && Bits(a.x.s[i], b.x.s[i]);
  return same;
}
bool Same(const SampleContact& a, const SampleContact& b) {
  const ContactEvent &x = a.event, &y = b.event;
  return a.sample == b.sample && x.kind == y.kind && x.surface == y.surface && Bits(x.t_s, y.t_s) &&
         Bits(x.p_W.x, y.p_W.x) && Bits(x.p_W.y, y.p_W.y) && Bits(x.p_W.z, y.p_W.z) &&
         Bits(x.v_out_W.x, y.v_out_W.x) && Bits(x.v_out_W.z, y.v_out_W.z) && Bits(x.kinetic_energy_J, y.kinetic_energy_J);
}

// Records every batch it is given.
class Recorder final : public SampleSink {
 public:
  void Consume(const SampleBatch& b) override {
    batches.push_back({b.begin, b.end});
    for (std::size_t k = b.begin; k < b.end; ++k) outcomes.push_back(b.outcome(k));
    contacts.insert(contacts.end(), b.contacts.begin(), b.contacts.end());
    stations.insert(stations.end(), b.stations.begin(), b.stations.end());
    thread = std::this_thread::get_id();
  }
  std::vector<std::pair<std::size_t, std::size_t>> batches;
  std::vector<SampleOutcome> outcomes;
  std::vector<SampleContact> contacts;
  std::vector<float> stations;
  std::thread::id thread;
};

}  // namespace

TEST_CASE("run layer: ranges and batches of any size give the whole ensemble's outcomes bit for bit") {
  const Case c = PadCase(120);
  const CaseSampleSource source(c);
  const EnsembleResult whole = RunEnsemble(c.model, source);
  REQUIRE(whole.finished == 120);
  REQUIRE(!whole.contacts.empty());
  // three ranges, flown in batches of 7 on two threads, into one recorder
  Recorder rec;
  for (const auto& [b, e] : std::vector<std::pair<std::size_t, std::size_t>>{{0, 50}, {50, 51}, {51, 200}}) {
    RunScenarioOptions o;
    o.begin = b;
    o.end = e;  // the last one is clipped to the ensemble
    o.batch_samples = 7;
    o.threads = 2;
    o.sink = &rec;
    const RunReport r = RunScenario(c, source, o);
    CHECK(r.begin == b);
    CHECK(r.end == std::min<std::size_t>(e, 120));
    CHECK(r.finished == r.end - r.begin);
    CHECK_FALSE(r.cancelled);
  }
  // in order, contiguous, none larger than a batch
  REQUIRE(!rec.batches.empty());
  CHECK(rec.batches.front().first == 0);
  CHECK(rec.batches.back().second == 120);
  for (std::size_t i = 0; i < rec.batches.size(); ++i) {
    CHECK(rec.batches[i].second - rec.batches[i].first <= 7);
    if (i > 0) CHECK(rec.batches[i].first == rec.batches[i - 1].second);
  }
  CHECK(rec.thread == std::this_thread::get_id());  // the sink runs on the calling thread
  REQUIRE(rec.outcomes.size() == 120);
  for (std::size_t k = 0; k < 120; ++k) CHECK(Same(rec.outcomes[k], whole.outcomes[k]));
  REQUIRE(rec.contacts.size() == whole.contacts.size());  // global sample ids, by sample then time
  for (std::size_t i = 0; i < rec.contacts.size(); ++i) CHECK(Same(rec.contacts[i], whole.contacts[i]));
  REQUIRE(rec.stations.size() == whole.stations.size());
  CHECK(std::memcmp(rec.stations.data(), whole.stations.data(), rec.stations.size() * sizeof(float)) == 0);
}

TEST_CASE("run layer: progress on the calling thread, throttled, the last call at the end") {
  const Case c = PadCase(300);
  const CaseSampleSource source(c);
  RunScenarioOptions o;
  o.batch_samples = 64;
  o.progress_interval_s = 0.01;
  std::vector<RunProgress> calls;
  bool other_thread = false;
  const std::thread::id me = std::this_thread::get_id();
  o.progress = [&](const RunProgress& p) {
    other_thread = other_thread || std::this_thread::get_id() != me;
    calls.push_back(p);
  };
  const RunReport r = RunScenario(c, source, o);
  CHECK_FALSE(other_thread);
  REQUIRE(!calls.empty());
  CHECK(calls.back().done == 300);
  CHECK(calls.back().total == 300);
  for (std::size_t i = 1; i < calls.size(); ++i) CHECK(calls[i].done >= calls[i - 1].done);
  CHECK(r.finished == 300);
}

TEST_CASE("run layer: a cancel stops the run and the finished samples are still handed over") {
  const Case c = PadCase(2000);
  const CaseSampleSource source(c);
  std::atomic<bool> cancel{false};
  Recorder rec;
  RunScenarioOptions o;
  o.batch_samples = 100;
  o.cancel = &cancel;
  o.sink = &rec;
  o.progress_interval_s = 0.001;
  o.progress = [&](const RunProgress& p) {
    if (p.done >= 150) cancel.store(true);
  };
  const RunReport r = RunScenario(c, source, o);
  CHECK(r.cancelled);
  CHECK(r.finished >= 150);
  CHECK(r.finished < 2000);
  std::size_t flown = 0;
  for (const SampleOutcome& x : rec.outcomes) flown += x.status != LaneStatus::kRunning;
  CHECK(flown == r.finished);
  // what finished is what the whole run gives for those samples
  const EnsembleResult whole = RunEnsemble(c.model, source);
  for (std::size_t k = 0; k < rec.outcomes.size(); ++k) {
    if (rec.outcomes[k].status != LaneStatus::kRunning) CHECK(Same(rec.outcomes[k], whole.outcomes[k]));
  }
}

TEST_CASE("run layer: a bad range or batch size is refused; replays end where the ensemble says") {
  const Case c = PadCase(10);
  const CaseSampleSource source(c);
  RunScenarioOptions o;
  o.batch_samples = 0;
  CHECK_THROWS_AS(RunScenario(c, source, o), std::invalid_argument);
  o.batch_samples = 4;
  o.begin = 11;
  CHECK_THROWS_AS(RunScenario(c, source, o), std::invalid_argument);
  o.begin = 10;  // an empty range at the end is fine
  CHECK(RunScenario(c, source, o).finished == 0);

  const EnsembleResult whole = RunEnsemble(c.model, source);
  std::vector<int> seen(10, 0);
  const std::size_t n = ReplayMany(c, source, {0, 3, 9}, 2, nullptr, [&](std::size_t k, TrajectoryResult&& t) {
    ++seen[k];
    CHECK(t.lane.t_s == whole.outcomes[k].t_s);
    for (int i = 0; i < BodyState<double>::kSize; ++i) CHECK(Bits(t.lane.x.s[i], whole.outcomes[k].x.s[i]));
    CHECK(!t.history.empty());
  });
  CHECK(n == 3);
  CHECK(seen[0] + seen[3] + seen[9] == 3);
}

}  // namespace dtraj
