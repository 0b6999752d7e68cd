#include "kernel/aero_table.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <stdexcept>

namespace dtraj {
namespace {

// Largest bucket index worth building; coarser tables fall back to search.
constexpr std::size_t kMaxBuckets = 4096;

bool IsUniform(const std::vector<double>& ord) {
  const std::size_t n = ord.size();
  const double step = (ord[n - 1] - ord[0]) / double(n - 1);
  for (std::size_t i = 0; i < n; ++i)
    if (std::fabs(ord[i] - (ord[0] + step * double(i))) > 1e-9 * step) return false;
  return true;
}

}  // namespace

std::pair<double, double> AeroTableSet::IndexAxis(const std::vector<double>& ord) {
  const std::size_t n = ord.size();
  if (n < 2) return {0.0, -1.0};
  if (IsUniform(ord)) return {double(n - 1) / (ord[n - 1] - ord[0]), -1.0};
  // buckets narrower than half the smallest spacing: two neighbours never
  // hold two ordinates, so a bucket's answer is at most one interval off
  double min_gap = ord[1] - ord[0];
  for (std::size_t i = 2; i < n; ++i) min_gap = std::min(min_gap, ord[i] - ord[i - 1]);
  const double width = 0.49 * min_gap;
  const double count = std::ceil((ord[n - 1] - ord[0]) / width) + 1.0;
  if (!(count <= double(kMaxBuckets))) return {0.0, -1.0};
  const double off = double(buckets_.size());
  const double inv = 1.0 / width;
  for (std::size_t k = 0; k < static_cast<std::size_t>(count); ++k) {
    const double edge = ord[0] + double(k) * width;
    std::size_t i = 0;
    while (i + 1 < n - 1 && ord[i + 1] <= edge) ++i;
    buckets_.push_back(double(i));
  }
  return {inv, off};
}

int AeroTableSet::Add(const AeroDatabase& db) {
  const std::size_t na = db.alpha_rad.size(), nb = db.beta_rad.size(), nm = db.mach.size();
  if (na == 0 || nb == 0 || nm == 0) throw std::invalid_argument("aero database '" + db.shape + "' has an empty ordinate");
  const int id = size();
  auto append = [&](const std::vector<double>& o) {
    const double off = static_cast<double>(ord_.size());
    ord_.insert(ord_.end(), o.begin(), o.end());
    return off;
  };
  const double a_off = append(db.alpha_rad), b_off = append(db.beta_rad), m_off = append(db.mach);
  const double v_off = static_cast<double>(val_.size());
  const std::size_t nodes = db.NumNodes();
  val_.resize(val_.size() + nodes * kAeroNodeStride, 0.0);
  double* v = val_.data() + static_cast<std::size_t>(v_off);
  for (std::size_t n = 0; n < nodes; ++n) {
    for (int c = 0; c < kNumStaticCoefs; ++c) v[n * kAeroNodeStride + c] = AeroDatabase::At(db.statics[c], n);
    for (int c = 0; c < kNumDampingCoefs; ++c) {
      const CoefficientData& d = db.damping[c];
      v[n * kAeroNodeStride + kDampingOffset + c] = d.present ? AeroDatabase::At(d, n) : 0.0;
    }
  }
  std::vector<double> row(kDescSize, 0.0);
  row[kAlphaOff] = a_off;
  row[kAlphaN] = double(na);
  std::tie(row[kAlphaInv], row[kAlphaBuckets]) = IndexAxis(db.alpha_rad);
  row[kBetaOff] = b_off;
  row[kBetaN] = double(nb);
  std::tie(row[kBetaInv], row[kBetaBuckets]) = IndexAxis(db.beta_rad);
  row[kMachOff] = m_off;
  row[kMachN] = double(nm);
  std::tie(row[kMachInv], row[kMachBuckets]) = IndexAxis(db.mach);
  row[kValueOff] = v_off;
  row[kStrideAlpha] = na > 1 ? double(kAeroNodeStride) : 0.0;
  row[kStrideBeta] = nb > 1 ? double(kAeroNodeStride * na) : 0.0;
  row[kStrideMach] = nm > 1 ? double(kAeroNodeStride * na * nb) : 0.0;
  row[kRateHatMax] = db.rate_hat_max;
  for (int half = 0; half < 2; ++half) row[kRowAllTable + half] = 1.0;
  for (int c = 0; c < kAeroValuesPerNode; ++c) {
    const CoefficientData& d = c < kNumStaticCoefs ? db.statics[c] : db.damping[c - kNumStaticCoefs];
    const bool constant = d.constant || !d.present;
    row[kIsTable + c] = constant ? 0.0 : 1.0;
    row[kConstant + c] = d.present && d.constant ? d.value : 0.0;
    if (!constant) row[kRowHasTable + c / 8] = 1.0;
    if (constant) row[kRowAllTable + c / 8] = 0.0;
  }
  desc_.insert(desc_.end(), row.begin(), row.end());
  return id;
}

}  // namespace dtraj
