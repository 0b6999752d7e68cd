// Lane-generic transcendental functions: exp, log, pow, atan2 (and asin, acos).
//
// Why: the SIMD batch path must reproduce the scalar path bit for bit. IEEE
// + - * / sqrt floor and comparisons are exactly rounded on every lane type,
// but libm's exp/log/pow/atan2 are not something a SIMD lane can call, and no
// two libms round alike. So these functions are written once, as templates over
// the lane type V, from exactly rounded operations only, and every lane type,
// V = double included (kernel/lanes.hpp routes its Exp, Log, Pow and Atan2
// here), evaluates the very same sequence of roundings.
//
// Rules every body below keeps (check them when editing):
//  * only + - * /, comparisons, mask && || !, V(double), and the vocabulary of
//    kernel/lanes.hpp: Select, Abs, Min, Max, Sqrt, Floor, plus the bit-level
//    ExponentOf, MantissaOf, Ldexp2k;
//  * no `if` on lane values, no loop whose trip count depends on a lane, no
//    std:: math; every branch of the classic algorithms is computed and one
//    result Select-ed per lane;
//  * no FMA: a*b+c is two roundings (the build pins -ffp-contract=off); the
//    double-double steps use Dekker's split product, which needs no FMA;
//  * no unary minus on V (not every lane type has one): negation is * V(-1.0),
//    which is exact, zeros and NaN included.
//
// Algorithms (public, well known; constants re-checked against fdlibm):
//  * ExpT:   fdlibm e_exp.c: x = k ln2 + r with a Cody-Waite split ln2, Remez
//            rational form exp(r) = 1 + r + r c / (2 - c), scaling by 2^k.
//  * LogT:   fdlibm e_log.c: x = 2^k m, m in [sqrt2/2, sqrt2), s = f/(2+f),
//            log(1+f) = f - (f^2/2 - s (f^2/2 + R(s^2))), Remez R.
//  * PowT:   exp(y log x) in double-double: log x as a double-double (the
//            atanh series 2 atanh(s) with s, s^2, s^3 and the 2/3 s^3 term in
//            double-double), the product with y by Dekker's exact product,
//            and the exp kernel above fed the low part of y log x.
//  * Atan2T: fdlibm s_atan.c / e_atan2.c: atan(|y/x|) with the five-interval
//            reduction (atan(c) + atan((t - c)/(1 + t c)), c = 0, .5, 1, 1.5,
//            inf) and a Remez odd polynomial; the quadrant and the special
//            cases of C99 Annex F selected per lane.
//  * AsinT, AcosT: atan2 of (x, sqrt((1-x)(1+x))).
//
// Accuracy (measured by tests/kernel/lane_math_test.cpp against long double
// libm on x86-64, i.e. against the exact value to ~2^-11 ulp, 10^6 points per
// range, and by a 2 x 10^7-point run; see each function's comment): exp, log
// and pow below 1 ulp, atan2 below 1.5 ulp, asin and acos below 2.3 ulp. On
// every point tested exp, log, pow and atan2 are within 1 ulp of glibc (and
// bit-identical to it on 80% to over 99% of the points, by range).
#pragma once

#include <limits>

#include "kernel/config.hpp"
#include "kernel/lanes.hpp"

