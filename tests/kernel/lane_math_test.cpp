// Lane-generic transcendental functions (kernel/lane_math.hpp).
//
// Accuracy is measured in ulps of the double result against long double libm
// (x87 extended precision on x86-64: 11 bits beyond double, so the reference
// is the exact value to ~2^-11 ulp), on millions of points over wide and
// narrow ranges; the bounds asserted are the ones documented in the header.
// The tests also report how far the functions are from glibc's double
// functions, check the special values against std:: (bit for bit, zero signs
// included), and instantiate every template with an emulated two-lane type to
// show that the bodies use only the lane vocabulary and reproduce the scalar
// path bit for bit in every lane.
#include <doctest/doctest.h>

#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

#include "kernel/atmosphere_us76.hpp"
#include "kernel/lane_math.hpp"
#include "kernel/lanes.hpp"

// --- an emulated two-lane type with only the lane vocabulary -------------------
// Deliberately minimal: explicit construction from double, binary operators,
// no unary minus, a mask type that is not bool (an `if` on a lane value does
// not compile), no std:: math. Every operation is the scalar one per lane.
namespace lane2 {

struct Mask2 {
  bool m[2];
};
struct Lane2 {
  double v[2];
  explicit Lane2(double x) : v{x, x} {}
  Lane2(double a, double b) : v{a, b} {}
};

template <class F>
Lane2 Map(const Lane2& a, F f) { return {f(a.v[0]), f(a.v[1])}; }
template <class F>
Lane2 Map(const Lane2& a, const Lane2& b, F f) { return {f(a.v[0], b.v[0]), f(a.v[1], b.v[1])}; }
template <class F>
Mask2 Cmp(const Lane2& a, const Lane2& b, F f) { return {{f(a.v[0], b.v[0]), f(a.v[1], b.v[1])}}; }

inline Lane2 operator+(const Lane2& a, const Lane2& b) { return Map(a, b, [](double x, double y) { return x + y; }); }
inline Lane2 operator-(const Lane2& a, const Lane2& b) { return Map(a, b, [](double x, double y) { return x - y; }); }
inline Lane2 operator*(const Lane2& a, const Lane2& b) { return Map(a, b, [](double x, double y) { return x * y; }); }
inline Lane2 operator/(const Lane2& a, const Lane2& b) { return Map(a, b, [](double x, double y) { return x / y; }); }
inline Mask2 operator<(const Lane2& a, const Lane2& b) { return Cmp(a, b, [](double x, double y) { return x < y; }); }
inline Mask2 operator<=(const Lane2& a, const Lane2& b) { return Cmp(a, b, [](double x, double y) { return x <= y; }); }
inline Mask2 operator>(const Lane2& a, const Lane2& b) { return Cmp(a, b, [](double x, double y) { return x > y; }); }
inline Mask2 operator>=(const Lane2& a, const Lane2& b) { return Cmp(a, b, [](double x, double y) { return x >= y; }); }
inline Mask2 operator==(const Lane2& a, const Lane2& b) { return Cmp(a, b, [](double x, double y) { return x == y; }); }
inline Mask2 operator!=(const Lane2& a, const Lane2& b) { return Cmp(a, b, [](double x, double y) { return x != y; }); }
inline Mask2 operator&&(const Mask2& a, const Mask2& b) { return {{a.m[0] && b.m[0], a.m[1] && b.m[1]}}; }
inline Mask2 operator||(const Mask2& a, const Mask2& b) { return {{a.m[0] || b.m[0], a.m[1] || b.m[1]}}; }
inline Mask2 operator!(const Mask2& a) { return {{!a.m[0], !a.m[1]}}; }

inline Lane2 Select(const Mask2& m, const Lane2& a, const Lane2& b) {
  return {m.m[0] ? a.v[0] : b.v[0], m.m[1] ? a.v[1] : b.v[1]};
}
inline Lane2 Abs(const Lane2& a) { return Map(a, [](double x) { return dtraj::Abs(x); }); }
inline Lane2 Min(const Lane2& a, const Lane2& b) { return Map(a, b, [](double x, double y) { return dtraj::Min(x, y); }); }
inline Lane2 Max(const Lane2& a, const Lane2& b) { return Map(a, b, [](double x, double y) { return dtraj::Max(x, y); }); }
inline Lane2 Sqrt(const Lane2& a) { return Map(a, [](double x) { return dtraj::Sqrt(x); }); }
inline Lane2 Floor(const Lane2& a) { return Map(a, [](double x) { return dtraj::Floor(x); }); }
inline Mask2 SignBit(const Lane2& a) { return {{dtraj::SignBit(a.v[0]), dtraj::SignBit(a.v[1])}}; }
inline Lane2 ExponentOf(const Lane2& a) { return Map(a, [](double x) { return dtraj::ExponentOf(x); }); }
inline Lane2 MantissaOf(const Lane2& a) { return Map(a, [](double x) { return dtraj::MantissaOf(x); }); }
inline Lane2 Ldexp2k(const Lane2& a, const Lane2& k) {
  return Map(a, k, [](double x, double y) { return dtraj::Ldexp2k(x, y); });
}

}  // namespace lane2

