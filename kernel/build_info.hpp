// What the batch engine was compiled for: the Highway target of its SIMD
// lanes and their width (doubles per vector). Recorded in a result folder's
// manifest and in the benchmarks' context.
#pragma once

#include <string>

namespace dtraj {

std::string SimdTarget();  // e.g. "AVX3_ZEN4, 8 lanes"

}  // namespace dtraj