namespace dtraj {

namespace lane_math_detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kMinNormal = 2.2250738585072014e-308;  // 2^-1022
inline constexpr double kTwo54 = 18014398509481984.0;          // 2^54
inline constexpr double kSplitter = 134217729.0;               // 2^27 + 1 (Dekker)
inline constexpr double kSqrt2 = 1.4142135623730951;           // sqrt(2) rounded

// ln 2 = kLn2Hi + kLn2Lo; kLn2Hi has 32 trailing zero bits so k * kLn2Hi is
// exact for |k| < 2^21 (fdlibm ln2HI / ln2LO, 0x3fe62e42fee00000, 0x3dea39ef35793c76).
inline constexpr double kLn2Hi = 6.93147180369123816490e-01;
inline constexpr double kLn2Lo = 1.90821492927058770002e-10;
inline constexpr double kInvLn2 = 1.44269504088896338700e+00;

// exp: |x| beyond these give inf / 0 (fdlibm o_threshold, u_threshold).
inline constexpr double kExpOverflow = 7.09782712893383973096e+02;
inline constexpr double kExpUnderflow = -7.45133219101941108420e+02;
// Remez coefficients of fdlibm e_exp.c for R(r^2) on [0, 0.34658^2]:
// |error| < 2^-59.
inline constexpr double kP1 = 1.66666666666666019037e-01;
inline constexpr double kP2 = -2.77777777770155933842e-03;
inline constexpr double kP3 = 6.61375632143793436117e-05;
inline constexpr double kP4 = -1.65339022054652515390e-06;
inline constexpr double kP5 = 4.13813679705723846039e-08;

// log: fdlibm e_log.c Remez coefficients, |error| < 2^-58.45 on [0, 0.1716].
inline constexpr double kLg1 = 6.666666666666735130e-01;
inline constexpr double kLg2 = 3.999999999940941908e-01;
inline constexpr double kLg3 = 2.857142874366239149e-01;
inline constexpr double kLg4 = 2.222219843214978396e-01;
inline constexpr double kLg5 = 1.818357216161805012e-01;
inline constexpr double kLg6 = 1.531383769920937332e-01;
inline constexpr double kLg7 = 1.479819860511658591e-01;

// 2/3 as a double-double.
inline constexpr double kTwoThirdsHi = 0.6666666666666666;
inline constexpr double kTwoThirdsLo = 3.700743415417188e-17;

// atan: fdlibm s_atan.c. atan(0.5), atan(1), atan(1.5), atan(inf) split in
// high and low parts, and the odd polynomial aT[0..10].
inline constexpr double kAtanHi0 = 4.63647609000806093515e-01;
inline constexpr double kAtanHi1 = 7.85398163397448278999e-01;
inline constexpr double kAtanHi2 = 9.82793723247329054082e-01;
inline constexpr double kAtanHi3 = 1.57079632679489655800e+00;
inline constexpr double kAtanLo0 = 2.26987774529616870924e-17;
inline constexpr double kAtanLo1 = 3.06161699786838301793e-17;
inline constexpr double kAtanLo2 = 1.39033110312309984516e-17;
inline constexpr double kAtanLo3 = 6.12323399573676603587e-17;
inline constexpr double kAT0 = 3.33333333333329318027e-01;
inline constexpr double kAT1 = -1.99999999998764832476e-01;
inline constexpr double kAT2 = 1.42857142725034663711e-01;
inline constexpr double kAT3 = -1.11111104054623557880e-01;
inline constexpr double kAT4 = 9.09088713343650656196e-02;
inline constexpr double kAT5 = -7.69187620504482999495e-02;
inline constexpr double kAT6 = 6.66107313738753120669e-02;
inline constexpr double kAT7 = -5.83357013379057348645e-02;
inline constexpr double kAT8 = 4.97687799461593236017e-02;
inline constexpr double kAT9 = -3.65315727442169155270e-02;
inline constexpr double kAT10 = 1.62858201153657823623e-02;
// pi = kPiHi + kPiLo (fdlibm e_atan2.c pi, pi_lo), 3 pi / 4 rounded.
inline constexpr double kPiHi = 3.1415926535897931160e+00;
inline constexpr double kPiLo = 1.2246467991473531772e-16;
inline constexpr double kThreePiOver4 = 2.356194490192344928846982537459627163;

// A double-double hi + lo, |lo| <= ulp(hi) / 2 after normalization.
template <class V>
struct DD {
  V hi;
  V lo;
};

template <class V>
DTRAJ_HD V Neg(const V& a) { return a * V(-1.0); }

// a + b exactly, for exponent(a) >= exponent(b) (or a == 0 == b) (Dekker).
template <class V>
DTRAJ_HD DD<V> FastTwoSum(const V& a, const V& b) {
  const V s = a + b;
  return {s, b - (s - a)};
}

// a + b exactly, any order (Knuth).
template <class V>
DTRAJ_HD DD<V> TwoSum(const V& a, const V& b) {
  const V s = a + b;
  const V bb = s - a;
  return {s, (a - (s - bb)) + (b - bb)};
}

// a = hi + lo with hi, lo of at most 26 significant bits (Veltkamp); needs
// |a| < 2^995.
template <class V>
DTRAJ_HD DD<V> Split(const V& a) {
  const V c = V(kSplitter) * a;
  const V hi = c - (c - a);
  return {hi, a - hi};
}

// a * b exactly, without FMA (Dekker); needs |a|, |b| < 2^995 and no
// underflow of the partial products.
template <class V>
DTRAJ_HD DD<V> TwoProd(const V& a, const V& b) {
  const V p = a * b;
  const DD<V> as = Split(a);
  const DD<V> bs = Split(b);
  const V e = (((as.hi * bs.hi - p) + as.hi * bs.lo) + as.lo * bs.hi) + as.lo * bs.lo;
  return {p, e};
}

// Double-double sum (the "sloppy" add: accurate unless a and b nearly cancel,
// which the callers rule out).
template <class V>
DTRAJ_HD DD<V> AddDD(const DD<V>& a, const DD<V>& b) {
  const DD<V> s = TwoSum(a.hi, b.hi);
  return FastTwoSum(s.hi, (s.lo + a.lo) + b.lo);
}

template <class V>
DTRAJ_HD DD<V> MulDD(const DD<V>& a, const DD<V>& b) {
  const DD<V> p = TwoProd(a.hi, b.hi);
  return FastTwoSum(p.hi, p.lo + (a.hi * b.lo + a.lo * b.hi));
}

// exp(xh + xl) for |xh| <= 746 and |xl| <= 2^-40 |xh|: fdlibm's kernel with
// lo = k ln2_lo - xl. Overflow to inf and gradual underflow happen in the
// final scaling (Ldexp2k rounds once).
template <class V>
DTRAJ_HD V ExpCore(const V& xh, const V& xl) {
  const V k = Floor(xh * V(kInvLn2) + V(0.5));
  const V hi = xh - k * V(kLn2Hi);  // exact: k kLn2Hi is exact, and hi is Sterbenz
  const V lo = k * V(kLn2Lo) - xl;
  const V r = hi - lo;  // |r| <= 0.3466 (slightly more from the rounded k)
  const V t = r * r;
  const V c = r - t * (V(kP1) + t * (V(kP2) + t * (V(kP3) + t * (V(kP4) + t * V(kP5)))));
  const V y = V(1.0) - ((lo - (r * c) / (V(2.0) - c)) - hi);
  return Ldexp2k(y, k);
}

// x = 2^e m with m in [sqrt2/2, sqrt2), for x > 0 (subnormals included);
// other lanes get finite garbage.
template <class V>
struct Reduced {
  V e;
  V m;
};
template <class V>
DTRAJ_HD Reduced<V> Reduce(const V& x) {
  const MaskOf<V> sub = x < V(kMinNormal);
  const V xs = Select(sub, x * V(kTwo54), x);
  const V e0 = ExponentOf(xs) - Select(sub, V(54.0), V(0.0));
  const V m0 = MantissaOf(xs);  // [1, 2)
  const MaskOf<V> big = m0 > V(kSqrt2);
  return {Select(big, e0 + V(1.0), e0), Select(big, m0 * V(0.5), m0)};  // m0 / 2 is exact
}

// log x as a double-double, for finite x > 0 (other lanes: finite garbage or
// NaN, to be Select-ed away). Relative error below 2^-63 (analysis: the s^5
// tail, at most 2^-12.5 of the result, is the only part in plain double;
// measured against 160-bit mpmath on 3e4 points: max 2^-63.65).
template <class V>
DTRAJ_HD DD<V> LogDD(const V& x) {
  const Reduced<V> xr = Reduce(x);
  const V e = xr.e;
  const V m = xr.m;
  const V f = m - V(1.0);                          // exact (Sterbenz)
  const DD<V> den = FastTwoSum(V(1.0), m);         // 1 + m exactly
  const V inv = V(1.0) / den.hi;                   // one division for both parts
  const V sh = f * inv;                            // s = f / (1 + m), |s| <= 0.1716, within 1.5 ulp
  const DD<V> q = TwoProd(sh, den.hi);
  const V sl = (((f - q.hi) - q.lo) - sh * den.lo) * inv;  // the exact residual, over 1 + m
  const DD<V> s{sh, sl};
  // s^2 as a double-double: TwoProd(sh, sh) + 2 sh sl
  const DD<V> sq = TwoProd(sh, sh);
  const DD<V> s2 = FastTwoSum(sq.hi, sq.lo + V(2.0) * sh * sl);
  const DD<V> s3 = MulDD(s2, s);
  const DD<V> t3 = MulDD(s3, DD<V>{V(kTwoThirdsHi), V(kTwoThirdsLo)});  // 2/3 s^3
  // log m = 2 atanh s = 2 s + 2/3 s^3 + s^5 (2/5 + 2/7 z + ... + 2/25 z^10),
  // z = s^2 <= 0.02944; the first omitted term is below 2^-71 of the result.
  // Even and odd coefficients as two Horner chains in z^2 (half the latency).
  const V z = s2.hi;
  const V z2 = z * z;
  const V even = V(2.0 / 5.0) +
                 z2 * (V(2.0 / 9.0) + z2 * (V(2.0 / 13.0) + z2 * (V(2.0 / 17.0) + z2 * (V(2.0 / 21.0) + z2 * V(2.0 / 25.0)))));
  const V odd = V(2.0 / 7.0) + z2 * (V(2.0 / 11.0) + z2 * (V(2.0 / 15.0) + z2 * (V(2.0 / 19.0) + z2 * V(2.0 / 23.0))));
  const V tail = even + z * odd;
  const V t5 = s3.hi * z * tail;
  DD<V> acc = FastTwoSum(t3.hi, t3.lo + t5);
  acc = AddDD(DD<V>{V(2.0) * s.hi, V(2.0) * s.lo}, acc);
  // + e ln2: e kLn2Hi is exact; |e ln2| >= 0.69 > 2 |log m| whenever e != 0,
  // so the sum never cancels by more than a factor 2.
  return AddDD(DD<V>{e * V(kLn2Hi), e * V(kLn2Lo)}, acc);
}

// atan t for t >= 0 (t = +inf gives pi/2, NaN gives NaN): fdlibm s_atan.c.
template <class V>
DTRAJ_HD V AtanNonNeg(const V& t) {
  const MaskOf<V> r0 = t >= V(0.4375);  // 7/16
  const MaskOf<V> r1 = t >= V(0.6875);  // 11/16
  const MaskOf<V> r2 = t >= V(1.1875);  // 19/16
  const MaskOf<V> r3 = t >= V(2.4375);  // 39/16
  // reduced argument u = num / den, exactly fdlibm's expressions per interval
  const V num = Select(r3, V(-1.0),
                       Select(r2, t - V(1.5), Select(r1, t - V(1.0), Select(r0, V(2.0) * t - V(1.0), t))));
  const V den = Select(r3, t,
                       Select(r2, V(1.0) + V(1.5) * t, Select(r1, t + V(1.0), Select(r0, V(2.0) + t, V(1.0)))));
  const V hi = Select(r3, V(kAtanHi3), Select(r2, V(kAtanHi2), Select(r1, V(kAtanHi1), Select(r0, V(kAtanHi0), V(0.0)))));
  const V lo = Select(r3, V(kAtanLo3), Select(r2, V(kAtanLo2), Select(r1, V(kAtanLo1), Select(r0, V(kAtanLo0), V(0.0)))));
  const V u = num / den;
  const V z = u * u;
  const V w = z * z;
  const V s1 = z * (V(kAT0) + w * (V(kAT2) + w * (V(kAT4) + w * (V(kAT6) + w * (V(kAT8) + w * V(kAT10))))));
  const V s2 = w * (V(kAT1) + w * (V(kAT3) + w * (V(kAT5) + w * (V(kAT7) + w * V(kAT9)))));
  // For t < 7/16 (hi = lo = 0) this is fdlibm's u - u (s1 + s2), to the bit.
  return hi - ((u * (s1 + s2) - lo) - u);
}

}  // namespace lane_math_detail