template <>
struct dtraj::LaneTraits<lane2::Lane2> {
  using Mask = lane2::Mask2;
  using Index = std::int64_t;
  static constexpr int kWidth = 2;
};

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDenormMin = std::numeric_limits<double>::denorm_min();
constexpr double kMax = std::numeric_limits<double>::max();
constexpr double kMinNormal = std::numeric_limits<double>::min();

static_assert(LDBL_MANT_DIG >= 64, "the ulp measurement needs an extended long double reference");

// Error of a double result in ulps of the exact value ref (ulp at double
// precision, subnormal spacing below 2^-1022). Only for finite, in-range ref.
double UlpError(double got, long double ref) {
  const long double a = std::fabs(ref);
  int e = a == 0.0L ? -1074 : std::ilogb(a);
  if (e < -1022) e = -1022;
  const long double ulp = std::ldexp(1.0L, e - 52);
  return static_cast<double>(std::fabs(static_cast<long double>(got) - ref) / ulp);
}

// Distance in representable doubles (0 when bit-identical, also for NaNs).
std::int64_t Ordered(double x) {
  const auto b = std::bit_cast<std::int64_t>(x);
  return b < 0 ? std::numeric_limits<std::int64_t>::min() - b : b;
}
double UlpsApart(double a, double b) {
  if (std::isnan(a) && std::isnan(b)) return 0.0;
  if (std::isnan(a) || std::isnan(b)) return kInf;
  const std::int64_t d = Ordered(a) - Ordered(b);
  return static_cast<double>(d < 0 ? -d : d);
}

bool SameBits(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

struct Stats {
  double max_ulp = 0.0;   // against the long double reference
  double at_x = 0.0, at_y = 0.0;
  double max_vs_std = 0;  // against glibc double, in representable steps
  long n = 0;
  long differs_from_std = 0;
  void Add(double got, long double ref, double std_value, double x, double y = 0.0) {
    ++n;
    const double u = UlpError(got, ref);
    if (u > max_ulp) {
      max_ulp = u;
      at_x = x;
      at_y = y;
    }
    const double s = UlpsApart(got, std_value);
    if (s > 0) ++differs_from_std;
    if (s > max_vs_std) max_vs_std = s;
  }
  void Report(const char* name) const {
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "%-44s n=%ld  max %.3f ulp (at x=%.17g y=%.17g)  vs glibc: max %.0f ulp apart, %.2f%% differ",
                  name, n, max_ulp, at_x, at_y, max_vs_std, 100.0 * static_cast<double>(differs_from_std) / static_cast<double>(n));
    MESSAGE(buf);
  }
};

// Random doubles.
struct Rng {
  std::mt19937_64 g;
  explicit Rng(std::uint64_t seed) : g(seed) {}
  double Uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(g); }
  // |x| log-uniform in [lo, hi] (0 < lo < hi)
  double LogUniform(double lo, double hi) { return std::exp(Uniform(std::log(lo), std::log(hi))); }
  double Sign() { return (g() & 1U) != 0 ? 1.0 : -1.0; }
  // uniform over the bit patterns of positive finite normal doubles
  double AnyPositiveNormal() {
    for (;;) {
      const double x = std::bit_cast<double>(g() & 0x7fffffffffffffffULL);
      if (std::isfinite(x) && x >= kMinNormal) return x;
    }
  }
  double AnyPositiveSubnormal() { return std::bit_cast<double>((g() & 0x000fffffffffffffULL) | 1U); }
};

constexpr long kN = 1000000;  // points per wide range

using dtraj::AcosT;
using dtraj::AsinT;
using dtraj::Atan2T;
using dtraj::ExpT;
using dtraj::LogT;
using dtraj::PowT;

}  // namespace

TEST_CASE("lane math: the double vocabulary routes to the templates") {
  const double xs[] = {-700.5, -1.0, -1e-300, 0.0, 1e-300, 0.3, 1.0, 2.5, 700.1, 1e300};
  for (double x : xs) {
    CHECK(SameBits(dtraj::Exp(x), ExpT(x)));
    CHECK(SameBits(dtraj::Log(x), LogT(x)));
    CHECK(SameBits(dtraj::Pow(x, 0.37), PowT(x, 0.37)));
    CHECK(SameBits(dtraj::Atan2(x, -0.7), Atan2T(x, -0.7)));
  }
}

