// The power-law wind factor (h_s / h_ref)^e without exp or log per
// evaluation (docs/physics.md §5): a table built once per wind model
// (PrepareWind, kernel/environment.hpp), lane-generic.
//
// The table is in log-spaced nodes, read off the bits of h_s: with
// h_s = 2^k m, m in [1, 2),
//   (h_s / h_ref)^e = (2^k / h_ref)^e * m^e,
// the first factor one value per binade k (kPowerLawBinades of them, h_s from
// 2^kPowerLawMinBinade m up), the second quintic Hermite pieces in m on
// kPowerLawPieces equal parts of [1, 2), located by the mantissa's leading
// bits (exactly: m - 1 and its multiples by 32 are exact). So the relative
// error is the same at every height: near the ground, where the profile's
// slope is infinite, as high up; at the reference height the factor is 1 to
// a few ulp. Heights at or below the surface (and NaN) give exactly 0;
// positive heights outside the binades (below 5e-20 m or beyond 1.8e19 m, and
// +inf) take the exact formula, as does a model whose table is missing or
// was built for another exponent or reference height.
//
// Error against the exact formula (tests/kernel/environment_test.cpp):
// kPowerLawMaxRelErr for exponents up to kPowerLawMaxExponent; larger
// exponents are not tabulated (the pieces' error grows like e^6).
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <memory>

#include "kernel/interp.hpp"
#include "kernel/lanes.hpp"

namespace dtraj {

inline constexpr int kPowerLawMinBinade = -64;
inline constexpr int kPowerLawBinades = 128;  // 2^-64 .. 2^64 m
inline constexpr int kPowerLawPieces = 32;    // on m in [1, 2)
inline constexpr int kPowerLawRow = 8;        // 6 coefficients and 2 of padding (one row load)
inline constexpr double kPowerLawMaxExponent = 5.0;
inline constexpr double kPowerLawMaxRelErr = 5e-13;  // the test holds it to this (measured 3.2e-13)

struct PowerLawTable {
  double exponent = std::numeric_limits<double>::quiet_NaN();  // what it was built for
  double ref_height_m = std::numeric_limits<double>::quiet_NaN();
  std::array<double, kPowerLawBinades> binade{};  // (2^k / h_ref)^e, k = kPowerLawMinBinade + index
  alignas(64) std::array<double, kPowerLawPieces * kPowerLawRow> pieces{};  // m^e, u = 32 (m - 1) - j
};

// The table for exponent e and reference height h_ref; null where it is not
// tabulated (e outside (0, kPowerLawMaxExponent], or a binade factor that is
// not a finite normal number): then the exact formula is used. Set-up code.
inline std::shared_ptr<const PowerLawTable> MakePowerLawTable(double exponent, double ref_height_m) {
  if (!(exponent > 0.0 && exponent <= kPowerLawMaxExponent && ref_height_m > 0.0 && std::isfinite(ref_height_m)))
    return nullptr;
  auto t = std::make_shared<PowerLawTable>();
  t->exponent = exponent;
  t->ref_height_m = ref_height_m;
  const long double e = exponent;
  for (int i = 0; i < kPowerLawBinades; ++i) {
    const long double x = std::ldexp(1.0L, kPowerLawMinBinade + i) / static_cast<long double>(ref_height_m);
    const double f = static_cast<double>(std::pow(x, e));
    if (!std::isnormal(f)) return nullptr;
    t->binade[static_cast<std::size_t>(i)] = f;
  }
  const long double h = 1.0L / kPowerLawPieces;
  auto ends = [&](long double m, long double out[3]) {  // m^e, h (m^e)', h^2 (m^e)''
    const long double f = std::pow(m, e);
    out[0] = f;
    out[1] = h * e * f / m;
    out[2] = h * h * e * (e - 1) * f / (m * m);
  };
  for (int j = 0; j < kPowerLawPieces; ++j) {
    long double a[3], b[3];
    ends(1 + j * h, a);
    ends(1 + (j + 1) * h, b);
    QuinticHermite(a[0], a[1], a[2], b[0], b[1], b[2], t->pieces.data() + j * kPowerLawRow);
  }
  return t;
}

// (max(h_s, 0) / h_ref)^e by its formula, per lane (the oracle, and the
// fallback): e ln(.) is small, so plain Log keeps the result within a few
// ulp; h_s <= 0 gives ln 0 = -inf and a factor of 0.
template <class V>
DTRAJ_HD V PowerLawFactorExact(double exponent, double ref_height_m, const V& hs) {
  return Exp(V(exponent) * Log(Max(hs, V(0.0)) / V(ref_height_m)));
}

// (max(h_s, 0) / h_ref)^e from the table t when it was built for (exponent,
// ref_height_m), else by the formula.
template <class V>
DTRAJ_HD V PowerLawFactor(const PowerLawTable* t, double exponent, double ref_height_m, const V& hs) {
  if (t == nullptr || t->exponent != exponent || t->ref_height_m != ref_height_m)  // uniform
    return PowerLawFactorExact(exponent, ref_height_m, hs);
  const V lo(std::ldexp(1.0, kPowerLawMinBinade)), hi(std::ldexp(1.0, kPowerLawMinBinade + kPowerLawBinades));
  const MaskOf<V> in = hs >= lo && hs < hi;  // false for NaN
  const V hc = Select(in, hs, V(1.0));       // keeps the indices in range
  const V k = ExponentOf(hc) - V(double(kPowerLawMinBinade));
  const V s = (MantissaOf(hc) - V(1.0)) * V(double(kPowerLawPieces));  // exact
  const V j = Floor(s);
  V c[kPowerLawRow];
  LoadRows8(t->pieces.data(), ToIndex(j * V(double(kPowerLawRow))), c);
  // lanes in one binade (the usual case) take its factor without a gather
  const double k0 = FirstLane(k);
  const V binade = AllOf(k == V(k0)) ? V(t->binade[static_cast<std::size_t>(k0)]) : Gather(t->binade.data(), ToIndex(k));
  const V f = binade * Polynomial<6>(c, s - j);
  V out = Select(in, f, V(0.0));  // h_s <= 0 and NaN: 0, as the formula gives
  const MaskOf<V> outside = hs > V(0.0) && !in;
  if (AnyOf(outside)) out = Select(outside, PowerLawFactorExact(exponent, ref_height_m, hs), out);
  return out;
}

}  // namespace dtraj
