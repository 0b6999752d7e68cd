#include "kernel/build_info.hpp"

#include <hwy/targets.h>

#include "kernel/simd_lanes.hpp"

namespace dtraj {

std::string SimdTarget() {
  return std::string(hwy::TargetName(HWY_STATIC_TARGET)) + ", " + std::to_string(LaneTraits<SimdD>::kWidth) + " lanes";
}

}  // namespace dtraj
