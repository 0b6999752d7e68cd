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
  V rate_hat_max;            // the table's bound on nondimensional rates (infinity: none)
};

class AeroTableSet {
 public:
  // Descriptor layout, one row of doubles per table: offsets and counts
  // (exact integers), inverse ordinate steps (0: not uniform), the node
  // strides in values along each axis (0 for a single ordinate), per node row
  // whether some value in it / every value in it is a table (1) or not (0),
  // and per value whether it is a table (1) or a constant (0) with that constant.
  enum : int {
    kAlphaOff = 0, kAlphaN, kAlphaInv, kAlphaBuckets, kBetaOff, kBetaN, kBetaInv, kBetaBuckets, kMachOff, kMachN,
    kMachInv, kMachBuckets, kValueOff, kStrideAlpha, kStrideBeta, kStrideMach, kRowHasTable, kRowAllTable = kRowHasTable + 2,
    kRateHatMax = kRowAllTable + 2, kIsTable, kConstant = kIsTable + kAeroValuesPerNode,
    kDescSize = kConstant + kAeroValuesPerNode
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

namespace aero_detail {

// An axis' descriptor fields follow its offset: count, inverse step, buckets.
static_assert(AeroTableSet::kAlphaN == AeroTableSet::kAlphaOff + 1 && AeroTableSet::kAlphaInv == AeroTableSet::kAlphaOff + 2 &&
              AeroTableSet::kAlphaBuckets == AeroTableSet::kAlphaOff + 3 && AeroTableSet::kBetaOff == AeroTableSet::kAlphaOff + 4 &&
              AeroTableSet::kMachOff == AeroTableSet::kBetaOff + 4);

// The lookup, given how its lanes read their descriptors: field(k) is value k
// of each lane's descriptor, any_flag(k) / all_flags(k) whether flag k is set
// for some / every lane, choose(k, a, b) a where a lane's flag k is set and b
// elsewhere, locate(axis, x) the interval of x on the axis whose descriptor
// fields start at `axis`.
template <class V, class Field, class AnyFlag, class AllFlags, class Choose, class LocateAxis>
DTRAJ_HD AeroCoefs<V> LookupAeroWith(const double* val, Field field, AnyFlag any_flag, AllFlags all_flags,
                                     Choose choose, LocateAxis locate, const V& alpha_rad, const V& beta_rad,
                                     const V& mach) {
  const Interval<V> ia = locate(AeroTableSet::kAlphaOff, alpha_rad);
  const Interval<V> ib = locate(AeroTableSet::kBetaOff, beta_rad);
  const Interval<V> im = locate(AeroTableSet::kMachOff, mach);

  // node strides in values (alpha fastest); a single-ordinate axis has
  // stride 0, so its upper corners repeat the lower ones exactly and need
  // not be read
  const V sa = field(AeroTableSet::kStrideAlpha), sb = field(AeroTableSet::kStrideBeta),
          sm = field(AeroTableSet::kStrideMach);
  const bool beta_varies = any_flag(AeroTableSet::kStrideBeta);  // strides are 0 or >= 16
  const bool mach_varies = any_flag(AeroTableSet::kStrideMach);
  const V base = field(AeroTableSet::kValueOff) + (im.i * sm + ib.i * sb + ia.i * sa);

  AeroCoefs<V> out;
  out.out_of_table = ia.outside || ib.outside || im.outside;
  out.rate_hat_max = field(AeroTableSet::kRateHatMax);
  const V w[6] = {V(1.0) - ia.w, ia.w, V(1.0) - ib.w, ib.w, V(1.0) - im.w, im.w};

  // the node rows of the cell's corners k = a + 2b + 4c; values 0-7 are
  // one row, 8-10 the first half of the next
  IndexOf<V> corner[8];
  for (int k = 0; k < 8; ++k) {
    V o = base;
    if (k & 1) o = o + sa;
    if (k & 2) o = o + sb;
    if (k & 4) o = o + sm;
    corner[k] = ToIndex(o);
  }
  // a row is interpolated where some lane's value in it is a table; a
  // constant is used as it is (interpolating it would round)
  const bool interpolate[2] = {any_flag(AeroTableSet::kRowHasTable), any_flag(AeroTableSet::kRowHasTable + 1)};
  V res[2][8];
  if (interpolate[0] && interpolate[1]) {
    BlendNodeRows<true, true>(val, corner, w, beta_varies, mach_varies, res[0], res[1]);
  } else if (interpolate[0]) {
    BlendNodeRows<true, false>(val, corner, w, beta_varies, mach_varies, res[0], res[1]);
  } else if (interpolate[1]) {
    BlendNodeRows<false, true>(val, corner, w, beta_varies, mach_varies, res[0], res[1]);
  }
  for (int half = 0; half < 2; ++half) {
    const int c0 = 8 * half, c1 = half == 0 ? 8 : kAeroValuesPerNode;
    if (interpolate[half] && all_flags(AeroTableSet::kRowAllTable + half)) {
      for (int c = c0; c < c1; ++c) out.c[c] = res[half][c - c0];
      continue;
    }
    for (int c = c0; c < c1; ++c) {
      const V constant = field(AeroTableSet::kConstant + c);
      out.c[c] = interpolate[half] ? choose(AeroTableSet::kIsTable + c, res[half][c - c0], constant) : constant;
    }
  }
  return out;
}

}  // namespace aero_detail

// All eleven coefficients of table `id` at (alpha, beta, mach), clamped to the
// table range (out_of_table set where clamped).
template <class V>
DTRAJ_HD AeroCoefs<V> LookupAero(const AeroTableSet& set, const V& id, const V& alpha_rad, const V& beta_rad,
                                 const V& mach) {
  const double* d = set.desc();
  const double* ord = set.ordinates();
  const double* bk = set.buckets();
  const V row = id * V(double(AeroTableSet::kDescSize));
  const double row0 = FirstLane(row);
  if (AllOf(row == V(row0))) {
    // lanes usually share one table: its descriptor is read once, as scalars
    const double* d0 = d + static_cast<std::size_t>(row0);
    auto field = [d0](int k) { return V(d0[k]); };
    auto flag = [d0](int k) { return d0[k] > 0.5; };
    auto choose = [d0](int k, const V& a, const V& b) { return d0[k] > 0.5 ? a : b; };
    // Locate(..., shared = true) in effect, with the descriptor's scalars
    // passed as they are (the lane extracts it would take cost 18 AVX2
    // instructions per body-step)
    auto locate = [&](int a, const V& x) {
      Interval<V> iv;
      if (!LocateShared(ord + static_cast<std::size_t>(d0[a]), static_cast<int>(d0[a + 1]), d0[a + 2], d0[a + 3] >= 0.0,
                        x, kTableEdgeSlack, &iv))
        iv = Locate(ord, V(d0[a]), V(d0[a + 1]), x, kTableEdgeSlack, V(d0[a + 2]), bk, V(d0[a + 3]));
      return iv;
    };
    return aero_detail::LookupAeroWith<V>(set.values(), field, flag, flag, choose, locate, alpha_rad, beta_rad, mach);
  }
  auto field = [&](int k) { return Gather(d, ToIndex(row + V(double(k)))); };
  auto any_flag = [&](int k) { return AnyOf(field(k) > V(0.5)); };
  auto all_flags = [&](int k) { return AllOf(field(k) > V(0.5)); };
  auto choose = [&](int k, const V& a, const V& b) { return Select(field(k) > V(0.5), a, b); };
  auto locate = [&](int a, const V& x) {
    return Locate(ord, field(a), field(a + 1), x, kTableEdgeSlack, field(a + 2), bk, field(a + 3));
  };
  return aero_detail::LookupAeroWith<V>(set.values(), field, any_flag, all_flags, choose, locate, alpha_rad, beta_rad,
                                        mach);
}

}  // namespace dtraj