TEST_CASE("lane math: bit-level helpers") {
  CHECK(dtraj::ExponentOf(1.0) == 0.0);
  CHECK(dtraj::ExponentOf(1.9999) == 0.0);
  CHECK(dtraj::ExponentOf(0.5) == -1.0);
  CHECK(dtraj::ExponentOf(-6.0) == 2.0);
  CHECK(dtraj::ExponentOf(kMax) == 1023.0);
  CHECK(dtraj::ExponentOf(kMinNormal) == -1022.0);
  CHECK(dtraj::ExponentOf(0.0) == -1023.0);
  CHECK(dtraj::ExponentOf(kDenormMin) == -1023.0);
  CHECK(dtraj::ExponentOf(kInf) == 1024.0);
  CHECK(dtraj::MantissaOf(6.0) == 1.5);
  CHECK(dtraj::MantissaOf(-6.0) == 1.5);
  CHECK(dtraj::MantissaOf(kMax) == 2.0 - 0x1p-52);
  CHECK(dtraj::MantissaOf(0.0) == 1.0);
  CHECK(dtraj::MantissaOf(kInf) == 1.0);
  CHECK(dtraj::Ldexp2k(1.0, 0.0) == 1.0);
  CHECK(dtraj::Ldexp2k(1.5, 10.0) == 1536.0);
  CHECK(dtraj::Ldexp2k(1.5, -1.0) == 0.75);
  CHECK(dtraj::Ldexp2k(1.0, 1023.0) == 0x1p1023);
  CHECK(dtraj::Ldexp2k(0.75, 1024.0) == 0x1.8p1023);
  CHECK(dtraj::Ldexp2k(1.0, 1024.0) == kInf);
  CHECK(dtraj::Ldexp2k(1.0, -1074.0) == kDenormMin);
  CHECK(dtraj::Ldexp2k(1.0, -1075.0) == 0.0);            // ties to even
  CHECK(dtraj::Ldexp2k(1.5, -1075.0) == kDenormMin);     // 0.75 denorm_min rounds up
  CHECK(dtraj::Ldexp2k(0x1p-1000, 2000.0) == 0x1p1000);  // both factors used
  CHECK(dtraj::Ldexp2k(0x1p1000, -2000.0) == 0x1p-1000);
  CHECK(dtraj::Ldexp2k(1.0, 5000.0) == kInf);            // clamped k, still overflows
  CHECK(dtraj::Ldexp2k(1.0, -5000.0) == 0.0);
  CHECK(dtraj::Ldexp2k(1.0, kNaN) == 0.0);               // NaN k: clamped, no UB
  for (int k = -1074; k <= 1023; ++k) {
    REQUIRE(dtraj::Ldexp2k(1.0, static_cast<double>(k)) == std::ldexp(1.0, k));
  }
}

TEST_CASE("lane math: ExpT accuracy") {
  Rng r(1);
  Stats wide, unit, logu, sub;
  for (long i = 0; i < kN; ++i) {
    const double x = r.Uniform(-745.0, 709.78);
    wide.Add(ExpT(x), std::exp(static_cast<long double>(x)), std::exp(x), x);
  }
  for (long i = 0; i < kN; ++i) {
    const double x = r.Uniform(-1.0, 1.0);
    unit.Add(ExpT(x), std::exp(static_cast<long double>(x)), std::exp(x), x);
  }
  for (long i = 0; i < kN; ++i) {
    const double x = r.Sign() * r.LogUniform(1e-300, 700.0);
    logu.Add(ExpT(x), std::exp(static_cast<long double>(x)), std::exp(x), x);
  }
  for (long i = 0; i < kN / 5; ++i) {  // subnormal results
    const double x = r.Uniform(-745.13, -708.4);
    sub.Add(ExpT(x), std::exp(static_cast<long double>(x)), std::exp(x), x);
  }
  wide.Report("exp, x uniform in [-745, 709.78]");
  unit.Report("exp, x uniform in [-1, 1]");
  logu.Report("exp, |x| log-uniform in [1e-300, 700], +-");
  sub.Report("exp, subnormal results x in [-745.13, -708.4]");
  CHECK(wide.max_ulp <= 1.0);
  CHECK(unit.max_ulp <= 1.0);
  CHECK(logu.max_ulp <= 1.0);
  CHECK(sub.max_ulp <= 1.0);
}

TEST_CASE("lane math: LogT accuracy") {
  Rng r(2);
  Stats any, near1, tiny1, sub, logu;
  for (long i = 0; i < kN; ++i) {
    const double x = r.AnyPositiveNormal();
    any.Add(LogT(x), std::log(static_cast<long double>(x)), std::log(x), x);
  }
  for (long i = 0; i < kN; ++i) {
    const double x = 1.0 + r.Uniform(-0.3, 0.42);
    if (x == 1.0) continue;
    near1.Add(LogT(x), std::log(static_cast<long double>(x)), std::log(x), x);
  }
  for (long i = 0; i < kN; ++i) {
    const double x = 1.0 + r.Sign() * r.LogUniform(1e-16, 1e-2);
    if (x == 1.0) continue;
    tiny1.Add(LogT(x), std::log(static_cast<long double>(x)), std::log(x), x);
  }
  for (long i = 0; i < kN; ++i) {
    const double x = r.LogUniform(1e-12, 1e12);
    logu.Add(LogT(x), std::log(static_cast<long double>(x)), std::log(x), x);
  }
  for (long i = 0; i < kN / 5; ++i) {
    const double x = r.AnyPositiveSubnormal();
    sub.Add(LogT(x), std::log(static_cast<long double>(x)), std::log(x), x);
  }
  any.Report("log, x uniform over the normal bit patterns");
  near1.Report("log, x in [0.7, 1.42]");
  tiny1.Report("log, x = 1 +- [1e-16, 1e-2] log-uniform");
  logu.Report("log, x log-uniform in [1e-12, 1e12]");
  sub.Report("log, subnormal x");
  CHECK(any.max_ulp <= 1.0);
  CHECK(near1.max_ulp <= 1.0);
  CHECK(tiny1.max_ulp <= 1.0);
  CHECK(logu.max_ulp <= 1.0);
  CHECK(sub.max_ulp <= 1.0);
}

