// The stages of a body-step, each alone on the lane groups of the batch
// path (compiled per SIMD target, run on the library's): the ambient air
// (US76 and the power-law wind at the body), and the whole derivative
// (air, gravity, the aero table lookup with its angles, the loads and the
// rigid-body equations). With table_lookup_damping/batch (the lookup alone)
// and tumbling_brick/batch (RK4: four derivatives per body-step plus the
// stage sums and the step's bookkeeping), they break a body-step down
// (README, Performance). Counters: ns per lane evaluation.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "bench_stages.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "kernel/simd_lanes-inl.hpp"

#ifndef DTRAJ_BENCH_STAGES_SHARED_
#define DTRAJ_BENCH_STAGES_SHARED_

#include <benchmark/benchmark.h>

#include <vector>

#include "bench_models.hpp"
#include "kernel/dispatch.hpp"
#include "kernel/trajectory.hpp"

namespace dtraj::bench {

constexpr int kStageBodies = 2048;

// The brick benchmark's bodies at release, as columns of their state and parameters.
struct StageInputs {
  SimulationModel model = BrickModel(Method::kRk4, 1e-3, 0.25);
  std::vector<double> state[BodyState<double>::kSize];
  BodyParams<double> params;
  StageInputs() {
    const std::vector<BodyInit> bodies = BrickBodies(kStageBodies);
    params = bodies.front().params;  // the brick benchmark's bodies share their parameters
    for (const BodyInit& b : bodies) {
      const LaneIntegrator<double> L = InitLane(model, b);
      for (int i = 0; i < BodyState<double>::kSize; ++i) state[i].push_back(L.x.s[i]);
    }
  }
};

enum class Stage { kAmbient, kDerivative };

}  // namespace dtraj::bench
#endif  // DTRAJ_BENCH_STAGES_SHARED_

HWY_BEFORE_NAMESPACE();
namespace dtraj::bench {
namespace HWY_NAMESPACE {

// One pass of the stage over every body, in lane groups of this target.
DTRAJ_TARGET_FLATTEN double StagePass(const StageInputs& in, Stage stage) {
  using V = dtraj::HWY_NAMESPACE::SimdD;
  constexpr int W = LaneTraits<V>::kWidth;
  BodyParams<V> params;
  {
    BodyParams<double> p = in.params;
    double vals[64];
    int n = 0;
    ForEachLaneValue(p, [&](double& x) { vals[n++] = x; });
    int k = 0;
    ForEachLaneValue(params, [&](V& v) { v = V(vals[k++]); });
  }
  FieldHint hints[W];
  BodySystem<V> sys(in.model, params, hints);
  V sink(0.0);
  for (int first = 0; first + W <= kStageBodies; first += W) {
    BodyState<V> x;
    for (int i = 0; i < BodyState<V>::kSize; ++i) x.s[i] = LoadLanes<V>(in.state[i].data() + first);
    if (stage == Stage::kAmbient) {
      const Ambient<V> a = SampleAmbient(in.model.env, x.p_W());
      sink = sink + a.air.rho + a.v_air_W.x;
    } else {
      const BodyState<V> dx = sys.Derivative(V(0.0), x);
      sink = sink + dx.s[3] + dx.s[10];
    }
  }
  return SumOfLanes(sink);
}

}  // namespace HWY_NAMESPACE
}  // namespace dtraj::bench
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace dtraj::bench {

HWY_EXPORT(StagePass);

void BM_Stage(benchmark::State& state, Stage stage) {
  const StageInputs in;
  double sink = 0;
  for (auto _ : state) {
    sink += HWY_DYNAMIC_DISPATCH(StagePass)(in, stage);
    benchmark::DoNotOptimize(sink);
  }
  const double evals = double(kStageBodies) * double(state.iterations());
  state.counters["ns_per_eval"] = benchmark::Counter(evals / 1e9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK_CAPTURE(BM_Stage, ambient, Stage::kAmbient)->Name("stage/ambient/batch");
BENCHMARK_CAPTURE(BM_Stage, derivative, Stage::kDerivative)->Name("stage/derivative/batch");

}  // namespace dtraj::bench
#endif  // HWY_ONCE
