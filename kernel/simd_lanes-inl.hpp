// Lane vocabulary of the SIMD instantiations: Lanes<D> holds one Highway
// vector of doubles for the tag D, LanesMask<D> its mask, LanesIndex<D> the
// int64 lanes used for gathers. SimdD is the engine's type, the full width of
// the target being compiled (8 lanes with AVX-512, 4 with AVX2, 1 on the
// portable baseline); narrower widths (FixedTag<double, 2>, 4) instantiate
// the same physics in the tests. The kernels see the same operations as for
// double (kernel/lanes.hpp), so one template source serves all; every
// operation here rounds exactly like its scalar counterpart (IEEE add, mul,
// div, sqrt; no fused multiply-add), which makes the batch path reproduce the
// scalar path bit for bit.
//
// A per-target header in Highway's sense (no include guard of its own): a
// source that dispatches at run time includes it after hwy/foreach_target.h,
// and every pass defines the vocabulary again in dtraj::HWY_NAMESPACE, under
// that target's code-generation attributes (HWY_BEFORE_NAMESPACE). How the
// kernels' templates, defined outside those regions, become target code is
// in kernel/dispatch.hpp.


// Per-target include guard (Highway's toggle idiom).
#if defined(DTRAJ_KERNEL_SIMD_LANES_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef DTRAJ_KERNEL_SIMD_LANES_INL_H_
#undef DTRAJ_KERNEL_SIMD_LANES_INL_H_
#else
#define DTRAJ_KERNEL_SIMD_LANES_INL_H_
#endif

#include <hwy/highway.h>

#include <cstdint>

#include "kernel/lanes.hpp"

HWY_BEFORE_NAMESPACE();
namespace dtraj {
namespace HWY_NAMESPACE {
namespace simd {

namespace hn = hwy::HWY_NAMESPACE;

template <class D>
struct LanesMask {
  hn::Mask<D> m;
};

template <class D>
struct LanesIndex {
  hn::Vec<hn::RebindToSigned<D>> v;
};

template <class D>
struct Lanes {
  using Tag = D;
  using TagI = hn::RebindToSigned<D>;
  static constexpr int kCount = static_cast<int>(hn::MaxLanes(D()));