TEST_CASE("lane math: PowT accuracy") {
  Rng r(3);
  auto ref = [](double x, double y) { return std::pow(static_cast<long double>(x), static_cast<long double>(y)); };
  Stats wide, moderate, us76, wind, step, near1;
  // x anywhere, y such that |y log x| stays in range, log-uniform magnitude
  for (long i = 0; i < kN; ++i) {
    const double x = r.AnyPositiveNormal();
    const double lx = std::fabs(std::log(x));
    if (lx == 0.0) continue;
    const double y = r.Sign() * r.LogUniform(1e-6, 700.0) / lx;
    const long double R = ref(x, y);
    if (!(R < static_cast<long double>(kMax)) || R < static_cast<long double>(kMinNormal)) continue;
    wide.Add(PowT(x, y), R, std::pow(x, y), x, y);
  }
  for (long i = 0; i < kN; ++i) {
    const double x = r.LogUniform(1e-3, 1e3);
    const double y = r.Uniform(-40.0, 40.0);
    moderate.Add(PowT(x, y), ref(x, y), std::pow(x, y), x, y);
  }
  // US76 gradient layers: (T_b / T_M)^(g0 M0 / (R* L_b)), ratio in [0.5, 2]
  for (std::size_t b = 0; b < dtraj::us76::kNumLayers; ++b) {
    const double y = dtraj::us76::kPressureExponent[b];
    if (y == 0.0) continue;
    for (long i = 0; i < kN / 5; ++i) {
      const double x = r.Uniform(0.5, 2.0);
      us76.Add(PowT(x, y), ref(x, y), std::pow(x, y), x, y);
    }
  }
  // power-law wind: (h / h_ref)^(1/7) and nearby exponents
  for (long i = 0; i < kN; ++i) {
    const double x = r.Uniform(0.0, 1e4);
    const double y = (i % 2 == 0) ? 1.0 / 7.0 : r.Uniform(0.1, 0.4);
    if (x == 0.0) continue;
    wind.Add(PowT(x, y), ref(x, y), std::pow(x, y), x, y);
  }
  // step-size control: ratio^-0.2 with ratio >= 1e-30
  for (long i = 0; i < kN / 2; ++i) {
    const double x = r.LogUniform(1e-30, 1e30);
    step.Add(PowT(x, -0.2), ref(x, -0.2), std::pow(x, -0.2), x, -0.2);
  }
  // x close to 1 with a large y: the hard case for a plain exp(y log x)
  for (long i = 0; i < kN / 2; ++i) {
    const double x = 1.0 + r.Sign() * r.LogUniform(1e-15, 1e-3);
    const double y = r.Sign() * r.LogUniform(1.0, 300.0) / std::fabs(x - 1.0);
    const long double R = ref(x, y);
    if (!(R < static_cast<long double>(kMax)) || R < static_cast<long double>(kMinNormal)) continue;
    near1.Add(PowT(x, y), R, std::pow(x, y), x, y);
  }
  wide.Report("pow, any x, |y log x| log-unif. in [1e-6, 700]");
  moderate.Report("pow, x in [1e-3, 1e3], y in [-40, 40]");
  us76.Report("pow, US76: x in [0.5, 2], y = g0 M0/(R* L_b)");
  wind.Report("pow, wind: x in (0, 1e4], y = 1/7 or [0.1, 0.4]");
  step.Report("pow, step control: x in [1e-30, 1e30], y = -0.2");
  near1.Report("pow, x = 1 +- [1e-15, 1e-3], |y (x-1)| <= 300");
  CHECK(wide.max_ulp <= 1.0);
  CHECK(moderate.max_ulp <= 1.0);
  CHECK(us76.max_ulp <= 1.0);
  CHECK(wind.max_ulp <= 1.0);
  CHECK(step.max_ulp <= 1.0);
  CHECK(near1.max_ulp <= 1.0);
  // the kernels' requirement in relative terms
  CHECK(us76.max_ulp * 0x1p-52 < 1e-15);
  CHECK(wind.max_ulp * 0x1p-52 < 1e-15);
}

