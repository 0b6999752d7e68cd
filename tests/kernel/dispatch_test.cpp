// Run-time SIMD dispatch (kernel/dispatch.hpp, kernel/build_info.hpp): the
// targets compiled in, the one chosen, and forcing another. That every batch
// path gives the scalar path's bits on every target is tested where each
// path is (batch_engine_test, earth_test, field_ensemble_test,
// facility_test: support/simd_targets.hpp).
#include <doctest/doctest.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "dtraj/version.hpp"
#include "kernel/build_info.hpp"
#include "support/simd_targets.hpp"

namespace dtraj {
namespace {

bool Has(const std::vector<std::string>& v, const std::string& x) { return std::find(v.begin(), v.end(), x) != v.end(); }

TEST_CASE("dispatch: a portable build has the baseline, AVX2 and AVX-512, and this CPU runs at least the baseline") {
  const std::vector<std::string> compiled = CompiledSimdTargets(), here = SimdTargets();
  REQUIRE_FALSE(here.empty());
  CHECK(Has(here, "SCALAR"));
  for (const std::string& t : here) CHECK(Has(compiled, t));
  if (std::string(kArch).empty()) {  // not a one-machine build (DTRAJ_ARCH)
    CHECK(Has(compiled, "AVX2"));
    CHECK(Has(compiled, "AVX3"));
    CHECK(Has(compiled, "SCALAR"));
  }
  // the best one runs unless another is forced
  CHECK(SimdTarget().rfind(here.front() + ",", 0) == 0);
}

TEST_CASE("dispatch: a forced target runs, with its width, until the best is asked for again") {
  const std::string best = SimdTarget();
  test::ForEachSimdTarget([](int width) {
    const std::string name = SimdTarget();
    CHECK(name.find(std::to_string(width) + " lanes") != std::string::npos);
    if (name.rfind("SCALAR,", 0) == 0) CHECK(width == 1);
    if (name.rfind("AVX2,", 0) == 0) CHECK(width == 4);
    if (name.rfind("AVX3,", 0) == 0) CHECK(width == 8);
  });
  CHECK(SimdTarget() == best);
  ForceSimdTarget("SCALAR");
  CHECK(SimdWidth() == 1);
  ForceSimdTarget("");
  CHECK(SimdTarget() == best);
}

TEST_CASE("dispatch: an unknown target is refused, naming the compiled ones") {
  try {
    ForceSimdTarget("NEON");
    FAIL("NEON accepted");
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    CHECK(what.find("NEON") != std::string::npos);
    CHECK(what.find("SCALAR") != std::string::npos);
  }
  CHECK(SimdTarget().rfind(SimdTargets().front() + ",", 0) == 0);
}

}  // namespace
}  // namespace dtraj