  hn::Vec<D> v;
  Lanes() = default;
  Lanes(double x) : v(hn::Set(D(), x)) {}  // NOLINT: broadcast, like a scalar constant
  explicit Lanes(hn::Vec<D> x) : v(x) {}
};

template <class D>
inline Lanes<D> operator+(Lanes<D> a, Lanes<D> b) { return Lanes<D>(a.v + b.v); }
template <class D>
inline Lanes<D> operator-(Lanes<D> a, Lanes<D> b) { return Lanes<D>(a.v - b.v); }
template <class D>
inline Lanes<D> operator*(Lanes<D> a, Lanes<D> b) { return Lanes<D>(a.v * b.v); }
template <class D>
inline Lanes<D> operator/(Lanes<D> a, Lanes<D> b) { return Lanes<D>(a.v / b.v); }
template <class D>
inline Lanes<D> operator-(Lanes<D> a) { return Lanes<D>(hn::Neg(a.v)); }
// mixed with a scalar constant (templates do not convert their arguments)
template <class D>
inline Lanes<D> operator+(Lanes<D> a, double b) { return a + Lanes<D>(b); }
template <class D>
inline Lanes<D> operator+(double a, Lanes<D> b) { return Lanes<D>(a) + b; }
template <class D>
inline Lanes<D> operator-(Lanes<D> a, double b) { return a - Lanes<D>(b); }
template <class D>
inline Lanes<D> operator-(double a, Lanes<D> b) { return Lanes<D>(a) - b; }
template <class D>
inline Lanes<D> operator*(Lanes<D> a, double b) { return a * Lanes<D>(b); }
template <class D>
inline Lanes<D> operator*(double a, Lanes<D> b) { return Lanes<D>(a) * b; }
template <class D>
inline Lanes<D> operator/(Lanes<D> a, double b) { return a / Lanes<D>(b); }
template <class D>
inline Lanes<D> operator/(double a, Lanes<D> b) { return Lanes<D>(a) / b; }
template <class D>
inline LanesMask<D> operator<(Lanes<D> a, Lanes<D> b) { return {a.v < b.v}; }
template <class D>
inline LanesMask<D> operator<=(Lanes<D> a, Lanes<D> b) { return {a.v <= b.v}; }
template <class D>
inline LanesMask<D> operator>(Lanes<D> a, Lanes<D> b) { return {a.v > b.v}; }
template <class D>
inline LanesMask<D> operator>=(Lanes<D> a, Lanes<D> b) { return {a.v >= b.v}; }
template <class D>
inline LanesMask<D> operator==(Lanes<D> a, Lanes<D> b) { return {a.v == b.v}; }
template <class D>
inline LanesMask<D> operator!=(Lanes<D> a, Lanes<D> b) { return {hn::Not(a.v == b.v)}; }
// masks combine lane-wise (both sides are always evaluated)
template <class D>
inline LanesMask<D> operator&&(LanesMask<D> a, LanesMask<D> b) { return {hn::And(a.m, b.m)}; }
template <class D>
inline LanesMask<D> operator||(LanesMask<D> a, LanesMask<D> b) { return {hn::Or(a.m, b.m)}; }
template <class D>
inline LanesMask<D> operator!(LanesMask<D> a) { return {hn::Not(a.m)}; }

// --- the lane vocabulary (found by argument-dependent lookup from the kernels) ---
template <class D>
inline Lanes<D> Select(LanesMask<D> m, Lanes<D> a, Lanes<D> b) { return Lanes<D>(hn::IfThenElse(m.m, a.v, b.v)); }
template <class D>
inline LanesMask<D> Select(LanesMask<D> m, LanesMask<D> a, LanesMask<D> b) {
  return {hn::Or(hn::And(m.m, a.m), hn::AndNot(m.m, b.m))};
}
template <class D>
inline bool AnyOf(LanesMask<D> m) { return !hn::AllFalse(D(), m.m); }
template <class D>
inline bool AllOf(LanesMask<D> m) { return hn::AllTrue(D(), m.m); }
template <class D>
inline bool NoneOf(LanesMask<D> m) { return hn::AllFalse(D(), m.m); }
template <class D>
inline LanesMask<D> IsFinite(Lanes<D> x) { return {hn::IsFinite(x.v)}; }
template <class D>
inline LanesMask<D> SignBit(Lanes<D> x) {
  const hn::RebindToSigned<D> di;
  return {hn::RebindMask(D(), hn::Lt(hn::BitCast(di, x.v), hn::Zero(di)))};
}

template <class D>
inline Lanes<D> MulAdd(Lanes<D> a, Lanes<D> b, Lanes<D> c) { return a * b + c; }  // unfused, like the scalar path
template <class D>
inline Lanes<D> Abs(Lanes<D> x) { return Lanes<D>(hn::Abs(x.v)); }
// Min/Max follow the scalar a < b ? a : b, also for NaN operands
template <class D>
inline Lanes<D> Min(Lanes<D> a, Lanes<D> b) { return Select(a < b, a, b); }
template <class D>
inline Lanes<D> Max(Lanes<D> a, Lanes<D> b) { return Select(a > b, a, b); }
template <class D>
inline Lanes<D> Clamp(Lanes<D> x, Lanes<D> lo, Lanes<D> hi) { return Min(Max(x, lo), hi); }
template <class D>
inline Lanes<D> Sqrt(Lanes<D> x) { return Lanes<D>(hn::Sqrt(x.v)); }
template <class D>
inline Lanes<D> Floor(Lanes<D> x) { return Lanes<D>(hn::Floor(x.v)); }

template <class D>
inline Lanes<D> Gather(const double* base, LanesIndex<D> i) { return Lanes<D>(hn::GatherIndex(D(), base, i.v)); }
// The lanes' exact integers (indices, counts, floors: every use) as int64.
template <class D>
inline LanesIndex<D> ToIndex(Lanes<D> x) {
#if HWY_TARGET == HWY_AVX2
  // AVX2 has no double -> int64 conversion (Highway emulates it at length):
  // an integer of magnitude below 2^51 plus 1.5 * 2^52 is exact and sits in
  // the low mantissa bits, so the difference of the bit patterns is it
  const hn::RebindToSigned<D> di;
  const auto magic = hn::Set(D(), 6755399441055744.0);
  return {hn::Sub(hn::BitCast(di, hn::Add(x.v, magic)), hn::BitCast(di, magic))};
#else
  return {hn::ConvertTo(hn::RebindToSigned<D>(), x.v)};
#endif
}
// int64 lanes of magnitude below 2^51 as doubles, exactly (AVX2: the
// reverse of ToIndex's bit pattern difference, for want of a conversion).
template <class D>
inline hn::Vec<D> SmallToDouble(D d, hn::Vec<hn::RebindToSigned<D>> i) {
#if HWY_TARGET == HWY_AVX2
  const hn::RebindToSigned<D> di;
  const auto magic = hn::Set(d, 6755399441055744.0);
  return hn::Sub(hn::BitCast(d, hn::Add(i, hn::BitCast(di, magic))), magic);
#else
  return hn::ConvertTo(d, i);
#endif
}
template <class D>
inline Lanes<D> ToDouble(LanesIndex<D> i) { return Lanes<D>(SmallToDouble(D(), i.v)); }

template <class D>
inline void StoreLanes(Lanes<D> x, double* p) { hn::StoreU(x.v, D(), p); }

#if HWY_TARGET <= HWY_AVX3
// out[j] lane i = r[i][j]: eight rows of eight doubles transposed (24 shuffles).
inline void Transpose8x8(const __m512d r[8], __m512d out[8]) {
  // pairs within 128-bit blocks, then blocks across registers
  const __m512d t0 = _mm512_unpacklo_pd(r[0], r[1]), t1 = _mm512_unpackhi_pd(r[0], r[1]);
  const __m512d t2 = _mm512_unpacklo_pd(r[2], r[3]), t3 = _mm512_unpackhi_pd(r[2], r[3]);
  const __m512d t4 = _mm512_unpacklo_pd(r[4], r[5]), t5 = _mm512_unpackhi_pd(r[4], r[5]);
  const __m512d t6 = _mm512_unpacklo_pd(r[6], r[7]), t7 = _mm512_unpackhi_pd(r[6], r[7]);
  const __m512d u0 = _mm512_shuffle_f64x2(t0, t2, 0x88), u2 = _mm512_shuffle_f64x2(t0, t2, 0xdd);
  const __m512d u1 = _mm512_shuffle_f64x2(t1, t3, 0x88), u3 = _mm512_shuffle_f64x2(t1, t3, 0xdd);
  const __m512d u4 = _mm512_shuffle_f64x2(t4, t6, 0x88), u6 = _mm512_shuffle_f64x2(t4, t6, 0xdd);
  const __m512d u5 = _mm512_shuffle_f64x2(t5, t7, 0x88), u7 = _mm512_shuffle_f64x2(t5, t7, 0xdd);
  out[0] = _mm512_shuffle_f64x2(u0, u4, 0x88);
  out[4] = _mm512_shuffle_f64x2(u0, u4, 0xdd);
  out[1] = _mm512_shuffle_f64x2(u1, u5, 0x88);
  out[5] = _mm512_shuffle_f64x2(u1, u5, 0xdd);
  out[2] = _mm512_shuffle_f64x2(u2, u6, 0x88);
  out[6] = _mm512_shuffle_f64x2(u2, u6, 0xdd);
  out[3] = _mm512_shuffle_f64x2(u3, u7, 0x88);
  out[7] = _mm512_shuffle_f64x2(u3, u7, 0xdd);
}
#endif

#if HWY_TARGET <= HWY_AVX2
// out[j] lane i = r[i][j]: four rows of four doubles transposed (8 shuffles).
inline void Transpose4x4(const __m256d r[4], __m256d out[4]) {
  const __m256d t0 = _mm256_unpacklo_pd(r[0], r[1]), t1 = _mm256_unpackhi_pd(r[0], r[1]);
  const __m256d t2 = _mm256_unpacklo_pd(r[2], r[3]), t3 = _mm256_unpackhi_pd(r[2], r[3]);
  out[0] = _mm256_permute2f128_pd(t0, t2, 0x20);
  out[1] = _mm256_permute2f128_pd(t1, t3, 0x20);
  out[2] = _mm256_permute2f128_pd(t0, t2, 0x31);
  out[3] = _mm256_permute2f128_pd(t1, t3, 0x31);
}
#endif

// out[j] lane i = base[offset_i + j]: with eight AVX-512 lanes (or four
// AVX2 ones), the rows loaded and transposed where a gather per j costs far
// more.
template <class D>
inline void LoadRows8(const double* base, LanesIndex<D> offset, Lanes<D>* out) {
#if HWY_TARGET <= HWY_AVX3
  if constexpr (Lanes<D>::kCount == 8) {
    alignas(64) std::int64_t o[8];
    hn::Store(offset.v, hn::RebindToSigned<D>(), o);
    __m512d r[8], t[8];
    for (int i = 0; i < 8; ++i) r[i] = _mm512_loadu_pd(base + o[i]);
    Transpose8x8(r, t);
    for (int j = 0; j < 8; ++j) out[j] = Lanes<D>(hn::Vec512<double>{t[j]});
    return;
  }
#endif
#if HWY_TARGET <= HWY_AVX2
  if constexpr (Lanes<D>::kCount == 4) {
    alignas(32) std::int64_t o[4];
    hn::Store(offset.v, hn::RebindToSigned<D>(), o);
    for (int half = 0; half < 2; ++half) {  // values 0-3, then 4-7
      __m256d r[4], t[4];
      for (int i = 0; i < 4; ++i) r[i] = _mm256_loadu_pd(base + o[i] + 4 * half);
      Transpose4x4(r, t);
      for (int j = 0; j < 4; ++j) out[4 * half + j] = Lanes<D>(hn::Vec256<double>{t[j]});
    }
    return;
  }
#endif
  for (int j = 0; j < 8; ++j) out[j] = Lanes<D>(hn::GatherIndex(D(), base + j, offset.v));
}

// BlendNodeRows (kernel/lanes.hpp) for a lane group: with eight AVX-512
// lanes (or four AVX2 ones) each lane blends its corner rows as vectors (the
// products and sums of the transposed form, one lane at a time, without
// transposing the 8 corners' values), its corner offsets and weights read
// once for both rows, and only the results are transposed. The same
// operations on each value as the scalar form, so the same bits. Elsewhere
// the transposed form on gathers.
template <bool kRow0, bool kRow1, class D>
inline void BlendNodeRows(const double* base, const LanesIndex<D> corner[8], const Lanes<D> w[6], bool vary_b,
                          bool vary_m, Lanes<D>* out0, Lanes<D>* out1) {
  [[maybe_unused]] const hn::RebindToSigned<D> di;
  [[maybe_unused]] constexpr int kW = Lanes<D>::kCount;
#if HWY_TARGET <= HWY_AVX2
  if constexpr (kW == 8 || kW == 4) {
    alignas(64) std::int64_t o[8][kW];
    alignas(64) double wl[6][kW];
    for (int k = 0; k < 8; ++k) hn::Store(corner[k].v, di, o[k]);
    for (int k = 0; k < 6; ++k) hn::Store(w[k].v, D(), wl[k]);
    // rows of four values as a lane type of this target: TrilinearBlend is
    // defined outside the target's region and may only see the lane vocabulary
    const hn::FixedTag<double, 4> dq;
    using Quarter = Lanes<hn::FixedTag<double, 4>>;
#if HWY_TARGET <= HWY_AVX3
    if constexpr (kW == 8) {
      // the first row as one vector of eight, the second as four
      const hn::FixedTag<double, 8> dr;
      using Row = Lanes<hn::FixedTag<double, 8>>;
      __m512d rows0[8], rows1[8], t[8];
      for (int l = 0; l < 8; ++l) {
        Row wr[6];
        Quarter wq[6];
        for (int k = 0; k < 6; ++k) {
          wr[k] = Row(wl[k][l]);
          wq[k] = Quarter(hn::Vec256<double>{_mm512_castpd512_pd256(wr[k].v.raw)});  // the same weight
        }
        const double* p[8];
        for (int k = 0; k < 8; ++k) p[k] = base + o[k][l];
        if constexpr (kRow0)
          rows0[l] = TrilinearBlend<Row>([&](int k) { return Row(hn::LoadU(dr, p[k])); }, wr, vary_b, vary_m).v.raw;
        if constexpr (kRow1)
          rows1[l] = _mm512_castpd256_pd512(  // the upper half is never read
              TrilinearBlend<Quarter>([&](int k) { return Quarter(hn::LoadU(dq, p[k] + 8)); }, wq, vary_b, vary_m).v.raw);
      }
      if constexpr (kRow0) {
        Transpose8x8(rows0, t);
        for (int j = 0; j < 8; ++j) out0[j] = Lanes<D>(hn::Vec512<double>{t[j]});
      }
      if constexpr (kRow1) {
        Transpose8x8(rows1, t);
        for (int j = 0; j < 4; ++j) out1[j] = Lanes<D>(hn::Vec512<double>{t[j]});
      }
      return;
    }
#endif
    if constexpr (kW == 4) {
      // quarter rows: 0 and 1 the first row, 2 the second
      constexpr int q0 = kRow0 ? 0 : 2, q1 = kRow1 ? 3 : 2;
      __m256d rows[3][4], t[4];
      for (int l = 0; l < 4; ++l) {
        Quarter wq[6];
        for (int k = 0; k < 6; ++k) wq[k] = Quarter(wl[k][l]);
        const double* p[8];
        for (int k = 0; k < 8; ++k) p[k] = base + o[k][l];
        for (int q = q0; q < q1; ++q)
          rows[q][l] =
              TrilinearBlend<Quarter>([&](int k) { return Quarter(hn::LoadU(dq, p[k] + 4 * q)); }, wq, vary_b, vary_m).v.raw;
      }
      for (int q = q0; q < q1; ++q) {
        Transpose4x4(rows[q], t);
        for (int j = 0; j < 4; ++j) (q < 2 ? out0[4 * q + j] : out1[j]) = Lanes<D>(hn::Vec256<double>{t[j]});
      }
      return;
    }
  }
#endif
  if constexpr (kRow0)
    for (int j = 0; j < 8; ++j)
      out0[j] = TrilinearBlend<Lanes<D>>([&](int k) { return Gather(base + j, corner[k]); }, w, vary_b, vary_m);
  if constexpr (kRow1)
    for (int j = 0; j < 4; ++j)
      out1[j] = TrilinearBlend<Lanes<D>>([&](int k) { return Gather(base + 8 + j, corner[k]); }, w, vary_b, vary_m);
}

// a gather from a table of at most 16 values, by register permutes
template <class D>
inline Lanes<D> GatherSmall(const double* table, [[maybe_unused]] int n, LanesIndex<D> i) {
#if HWY_TARGET <= HWY_AVX3
  if constexpr (Lanes<D>::kCount == 8) {
    using V512 = hn::Vec512<double>;
    if (n <= 8) {
      const __m512d t = _mm512_maskz_loadu_pd(static_cast<__mmask8>((1u << n) - 1u), table);
      return Lanes<D>(V512{_mm512_permutexvar_pd(i.v.raw, t)});
    }
    if (n <= 16) {
      const __m512d lo = _mm512_loadu_pd(table);
      const __m512d hi = _mm512_maskz_loadu_pd(static_cast<__mmask8>((1u << (n - 8)) - 1u), table + 8);
      return Lanes<D>(V512{_mm512_permutex2var_pd(lo, i.v.raw, hi)});
    }
  }
#endif
#if HWY_TARGET <= HWY_AVX2
  if constexpr (Lanes<D>::kCount == 4) {
    if (n <= 16) {
      // quarters of the table in registers; each lane's value by a dword
      // permute within its quarter (doubles as dword pairs 2k, 2k + 1)
      const __m256i k2 = _mm256_slli_epi64(_mm256_and_si256(i.v.raw, _mm256_set1_epi64x(3)), 1);
      const __m256i idx = _mm256_or_si256(k2, _mm256_slli_epi64(_mm256_add_epi64(k2, _mm256_set1_epi64x(1)), 32));
      const __m256i quarter = _mm256_srli_epi64(i.v.raw, 2);
      __m256d r = _mm256_setzero_pd();
      for (int qt = 0; qt * 4 < n; ++qt) {
        const int left = n - 4 * qt;  // values of this quarter in the table
        const __m256i valid = _mm256_cmpgt_epi64(_mm256_set1_epi64x(left), _mm256_setr_epi64x(0, 1, 2, 3));
        const __m256d t = _mm256_maskload_pd(table + 4 * qt, valid);
        const __m256d v = _mm256_castsi256_pd(_mm256_permutevar8x32_epi32(_mm256_castpd_si256(t), idx));
        r = _mm256_blendv_pd(r, v, _mm256_castsi256_pd(_mm256_cmpeq_epi64(quarter, _mm256_set1_epi64x(qt))));
      }
      return Lanes<D>(hn::Vec256<double>{r});
    }
  }
#endif
  return Gather(table, i);
}

template <class D>
inline double FirstLane(Lanes<D> x) { return hn::GetLane(x.v); }
template <class D>
inline double GetLane(Lanes<D> x, int i) {
  alignas(64) double t[Lanes<D>::kCount];
  hn::Store(x.v, D(), t);
  return t[i];
}

// bit-level helpers of kernel/lane_math.hpp, with the bit formulas of the
// double versions in kernel/lanes.hpp
template <class D>
inline Lanes<D> ExponentOf(Lanes<D> x) {
  const hn::RebindToSigned<D> di;
  const auto b = hn::BitCast(di, x.v);
  const auto e = hn::And(hn::ShiftRight<52>(b), hn::Set(di, 0x7ff));
  return Lanes<D>(SmallToDouble(D(), hn::Sub(e, hn::Set(di, 1023))));
}
template <class D>
inline Lanes<D> MantissaOf(Lanes<D> x) {
  const hn::RebindToSigned<D> di;
  const auto b = hn::BitCast(di, x.v);
  const auto m = hn::Or(hn::And(b, hn::Set(di, 0x000fffffffffffffLL)), hn::Set(di, 0x3ff0000000000000LL));
  return Lanes<D>(hn::BitCast(D(), m));
}
template <class D>
inline Lanes<D> Ldexp2k(Lanes<D> x, Lanes<D> k) {
  const hn::RebindToSigned<D> di;
  const Lanes<D> kc = Select(k > Lanes<D>(2046.0), Lanes<D>(2046.0), Select(k >= Lanes<D>(-2044.0), k, Lanes<D>(-2044.0)));
  const auto ki = hn::ConvertTo(di, kc.v);
  const auto k1 = hn::ShiftRight<1>(ki);  // arithmetic: floor(k / 2)
  const auto k2 = hn::Sub(ki, k1);
  const auto bias = hn::Set(di, 1023);
  const Lanes<D> p1(hn::BitCast(D(), hn::ShiftLeft<52>(hn::Add(k1, bias))));
  const Lanes<D> p2(hn::BitCast(D(), hn::ShiftLeft<52>(hn::Add(k2, bias))));
  return (x * p1) * p2;
}

// the transcendental functions: the lane-generic templates, as for double
template <class D>
inline Lanes<D> Exp(Lanes<D> x) { return ExpT(x); }
template <class D>
inline Lanes<D> Log(Lanes<D> x) { return LogT(x); }
template <class D>
inline Lanes<D> Pow(Lanes<D> x, Lanes<D> y) { return PowT(x, y); }
template <class D>
inline Lanes<D> Atan2(Lanes<D> y, Lanes<D> x) { return Atan2T(y, x); }

}  // namespace simd

// The engine's lane type: the full width of this target.
using SimdD = simd::Lanes<simd::hn::ScalableTag<double>>;
using SimdMask = simd::LanesMask<simd::hn::ScalableTag<double>>;
using SimdIndex = simd::LanesIndex<simd::hn::ScalableTag<double>>;
// Narrower lane types for tests across widths.
template <int N>
using FixedLanes = simd::Lanes<simd::hn::FixedTag<double, N>>;

}  // namespace HWY_NAMESPACE

template <class D>
struct LaneTraits<HWY_NAMESPACE::simd::Lanes<D>> {
  using Mask = HWY_NAMESPACE::simd::LanesMask<D>;
  using Index = HWY_NAMESPACE::simd::LanesIndex<D>;
  static constexpr int kWidth = HWY_NAMESPACE::simd::Lanes<D>::kCount;
  static Mask NoLanes() { return {hwy::HWY_NAMESPACE::FirstN(D(), 0)}; }
  static HWY_NAMESPACE::simd::Lanes<D> Load(const double* p) {
    return HWY_NAMESPACE::simd::Lanes<D>(hwy::HWY_NAMESPACE::LoadU(D(), p));
  }
};

}  // namespace dtraj
HWY_AFTER_NAMESPACE();

#endif  // DTRAJ_KERNEL_SIMD_LANES_INL_H_