TEST_CASE("lane math: Atan2T accuracy") {
  Rng r(4);
  auto ref = [](double y, double x) { return std::atan2(static_cast<long double>(y), static_cast<long double>(x)); };
  Stats wide, unit, near_pi, diag, moderate;
  for (long i = 0; i < kN; ++i) {
    const double y = r.Sign() * r.LogUniform(1e-300, 1e300);
    const double x = r.Sign() * r.LogUniform(1e-300, 1e300);
    const long double R = ref(y, x);
    if (std::fabs(R) < static_cast<long double>(kMinNormal)) continue;  // subnormal results: below
    wide.Add(Atan2T(y, x), R, std::atan2(y, x), y, x);
  }
  for (long i = 0; i < kN; ++i) {
    const double y = r.Uniform(-1.0, 1.0);
    const double x = r.Uniform(-1.0, 1.0);
    unit.Add(Atan2T(y, x), ref(y, x), std::atan2(y, x), y, x);
  }
  for (long i = 0; i < kN; ++i) {
    const double y = r.Sign() * r.LogUniform(1e-3, 1e3);
    const double x = r.Sign() * r.LogUniform(1e-3, 1e3);
    moderate.Add(Atan2T(y, x), ref(y, x), std::atan2(y, x), y, x);
  }
  // near the axes: |y| << |x| with x < 0 (results near +-pi) and x ~ 0
  for (long i = 0; i < kN / 2; ++i) {
    const double x = r.Sign() * r.Uniform(0.5, 2.0);
    const double y = r.Sign() * r.LogUniform(1e-20, 1e-1);
    near_pi.Add(Atan2T(y, x), ref(y, x), std::atan2(y, x), y, x);
    near_pi.Add(Atan2T(x, y), ref(x, y), std::atan2(x, y), x, y);
  }
  // around the diagonals |y| = |x| and the interval edges of the reduction
  for (long i = 0; i < kN / 2; ++i) {
    const double x = r.Sign() * r.LogUniform(1e-5, 1e5);
    const double c = (i % 5 == 0) ? 0.4375 : (i % 5 == 1) ? 0.6875 : (i % 5 == 2) ? 1.1875 : (i % 5 == 3) ? 2.4375 : 1.0;
    const double y = r.Sign() * x * c * (1.0 + r.Uniform(-1e-3, 1e-3));
    diag.Add(Atan2T(y, x), ref(y, x), std::atan2(y, x), y, x);
  }
  wide.Report("atan2, |y|, |x| log-uniform [1e-300, 1e300] +-");
  unit.Report("atan2, y, x uniform in [-1, 1]");
  moderate.Report("atan2, |y|, |x| log-uniform [1e-3, 1e3] +-");
  near_pi.Report("atan2, near the axes (both half planes)");
  diag.Report("atan2, near |y/x| = 7/16, 11/16, 1, 19/16, 39/16");
  CHECK(wide.max_ulp <= 2.0);
  CHECK(unit.max_ulp <= 2.0);
  CHECK(moderate.max_ulp <= 2.0);
  CHECK(near_pi.max_ulp <= 2.0);
  CHECK(diag.max_ulp <= 2.0);
  // subnormal results (|y / x| < 2^-1022, x > 0): within an ulp of the subnormal spacing
  Stats sub;
  for (long i = 0; i < kN / 10; ++i) {
    const double x = r.LogUniform(1.0, 1e100);
    const double y = r.Sign() * r.LogUniform(1e-320, 1e-308) * x;
    if (!std::isfinite(y) || y == 0.0) continue;
    sub.Add(Atan2T(y, x), ref(y, x), std::atan2(y, x), y, x);
  }
  sub.Report("atan2, subnormal results");
  CHECK(sub.max_ulp <= 1.0);
}

