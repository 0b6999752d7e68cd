// What the batch paths run as: the Highway target chosen for this CPU
// (kernel/dispatch.hpp), and the forcing of another.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernel/build_info.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#ifndef DTRAJ_KERNEL_BUILD_INFO_SHARED_
#define DTRAJ_KERNEL_BUILD_INFO_SHARED_
#include <hwy/targets.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "kernel/build_info.hpp"
#endif

HWY_BEFORE_NAMESPACE();
namespace dtraj {
namespace HWY_NAMESPACE {

// The target this code was compiled for, and its doubles per vector.
std::int64_t ThisTarget() { return HWY_TARGET; }
int ThisWidth() { return static_cast<int>(hwy::HWY_NAMESPACE::Lanes(hwy::HWY_NAMESPACE::ScalableTag<double>())); }

}  // namespace HWY_NAMESPACE
}  // namespace dtraj
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace dtraj {

HWY_EXPORT(ThisTarget);
HWY_EXPORT(ThisWidth);

std::string SimdTarget() {
  return std::string(hwy::TargetName(HWY_DYNAMIC_DISPATCH(ThisTarget)())) + ", " + std::to_string(SimdWidth()) +
         " lanes";
}

int SimdWidth() { return HWY_DYNAMIC_DISPATCH(ThisWidth)(); }

std::vector<std::string> SimdTargets() {
  std::vector<std::string> out;
  for (std::int64_t t = HWY_TARGETS & hwy::SupportedTargets(); t != 0; t &= t - 1)
    out.push_back(hwy::TargetName(t & -t));
  return out;
}

std::vector<std::string> CompiledSimdTargets() {
  std::vector<std::string> out;
  for (std::int64_t t = HWY_TARGETS; t != 0; t &= t - 1) out.push_back(hwy::TargetName(t & -t));
  return out;
}

void ForceSimdTarget(const std::string& name) {
  hwy::SetSupportedTargetsForTest(0);  // back to what the CPU supports
  if (name.empty() || name == "best") return;
  std::string names;
  for (std::int64_t t = HWY_TARGETS; t != 0; t &= t - 1) {
    const std::int64_t bit = t & -t;
    if (name == hwy::TargetName(bit)) {
      if ((hwy::SupportedTargets() & bit) == 0)
        throw std::invalid_argument("SIMD target " + name + " is compiled in, but this CPU cannot run it");
      hwy::SetSupportedTargetsForTest(bit);
      return;
    }
    names += (names.empty() ? "" : ", ") + std::string(hwy::TargetName(bit));
  }
  throw std::invalid_argument("unknown SIMD target '" + name + "' (compiled: " + names + "; or best)");
}

}  // namespace dtraj
#endif  // HWY_ONCE
