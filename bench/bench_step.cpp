// Integration throughput: body-steps per second of the scalar reference path
// and the SIMD batch engine on the same ensembles, ratios in the same run.
#include <benchmark/benchmark.h>

#include "bench_models.hpp"

namespace dtraj::bench {
namespace {

struct Totals {
  double steps = 0, evals = 0, sim_s = 0;
};
Totals Sum(const EnsembleResult& r) {
  Totals t;
  for (const SampleOutcome& o : r.outcomes) {
    t.steps += o.steps;
    t.evals += o.evals;
    t.sim_s += o.t_s;
  }
  return t;
}

void Report(benchmark::State& state, const Totals& t) {
  state.counters["body_steps_per_second"] = benchmark::Counter(t.steps, benchmark::Counter::kIsRate);
  state.counters["evals_per_second"] = benchmark::Counter(t.evals, benchmark::Counter::kIsRate);
  state.counters["sim_seconds_per_second"] = benchmark::Counter(t.sim_s, benchmark::Counter::kIsRate);
}

// Every body flies the same number of steps, so a run is n * t_max / dt body-steps.
void Fly(benchmark::State& state, const SimulationModel& m, const std::vector<BodyInit>& bodies, bool batch,
         int threads) {
  const ListSampleSource src(bodies);
  EnsembleOptions opt;
  opt.threads = threads;
  Totals total;
  for (auto _ : state) {
    const EnsembleResult r = batch ? RunEnsemble(m, src, opt) : RunEnsembleScalar(m, src, opt);
    const Totals t = Sum(r);
    total.steps += t.steps;
    total.evals += t.evals;
    total.sim_s += t.sim_s;
    benchmark::DoNotOptimize(r.outcomes.data());
  }
  Report(state, total);
}

constexpr std::size_t kBricks = 2048;

void BM_TumblingBrick(benchmark::State& state, bool batch, int threads) {
  Fly(state, BrickModel(Method::kRk4, 1e-3, 0.25), BrickBodies(kBricks), batch, threads);
}
BENCHMARK_CAPTURE(BM_TumblingBrick, scalar, false, 1)->Name("tumbling_brick/scalar")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_TumblingBrick, batch, true, 1)->Name("tumbling_brick/batch")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_TumblingBrick, batch2, true, 2)->Name("tumbling_brick/batch_threads:2")->Unit(benchmark::kMillisecond)->UseRealTime();

// The realism tax: tumbling_brick (a flat Earth, US76 air and a power-law
// wind) with one model added or taken away, the same bodies and steps, so
// that each ratio to tumbling_brick/batch in the same run is that model's
// cost. realism/still_air: no wind (the wind's cost is its inverse ratio);
// realism/wgs84_j2: over the rotating WGS-84 ellipsoid with J2 gravity,
// Coriolis and centrifugal terms, the wind given in the local NED axes.
SimulationModel StillAirBrick() {
  SimulationModel m = BrickModel(Method::kRk4, 1e-3, 0.25);
  m.env.wind.kind = WindKind::kNone;
  return m;
}
SimulationModel RotatingEarthBrick() {
  SimulationModel m = BrickModel(Method::kRk4, 1e-3, 0.25);
  EarthSpec s;
  s.shape = EarthShape::kWgs84;
  s.anchor = {28.6 * kDegToRad, -80.6 * kDegToRad, 0.0};  // the pad's latitude and longitude, datum height 0
  m.env.earth = MakeEarthModel(s);
  m.env.wind.frame = WindFrame::kNed;
  return m;
}
void BM_Realism(benchmark::State& state, SimulationModel (*model)(), bool batch) {
  Fly(state, model(), BrickBodies(kBricks), batch, 1);
}
BENCHMARK_CAPTURE(BM_Realism, a, StillAirBrick, false)->Name("realism/still_air/scalar")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Realism, b, StillAirBrick, true)->Name("realism/still_air/batch")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Realism, c, RotatingEarthBrick, false)->Name("realism/wgs84_j2/scalar")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Realism, d, RotatingEarthBrick, true)->Name("realism/wgs84_j2/batch")->Unit(benchmark::kMillisecond)->UseRealTime();

// accepted steps, derivative evaluations and simulated seconds per wall second
void BM_TumblingBrickAdaptive(benchmark::State& state, Method method, bool batch) {
  Fly(state, BrickModel(method, 1e-3, 1.0), BrickBodies(kBricks / 4), batch, 1);
}
BENCHMARK_CAPTURE(BM_TumblingBrickAdaptive, a, Method::kRk4Doubling, false)
    ->Name("tumbling_brick_adaptive/doubling/scalar")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_TumblingBrickAdaptive, b, Method::kRk4Doubling, true)
    ->Name("tumbling_brick_adaptive/doubling/batch")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_TumblingBrickAdaptive, c, Method::kDormandPrince54, false)
    ->Name("tumbling_brick_adaptive/dopri/scalar")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_TumblingBrickAdaptive, d, Method::kDormandPrince54, true)
    ->Name("tumbling_brick_adaptive/dopri/batch")->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Sphere3Dof(benchmark::State& state, bool batch) {
  Fly(state, SphereModel3Dof(1e-3, 0.25), BrickBodies(kBricks), batch, 1);
}
BENCHMARK_CAPTURE(BM_Sphere3Dof, scalar, false)->Name("sphere_3dof/scalar")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Sphere3Dof, batch, true)->Name("sphere_3dof/batch")->Unit(benchmark::kMillisecond)->UseRealTime();

// Throughput against ensemble size: 100 steps per body, all cores.
void BM_EnsembleSize(benchmark::State& state) {
  Fly(state, BrickModel(Method::kRk4, 1e-3, 0.1), BrickBodies(static_cast<std::size_t>(state.range(0))), true, 0);
}
BENCHMARK(BM_EnsembleSize)->Name("ensemble_size")->Arg(1000)->Arg(10000)->Arg(100000)->Arg(1000000)
    ->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace dtraj::bench