// The ends of the double range: arguments near DBL_MAX (where a reduction
// formed from |y| and |x| themselves, e.g. 2|x| + |y|, would overflow), both
// subnormal (where products such as 1.5 |x| would round by half the subnormal
// spacing), one huge and one tiny (the ratio overflows or underflows), and
// ratios on the reduction's interval edges and a representable step either side.
TEST_CASE("lane math: Atan2T at the ends of the double range and on the reduction's edges") {
  Rng r(14);
  auto ref = [](double y, double x) { return std::atan2(static_cast<long double>(y), static_cast<long double>(x)); };
  Stats huge, huge_tiny, subnormal, edges;
  for (long i = 0; i < kN / 10; ++i) {
    // both near DBL_MAX: every ratio of the reduction's intervals
    const double x = r.Sign() * r.LogUniform(1e306, kMax);
    const double y = r.Sign() * r.LogUniform(1e306, kMax);
    huge.Add(Atan2T(y, x), ref(y, x), std::atan2(y, x), y, x);
    huge.Add(Atan2T(x, y), ref(x, y), std::atan2(x, y), x, y);
    // one huge, one tiny or subnormal: the ratio overflows or underflows
    const double t = r.Sign() * (i % 2 == 0 ? r.LogUniform(1e-300, 1e300) : r.AnyPositiveSubnormal());
    const long double R1 = ref(t, x);
    if (std::fabs(R1) >= static_cast<long double>(kMinNormal) || R1 == 0.0L) huge_tiny.Add(Atan2T(t, x), R1, std::atan2(t, x), t, x);
    huge_tiny.Add(Atan2T(x, t), ref(x, t), std::atan2(x, t), x, t);
    // both subnormal
    const double a = r.Sign() * r.AnyPositiveSubnormal(), b = r.Sign() * r.AnyPositiveSubnormal();
    subnormal.Add(Atan2T(a, b), ref(a, b), std::atan2(a, b), a, b);
    // on an edge: |y| = c |x| rounded, and its neighbours
    const double c = (i % 4 == 0) ? 0.4375 : (i % 4 == 1) ? 0.6875 : (i % 4 == 2) ? 1.1875 : 2.4375;
    const double ex = r.Sign() * r.LogUniform(1e-300, 1e300);
    const double ey0 = c * std::fabs(ex);
    for (double ey : {std::nextafter(ey0, 0.0), ey0, std::nextafter(ey0, kInf)}) {
      const double sy = r.Sign() * ey;
      edges.Add(Atan2T(sy, ex), ref(sy, ex), std::atan2(sy, ex), sy, ex);
    }
  }
  huge.Report("atan2, |y|, |x| log-uniform [1e306, DBL_MAX]");
  huge_tiny.Report("atan2, one of |y|, |x| near DBL_MAX");
  subnormal.Report("atan2, y, x subnormal");
  edges.Report("atan2, |y/x| on 7/16, 11/16, 19/16, 39/16 +- 1 ulp");
  CHECK(huge.max_ulp <= 2.0);
  CHECK(huge_tiny.max_ulp <= 2.0);
  CHECK(subnormal.max_ulp <= 2.0);
  CHECK(edges.max_ulp <= 2.0);
  const double pi4 = 0.78539816339744828, pi = 3.1415926535897931;
  CHECK(SameBits(Atan2T(kMax, kMax), pi4));
  CHECK(SameBits(Atan2T(-kMax, kMax), -pi4));
  CHECK(SameBits(Atan2T(kMax, -kMax), 3.0 * pi4));
  CHECK(SameBits(Atan2T(kDenormMin, kDenormMin), pi4));
  CHECK(SameBits(Atan2T(kDenormMin, -kDenormMin), 3.0 * pi4));
  CHECK(SameBits(Atan2T(kDenormMin, kMax), 0.0));
  CHECK(SameBits(Atan2T(-kDenormMin, -kMax), -pi));
  CHECK(UlpsApart(Atan2T(kMax, kDenormMin), std::atan2(kMax, kDenormMin)) <= 1.0);
  CHECK(UlpsApart(Atan2T(kMax, -kDenormMin), std::atan2(kMax, -kDenormMin)) <= 1.0);
}

TEST_CASE("lane math: AsinT, AcosT accuracy") {
  Rng r(5);
  Stats as, ac, as1, ac1;
  for (long i = 0; i < kN; ++i) {
    const double x = r.Uniform(-1.0, 1.0);
    as.Add(AsinT(x), std::asin(static_cast<long double>(x)), std::asin(x), x);
    ac.Add(AcosT(x), std::acos(static_cast<long double>(x)), std::acos(x), x);
  }
  for (long i = 0; i < kN / 2; ++i) {  // near +-1
    const double x = r.Sign() * (1.0 - r.LogUniform(1e-16, 1e-2));
    as1.Add(AsinT(x), std::asin(static_cast<long double>(x)), std::asin(x), x);
    ac1.Add(AcosT(x), std::acos(static_cast<long double>(x)), std::acos(x), x);
  }
  as.Report("asin, x uniform in [-1, 1]");
  ac.Report("acos, x uniform in [-1, 1]");
  as1.Report("asin, x = +-(1 - [1e-16, 1e-2])");
  ac1.Report("acos, x = +-(1 - [1e-16, 1e-2])");
  CHECK(as.max_ulp <= 2.5);
  CHECK(ac.max_ulp <= 2.5);
  CHECK(as1.max_ulp <= 2.5);
  CHECK(ac1.max_ulp <= 2.5);
}