// e^x, every double x.
// Accuracy (measured): max 0.92 ulp (x uniform in [-745, 709.78], 2e7
// points); 0.83 ulp on [-1, 1]; 0.75 ulp (of the subnormal spacing) for
// subnormal results. exp(1) = 2.7182818284590455, fdlibm's well-known value
// (0.67 ulp; glibc rounds correctly to ...045).
// Special values as std::exp: exp(+-0) = 1, exp(+inf) = +inf, exp(-inf) = +0,
// NaN -> NaN, x > 709.78 -> +inf, x < -745.13 -> +0.
template <class V>
DTRAJ_HD V ExpT(const V& x) {
  namespace d = lane_math_detail;
  const V xc = Min(Max(x, V(-746.0)), V(710.0));  // keeps k in range for every lane
  V r = d::ExpCore(xc, V(0.0));
  r = Select(x > V(d::kExpOverflow), V(d::kInf), r);
  r = Select(x < V(d::kExpUnderflow), V(0.0), r);
  return Select(x != x, x + x, r);
}

// Natural logarithm, every double x.
// Accuracy (measured): max 0.84 ulp (x in [0.7, 1.42], where m is near the
// ends of [sqrt2/2, sqrt2)); 0.74 ulp over all positive normal doubles; 0.50
// ulp for x = 1 +- [1e-16, 1e-2] and for subnormal x.
// Special values as std::log: log(1) = +0, log(+-0) = -inf, log(+inf) = +inf,
// x < 0 -> NaN, NaN -> NaN.
template <class V>
DTRAJ_HD V LogT(const V& x) {
  namespace d = lane_math_detail;
  const d::Reduced<V> xr = d::Reduce(x);
  const V e = xr.e;
  const V f = xr.m - V(1.0);  // exact (Sterbenz)
  const V s = f / (V(2.0) + f);
  const V z = s * s;
  const V w = z * z;
  const V t1 = w * (V(d::kLg2) + w * (V(d::kLg4) + w * V(d::kLg6)));
  const V t2 = z * (V(d::kLg1) + w * (V(d::kLg3) + w * (V(d::kLg5) + w * V(d::kLg7))));
  const V R = t2 + t1;
  const V hfsq = V(0.5) * f * f;
  // fdlibm's "better accuracy" form, used for every f (with e = 0 it is
  // f - (hfsq - s (hfsq + R)) to the bit).
  V r = e * V(d::kLn2Hi) - ((hfsq - (s * (hfsq + R) + e * V(d::kLn2Lo))) - f);
  r = Select(x == V(d::kInf), x, r);
  r = Select(x == V(0.0), V(-d::kInf), r);
  r = Select(x < V(0.0), V(d::kNaN), r);
  return Select(x != x, x + x, r);
}

