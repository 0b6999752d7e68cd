// Aero table lookup at random (alpha, beta, Mach), scalar and SIMD lanes:
// table_lookup/* the six static coefficients (damping constant), as the
// batch-engine issue specifies; table_lookup_damping/* all eleven values with
// the damping derivatives as tables too.
//
// The batch loop is compiled for every SIMD target, as the library's batch
// paths are, and runs on the one the library runs on (kernel/dispatch.hpp).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "bench_aero_table.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "kernel/simd_lanes-inl.hpp"

#ifndef DTRAJ_BENCH_AERO_TABLE_SHARED_
#define DTRAJ_BENCH_AERO_TABLE_SHARED_

#include <benchmark/benchmark.h>

#include <random>

#include "bench_models.hpp"
#include "kernel/dispatch.hpp"

namespace dtraj::bench {

constexpr int kPoints = 4096;

// elapsed time / (lookups / 1e9) = nanoseconds per lookup
void SetLookupCounters(benchmark::State& state) {
  const double lookups = double(kPoints) * double(state.iterations());
  state.counters["ns_per_lookup"] =
      benchmark::Counter(lookups / 1e9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["lookups_per_second"] = benchmark::Counter(lookups, benchmark::Counter::kIsRate);
}

struct Points {
  alignas(64) double alpha[kPoints], beta[kPoints], mach[kPoints];
  Points() {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> ua(-kPi, kPi), ub(-kPi / 2, kPi / 2), um(0.0, 2.0);
    for (int i = 0; i < kPoints; ++i) {
      alpha[i] = ua(rng);
      beta[i] = ub(rng);
      mach[i] = um(rng);
    }
  }
};

AeroDatabase LookupAero6() {
  AeroDatabase db = BrickAero();
  for (int k = 0; k < kNumDampingCoefs; ++k) db.damping[k] = {};
  return db;
}

void BM_LookupScalar(benchmark::State& state, bool damping) {
  AeroTableSet set;
  set.Add(damping ? BrickAero() : LookupAero6());
  const Points p;
  double sink = 0;
  for (auto _ : state) {
    for (int i = 0; i < kPoints; ++i) {
      const AeroCoefs<double> c = LookupAero(set, 0.0, p.alpha[i], p.beta[i], p.mach[i]);
      sink += c.c[kCX] + c.c[kCn];
    }
    benchmark::DoNotOptimize(sink);
  }
  SetLookupCounters(state);
}
BENCHMARK_CAPTURE(BM_LookupScalar, six, false)->Name("table_lookup/scalar");
BENCHMARK_CAPTURE(BM_LookupScalar, eleven, true)->Name("table_lookup_damping/scalar");

}  // namespace dtraj::bench
#endif  // DTRAJ_BENCH_AERO_TABLE_SHARED_

HWY_BEFORE_NAMESPACE();
namespace dtraj::bench {
namespace HWY_NAMESPACE {

// One pass over the points in lane groups of this target: the sum of CX + Cn.
DTRAJ_TARGET_FLATTEN double LookupPoints(const AeroTableSet& set, const Points& p) {
  using V = dtraj::HWY_NAMESPACE::SimdD;
  constexpr int W = LaneTraits<V>::kWidth;
  V sink(0.0);
  for (int i = 0; i < kPoints; i += W) {
    const AeroCoefs<V> c =
        LookupAero(set, V(0.0), LoadLanes<V>(p.alpha + i), LoadLanes<V>(p.beta + i), LoadLanes<V>(p.mach + i));
    sink = sink + c.c[kCX] + c.c[kCn];
  }
  return SumOfLanes(sink);
}

}  // namespace HWY_NAMESPACE
}  // namespace dtraj::bench
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace dtraj::bench {

HWY_EXPORT(LookupPoints);

void BM_LookupBatch(benchmark::State& state, bool damping) {
  AeroTableSet set;
  set.Add(damping ? BrickAero() : LookupAero6());
  const Points p;
  double sink = 0;
  for (auto _ : state) {
    sink += HWY_DYNAMIC_DISPATCH(LookupPoints)(set, p);
    benchmark::DoNotOptimize(sink);
  }
  SetLookupCounters(state);
}
BENCHMARK_CAPTURE(BM_LookupBatch, six, false)->Name("table_lookup/batch");
BENCHMARK_CAPTURE(BM_LookupBatch, eleven, true)->Name("table_lookup_damping/batch");

}  // namespace dtraj::bench
#endif  // HWY_ONCE
