// dtraj-bench: Google Benchmark main with the run's context recorded
// (SIMD target and width, FP policy), so that every figure says where it came from.
#include <benchmark/benchmark.h>

#include <string>

#include "kernel/simd_lanes.hpp"

int main(int argc, char** argv) {
  benchmark::AddCustomContext("dtraj_simd_target", hwy::TargetName(HWY_STATIC_TARGET));
  benchmark::AddCustomContext("dtraj_lanes", std::to_string(dtraj::LaneTraits<dtraj::SimdD>::kWidth));
  benchmark::AddCustomContext("dtraj_fp_policy", "IEEE, -ffp-contract=off, no FMA, denormals kept");
  // Ensembles run on worker threads: wall time is the honest clock, so
  // RunEnsemble benchmarks time themselves (Fly) and every benchmark reports
  // milliseconds.
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
