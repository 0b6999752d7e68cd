// Aero tables bound for the kernels: every database of a run packed into flat
// arrays, found by a per-lane table id, looked up by trilinear interpolation
// over (alpha, beta, Mach) on non-uniform ordinates (docs/physics.md 2.2).
#pragma once

#include <utility>
#include <vector>

#include "kernel/aero_database.hpp"
#include "kernel/interp.hpp"

namespace dtraj {

// Values stored at each grid node: the six statics, then the five damping
// derivatives (absent ones are zero).
inline constexpr int kAeroValuesPerNode = int(kNumStaticCoefs) + int(kNumDampingCoefs);
// Doubles per grid node in storage: the values padded to two rows of eight,
// so a lane blends a node's values as rows (BlendNodeRows) rather than by gathers.
inline constexpr int kAeroNodeStride = 16;
// Offset of the damping derivatives within a node's values.
inline constexpr int kDampingOffset = int(kNumStaticCoefs);
static_assert(kAeroValuesPerNode > 8 && kAeroValuesPerNode <= 12, "a node's values fill a row and half a row");

template <class V>
struct AeroCoefs {
  V c[kAeroValuesPerNode];   // CX CY CZ Cl Cm Cn Clp Cmq Cnr Clr Cnp
  MaskOf<V> out_of_table;    // some argument lay outside the table range
};

class AeroTableSet {
 public:
  // Descriptor layout, one row of doubles per table: offsets and counts
  // (exact integers), inverse ordinate steps (0: not uniform), and per value
  // whether it is a table (1) or a constant (0) with that constant.
  enum : int {
    kAlphaOff = 0, kAlphaN, kAlphaInv, kAlphaBuckets, kBetaOff, kBetaN, kBetaInv, kBetaBuckets, kMachOff, kMachN,
    kMachInv, kMachBuckets, kValueOff,
    kRateHatMax, kIsTable, kConstant = kIsTable + kAeroValuesPerNode, kDescSize = kConstant + kAeroValuesPerNode
  };

  // Packs a database and returns its table id.
  int Add(const AeroDatabase& db);
  int size() const { return static_cast<int>(desc_.size() / kDescSize); }

  const double* desc() const { return desc_.data(); }
  const double* ordinates() const { return ord_.data(); }
  const double* values() const { return val_.data(); }
  const double* buckets() const { return buckets_.data(); }

 private:
  std::vector<double> desc_;
  std::vector<double> ord_;
  std::vector<double> val_;
  std::vector<double> buckets_;  // bucket indexes of non-uniform ordinates (kernel/interp.hpp)

  // Adds the ordinate axis' lookup aids; returns (inverse step, bucket offset or -1).
  std::pair<double, double> IndexAxis(const std::vector<double>& ord);
};

// Slack below which an argument just past a table edge (round-off in atan2,
// e.g. alpha = pi against a node at 180 deg) is not counted as out of table.
inline constexpr double kTableEdgeSlack = 1e-12;

// All eleven coefficients of table `id` at (alpha, beta, mach), clamped to the
// table range (out_of_table set where clamped).
template <class V>
DTRAJ_HD AeroCoefs<V> LookupAero(const AeroTableSet& set, const V& id, const V& alpha_rad, const V& beta_rad,
                                 const V& mach) {
  const double* d = set.desc();
  const double* ord = set.ordinates();
  const double* val = set.values();
  const V row = id * V(double(AeroTableSet::kDescSize));
  // lanes usually share one table: then its descriptor is read once
  const double row0 = FirstLane(row);
  const bool one_table = AllOf(row == V(row0));
  const double* d0 = d + static_cast<std::size_t>(row0);
  auto field = [&](int k) { return one_table ? V(d0[k]) : Gather(d, ToIndex(row + V(double(k)))); };
  const V na = field(AeroTableSet::kAlphaN), nb = field(AeroTableSet::kBetaN), nm = field(AeroTableSet::kMachN);
  const double* bk = set.buckets();
  const Interval<V> ia = Locate(ord, field(AeroTableSet::kAlphaOff), na, alpha_rad, kTableEdgeSlack,
                                field(AeroTableSet::kAlphaInv), bk, field(AeroTableSet::kAlphaBuckets), one_table);
  const Interval<V> ib = Locate(ord, field(AeroTableSet::kBetaOff), nb, beta_rad, kTableEdgeSlack,
                                field(AeroTableSet::kBetaInv), bk, field(AeroTableSet::kBetaBuckets), one_table);
  const Interval<V> im = Locate(ord, field(AeroTableSet::kMachOff), nm, mach, kTableEdgeSlack,
                                field(AeroTableSet::kMachInv), bk, field(AeroTableSet::kMachBuckets), one_table);

  // node strides (alpha fastest); a single-ordinate axis has stride 0, so its
  // upper corners repeat the lower ones exactly and need not be read
  const V sa = Select(na > V(1.5), V(1.0), V(0.0));
  const V sb = Select(nb > V(1.5), na, V(0.0));
  const V sm = Select(nm > V(1.5), na * nb, V(0.0));
  const bool beta_varies = AnyOf(nb > V(1.5));
  const bool mach_varies = AnyOf(nm > V(1.5));
  const V stride = V(double(kAeroNodeStride));
  const V base = field(AeroTableSet::kValueOff) + stride * ((im.i * nb + ib.i) * na + ia.i);

  AeroCoefs<V> out;
  out.out_of_table = ia.outside || ib.outside || im.outside;
  const V w[6] = {V(1.0) - ia.w, ia.w, V(1.0) - ib.w, ib.w, V(1.0) - im.w, im.w};

  // the node rows of the cell's corners k = a + 2b + 4c; values 0-7 are
  // one row, 8-10 the first half of the next
  IndexOf<V> corner[8];
  for (int k = 0; k < 8; ++k) {
    V o = base;
    if (k & 1) o = o + stride * sa;
    if (k & 2) o = o + stride * sb;
    if (k & 4) o = o + stride * sm;
    corner[k] = ToIndex(o);
  }
  // a row is interpolated where some lane's value in it is a table; a
  // constant is used as it is (interpolating it would round)
  bool interpolate[2];
  for (int half = 0; half < 2; ++half) {
    const int n = half == 0 ? 8 : kAeroValuesPerNode - 8;
    MaskOf<V> any_table = NoLanes<V>();
    for (int j = 0; j < n; ++j) any_table = any_table || (field(AeroTableSet::kIsTable + 8 * half + j) > V(0.5));
    interpolate[half] = AnyOf(any_table);
  }
  V res[2][8];
  if (interpolate[0] && interpolate[1]) {
    BlendNodeRows<true, true>(val, corner, w, beta_varies, mach_varies, res[0], res[1]);
  } else if (interpolate[0]) {
    BlendNodeRows<true, false>(val, corner, w, beta_varies, mach_varies, res[0], res[1]);
  } else if (interpolate[1]) {
    BlendNodeRows<false, true>(val, corner, w, beta_varies, mach_varies, res[0], res[1]);
  }
  for (int c = 0; c < kAeroValuesPerNode; ++c) {
    const int half = c / 8, j = c % 8;
    const V constant = field(AeroTableSet::kConstant + c);
    out.c[c] = interpolate[half] ? Select(field(AeroTableSet::kIsTable + c) > V(0.5), res[half][j], constant) : constant;
  }
  return out;
}

}  // namespace dtraj
