// The SIMD batch engine behind RunEnsemble (kernel/ensemble.hpp), compiled
// for every SIMD target Highway builds (AVX-512, AVX2 and the portable
// baseline; CMakeLists.txt) and chosen at run time for the CPU it runs on
// (kernel/dispatch.hpp).
//
// The file is read once per target (hwy/foreach_target.h): what every target
// shares (the run's context, the scalar lane, the sinks) is guarded to be
// defined once; the lane groups and their sweep are defined again in
// dtraj::HWY_NAMESPACE for each.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernel/batch_engine.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "kernel/simd_lanes-inl.hpp"  // the lane vocabulary of this target

#ifndef DTRAJ_KERNEL_BATCH_ENGINE_SHARED_
#define DTRAJ_KERNEL_BATCH_ENGINE_SHARED_

#include <hwy/aligned_allocator.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <new>
#include <span>
#include <type_traits>
#include <vector>

#include "kernel/dispatch.hpp"
#include "kernel/ensemble.hpp"

namespace dtraj {
namespace {  // shared by every target's code below

// What one lane carries, in scalar form (for refill, compaction and the tail).
struct ScalarLane {
  LaneIntegrator<double> L;
  BodyParams<double> params;
  Track<double> track;
  std::int64_t sample;
  FieldHint hint;
};

// Shared by the workers of one run.
struct RunContext {
  const SimulationModel& model;
  const SampleSource& source;
  const EnsembleOptions& opt;
  TrackAxes axes;
  std::size_t n;
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> finished{0};
  EnsembleResult* result;

  std::mutex contacts_mutex;

  bool Cancelled() const { return opt.cancel && opt.cancel->load(std::memory_order_relaxed); }

  void AddContacts(std::vector<SampleContact> c) {
    const std::lock_guard<std::mutex> lock(contacts_mutex);
    result->contacts.insert(result->contacts.end(), c.begin(), c.end());
  }

  // The next pending sample as a lane, or false when none is left.
  bool Take(ScalarLane* s) {
    if (Cancelled()) return false;
    const std::size_t k = next.fetch_add(1, std::memory_order_relaxed);
    if (k >= n) return false;
    const BodyInit init = source.Make(k);
    s->L = InitLane(model, init);
    s->params = init.params;
    s->track = StartTrack(s->L.x.p_W());
    s->sample = static_cast<std::int64_t>(k);
    s->hint = FieldHint{};
    return true;
  }

  void Retire(const ScalarLane& s) {
    result->outcomes[static_cast<std::size_t>(s.sample)] = OutcomeOf(s.L, s.track.max_cross_range_m);
    const std::size_t done = finished.fetch_add(1, std::memory_order_relaxed) + 1;
    if (opt.progress) opt.progress(done, n);
  }
};

bool Running(double status) { return status == double(LaneStatus::kRunning); }

// Contacts of a worker's lanes, tagged with the sample each lane flies.
class TileContacts final : public ContactSink {
 public:
  void Bind(const std::int64_t* samples) { samples_ = samples; }
  void Record(int lane, const ContactEvent& e) override { out.push_back({samples_[lane], e}); }
  std::vector<SampleContact> out;

 private:
  const std::int64_t* samples_ = nullptr;
};

// Station values of a worker's lanes, written straight into the sample's row
// of EnsembleResult::stations (each row has one writer: the worker flying it).
class TileStations final : public StationSink {
 public:
  explicit TileStations(EnsembleResult* r) : r_(r) {}
  void Bind(const std::int64_t* samples) { samples_ = samples; }
  void Record(int lane, int station, double cross_range_m) override {
    const std::size_t row = static_cast<std::size_t>(samples_[lane]) * static_cast<std::size_t>(r_->station_count);
    r_->stations[row + static_cast<std::size_t>(station)] = static_cast<float>(cross_range_m);
  }

 private:
  EnsembleResult* r_;
  const std::int64_t* samples_ = nullptr;
};

// Where a worker's lanes report.
struct TileSinks {
  TileContacts contacts;
  TileStations stations;

  void Bind(const std::int64_t* samples) {
    contacts.Bind(samples);
    stations.Bind(samples);
  }
};

// The scalar path for one lane to its end: the same templates with V = double.
void FinishScalar(const RunContext& ctx, ScalarLane* s, TileSinks* sinks) {
  const SimulationModel& m = ctx.model;
  BodySystem<double> sys(m, s->params, &s->hint);
  sinks->Bind(&s->sample);
  while (Running(s->L.status))
    AdvanceTracked(sys, m, ctx.axes, &s->track, &s->L, true, &sinks->contacts, &sinks->stations);
}

}  // namespace
}  // namespace dtraj

