// Runs a test body once on every SIMD target this CPU supports among those
// the library was compiled for (kernel/build_info.hpp), so that each batch
// path is checked against the scalar path on each target (AVX-512, AVX2 and
// the baseline on an AVX-512 machine), then returns to the best target.
#pragma once

#include <doctest/doctest.h>

#include <string>

#include "kernel/build_info.hpp"

namespace dtraj::test {

template <class F>
void ForEachSimdTarget(F&& body) {
  struct Restore {
    ~Restore() { ForceSimdTarget("best"); }
  } restore;
  for (const std::string& target : SimdTargets()) {
    ForceSimdTarget(target);
    CAPTURE(target);
    body(SimdWidth());
  }
}

}  // namespace dtraj::test