TEST_CASE("lane math: special values as std::") {
  // the special values proper: bit for bit as glibc, zero signs included
  const double specials[] = {0.0, -0.0, kInf, -kInf, kNaN, kDenormMin, -kDenormMin, kMinNormal, kMax, -kMax,
                             1e-300, -1e-300, 1e300, 709.79, -745.2, 0x1p-60, -0x1p-60};
  for (double x : specials) {
    INFO("x = " << x);
    CHECK(SameBits(ExpT(x), std::exp(x)));
    if (!(x < 0.0)) CHECK(SameBits(LogT(x), std::log(x)));
    if (x < 0.0) CHECK(std::isnan(LogT(x)));  // the sign of glibc's NaN differs
  }
  const double zeros_infs[] = {0.0, -0.0, kInf, -kInf, kNaN};
  const double others[] = {0.0, -0.0, kInf, -kInf, kNaN, kDenormMin, -kDenormMin, kMinNormal, kMax, -kMax,
                           1.0, -1.0, 0.5, -2.0, 1e-300, -1e300};
  for (double a : zeros_infs) {
    for (double b : others) {
      INFO("a = " << a << ", b = " << b);
      CHECK(SameBits(Atan2T(a, b), std::atan2(a, b)));
      CHECK(SameBits(Atan2T(b, a), std::atan2(b, a)));
    }
  }
  // the thresholds and edges: within an ulp of glibc
  const double edges[] = {709.78, 709.782712893384, -708.4, -745.13, -745.1332191019411, 0x1p-28, -0x1p-28,
                          0.5 * 0.6931471805599453, -0.5 * 0.6931471805599453, 1.5 * 0.6931471805599453};
  for (double x : edges) {
    INFO("x = " << x);
    CHECK(UlpsApart(ExpT(x), std::exp(x)) <= 1.0);
  }
  CHECK(ExpT(0.0) == 1.0);
  CHECK(LogT(1.0) == 0.0);
  CHECK(!std::signbit(LogT(1.0)));
  // e itself: fdlibm's algorithm famously gives 2.7182818284590455, one ulp
  // above the correctly rounded e that glibc returns (error 0.67 ulp)
  CHECK(UlpsApart(ExpT(1.0), std::exp(1.0)) <= 1.0);
  CHECK(UlpError(ExpT(1.0), std::exp(1.0L)) < 0.7);
  // atan2's C99 table, spelled out
  const double pi = 3.141592653589793, pi2 = 1.5707963267948966, pi4 = 0.7853981633974483;
  CHECK(SameBits(Atan2T(0.0, 0.0), 0.0));
  CHECK(SameBits(Atan2T(-0.0, 0.0), -0.0));
  CHECK(SameBits(Atan2T(0.0, -0.0), pi));
  CHECK(SameBits(Atan2T(-0.0, -0.0), -pi));
  CHECK(SameBits(Atan2T(0.0, -3.0), pi));
  CHECK(SameBits(Atan2T(-0.0, -3.0), -pi));
  CHECK(SameBits(Atan2T(3.0, 0.0), pi2));
  CHECK(SameBits(Atan2T(3.0, -0.0), pi2));
  CHECK(SameBits(Atan2T(-3.0, -0.0), -pi2));
  CHECK(SameBits(Atan2T(kInf, -kInf), 3.0 * pi4));
  CHECK(SameBits(Atan2T(-kInf, -kInf), -3.0 * pi4));
  CHECK(SameBits(Atan2T(kInf, kInf), pi4));
  CHECK(SameBits(Atan2T(-2.0, kInf), -0.0));
  CHECK(SameBits(Atan2T(2.0, -kInf), pi));
  CHECK(std::isnan(Atan2T(kNaN, 0.0)));
  CHECK(std::isnan(Atan2T(0.0, kNaN)));
}

TEST_CASE("lane math: PowT special values and domain") {
  // y == 0 and x == 1 give 1
  for (double x : {0.0, -0.0, kDenormMin, 0.5, 1.0, 2.0, kMax, kInf}) {
    CHECK(PowT(x, 0.0) == 1.0);
    CHECK(PowT(x, -0.0) == 1.0);
  }
  for (double y : {-kInf, -1e300, -3.0, -0.5, 0.0, 0.5, 3.0, 1e300, kInf}) CHECK(PowT(1.0, y) == 1.0);
  // x == 0 with y > 0 is exactly +0; y < 0 is +inf
  for (double y : {kDenormMin, 1e-300, 1.0 / 7.0, 0.5, 1.0, 3.0, 1e300, kInf}) {
    CHECK(SameBits(PowT(0.0, y), 0.0));
    CHECK(SameBits(PowT(-0.0, y), 0.0));
    CHECK(PowT(0.0, -y) == kInf);
    CHECK(PowT(kInf, y) == kInf);
    CHECK(SameBits(PowT(kInf, -y), 0.0));
  }
  // y = +-inf
  CHECK(PowT(0.5, kInf) == 0.0);
  CHECK(PowT(0.5, -kInf) == kInf);
  CHECK(PowT(2.0, kInf) == kInf);
  CHECK(PowT(2.0, -kInf) == 0.0);
  CHECK(PowT(1.0 + 0x1p-52, kInf) == kInf);
  CHECK(PowT(1.0 - 0x1p-53, kInf) == 0.0);
  // overflow, underflow, subnormal results
  CHECK(PowT(10.0, 309.0) == kInf);
  CHECK(PowT(10.0, -324.0) == 0.0);
  CHECK(PowT(2.0, 1023.0) == 0x1p1023);
  CHECK(PowT(2.0, -1074.0) == kDenormMin);
  CHECK(PowT(2.0, -1022.5) == std::pow(2.0, -1022.5));
  CHECK(PowT(kMax, 1.0) == kMax);
  CHECK(PowT(kDenormMin, 1.0) == kDenormMin);
  CHECK(PowT(kDenormMin, 0.5) == std::pow(kDenormMin, 0.5));
  CHECK(UlpsApart(PowT(kMax, 0.5), std::pow(kMax, 0.5)) <= 1.0);
  // outside the domain: NaN
  for (double y : {-2.0, -1.0, 0.0, 0.5, 1.0, 2.0, 3.0}) {
    CHECK(std::isnan(PowT(-2.0, y)));
    CHECK(std::isnan(PowT(-kInf, y)));
    CHECK(std::isnan(PowT(kNaN, y)));
    CHECK(std::isnan(PowT(2.0, kNaN)));
  }
  CHECK(std::isnan(PowT(1.0, kNaN)));
  CHECK(std::isnan(PowT(-kDenormMin, 0.5)));
  // small integer powers and roots come out exact, like glibc
  for (int i = 1; i <= 20; ++i) {
    const double x = static_cast<double>(i);
    CHECK(PowT(x, 2.0) == x * x);
    CHECK(PowT(x, 3.0) == x * x * x);
    CHECK(PowT(x * x, 0.5) == x);
    CHECK(PowT(x, 1.0) == x);
    CHECK(PowT(x, -1.0) == 1.0 / x);
  }
}

