// Aero database checks (model/aero_check.hpp).
#include "model/aero_check.hpp"

#include <cmath>
#include <vector>

#include "kernel/config.hpp"
#include "model/checks.hpp"

namespace dtraj {

namespace {

std::string CheckOrdinate(const char* name, const std::vector<double>& v, double lo, double hi) {
  if (v.empty()) return std::string(name) + " has no values";
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i]) || v[i] < lo || v[i] > hi)
      return std::string(name) + " value " + ShortestNum(v[i]) + " is outside [" + ShortestNum(lo) + ", " + ShortestNum(hi) + "]";
    if (i > 0 && !(v[i] > v[i - 1])) return std::string(name) + " is not strictly increasing";
  }
  return "";
}

std::string CheckCoefficient(const char* name, const CoefficientData& c, std::size_t nodes) {
  if (c.constant) return std::isfinite(c.value) ? "" : std::string(name) + " is not finite";
  if (c.table.size() != nodes) {
    return std::string(name) + " table has " + std::to_string(c.table.size()) + " values, the grid has " +
           std::to_string(nodes) + " nodes";
  }
  for (double v : c.table) {
    if (!std::isfinite(v)) return std::string(name) + " table has a non-finite value";
  }
  return "";
}

}  // namespace

std::string CheckAeroDatabase(const AeroDatabase& db) {
  const std::string shape = "aero database '" + db.shape + "': ";
  for (const std::string& why : {CheckOrdinate("alpha_rad", db.alpha_rad, -kPi * (1 + 1e-12), kPi * (1 + 1e-12)),
                                 CheckOrdinate("beta_rad", db.beta_rad, -0.5 * kPi * (1 + 1e-12), 0.5 * kPi * (1 + 1e-12)),
                                 CheckOrdinate("mach", db.mach, 0.0, HUGE_VAL)}) {
    if (!why.empty()) return shape + why;
  }
  const std::size_t nodes = db.NumNodes();
  for (int c = 0; c < kNumStaticCoefs; ++c) {
    if (!db.statics[c].present) return shape + "missing static coefficient " + kStaticCoefNames[c];
    if (const std::string why = CheckCoefficient(kStaticCoefNames[c], db.statics[c], nodes); !why.empty()) return shape + why;
  }
  for (int c = 0; c < kNumDampingCoefs; ++c) {
    if (!db.damping[c].present) continue;
    if (const std::string why = CheckCoefficient(kDampingCoefNames[c], db.damping[c], nodes); !why.empty()) return shape + why;
  }
  if (!(db.rate_hat_max > 0.0)) return shape + "rate_hat_max must be > 0, got " + ShortestNum(db.rate_hat_max);
  return "";
}

}  // namespace dtraj
