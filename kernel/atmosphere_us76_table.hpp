// US Standard Atmosphere 1976 as the kernels evaluate it: a table in
// geometric altitude built once from the exact model (Us76Exact,
// kernel/atmosphere_us76.hpp) with piecewise Hermite interpolation, so that an
// evaluation costs a few multiply-adds instead of the model's log and exp
// (docs/physics.md §3). One lane-generic source for V = double and every
// SIMD lane type.
//
// What is tabulated, and why: P and rho with quintic Hermite pieces (value,
// first and second derivative at both ends; both vary like exp(-z / 6 km),
// and a quintic keeps 1e-12 at a 400 m spacing where a cubic would need
// ~50 m), T_M with cubic pieces (it is linear in geopotential altitude, so
// its fourth derivative in z is ~1e-21 K/m^4). T, a and mu follow from T_M
// exactly as in the exact model (one division for mu, two square roots).
// Every segment boundary is a node: sea level and the six inner layer bases,
// where the profile has kinks. Within a segment the nodes are uniform, so an
// interval is found by one multiplication.
//
// Error against Us76Exact (tests/kernel/atmosphere_test.cpp, 2e5 altitudes
// plus every node, layer base +- 1 mm and the range ends): see
// kUs76TableMaxRelErr below.
#pragma once

#include <array>
#include <cstddef>

#include "kernel/atmosphere_us76.hpp"
#include "kernel/interp.hpp"

