// Two lane vectors as one lane type: LanePair<L> holds lanes lo and hi of
// any SIMD lane type L (kernel/simd_lanes.hpp) and applies every operation
// of the lane vocabulary to both halves. A kernel instantiated with it runs
// two independent lane groups in one instruction stream: the per-body
// physics is one long dependency chain (velocity -> atan2 -> table interval
// -> loads -> loads -> derivative), and interleaving two chains lets the
// core overlap one group's latencies with the other's work. Each half
// computes exactly what L computes, so results stay bit for bit those of
// the scalar path.
#pragma once

#include "kernel/simd_lanes.hpp"

namespace dtraj {
namespace simd {

template <class L>
struct LanePair {
  static constexpr int kHalf = LaneTraits<L>::kWidth;
  L lo, hi;
  LanePair() = default;
  LanePair(double x) : lo(x), hi(x) {}  // NOLINT: broadcast, like a scalar constant
  LanePair(L a, L b) : lo(a), hi(b) {}
};

template <class L>
struct MaskPair {
  MaskOf<L> lo, hi;
};

template <class L>
struct IndexPair {
  IndexOf<L> lo, hi;
};

#define DTRAJ_PAIR_BINARY(op)                                                                              \
  template <class L>                                                                                       \
  inline LanePair<L> operator op(const LanePair<L>& a, const LanePair<L>& b) {                            \
    return {a.lo op b.lo, a.hi op b.hi};                                                                   \
  }                                                                                                        \
  template <class L>                                                                                       \
  inline LanePair<L> operator op(const LanePair<L>& a, double b) {                                        \
    return a op LanePair<L>(b);                                                                            \
  }                                                                                                        \
  template <class L>                                                                                       \
  inline LanePair<L> operator op(double a, const LanePair<L>& b) {                                        \
    return LanePair<L>(a) op b;                                                                            \
  }
DTRAJ_PAIR_BINARY(+)
DTRAJ_PAIR_BINARY(-)
DTRAJ_PAIR_BINARY(*)
DTRAJ_PAIR_BINARY(/)
#undef DTRAJ_PAIR_BINARY

#define DTRAJ_PAIR_COMPARE(op)                                                                             \
  template <class L>                                                                                       \
  inline MaskPair<L> operator op(const LanePair<L>& a, const LanePair<L>& b) {                            \
    return {a.lo op b.lo, a.hi op b.hi};                                                                   \
  }
DTRAJ_PAIR_COMPARE(<)
DTRAJ_PAIR_COMPARE(<=)
DTRAJ_PAIR_COMPARE(>)
DTRAJ_PAIR_COMPARE(>=)
DTRAJ_PAIR_COMPARE(==)
DTRAJ_PAIR_COMPARE(!=)
#undef DTRAJ_PAIR_COMPARE

template <class L>
inline LanePair<L> operator-(const LanePair<L>& a) { return {-a.lo, -a.hi}; }
template <class L>
inline MaskPair<L> operator&&(const MaskPair<L>& a, const MaskPair<L>& b) { return {a.lo && b.lo, a.hi && b.hi}; }
template <class L>
inline MaskPair<L> operator||(const MaskPair<L>& a, const MaskPair<L>& b) { return {a.lo || b.lo, a.hi || b.hi}; }
template <class L>
inline MaskPair<L> operator!(const MaskPair<L>& a) { return {!a.lo, !a.hi}; }

// --- the lane vocabulary, half by half ---------------------------------------
template <class L>
inline LanePair<L> Select(const MaskPair<L>& m, const LanePair<L>& a, const LanePair<L>& b) {
  return {Select(m.lo, a.lo, b.lo), Select(m.hi, a.hi, b.hi)};
}
template <class L>
inline MaskPair<L> Select(const MaskPair<L>& m, const MaskPair<L>& a, const MaskPair<L>& b) {
  return {Select(m.lo, a.lo, b.lo), Select(m.hi, a.hi, b.hi)};
}
template <class L>
inline bool AnyOf(const MaskPair<L>& m) { return AnyOf(m.lo || m.hi); }
template <class L>
inline bool AllOf(const MaskPair<L>& m) { return AllOf(m.lo && m.hi); }
template <class L>
inline bool NoneOf(const MaskPair<L>& m) { return NoneOf(m.lo || m.hi); }
template <class L>
inline MaskPair<L> IsFinite(const LanePair<L>& x) { return {IsFinite(x.lo), IsFinite(x.hi)}; }

template <class L>
inline LanePair<L> MulAdd(const LanePair<L>& a, const LanePair<L>& b, const LanePair<L>& c) { return a * b + c; }
#define DTRAJ_PAIR_UNARY(f) \
  template <class L>        \
  inline LanePair<L> f(const LanePair<L>& x) { return {f(x.lo), f(x.hi)}; }
DTRAJ_PAIR_UNARY(Abs)
DTRAJ_PAIR_UNARY(Sqrt)
DTRAJ_PAIR_UNARY(Floor)
DTRAJ_PAIR_UNARY(ExponentOf)
DTRAJ_PAIR_UNARY(MantissaOf)
#undef DTRAJ_PAIR_UNARY
template <class L>
inline LanePair<L> Min(const LanePair<L>& a, const LanePair<L>& b) { return {Min(a.lo, b.lo), Min(a.hi, b.hi)}; }
template <class L>
inline LanePair<L> Max(const LanePair<L>& a, const LanePair<L>& b) { return {Max(a.lo, b.lo), Max(a.hi, b.hi)}; }
template <class L>
inline LanePair<L> Clamp(const LanePair<L>& x, const LanePair<L>& lo, const LanePair<L>& hi) { return Min(Max(x, lo), hi); }
template <class L>
inline LanePair<L> Ldexp2k(const LanePair<L>& x, const LanePair<L>& k) { return {Ldexp2k(x.lo, k.lo), Ldexp2k(x.hi, k.hi)}; }

template <class L>
inline LanePair<L> Gather(const double* base, const IndexPair<L>& i) { return {Gather(base, i.lo), Gather(base, i.hi)}; }
template <class L>
inline IndexPair<L> ToIndex(const LanePair<L>& x) { return {ToIndex(x.lo), ToIndex(x.hi)}; }
template <class L>
inline LanePair<L> ToDouble(const IndexPair<L>& i) { return {ToDouble(i.lo), ToDouble(i.hi)}; }
template <class L>
inline void StoreLanes(const LanePair<L>& x, double* p) {
  StoreLanes(x.lo, p);
  StoreLanes(x.hi, p + LanePair<L>::kHalf);
}
template <class L>
inline LanePair<L> GatherSmall(const double* table, int n, const IndexPair<L>& i) {
  return {GatherSmall(table, n, i.lo), GatherSmall(table, n, i.hi)};
}
template <class L>
inline void LoadRows8(const double* base, const IndexPair<L>& offset, LanePair<L>* out) {
  L lo[8], hi[8];
  LoadRows8(base, offset.lo, lo);
  LoadRows8(base, offset.hi, hi);
  for (int j = 0; j < 8; ++j) out[j] = {lo[j], hi[j]};
}
template <int kRow, class L>
inline void BlendCornerRows(const double* base, const IndexPair<L> corner[8], const LanePair<L> w[6], bool vary_b,
                            bool vary_m, LanePair<L>* out) {
  IndexOf<L> c_lo[8], c_hi[8];
  L w_lo[6], w_hi[6], lo[kRow], hi[kRow];
  for (int k = 0; k < 8; ++k) c_lo[k] = corner[k].lo, c_hi[k] = corner[k].hi;
  for (int k = 0; k < 6; ++k) w_lo[k] = w[k].lo, w_hi[k] = w[k].hi;
  BlendCornerRows<kRow>(base, c_lo, w_lo, vary_b, vary_m, lo);
  BlendCornerRows<kRow>(base, c_hi, w_hi, vary_b, vary_m, hi);
  for (int j = 0; j < kRow; ++j) out[j] = {lo[j], hi[j]};
}
template <class L>
inline double FirstLane(const LanePair<L>& x) { return FirstLane(x.lo); }
template <class L>
inline double GetLane(const LanePair<L>& x, int i) {
  return i < LanePair<L>::kHalf ? GetLane(x.lo, i) : GetLane(x.hi, i - LanePair<L>::kHalf);
}

// the transcendental functions: the lane-generic templates on the pair, so
// that both halves' instructions interleave
template <class L>
inline LanePair<L> Exp(const LanePair<L>& x) { return ExpT(x); }
template <class L>
inline LanePair<L> Log(const LanePair<L>& x) { return LogT(x); }
template <class L>
inline LanePair<L> Pow(const LanePair<L>& x, const LanePair<L>& y) { return PowT(x, y); }
template <class L>
inline LanePair<L> Atan2(const LanePair<L>& y, const LanePair<L>& x) { return Atan2T(y, x); }

}  // namespace simd

template <class L>
struct LaneTraits<simd::LanePair<L>> {
  using Mask = simd::MaskPair<L>;
  using Index = simd::IndexPair<L>;
  static constexpr int kWidth = 2 * LaneTraits<L>::kWidth;
  static Mask NoLanes() { return {LaneTraits<L>::NoLanes(), LaneTraits<L>::NoLanes()}; }
  static simd::LanePair<L> Load(const double* p) {
    return {LaneTraits<L>::Load(p), LaneTraits<L>::Load(p + LaneTraits<L>::kWidth)};
  }
};

// Two native vectors per lane group (16 lanes with AVX-512): the batch
// engine's lane type.
using SimdPairD = simd::LanePair<SimdD>;
using EngineLanes = SimdPairD;

}  // namespace dtraj
