// dtraj-bench: Google Benchmark main with the run's context recorded
// (the SIMD target the batch paths run on, the targets compiled in and
// supported, the FP policy), so that every figure says where it came from.
// `--dtraj_simd=AVX2` (or any compiled target) runs the batch paths on that
// target instead of the best one, for A/B figures from one binary.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "kernel/build_info.hpp"

namespace {

std::string Joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  // our own flag first: Google Benchmark refuses flags it does not know
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    const char* flag = "--dtraj_simd=";
    if (std::strncmp(argv[i], flag, std::strlen(flag)) == 0) {
      try {
        dtraj::ForceSimdTarget(argv[i] + std::strlen(flag));
      } catch (const std::invalid_argument& e) {
        std::fprintf(stderr, "dtraj-bench: %s\n", e.what());
        return 1;
      }
      continue;
    }
    argv[kept++] = argv[i];
  }
  argc = kept;
  benchmark::AddCustomContext("dtraj_simd_target", dtraj::SimdTarget());
  benchmark::AddCustomContext("dtraj_simd_targets_supported", Joined(dtraj::SimdTargets()));
  benchmark::AddCustomContext("dtraj_simd_targets_compiled", Joined(dtraj::CompiledSimdTargets()));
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