// x^y for x >= 0 (the domain of the kernels: ratios of temperatures, heights,
// error estimates), every y.
// Special values: y == 0 -> 1 and x == 1 -> 1 (x not NaN); x == +-0: y > 0 ->
// +0 exactly, y < 0 -> +inf; x == +inf: y > 0 -> +inf, y < 0 -> +0;
// y = +-inf: 0, 1 or inf by |x| vs 1 as in C99; results beyond the double
// range overflow to +inf or underflow (gradually) to 0.
// Outside the domain: x < 0 (any y, even y == 0 or an integer) and NaN in x
// or y (any other argument) give NaN; this is where it differs from std::pow,
// which has pow(-8, 3) = -512, pow(NaN, 0) = pow(1, NaN) = 1. -0 is treated
// as +0 (std::pow(-0, 3) = -0, PowT gives +0).
// Accuracy (measured): max 0.99 ulp for |y log x| up to 700 (2e7 points; the
// exp kernel's own rounding dominates, the double-double log has relative
// error below 2^-63.6); on the kernels' ranges max 0.89 ulp (US76: x in
// [0.5, 2], y = g0 M0 / (R* L_b) = 5.26, -34.2, -12.2, ...), 0.87 ulp (wind:
// x in (0, 1e4], y = 1/7), 0.86 ulp (step control: x in [1e-30, 1e30],
// y = -0.2), 0.86 ulp for x = 1 +- [1e-15, 1e-3] with |y (x - 1)| up to 300:
// below 2.2e-16 relative everywhere.
template <class V>
DTRAJ_HD V PowT(const V& x, const V& y) {
  namespace d = lane_math_detail;
  // |y| > 2^900 means |y log x| > 2^847 unless x == 1: same result as +-inf;
  // the clamp keeps Dekker's split of y finite.
  const V yc = Min(Max(y, V(-0x1p900)), V(0x1p900));
  const d::DD<V> L = d::LogDD(x);
  const d::DD<V> p = d::TwoProd(L.hi, yc);
  const d::DD<V> D = d::FastTwoSum(p.hi, p.lo + L.lo * yc);  // y log x
  const V dh = Min(Max(D.hi, V(-746.0)), V(710.0));
  V r = d::ExpCore(dh, D.lo);
  r = Select(D.hi > V(710.0), V(d::kInf), r);
  r = Select(D.hi < V(-746.0), V(0.0), r);
  // x == 0 and x == inf
  r = Select(x == V(0.0), Select(y > V(0.0), V(0.0), V(d::kInf)), r);
  r = Select(x == V(d::kInf), Select(y > V(0.0), V(d::kInf), V(0.0)), r);
  r = Select(y == V(0.0) || x == V(1.0), V(1.0), r);
  return Select(x < V(0.0) || x != x || y != y, V(d::kNaN), r);
}