#endif  // DTRAJ_KERNEL_BATCH_ENGINE_SHARED_

HWY_BEFORE_NAMESPACE();
namespace dtraj {
namespace HWY_NAMESPACE {
namespace {

using V = SimdD;
constexpr int kW = LaneTraits<V>::kWidth;
constexpr int kMaxLaneValues = 64;  // more than any lane struct has

// A group of kW lanes: integration state, body constants, ground track and
// the sample each lane flies (-1: empty, parked).
struct LaneGroup {
  LaneIntegrator<V> L;
  BodyParams<V> params;
  Track<V> track;
  std::int64_t sample[kW];
  FieldHint hints[kW];
};

// The memory budget: at most 1 KiB per body in flight.
static_assert(sizeof(LaneGroup) / kW <= 1024, "lane state exceeds 1 KiB per body");

// The body system the sweep steps: BodySystem with its derivative as one
// out-of-line function of this target, which the flattened sweep calls at
// every stage instead of inlining each stage's copy (kernel/dispatch.hpp).
class TargetSystem final : public BodySystem<V> {
 public:
  using BodySystem<V>::BodySystem;
  HWY_NOINLINE DTRAJ_TARGET_FLATTEN BodyState<V> Derivative(const V& t_s, const BodyState<V>& x) {
    return BodySystem<V>::Derivative(t_s, x);
  }
};

// --- lane access through the field visitors ---------------------------------
// A lane's values are blended in under a mask of that lane: storing the one
// value into a copy of the vector and loading the vector back would stall
// store forwarding at every value (moves only, so the same bits either way).
template <class GroupT, class ScalarT>
void CopyLaneIn(GroupT* g, int lane, ScalarT s) {
  double vals[kMaxLaneValues];
  int n = 0;
  ForEachLaneValue(s, [&](double& x) { vals[n++] = x; });
  static_assert(kW <= 16);
  alignas(64) static constexpr double kLaneNumbers[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
  const MaskOf<V> at = LoadLanes<V>(kLaneNumbers) == V(static_cast<double>(lane));
  int k = 0;
  ForEachLaneValue(*g, [&](V& v) { v = Select(at, V(vals[k++]), v); });
}
template <class GroupT, class ScalarT>
void CopyLaneOut(GroupT& g, int lane, ScalarT* s) {
  double vals[kMaxLaneValues];
  int n = 0;
  ForEachLaneValue(g, [&](V& v) {
    alignas(64) double t[kW];
    StoreLanes(v, t);
    vals[n++] = t[lane];
  });
  int k = 0;
  ForEachLaneValue(*s, [&](double& x) { x = vals[k++]; });
}
DTRAJ_TARGET_FLATTEN ScalarLane Extract(LaneGroup& g, int lane) {
  ScalarLane s;
  CopyLaneOut(g.L, lane, &s.L);
  CopyLaneOut(g.params, lane, &s.params);
  CopyLaneOut(g.track, lane, &s.track);
  s.sample = g.sample[lane];
  s.hint = g.hints[lane];
  return s;
}

DTRAJ_TARGET_FLATTEN void Insert(const ScalarLane& s, LaneGroup* g, int lane) {
  CopyLaneIn(&g->L, lane, s.L);
  CopyLaneIn(&g->params, lane, s.params);
  CopyLaneIn(&g->track, lane, s.track);
  g->sample[lane] = s.sample;
  g->hints[lane] = s.hint;
}

// Up to `steps` steps of every running lane of a group.
// The hot path: flattened into target code (kernel/dispatch.hpp).
DTRAJ_TARGET_FLATTEN void Sweep(const RunContext& ctx, LaneGroup* g, int steps, TileSinks* sinks) {
  const SimulationModel& m = ctx.model;
  TargetSystem sys(m, g->params, g->hints);
  sinks->Bind(g->sample);
  for (int s = 0; s < steps; ++s) {
    const MaskOf<V> running = g->L.status == V(double(LaneStatus::kRunning));
    if (NoneOf(running)) break;
    AdvanceTracked(sys, m, ctx.axes, &g->track, &g->L, running, &sinks->contacts, &sinks->stations);
  }
}

void RunTile(RunContext& ctx) {
  const int groups = std::max(1, (ctx.opt.tile_lanes + kW - 1) / kW);
  const int tail = ctx.opt.scalar_tail >= 0 ? ctx.opt.scalar_tail : kW / 2;
  const int sweep = std::max(1, ctx.opt.steps_per_sweep);
  // not a std::vector: GCC 12 allocates a container of a type with vectors
  // of a target's region at the default 16-byte alignment (kernel/dispatch.hpp)
  static_assert(std::is_trivially_destructible_v<LaneGroup>);  // freed without destructor calls
  const hwy::AlignedFreeUniquePtr<LaneGroup[]> tile_groups =
      hwy::AllocateAligned<LaneGroup>(static_cast<std::size_t>(groups));
  const std::span<LaneGroup> tile(tile_groups.get(), static_cast<std::size_t>(groups));
  for (LaneGroup& g : tile) new (&g) LaneGroup();

  // every lane starts as a parked copy of a valid body, so that masked-out
  // arithmetic stays finite; then the lanes are filled from the pending samples
  ScalarLane parked;
  if (!ctx.Take(&parked)) return;
  ScalarLane first = parked;
  parked.sample = -1;
  parked.L.status = double(LaneStatus::kTimeLimit);
  for (LaneGroup& g : tile)
    for (int j = 0; j < kW; ++j) Insert(parked, &g, j);
  Insert(first, &tile[0], 0);
  bool pending = true;
  for (LaneGroup& g : tile)
    for (int j = 0; j < kW && pending; ++j) {
      if (g.sample[j] >= 0) continue;
      ScalarLane s;
      if ((pending = ctx.Take(&s))) Insert(s, &g, j);
    }

  TileSinks sinks{{}, TileStations(ctx.result)};
  int active_groups = groups;
  while (true) {
    for (int gi = 0; gi < active_groups; ++gi) Sweep(ctx, &tile[static_cast<std::size_t>(gi)], sweep, &sinks);

    // retire finished lanes and refill them
    int live = 0;
    for (int gi = 0; gi < active_groups; ++gi) {
      LaneGroup& g = tile[static_cast<std::size_t>(gi)];
      alignas(64) double status[kW];
      StoreLanes(g.L.status, status);
      for (int j = 0; j < kW; ++j) {
        if (g.sample[j] < 0) continue;
        if (Running(status[j])) {
          ++live;
          continue;
        }
        ctx.Retire(Extract(g, j));
        ScalarLane s;
        if (pending && (pending = ctx.Take(&s))) {
          Insert(s, &g, j);
          ++live;
        } else {
          Insert(parked, &g, j);
        }
      }
    }
    if (ctx.Cancelled() || live == 0) break;
    if (pending) continue;

    // nothing pending: gather the live lanes into the first groups, and
    // finish the last few on the scalar path
    std::vector<ScalarLane> alive;
    for (int gi = 0; gi < active_groups; ++gi) {
      LaneGroup& g = tile[static_cast<std::size_t>(gi)];
      for (int j = 0; j < kW; ++j)
        if (g.sample[j] >= 0) {
          alive.push_back(Extract(g, j));
          Insert(parked, &g, j);
        }
    }
    if (static_cast<int>(alive.size()) <= tail) {
      for (ScalarLane& s : alive) {
        FinishScalar(ctx, &s, &sinks);
        ctx.Retire(s);
      }
      break;
    }
    for (std::size_t i = 0; i < alive.size(); ++i)
      Insert(alive[i], &tile[i / kW], static_cast<int>(i % kW));
    active_groups = static_cast<int>((alive.size() + kW - 1) / kW);
  }
  ctx.AddContacts(std::move(sinks.contacts.out));
}

}  // namespace

// The workers' loop of this target: each worker flies tiles of lane groups
// until no sample is left.
void RunWorker(RunContext* ctx) { RunTile(*ctx); }

}  // namespace HWY_NAMESPACE
}  // namespace dtraj
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace dtraj {

HWY_EXPORT(RunWorker);

EnsembleResult RunEnsemble(const SimulationModel& model, const SampleSource& source, const EnsembleOptions& opt) {
  EnsembleResult result;
  RunContext ctx{model, source, opt, model.Axes(), source.size(), {}, {}, &result, {}};
  result.outcomes.resize(ctx.n);
  StartStations(model, &result);
  const int threads = opt.threads > 0 ? opt.threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(0, threads, [&](int) { HWY_DYNAMIC_DISPATCH(RunWorker)(&ctx); }, tbb::static_partitioner());
  });
  result.finished = ctx.finished.load();
  result.cancelled = ctx.Cancelled() && result.finished < ctx.n;
  // the contacts of finished samples, in the order the scalar path gives them
  // (a cancelled run drops the samples in flight, and their contacts)
  std::vector<SampleContact>& c = result.contacts;
  c.erase(std::remove_if(c.begin(), c.end(),
                         [&](const SampleContact& x) {
                           return result.outcomes[static_cast<std::size_t>(x.sample)].status == LaneStatus::kRunning;
                         }),
          c.end());
  std::stable_sort(c.begin(), c.end(), [](const SampleContact& a, const SampleContact& b) { return a.sample < b.sample; });
  return result;
}

}  // namespace dtraj
#endif  // HWY_ONCE
