// The lane types of the build machine's own SIMD target (SimdD, its full
// width, and FixedLanes<N>), for tests that instantiate the kernels'
// templates themselves rather than through the dispatched library. Their
// sources are compiled with -march=native and Highway's static dispatch
// (tests/CMakeLists.txt); the library's own targets are tested through
// dtraj::ForceSimdTarget (tests/kernel/dispatch_test.cpp).
#pragma once

#include "kernel/simd_lanes-inl.hpp"

namespace dtraj {
using HWY_NAMESPACE::FixedLanes;
using HWY_NAMESPACE::SimdD;
}  // namespace dtraj