namespace dtraj {

namespace us76 {

// Segments: [-5 km, 0], [0, z_1], [z_1, z_2], ..., [z_6, 86 km] with z_b the
// geometric altitude of layer base b; segment s > 0 lies in layer s - 1.
inline constexpr std::size_t kTableSegments = kNumLayers + 1;
inline constexpr double kTableStep_m = 400.0;  // the largest node spacing
// One row per interval: P (6 coefficients), rho (6), T_M (4), in powers of
// the local coordinate u in [0, 1].
inline constexpr std::size_t kTableRow = 16;
inline constexpr std::size_t kRowP = 0, kRowRho = 6, kRowTM = 12;

namespace table_detail {

constexpr std::array<double, kTableSegments + 1> SegmentBounds() {
  std::array<double, kTableSegments + 1> z{};
  z[0] = kUs76MinAltitude_m;
  z[1] = 0.0;
  for (std::size_t b = 1; b < kNumLayers; ++b) z[b + 1] = kR0 * kBaseH_m[b] / (kR0 - kBaseH_m[b]);
  z[kTableSegments] = kUs76MaxAltitude_m;
  return z;
}
inline constexpr std::array<double, kTableSegments + 1> kBounds_m = SegmentBounds();

constexpr std::size_t Intervals(std::size_t s) {
  const double len = kBounds_m[s + 1] - kBounds_m[s];
  const auto n = static_cast<std::size_t>(len / kTableStep_m);
  return static_cast<double>(n) * kTableStep_m < len ? n + 1 : n;
}
constexpr std::size_t TotalIntervals() {
  std::size_t n = 0;
  for (std::size_t s = 0; s < kTableSegments; ++s) n += Intervals(s);
  return n;
}

}  // namespace table_detail

inline constexpr std::size_t kTableIntervals = table_detail::TotalIntervals();

// Max relative error of the table against Us76Exact over rho, p, T, a and mu,
// as the test holds it (measured 4.1e-12, rho at 32.4 km; p 2.7e-12; T, a,
// mu below 1e-15; the requirement is 1e-10).
inline constexpr double kUs76TableMaxRelErr = 1e-11;

struct Table {
  // per segment: start [m], 1 / node spacing [1/m], first row, last interval
  // index (row counts as doubles: the kernel computes them in lane arithmetic)
  std::array<double, kTableSegments> z0_m{}, inv_h_per_m{}, first_row{}, last_interval{};
  alignas(64) std::array<double, kTableIntervals * kTableRow> rows{};
};

namespace table_detail {

// The ends of a piece at node z of layer b: values and scaled derivatives
// (d = h f', s = h^2 f'') of P and rho, value and d of T_M. Values from the
// exact model; derivatives from the model's equations in layer b (one-sided
// at a layer base: the piece's own layer): with H' = dH/dz = (r0/(r0+z))^2,
//   T_M' = L_b H',  (ln P)' = -g0 M0 H' / (R* T_M)  (hydrostatic),
//   ln rho = ln P - ln T_M + const.
struct Ends {
  long double p[3], rho[3], TM[2];
};

inline Ends EndsAt(double z_m, std::size_t b, double h_m) {
  const MolecularState<double> m = ExactMolecular(z_m);
  const long double z = z_m, h = h_m, TM = m.TM, p = m.p;
  const long double rho = m.p * (kM0 / kRstar) / m.TM;  // as Us76Exact rounds it
  const long double L = kLapse_K_per_m[b];
  const long double g = kR0 / (kR0 + z);
  const long double H1 = g * g;               // dH/dz
  const long double H2 = -2 * H1 / (kR0 + z);  // d2H/dz2
  const long double t1 = L * H1 / TM;          // (ln T_M)'
  const long double t2 = L * H2 / TM;          // T_M'' / T_M
  const long double a1 = -kGMR * H1 / TM;      // (ln P)'
  const long double a2 = -kGMR * H2 / TM - a1 * t1;  // (ln P)''
  const long double r1 = a1 - t1;                    // (ln rho)'
  const long double r2 = a2 - (t2 - t1 * t1);        // (ln rho)''
  return {{p, h * p * a1, h * h * p * (a1 * a1 + a2)},
          {rho, h * rho * r1, h * h * rho * (r1 * r1 + r2)},
          {TM, h * L * H1}};
}

inline void FillRow(const Ends& a, const Ends& c, double* row) {
  QuinticHermite(a.p[0], a.p[1], a.p[2], c.p[0], c.p[1], c.p[2], row + kRowP);
  QuinticHermite(a.rho[0], a.rho[1], a.rho[2], c.rho[0], c.rho[1], c.rho[2], row + kRowRho);
  CubicHermite(a.TM[0], a.TM[1], c.TM[0], c.TM[1], row + kRowTM);
}

inline Table Build() {
  Table t;
  std::size_t row = 0;
  for (std::size_t s = 0; s < kTableSegments; ++s) {
    const std::size_t b = s == 0 ? 0 : s - 1;
    const double lo = kBounds_m[s], hi = kBounds_m[s + 1];
    const std::size_t n = Intervals(s);
    const double h = (hi - lo) / static_cast<double>(n);
    t.z0_m[s] = lo;
    t.inv_h_per_m[s] = 1.0 / h;
    t.first_row[s] = static_cast<double>(row);
    t.last_interval[s] = static_cast<double>(n - 1);
    Ends left = EndsAt(lo, b, h);
    for (std::size_t i = 0; i < n; ++i, ++row) {
      const double z_right = i + 1 == n ? hi : lo + static_cast<double>(i + 1) * h;
      const Ends right = EndsAt(z_right, b, h);
      FillRow(left, right, t.rows.data() + row * kTableRow);
      left = right;
    }
  }
  return t;
}

}  // namespace table_detail

// The table, built on first use (thread-safe static initialization).
inline const Table& TheTable() {
  static const Table t = table_detail::Build();
  return t;
}

}  // namespace us76

// US76 at geometric altitude z_m [m] from the table: the kernels' atmosphere.
// Same contract as Us76Exact (range, clamping, *out_of_range OR-ed in, null
// allowed; rho, p, kinetic T, a, mu), within kUs76TableMaxRelErr of it.
template <class V>
DTRAJ_HD AirState<V> Us76(const V& z_m, MaskOf<V>* out_of_range) {
  namespace u = us76;
  const u::Table& tab = u::TheTable();
  const V z = u::ClampedAltitude(z_m, out_of_range);
  // segment s = #{s >= 1 : z >= z0[s]}, branch-free; then its interval
  V count(0.0);
  for (std::size_t s = 1; s < u::kTableSegments; ++s) count = count + Select(z >= V(tab.z0_m[s]), V(1.0), V(0.0));
  const IndexOf<V> is = ToIndex(count);
  constexpr int kS = static_cast<int>(u::kTableSegments);
  const V z0 = GatherSmall(tab.z0_m.data(), kS, is);
  const V t = (z - z0) * GatherSmall(tab.inv_h_per_m.data(), kS, is);  // >= 0: z >= z0
  const V i = Min(Floor(t), GatherSmall(tab.last_interval.data(), kS, is));
  const V x = t - i;  // in [0, 1] up to a rounding at the segment's top
  const V row = (GatherSmall(tab.first_row.data(), kS, is) + i) * V(static_cast<double>(u::kTableRow));
  V c[u::kTableRow];
  const double row0 = FirstLane(row);
  if (AllOf(row == V(row0))) {
    // lanes at one interval (a group's bodies within a few hundred metres of
    // each other, as they usually are): its coefficients broadcast, no transposes
    const double* r = tab.rows.data() + static_cast<std::size_t>(row0);
    for (std::size_t j = 0; j < u::kTableRow; ++j) c[j] = V(r[j]);
  } else {
    LoadRows8(tab.rows.data(), ToIndex(row), c);
    LoadRows8(tab.rows.data(), ToIndex(row + V(8.0)), c + 8);
  }
  const V p = Polynomial<6>(c + u::kRowP, x);
  const V rho = Polynomial<6>(c + u::kRowRho, x);
  const V TM = Polynomial<4>(c + u::kRowTM, x);
  return u::AirFromMolecular(z, p, TM, rho);
}

}  // namespace dtraj
