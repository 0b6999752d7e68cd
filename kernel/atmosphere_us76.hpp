// US Standard Atmosphere 1976, -5 km .. 86 km geometric altitude (docs/physics.md §3),
// as a lane kernel: the same source serves V = double and every SIMD lane type.
// This is the exact model (Us76Exact); the kernels evaluate its table
// (kernel/atmosphere_us76_table.hpp).
//
// The model is the seven-layer piecewise-linear molecular-scale temperature
// profile T_M(H) in geopotential altitude H = r0 z / (r0 + z), with the
// hydrostatic pressure integrated exactly in each layer:
//   L_b != 0: P = P_b (T_b / T_M)^(g0 M0 / (R* L_b))
//   L_b == 0: P = P_b exp(-g0 M0 (H - H_b) / (R* T_b))
// The layer base pressures P_b are not typed in: they are derived at compile
// time from the layers below with the same formulas (and the same constants),
// so the profile is continuous to round-off at every layer base.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "kernel/config.hpp"
#include "kernel/lanes.hpp"

namespace dtraj {

// Air properties at one altitude (per lane).
template <class V>
struct AirState {
  V rho;  // density [kg/m^3]
  V p;    // pressure [Pa]
  V T;    // kinetic temperature [K] (= T_M below 80 km)
  V a;    // speed of sound [m/s]
  V mu;   // dynamic viscosity [Pa s]
};

// Geometric altitude range of the model [m]. The tables start at -5 km (the
// first layer's lapse rate extends below sea level) and end at 86 km, where
// the 1976 standard switches to its non-hydrostatic upper-atmosphere model.
inline constexpr double kUs76MinAltitude_m = -5000.0;
inline constexpr double kUs76MaxAltitude_m = 86000.0;

namespace us76 {

// --- constants of the standard (docs/physics.md §3) --------------------------------
inline constexpr double kRstar = 8.31432;      // universal gas constant as US76 defines it [J/(mol K)] (not CODATA)
inline constexpr double kM0 = 28.9644e-3;      // sea-level mean molar mass [kg/mol]
inline constexpr double kG0 = kStandardGravity;  // g0 [m/s^2]
inline constexpr double kR0 = 6356766.0;       // effective Earth radius for geopotential altitude [m]
inline constexpr double kGamma = 1.40;         // ratio of specific heats [1]
inline constexpr double kSutherlandBeta = 1.458e-6;  // Sutherland beta_s [kg/(m s K^1/2)]
inline constexpr double kSutherlandS = 110.4;  // Sutherland constant S [K]
inline constexpr double kGMR = kG0 * kM0 / kRstar;  // g0 M0 / R* = 0.034163195 [K/m]

inline constexpr std::size_t kNumLayers = 7;

// Layer bases b = 0..6 plus the top of layer 6 (index 7, z = 86 km).
// H_b and L_b are the defining values of the standard; T_b are the decimal
// values of the standard, checked below against T_b + L_b (H_{b+1} - H_b).
inline constexpr std::array<double, kNumLayers + 1> kBaseH_m = {
    0.0, 11000.0, 20000.0, 32000.0, 47000.0, 51000.0, 71000.0, 84852.0};  // geopotential [m]
inline constexpr std::array<double, kNumLayers> kLapse_K_per_m = {
    -0.0065, 0.0, 0.0010, 0.0028, 0.0, -0.0028, -0.0020};  // dT_M/dH [K/m]
inline constexpr std::array<double, kNumLayers + 1> kBaseT_K = {
    288.15, 216.65, 216.65, 228.65, 270.65, 270.65, 214.65, 186.946};  // T_M at H_b [K]

// Mean molar mass ratio M/M0 from 80 km to 86 km geometric altitude in 0.5 km
// steps (US76 Table 8); the kinetic temperature there is T = T_M (M/M0).
inline constexpr double kMolarRatioZ0_m = 80000.0;  // first node [m]
inline constexpr double kMolarRatioStep_m = 500.0;  // node spacing [m]
inline constexpr std::size_t kNumMolarRatioNodes = 13;
inline constexpr std::array<double, kNumMolarRatioNodes> kMolarRatio = {
    1.000000, 0.999996, 0.999989, 0.999971, 0.999941, 0.999909, 0.999870,
    0.999829, 0.999786, 0.999741, 0.999694, 0.999641, 0.999579};

namespace detail {

// Compile-time exp and log (std:: math is not constexpr in C++20). Both use
// the classic reductions (x = k ln2 + r; x = m 2^e with m in [1/sqrt2, sqrt2))
// and series summed far past double precision; they agree with <cmath> to a
// few ulp, which the tests check. Set-up code only, not lane code.
inline constexpr double kLn2Hi = 6.93147180369123816490e-01;  // ln 2, high part (exact k*hi for |k| < 2^20)
inline constexpr double kLn2Lo = 1.90821492927058770002e-10;  // ln 2 - kLn2Hi
inline constexpr double kLn2 = 0.69314718055994530942;
inline constexpr double kSqrt2 = 1.41421356237309504880;

constexpr double ConstExp(double x) {
  const double t = x / kLn2;
  const long long k = static_cast<long long>(t < 0.0 ? t - 0.5 : t + 0.5);
  const double kd = static_cast<double>(k);
  const double r = (x - kd * kLn2Hi) - kd * kLn2Lo;  // |r| <= ln2 / 2
  // Horner form of sum_{n=0}^{30} r^n / n!; the first omitted term is < 1e-40.
  double s = 1.0;
  for (int n = 30; n >= 1; --n) s = 1.0 + s * r / static_cast<double>(n);
  for (long long i = 0; i < k; ++i) s *= 2.0;  // exact scaling by 2^k
  for (long long i = 0; i > k; --i) s *= 0.5;
  return s;
}

constexpr double ConstLog(double x) {  // x > 0, finite
  double m = x;
  int e = 0;
  while (m > kSqrt2) { m *= 0.5; ++e; }  // exact
  while (m < 0.5 * kSqrt2) { m *= 2.0; --e; }
  const double s = (m - 1.0) / (m + 1.0);  // |s| <= 0.1716; log m = 2 atanh s
  const double s2 = s * s;
  double sum = 0.0;  // sum_{k=0}^{24} s2^k / (2k + 1), first omitted term < 1e-38
  for (int k = 24; k >= 0; --k) sum = 1.0 / static_cast<double>(2 * k + 1) + s2 * sum;
  const double ed = static_cast<double>(e);
  return (2.0 * s * sum + ed * kLn2Lo) + ed * kLn2Hi;
}

// Pressure at the top of layer b given the pressure at its base: the formulas
// of the kernel below, evaluated at H = H_{b+1}.
constexpr std::array<double, kNumLayers + 1> BasePressures() {
  std::array<double, kNumLayers + 1> p{};
  p[0] = 101325.0;  // P0 [Pa]
  for (std::size_t b = 0; b < kNumLayers; ++b) {
    const double dH = kBaseH_m[b + 1] - kBaseH_m[b];
    if (kLapse_K_per_m[b] == 0.0) {
      p[b + 1] = p[b] * ConstExp(-kGMR * dH / kBaseT_K[b]);
    } else {
      const double TM = kBaseT_K[b] + kLapse_K_per_m[b] * dH;
      p[b + 1] = p[b] * ConstExp((kGMR / kLapse_K_per_m[b]) * ConstLog(kBaseT_K[b] / TM));
    }
  }
  return p;
}

// Exponent g0 M0 / (R* L_b) of the gradient-layer formula; 0 in isothermal
// layers, where the gradient branch is computed but not selected (and then
// evaluates to 0 * ln(1) = 0: no division by L_b = 0 ever happens).
constexpr std::array<double, kNumLayers> PressureExponents() {
  std::array<double, kNumLayers> e{};
  for (std::size_t b = 0; b < kNumLayers; ++b) {
    e[b] = kLapse_K_per_m[b] == 0.0 ? 0.0 : kGMR / kLapse_K_per_m[b];
  }
  return e;
}

constexpr bool BaseTemperaturesConsistent() {
  for (std::size_t b = 0; b < kNumLayers; ++b) {
    const double T = kBaseT_K[b] + kLapse_K_per_m[b] * (kBaseH_m[b + 1] - kBaseH_m[b]);
    const double d = T - kBaseT_K[b + 1];
    if (d > 1e-9 || d < -1e-9) return false;
  }
  return true;
}

}  // namespace detail

static_assert(detail::BaseTemperaturesConsistent(), "US76 T_b table disagrees with H_b, L_b");

// Layer base pressures P_b [Pa], b = 0..6, plus the pressure at the top of
// layer 6 (index 7), derived from the layers below (see detail::BasePressures).
inline constexpr std::array<double, kNumLayers + 1> kBaseP_Pa = detail::BasePressures();
// g0 M0 / (R* L_b) per layer [1]; 0 for isothermal layers.
inline constexpr std::array<double, kNumLayers> kPressureExponent = detail::PressureExponents();

// The altitude clamped to [kUs76MinAltitude_m, kUs76MaxAltitude_m] (NaN to
// the bottom), with *out_of_range OR-ed with "z_m was outside" (NaN included);
// out_of_range may be null. Shared by the exact model and the table.
template <class V>
DTRAJ_HD V ClampedAltitude(const V& z_m, MaskOf<V>* out_of_range) {
  const V z = Clamp(z_m, V(kUs76MinAltitude_m), V(kUs76MaxAltitude_m));
  if (out_of_range != nullptr) {  // a pointer test, uniform across lanes
    const MaskOf<V> outside = z != z_m;  // true also for NaN (NaN != anything)
    *out_of_range = Select(outside, outside, *out_of_range);
  }
  return z;
}

// Pressure and molecular-scale temperature of the exact model.
template <class V>
struct MolecularState {
  V p;   // pressure [Pa]
  V TM;  // molecular-scale temperature [K]
};

// The exact model's P and T_M at a geometric altitude z_m inside the range.
template <class V>
DTRAJ_HD MolecularState<V> ExactMolecular(const V& z) {
  // Geopotential altitude and layer index b = #{b >= 1 : H >= H_b}, branch-free.
  const V H = V(kR0) * z / (V(kR0) + z);
  V count(0.0);
  for (std::size_t b = 1; b < kNumLayers; ++b) {
    count = count + Select(H >= V(kBaseH_m[b]), V(1.0), V(0.0));
  }
  const IndexOf<V> ib = ToIndex(count);
  constexpr int kL = static_cast<int>(kNumLayers);
  const V Hb = GatherSmall(kBaseH_m.data(), kL, ib);
  const V Lb = GatherSmall(kLapse_K_per_m.data(), kL, ib);
  const V Tb = GatherSmall(kBaseT_K.data(), kL, ib);
  const V Pb = GatherSmall(kBaseP_Pa.data(), kL, ib);
  const V expo = GatherSmall(kPressureExponent.data(), kL, ib);

  const V dH = H - Hb;
  const V TM = Tb + Lb * dH;  // molecular-scale temperature [K]
  // Both pressure formulas are finite for every layer (expo = 0 where
  // L_b = 0, T_M > 0 always); the lane's layer picks one.
  // One Exp for both: P = P_b exp(expo ln(T_b/T_M)) or P_b exp(-g0 M0 dH/(R* T_b)).
  // Plain Log is enough here: the exponent's argument |ln(P/P_b)| < 3 carries
  // its 1-ulp error into a ~1e-16 relative error of P (no double-double pow).
  const V gradient_arg = expo * Log(Tb / TM);
  const V isothermal_arg = V(-kGMR) * dH / Tb;
  const V p = Pb * Exp(Select(Lb == V(0.0), isothermal_arg, gradient_arg));
  return {p, TM};
}

// Kinetic temperature T = T_M (M/M0), M/M0 interpolated linearly in z on the
// 0.5 km grid of Table 8 from 80 km; below 80 km s clamps to 0 and the ratio
// is exactly 1, T = T_M to the bit. That is also why the interpolation may be
// skipped when no lane is above 80 km: it would give every lane T_M * 1.
template <class V>
DTRAJ_HD V KineticTemperature(const V& z, const V& TM) {
  if (NoneOf(z > V(kMolarRatioZ0_m))) return TM;  // uniform, and bit-identical to the formula
  const V s = Clamp((z - V(kMolarRatioZ0_m)) / V(kMolarRatioStep_m), V(0.0),
                    V(static_cast<double>(kNumMolarRatioNodes - 1)));
  const IndexOf<V> im = ToIndex(Min(s, V(static_cast<double>(kNumMolarRatioNodes - 2))));
  const V frac = s - ToDouble(im);
  constexpr int kM = static_cast<int>(kNumMolarRatioNodes);
  const V m0 = GatherSmall(kMolarRatio.data(), kM, im);
  const V m1 = GatherSmall(kMolarRatio.data() + 1, kM - 1, im);  // node im + 1
  return TM * (m0 + frac * (m1 - m0));
}

// The air state from z (in range), P, T_M and rho: kinetic T, a and mu as
// the model defines them (see Us76Exact).
template <class V>
DTRAJ_HD AirState<V> AirFromMolecular(const V& z, const V& p, const V& TM, const V& rho) {
  const V T = KineticTemperature(z, TM);
  const V a = Sqrt(V(kGamma * kRstar / kM0) * TM);
  const V mu = V(kSutherlandBeta) * T * Sqrt(T) / (T + V(kSutherlandS));
  return {rho, p, T, a, mu};
}

}  // namespace us76

// US Standard Atmosphere 1976 at geometric altitude z_m [m], evaluated from
// its formulas (two transcendental calls per evaluation). This is the oracle
// and the source of the table that the kernels use (Us76 in
// kernel/atmosphere_us76_table.hpp, within 1e-10 of this).
//
// Valid for kUs76MinAltitude_m <= z_m <= kUs76MaxAltitude_m (-5 km .. 86 km).
// Outside that range (NaN included) the altitude is clamped to the range, the
// values returned are those at the bound, and *out_of_range is set true for
// that lane; the flag is only ever OR-ed in, never cleared, so one mask can
// collect a whole step. out_of_range may be null.
//
// Returns rho [kg/m^3], p [Pa], kinetic T [K], a [m/s], mu [Pa s].
//  * Density uses the molecular-scale temperature: rho = P M0 / (R* T_M).
//    US76 defines T_M = T M0 / M precisely so that the gas law and the
//    hydrostatic equation keep the constant M0; this is exact also from 80 to
//    86 km where M drops below M0 (using kinetic T with M0 would be off by
//    M/M0, up to 4.2e-4 at 86 km).
//  * Speed of sound, as US76 defines it (eq. 50), also from T_M:
//    a = sqrt(gamma R* T_M / M0).
//  * Viscosity is a transport property of the real gas, so Sutherland's law
//    uses the kinetic temperature: mu = beta_s T^1.5 / (T + S), with
//    T = T_M (M/M0) from 80 to 86 km (M/M0 of US76 Table 8, linear in z).
template <class V>
DTRAJ_HD AirState<V> Us76Exact(const V& z_m, MaskOf<V>* out_of_range) {
  namespace u = us76;
  const V z = u::ClampedAltitude(z_m, out_of_range);
  const u::MolecularState<V> m = u::ExactMolecular(z);
  return u::AirFromMolecular(z, m.p, m.TM, m.p * V(u::kM0 / u::kRstar) / m.TM);
}

}  // namespace dtraj