TEST_CASE("lane math: ExpT(LogT(x)) and LogT(ExpT(x)) round trips") {
  Rng r(6);
  double worst_exp_log = 0.0, worst_log_exp = 0.0;
  for (long i = 0; i < kN; ++i) {
    const double x = r.LogUniform(1e-300, 1e300);
    const double l = LogT(x);
    // exp amplifies log's absolute error |l| ulp(l) / |l| ... : allow (|l| + 1) 2^-52 relative
    const double rel = std::fabs(ExpT(l) - x) / x / ((std::fabs(l) + 1.0) * 0x1p-52);
    if (rel > worst_exp_log) worst_exp_log = rel;
    const double y = r.Uniform(-700.0, 700.0);
    const double back = LogT(ExpT(y));
    // exp's rounding (relative 2^-53) becomes an absolute 2^-53 in log
    const double rel2 = std::fabs(back - y) / ((std::fabs(y) + 1.0) * 0x1p-52);
    if (rel2 > worst_log_exp) worst_log_exp = rel2;
  }
  MESSAGE("exp(log x): worst |err| / ((|log x| + 1) 2^-52 x) = " << worst_exp_log);
  MESSAGE("log(exp y): worst |err| / ((|y| + 1) 2^-52) = " << worst_log_exp);
  CHECK(worst_exp_log <= 1.0);
  CHECK(worst_log_exp <= 1.0);
}

TEST_CASE("lane math: the templates take any lane type, lane by lane bit-identical") {
  // pairs of arguments put into the two lanes in both orders, so each lane sees
  // every other one as its neighbour: a lane's result must never depend on its
  // neighbour (no lane-dependent branch or loop can hide).
  const double v[] = {0.0, -0.0, kInf, -kInf, kNaN, kDenormMin, kMinNormal, kMax, 1.0, -1.0, 0.5, 0.999,
                      1e-300, 2.4375, 0.4375, 700.0, -745.0, 1e300, -3.7, 42.0};
  using lane2::Lane2;
  for (double a : v) {
    for (double b : v) {
      INFO("a = " << a << ", b = " << b);
      const Lane2 x(a, b);
      const Lane2 y(b, a);
      const Lane2 e = ExpT(x), l = LogT(x), p = PowT(x, y), t = Atan2T(x, y), s = AsinT(x), c = AcosT(x);
      CHECK(SameBits(e.v[0], ExpT(a)));
      CHECK(SameBits(e.v[1], ExpT(b)));
      CHECK(SameBits(l.v[0], LogT(a)));
      CHECK(SameBits(l.v[1], LogT(b)));
      CHECK(SameBits(p.v[0], PowT(a, b)));
      CHECK(SameBits(p.v[1], PowT(b, a)));
      CHECK(SameBits(t.v[0], Atan2T(a, b)));
      CHECK(SameBits(t.v[1], Atan2T(b, a)));
      CHECK(SameBits(s.v[0], AsinT(a)));
      CHECK(SameBits(c.v[1], AcosT(b)));
    }
  }
  // atan2 with a huge, subnormal or zero argument pair beside an ordinary
  // one, every pair of argument pairs
  const double w[] = {1.0, -3.7, 1e-300, kMax, -kDenormMin, 2.4375, 0.0};
  for (double a : v) {
    for (double b : v) {
      for (double c : w) {
        for (double d : w) {
          INFO("a = " << a << ", b = " << b << ", c = " << c << ", d = " << d);
          const Lane2 t = Atan2T(Lane2(a, c), Lane2(b, d));
          CHECK(SameBits(t.v[0], Atan2T(a, b)));
          CHECK(SameBits(t.v[1], Atan2T(c, d)));
        }
      }
    }
  }
}