// Angle of the point (x, y) in (-pi, pi], every double x, y.
// Special values as std::atan2 (C99 Annex F): atan2(+-0, +0) = +-0,
// atan2(+-0, -0) = +-pi, atan2(+-0, x<0) = +-pi, atan2(y!=0, +-0) = +-pi/2,
// atan2(+-y, +inf) = +-0, atan2(+-y, -inf) = +-pi (y finite),
// atan2(+-inf, x finite) = +-pi/2, atan2(+-inf, +inf) = +-pi/4,
// atan2(+-inf, -inf) = +-3pi/4, NaN in either -> NaN.
// Accuracy (measured): max 1.50 ulp (y, x uniform in [-1, 1], 2e7 points);
// 1.19 ulp with |y|, |x| log-uniform over [1e-300, 1e300], 1.08 ulp near the
// axes, 1.29 ulp near the reduction's interval edges, 0.49 ulp (of the
// subnormal spacing) for subnormal results. The error is that of fdlibm:
// atan (< 1 ulp) of the rounded quotient |y/x|, plus pi - z on the left.
template <class V>
DTRAJ_HD V Atan2T(const V& y, const V& x) {
  namespace d = lane_math_detail;
  const V ax = Abs(x);
  const V ay = Abs(y);
  const MaskOf<V> both_inf = ax == V(d::kInf) && ay == V(d::kInf);
  V t = ay / ax;  // inf when x == 0 or on overflow: atan -> pi/2
  t = Select(ay == V(0.0), V(0.0), t);
  t = Select(both_inf, V(1.0), t);
  const V z = d::AtanNonNeg(t);
  // the sign bits, -0 included (a NaN's does not matter: NaN is returned below)
  const MaskOf<V> x_neg = SignBit(x);
  const MaskOf<V> y_neg = SignBit(y);
  // left half plane: pi - z, with pi = kPiHi + kPiLo (fdlibm's rounding)
  V a = Select(x_neg && t < V(d::kInf), V(d::kPiHi) - (z - V(d::kPiLo)), z);
  a = Select(both_inf && x_neg, V(d::kThreePiOver4), a);
  a = Select(y_neg, d::Neg(a), a);
  return Select(x != x || y != y, x + y, a);
}

// asin x = atan2(x, sqrt((1 - x)(1 + x))), every double x (|x| > 1 and NaN
// give NaN, asin(+-0) = +-0, asin(+-1) = +-pi/2).
// Accuracy (measured): max 2.25 ulp (x uniform in [-1, 1]; the error of
// atan2 plus that of the rounded sqrt); 0.67 ulp for |x| in [0.99, 1).
template <class V>
DTRAJ_HD V AsinT(const V& x) {
  return Atan2T(x, Sqrt((V(1.0) - x) * (V(1.0) + x)));
}

// acos x = atan2(sqrt((1 - x)(1 + x)), x), every double x (|x| > 1 and NaN
// give NaN, acos(1) = +0, acos(-1) = pi, acos(+-0) = pi/2).
// Accuracy (measured): max 1.97 ulp (x uniform in [-1, 1]), 1.90 ulp for
// |x| in [0.99, 1).
template <class V>
DTRAJ_HD V AcosT(const V& x) {
  return Atan2T(Sqrt((V(1.0) - x) * (V(1.0) + x)), x);
}

}  // namespace dtraj
