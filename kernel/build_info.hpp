// What the batch paths run as: the SIMD target chosen at run time for this
// CPU among those the package was compiled for (kernel/dispatch.hpp), with
// its width (doubles per vector). Recorded in a result folder's manifest, in
// `dtraj --version` and in the benchmarks' context.
#pragma once

#include <string>
#include <vector>

namespace dtraj {

// The target the batch paths run on now, e.g. "AVX3, 8 lanes".
std::string SimdTarget();
// Its width: doubles per vector, the lanes of a group.
int SimdWidth();
// The compiled targets this CPU can run, best first (e.g. AVX3, AVX2, SCALAR).
std::vector<std::string> SimdTargets();
// Every target the package was compiled for, best first.
std::vector<std::string> CompiledSimdTargets();
// Run the batch paths on the named target from now on ("AVX2", ...), or on
// the best one again ("best" or ""), for every thread. Throws
// std::invalid_argument for a target not compiled in or not supported by
// this CPU. Results are the same bit for bit on every target; speed differs.
// The choice is process-wide (Highway's): make it between runs, not while
// batch paths run on other threads.
void ForceSimdTarget(const std::string& name);

}  // namespace dtraj
