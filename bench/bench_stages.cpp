// The stages of a body-step, each alone on the lane groups of the batch
// path (compiled per SIMD target, run on the library's): the ambient air
// (US76 and the power-law wind at the body), and the whole derivative
// (air, gravity, the aero table lookup with its angles, the loads and the
// rigid-body equations). With table_lookup_damping/batch (the lookup alone)
// and tumbling_brick/batch (RK4: four derivatives per body-step plus the
// stage sums and the step's bookkeeping), they break a body-step down
// (README, Performance). The derivative also in the plume_plot3d field, and
// each derivative also chained (stage/*derivative_chain/batch): whether the
// core hides a derivative's dependent chain. Counters: ns per lane evaluation.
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
#include "bench_plume.hpp"
#include "kernel/dispatch.hpp"
#include "kernel/trajectory.hpp"

namespace dtraj::bench {

constexpr int kStageBodies = 2048;

// The brick benchmark's bodies at release, as columns of their state and
// parameters; with `plume`, the bricks of plume_plot3d in its field.
struct StageInputs {
  SimulationModel model = BrickModel(Method::kRk4, 1e-3, 0.25);
  std::shared_ptr<const FlowField> field;
  std::vector<double> state[BodyState<double>::kSize];
  BodyParams<double> params;
  // the field's search hints, one per body, kept between passes as the
  // engine keeps them between steps
  mutable std::vector<FieldHint> hints = std::vector<FieldHint>(kStageBodies);
  explicit StageInputs(bool plume) {
    if (plume) {
      field = PlotPlume();
      model.env.field = field.get();
    }
    const std::vector<BodyInit> bodies = plume ? PlumeBodies(kStageBodies) : BrickBodies(kStageBodies);
    params = bodies.front().params;  // the brick benchmark's bodies share their parameters
    for (const BodyInit& b : bodies) {
      const LaneIntegrator<double> L = InitLane(model, b);
      for (int i = 0; i < BodyState<double>::kSize; ++i) state[i].push_back(L.x.s[i]);
    }
  }
};

// kDerivativeChain: four derivatives in series per lane group, each at the
// state of an Euler step of 1 ms from the one before (as RK4's stages wait on
// each other), against kDerivative's independent groups: the difference is
// the latency of a derivative's dependent chain that the core cannot hide.
enum class Stage { kAmbient, kDerivative, kDerivativeChain };
constexpr int kChain = 4;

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
  V sink(0.0);
  for (int first = 0; first + W <= kStageBodies; first += W) {
    BodySystem<V> sys(in.model, params, in.hints.data() + first);  // per lane group, as in the engine
    BodyState<V> x;
    for (int i = 0; i < BodyState<V>::kSize; ++i) x.s[i] = LoadLanes<V>(in.state[i].data() + first);
    if (stage == Stage::kAmbient) {
      const Ambient<V> a = SampleAmbient(in.model.env, x.p_W(), sys.up_W());  // as BodySystem::AirAt
      sink = sink + a.air.rho + a.v_air_W.x;
    } else if (stage == Stage::kDerivative) {
      const BodyState<V> dx = sys.Derivative(V(0.0), x);
      sink = sink + dx.s[3] + dx.s[10];
    } else {
      for (int k = 0; k < kChain; ++k) {
        const BodyState<V> dx = sys.Derivative(V(0.0), x);
        for (int i = 0; i < BodyState<V>::kSize; ++i) x.s[i] = x.s[i] + V(1e-3) * dx.s[i];
      }
      sink = sink + x.s[3] + x.s[10];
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

void BM_Stage(benchmark::State& state, Stage stage, bool plume) {
  const StageInputs in(plume);
  double sink = 0;
  for (auto _ : state) {
    sink += HWY_DYNAMIC_DISPATCH(StagePass)(in, stage);
    benchmark::DoNotOptimize(sink);
  }
  const double evals = double(kStageBodies) * double(state.iterations()) * (stage == Stage::kDerivativeChain ? kChain : 1);
  state.counters["ns_per_eval"] = benchmark::Counter(evals / 1e9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK_CAPTURE(BM_Stage, ambient, Stage::kAmbient, false)->Name("stage/ambient/batch");
BENCHMARK_CAPTURE(BM_Stage, derivative, Stage::kDerivative, false)->Name("stage/derivative/batch");
BENCHMARK_CAPTURE(BM_Stage, derivative_chain, Stage::kDerivativeChain, false)->Name("stage/derivative_chain/batch");
BENCHMARK_CAPTURE(BM_Stage, plume_derivative, Stage::kDerivative, true)->Name("stage/plume_derivative/batch");
BENCHMARK_CAPTURE(BM_Stage, plume_derivative_chain, Stage::kDerivativeChain, true)
    ->Name("stage/plume_derivative_chain/batch");

}  // namespace dtraj::bench
#endif  // HWY_ONCE
