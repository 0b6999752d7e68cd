// Angles of table nodes for the aero tools: grids that divide 90 deg, and
// sines and cosines that are exact at multiples of 90 deg and mirror-exact
// (sin(180 - a) == sin(a), sin(-a) == -sin(a) bit for bit), so that tables
// built on mirrored nodes are mirror images of each other to the last bit.
#pragma once

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "kernel/config.hpp"

namespace dtraj::aero {

struct SinCos {
  double s = 0.0, c = 1.0;
};

// sin and cos of an angle in degrees: reduced by whole quarter turns first
// (exact for the integer-valued and other small-step degree values tables
// use), the remainder in [-45, 45] deg evaluated by std::sin/std::cos, and
// +-45 deg given the one correctly rounded value sqrt(1/2).
inline SinCos SinCosDeg(double deg) {
  const double q = std::nearbyint(deg / 90.0);
  const double r = deg - 90.0 * q;
  SinCos b;
  if (r == 45.0 || r == -45.0) {
    b.c = std::sqrt(0.5);
    b.s = r > 0 ? b.c : -b.c;
  } else if (r != 0.0) {
    b.s = std::sin(r * kDegToRad);
    b.c = std::cos(r * kDegToRad);
  }
  const long long k = static_cast<long long>(q);
  SinCos out = b;
  switch (((k % 4) + 4) % 4) {
    case 1: out = {b.c, -b.s}; break;   // + 90 deg
    case 2: out = {-b.s, -b.c}; break;  // + 180 deg
    case 3: out = {-b.c, b.s}; break;   // + 270 deg
    default: break;
  }
  return {out.s + 0.0, out.c + 0.0};  // + 0.0 turns -0 into +0
}

// Nodes -range .. range deg in steps that divide 90 deg: values 90 j / n
// (one rounding, so multiples of 90 are exact). Throws std::invalid_argument
// for a step outside [0.01, 90] deg or one that does not divide 90 deg.
inline std::vector<double> NodesDeg(double step_deg, int quarter_turns, const std::string& what) {
  if (!std::isfinite(step_deg) || !(step_deg >= 0.01) || step_deg > 90.0) {
    throw std::invalid_argument(what + ": expected a step in [0.01, 90] deg, got " + std::to_string(step_deg));
  }
  const double n_real = 90.0 / step_deg;
  const double n = std::round(n_real);
  if (std::fabs(n_real - n) > 1e-9 * n) {
    throw std::invalid_argument(what + ": the step " + std::to_string(step_deg) +
                                " deg must divide 90 deg exactly (so that 0 and +-90 deg are nodes)");
  }
  const auto ni = static_cast<std::int64_t>(n);
  std::vector<double> deg;
  for (std::int64_t j = -quarter_turns * ni; j <= quarter_turns * ni; ++j) {
    deg.push_back(static_cast<double>(90 * j) / static_cast<double>(ni));
  }
  return deg;
}

// Unit air-relative velocity (u, v, w) / V in body axes at (alpha, beta),
// docs/conventions.md §6: (cos a cos b, sin b, sin a cos b).
struct UnitFlow {
  double x, y, z;
};
inline UnitFlow FlowDirection(double alpha_deg, double beta_deg) {
  const SinCos a = SinCosDeg(alpha_deg), b = SinCosDeg(beta_deg);
  return {a.c * b.c, b.s, a.s * b.c};
}

}  // namespace dtraj::aero
