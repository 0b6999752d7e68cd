// Small rules and message helpers shared by the model builder and the case
// reader, so that a rule and the words of its message live in one place.
#pragma once

#include <algorithm>
#include <charconv>
#include <string>
#include <string_view>

#include "kernel/quat.hpp"

namespace dtraj {

// Most frames a bodies series (paraview/bodies.pvd) may have (a file each):
// 10,000 frames are minutes of animation; more are a frame interval far below the flight time.
inline constexpr double kMaxAnimationFrames = 10000;

// Largest ensemble: sample numbers stay exact in the summary's doubles.
inline constexpr double kMaxSamples = 9007199254740992.0;  // 2^53

// A number as messages show it: the shortest text that reads back to it.
inline std::string ShortestNum(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

// Ids and case names become file names: keep them portable and harmless.
inline bool IsSafeName(std::string_view s) {
  if (s.empty() || s.size() > 100 || s.front() == '.' || s.front() == '-') return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
           c == '.' || c == '+';
  });
}
inline constexpr const char* kSafeNameRule =
    "use 1 to 100 letters, digits, '_', '-', '.' or '+', not starting with '.' or '-' (it names output files)";

// Why the corners lo, hi of a box are out of order ("y: 3 >= 1"), or "" when
// they are not: lo < hi on every axis, or lo <= hi when `allow_flat`.
inline std::string BoxCornersOutOfOrder(const Vec3d& lo, const Vec3d& hi, bool allow_flat) {
  const double l[3] = {lo.x, lo.y, lo.z}, h[3] = {hi.x, hi.y, hi.z};
  for (int k = 0; k < 3; ++k) {
    if (allow_flat ? !(l[k] <= h[k]) : !(l[k] < h[k])) {
      return std::string(1, "xyz"[k]) + ": " + ShortestNum(l[k]) + (allow_flat ? " > " : " >= ") + ShortestNum(h[k]);
    }
  }
  return "";
}

}  // namespace dtraj
