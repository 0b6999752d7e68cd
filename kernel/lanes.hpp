// Lane vocabulary of the scalar instantiation.
//
// Every per-body kernel in dtraj is a template over a lane type V. The kernel
// body uses only the operations below (plus + - * / and comparisons), so the
// same source runs with V = double (this file: the scalar reference path and
// the oracle for all others) and with a SIMD vector type whose overloads live
// in their own header. Masks are MaskOf<V> (bool here); integer lanes, used
// for table indices and gathers, are IndexOf<V> (int64_t here).
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

#include "kernel/config.hpp"

namespace dtraj {

template <class V>
struct LaneTraits;

template <>
struct LaneTraits<double> {
  using Mask = bool;
  using Index = std::int64_t;
  static constexpr int kWidth = 1;
  static bool NoLanes() { return false; }
  static double Load(const double* p) { return *p; }
};

template <class V>
using MaskOf = typename LaneTraits<V>::Mask;
template <class V>
using IndexOf = typename LaneTraits<V>::Index;

// --- selection and masks ------------------------------------------------------
DTRAJ_HD double Select(bool m, double a, double b) { return m ? a : b; }
DTRAJ_HD std::int64_t Select(bool m, std::int64_t a, std::int64_t b) { return m ? a : b; }
DTRAJ_HD bool Select(bool m, bool a, bool b) { return m ? a : b; }
DTRAJ_HD bool AnyOf(bool m) { return m; }
DTRAJ_HD bool AllOf(bool m) { return m; }
DTRAJ_HD bool NoneOf(bool m) { return !m; }
DTRAJ_HD bool IsFinite(double x) { return std::isfinite(x); }
// The sign bit (set for -0.0 and negative numbers, and some NaNs).
DTRAJ_HD bool SignBit(double x) { return std::signbit(x); }
// A mask with no lane set, of the mask type of lane type V.
template <class V>
DTRAJ_HD MaskOf<V> NoLanes() {
  return LaneTraits<V>::NoLanes();
}

// --- arithmetic -----------------------------------------------------------------
// MulAdd is written where a fused operation is intended; the scalar path keeps
// it unfused (the build pins -ffp-contract=off) so that it rounds like the
// SIMD instantiation does with the same flags.
DTRAJ_HD double MulAdd(double a, double b, double c) { return a * b + c; }
DTRAJ_HD double Abs(double x) { return std::fabs(x); }
DTRAJ_HD double Min(double a, double b) { return a < b ? a : b; }
DTRAJ_HD double Max(double a, double b) { return a > b ? a : b; }
DTRAJ_HD double Clamp(double x, double lo, double hi) { return Min(Max(x, lo), hi); }
DTRAJ_HD double Sqrt(double x) { return std::sqrt(x); }
DTRAJ_HD double Floor(double x) { return std::floor(x); }

// --- bit-level helpers (exponent manipulation for kernel/lane_math.hpp) --------
// Bit-level; SIMD lane types implement them with integer lanes, with the same
// bit formulas, so that they agree with these on every input.
//
// ExponentOf(x): the biased exponent field of x minus 1023, as a double; this
// is floor(log2 |x|) for normal finite x, -1023 for +-0 and subnormals, 1024
// for +-inf and NaN.
DTRAJ_HD double ExponentOf(double x) {
  const std::uint64_t b = std::bit_cast<std::uint64_t>(x);
  return static_cast<double>(static_cast<std::int64_t>((b >> 52) & 0x7ffU) - 1023);
}
// MantissaOf(x): |x| with its exponent field replaced by 1023's, i.e. the
// significand of x in [1, 2) for normal finite x (+-0, +-inf -> 1; subnormal
// and NaN lanes get 1 + their fraction bits).
DTRAJ_HD double MantissaOf(double x) {
  const std::uint64_t b = std::bit_cast<std::uint64_t>(x);
  return std::bit_cast<double>((b & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL);
}
// Ldexp2k(x, k) = x * 2^k for integral k, computed as (x * 2^k1) * 2^k2 with
// k1 = floor(k / 2), k2 = k - k1, each factor a normal power of two built from
// its exponent bits, so any k in [-2044, 2046] is covered (k outside is
// clamped to that range, NaN to -2044). Exact whenever x * 2^k1 and the result
// are normal; when the result overflows it is inf, when it is subnormal it is
// rounded once provided x * 2^k1 is normal (|x| in [1/2, 2) and k >= -2042
// suffice: the exp reconstruction).
DTRAJ_HD double Ldexp2k(double x, double k) {
  const double kc = k > 2046.0 ? 2046.0 : (k >= -2044.0 ? k : -2044.0);
  const std::int64_t ki = static_cast<std::int64_t>(kc);
  const std::int64_t k1 = ki >> 1;  // floor(k / 2): arithmetic shift (C++20)
  const std::int64_t k2 = ki - k1;
  const double p1 = std::bit_cast<double>(static_cast<std::uint64_t>(k1 + 1023) << 52);
  const double p2 = std::bit_cast<double>(static_cast<std::uint64_t>(k2 + 1023) << 52);
  return (x * p1) * p2;
}

// --- transcendental functions -----------------------------------------------------
// Exp, Log, Pow and Atan2 are the lane-generic templates of kernel/lane_math.hpp
// at V = double, so the scalar reference path evaluates exactly the algorithm,
// rounding for rounding, that every SIMD lane type evaluates (std::exp & co.
// are not reproducible by a SIMD lane). Include structure, no cycle problem:
// the templates are only declared here; lane_math.hpp, which needs all of the
// vocabulary above, is included at the bottom of this file and defines them
// (it includes this file too, harmlessly: whichever of the two is included
// first, the vocabulary precedes the template bodies, and the bodies precede
// the end of the translation unit, where ExpT<double> & co. are instantiated).
// Accuracy: see lane_math.hpp (all within 1 ulp for exp, log and pow, 2 ulp
// for atan2). Pow is for x >= 0; x < 0 or a NaN argument gives NaN.
template <class V>
DTRAJ_HD V ExpT(const V& x);
template <class V>
DTRAJ_HD V LogT(const V& x);
template <class V>
DTRAJ_HD V PowT(const V& x, const V& y);
template <class V>
DTRAJ_HD V Atan2T(const V& y, const V& x);
DTRAJ_HD double Exp(double x) { return ExpT<double>(x); }
DTRAJ_HD double Log(double x) { return LogT<double>(x); }
DTRAJ_HD double Pow(double x, double y) { return PowT<double>(x, y); }
DTRAJ_HD double Atan2(double y, double x) { return Atan2T<double>(y, x); }
// Sin, Cos, Asin and Acos stay libm: no lane kernel calls them (set-up code
// only); lane_math.hpp has AsinT and AcosT should one need to.
DTRAJ_HD double Sin(double x) { return std::sin(x); }
DTRAJ_HD double Cos(double x) { return std::cos(x); }
DTRAJ_HD double Asin(double x) { return std::asin(x); }
DTRAJ_HD double Acos(double x) { return std::acos(x); }

// --- integer lanes and gathers ------------------------------------------------
DTRAJ_HD std::int64_t Min(std::int64_t a, std::int64_t b) { return a < b ? a : b; }
DTRAJ_HD std::int64_t Max(std::int64_t a, std::int64_t b) { return a > b ? a : b; }
DTRAJ_HD double Gather(const double* base, std::int64_t i) { return base[i]; }
DTRAJ_HD std::int64_t Gather(const std::int64_t* base, std::int64_t i) { return base[i]; }
DTRAJ_HD double ToDouble(std::int64_t i) { return static_cast<double>(i); }
// out[j] = base[offset + j], j < 8: a lane's eight consecutive values (SIMD
// lane types load one row per lane and transpose instead of gathering).
DTRAJ_HD void LoadRows8(const double* base, std::int64_t offset, double* out) {
  for (int j = 0; j < 8; ++j) out[j] = base[offset + j];
}
// The trilinear blend of a cell's eight corner values r(k), k = a + 2b + 4c,
// nested as the tables interpolate: along a on the four (b, c) edges, then
// b, then c, with w = {wa0, wa1, wb0, wb1, wm0, wm1}. R is what a corner
// holds: one value (V, or a lane's row of values in the SIMD path); one
// formula for every instantiation, so all round alike. !vary_b (!vary_m)
// says the corners with b = 1 (c = 1) equal those with b = 0 (c = 0): they
// are not read, and the formula is evaluated with the equal values.
template <class R, class W, class Corner>
DTRAJ_HD R TrilinearBlend(Corner r, const W w[6], bool vary_b, bool vary_m) {
  const R e00 = w[0] * r(0) + w[1] * r(1);
  const R e10 = vary_b ? R(w[0] * r(2) + w[1] * r(3)) : e00;
  const R c0 = w[2] * e00 + w[3] * e10;
  if (!vary_m) return w[4] * c0 + w[5] * c0;
  const R e01 = w[0] * r(4) + w[1] * r(5);
  const R e11 = vary_b ? R(w[0] * r(6) + w[1] * r(7)) : e01;
  return w[4] * c0 + w[5] * (w[2] * e01 + w[3] * e11);
}
// The values stored at a table node, interpolated together at a cell's
// corners: out0[j] = TrilinearBlend of base[corner[k] + j], j < 8 (the
// node's first row) where kRow0, out1[j] of base[corner[k] + 8 + j], j < 4
// (its second row) where kRow1. SIMD lane types blend each lane's rows as
// vectors, reading a lane's corner offsets and weights once for both rows,
// then transpose.
template <bool kRow0, bool kRow1>
DTRAJ_HD void BlendNodeRows(const double* base, const std::int64_t corner[8], const double w[6], bool vary_b,
                            bool vary_m, double* out0, double* out1) {
  if constexpr (kRow0)
    for (int j = 0; j < 8; ++j)
      out0[j] = TrilinearBlend<double>([&](int k) { return base[corner[k] + j]; }, w, vary_b, vary_m);
  if constexpr (kRow1)
    for (int j = 0; j < 4; ++j)
      out1[j] = TrilinearBlend<double>([&](int k) { return base[corner[k] + 8 + j]; }, w, vary_b, vary_m);
}
// Gather from a small table of at most 16 values (0 <= i < n); SIMD lane
// types permute registers instead of gathering from memory.
DTRAJ_HD double GatherSmall(const double* table, int n, std::int64_t i) {
  (void)n;
  return table[i];
}
// The value of the first lane (for uniform-over-lanes fast paths).
DTRAJ_HD double FirstLane(double x) { return x; }
// Lane loads and stores from plain arrays of kWidth doubles.
template <class V>
DTRAJ_HD V LoadLanes(const double* p) {
  return LaneTraits<V>::Load(p);
}
DTRAJ_HD void StoreLanes(double x, double* p) { *p = x; }
// An exact integer (every use: an index, a count, a floor) as an index; the
// SIMD versions may assume it is one (kernel/simd_lanes-inl.hpp).
DTRAJ_HD std::int64_t ToIndex(double x) { return static_cast<std::int64_t>(x); }

}  // namespace dtraj

// The definitions of ExpT, LogT, PowT, Atan2T (see "transcendental functions").
#include "kernel/lane_math.hpp"
