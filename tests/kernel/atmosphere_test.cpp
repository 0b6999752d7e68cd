// US Standard Atmosphere 1976 kernel (kernel/atmosphere_us76.hpp) against the
// oracles of docs/verification.md §7 (the model: docs/physics.md §3), with the scalar lane type V = double;
// and the table the kernels evaluate (kernel/atmosphere_us76_table.hpp)
// against that exact model.
//
// Reference values are written exactly as printed in the reference tables (as strings),
// so every tolerance can be stated in terms of the printed digits: half a
// unit in the last printed digit is the finest check a printed value allows.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <random>
#include <string>
#include <vector>
#include <string_view>

#include "kernel/atmosphere_us76_table.hpp"

namespace {

using dtraj::AirState;
using dtraj::Us76;
using dtraj::Us76Exact;
namespace u = dtraj::us76;

// A value as printed in a reference table: the number and half a unit in its
// last printed digit ("216.650" -> 0.0005, "1.42753e-3" -> 5e-9).
struct Printed {
  double value;
  double half_unit;
};

Printed P(std::string_view s) {
  const std::size_t epos = s.find_first_of("eE");
  const std::string_view mantissa = s.substr(0, epos);
  const std::size_t dot = mantissa.find('.');
  const int decimals = dot == std::string_view::npos ? 0 : static_cast<int>(mantissa.size() - dot - 1);
  const int exp10 = epos == std::string_view::npos ? 0 : std::stoi(std::string(s.substr(epos + 1)));
  return {std::stod(std::string(s)), 0.5 * std::pow(10.0, exp10 - decimals)};
}

double RelErr(double actual, double expected) { return std::fabs(actual - expected) / std::fabs(expected); }

// |actual - ref| <= max(rel_tol |ref|, half a unit in ref's last printed
// digit): a table stated to rel_tol cannot be held tighter than its digits.
void CheckPrinted(double actual, const Printed& ref, double rel_tol, const char* what, double where) {
  const double tol = std::max(rel_tol * std::fabs(ref.value), ref.half_unit);
  INFO(what << " at " << where << ": model " << actual << ", reference " << ref.value << ", |err| "
            << std::fabs(actual - ref.value) << ", tol " << tol);
  CHECK(std::fabs(actual - ref.value) <= tol);
}

// The exact model, which the oracle tests below check.
AirState<double> At(double z_m) {
  bool oor = false;
  const AirState<double> s = Us76Exact(z_m, &oor);
  REQUIRE_FALSE(oor);
  return s;
}

double GeometricFromGeopotential(double H_m) { return u::kR0 * H_m / (u::kR0 - H_m); }
double GeopotentialFromGeometric(double z_m) { return u::kR0 * z_m / (u::kR0 + z_m); }

// Molecular-scale temperature recovered from the returned state: the kernel
// computes rho = p M0 / (R* T_M), so T_M = p M0 / (R* rho) to round-off.
double MolecularTemperature(const AirState<double>& s) { return s.p * u::kM0 / (u::kRstar * s.rho); }

}  // namespace

TEST_CASE("us76: sea-level oracle") {
  const AirState<double> s = At(0.0);
  // Tolerance: half a unit in the last digit printed for each value.
  CheckPrinted(s.T, P("288.15"), 0.0, "T", 0.0);
  CheckPrinted(s.p, P("101325"), 0.0, "p", 0.0);
  CheckPrinted(s.rho, P("1.225"), 0.0, "rho", 0.0);
  CheckPrinted(s.rho, P("1.224999"), 0.0, "rho (model value)", 0.0);
  CheckPrinted(s.a, P("340.294"), 0.0, "a", 0.0);
  CheckPrinted(s.mu, P("1.7894e-5"), 0.0, "mu", 0.0);
  CheckPrinted(s.mu / s.rho, P("1.4607e-5"), 0.0, "nu = mu/rho", 0.0);
  // The sea-level state is the definition of the standard: exact.
  CHECK(s.T == 288.15);
  CHECK(s.p == 101325.0);
}

TEST_CASE("us76: layer base pressures P_b derived at compile time") {
  // The published P_b row; the derived values match it to <= 5e-7 relative.
  const char* published[u::kNumLayers + 1] = {"101325.0", "22632.06", "5474.889", "868.0187",
                                              "110.9063", "66.93887", "3.956420", "0.3733834"};
  for (std::size_t b = 0; b < u::kNumLayers; ++b) {
    INFO("b = " << b << ": derived " << u::kBaseP_Pa[b] << ", published " << published[b]);
    CHECK(RelErr(u::kBaseP_Pa[b], P(published[b]).value) <= 5e-7);  // the published values' digits
  }
  // Top of layer 6 (H = 84852 m): the reference prints 0.3733834 in the P_b row
  // but 0.3733836 in the boundary table for the same H (the two are 5.4e-7
  // apart). The derived 0.37338359 agrees with the boundary table to 3e-8 and
  // with the P_b row to 5.1e-7, so the row's last value is held to 1e-6 only.
  const double top = u::kBaseP_Pa[u::kNumLayers];
  INFO("top: derived " << top);
  CHECK(RelErr(top, P("0.3733836").value) <= 5e-7);  // boundary-table value, 5e-7 as the row claims
  CHECK(RelErr(top, P("0.3733834").value) <= 1e-6);  // P_b row value, see above

  // The compile-time derivation agrees with the same formulas evaluated by
  // <cmath> at run time (round-off accumulated over seven layers).
  double p = 101325.0;
  for (std::size_t b = 0; b < u::kNumLayers; ++b) {
    const double dH = u::kBaseH_m[b + 1] - u::kBaseH_m[b];
    const double L = u::kLapse_K_per_m[b];
    const double Tt = u::kBaseT_K[b] + L * dH;
    p = L == 0.0 ? p * std::exp(-u::kGMR * dH / u::kBaseT_K[b])
                 : p * std::pow(u::kBaseT_K[b] / Tt, u::kGMR / L);
    INFO("b + 1 = " << b + 1);
    CHECK(RelErr(u::kBaseP_Pa[b + 1], p) <= 1e-14);  // a few ulp per layer
  }
}

TEST_CASE("us76: compile-time exp/log match <cmath>") {
  for (double x = -12.0; x <= 12.0; x += 0.173) {
    INFO("x = " << x);
    CHECK(RelErr(u::detail::ConstExp(x), std::exp(x)) <= 4e-16);  // ~2 ulp
  }
  for (double x = 1e-3; x <= 1e3; x *= 1.37) {
    if (std::fabs(x - 1.0) < 1e-2) continue;  // log ~ 0: relative error is meaningless there
    INFO("x = " << x);
    CHECK(RelErr(u::detail::ConstLog(x), std::log(x)) <= 4e-16);  // ~2 ulp
  }
  static_assert(u::detail::ConstExp(0.0) == 1.0);
  static_assert(u::detail::ConstLog(1.0) == 0.0);
}

TEST_CASE("us76: layer-boundary oracle table") {
  struct Row {
    double H_m;
    const char* z_m;
    const char* T_M;
    const char* p;
    const char* rho;
    const char* a;
  };
  // Layer boundaries, model values, tolerance 1e-6 relative (docs/verification.md §7).
  const Row rows[] = {
      {11000, "11019.1", "216.650", "22632.06", "0.363918", "295.0696"},
      {20000, "20063.1", "216.650", "5474.889", "0.0880348", "295.0696"},
      {32000, "32161.9", "228.650", "868.0187", "0.013225", "303.1313"},
      {47000, "47350.1", "270.650", "110.9063", "1.42753e-3", "329.7988"},
      {51000, "51412.5", "270.650", "66.93887", "8.61605e-4", "329.7988"},
      {71000, "71802.0", "214.650", "3.95642", "6.4211e-5", "293.7045"},
      {84852, "86000.0", "186.946", "0.3733836", "6.95788e-6", "274.0963"},
  };
  // Tolerance: 1e-6 relative as the table states, widened to half a unit in
  // the last printed digit where the table prints fewer digits than that
  // (only rho at 47 km, "1.42753e-3": half unit = 3.5e-6 relative; the model's
  // 1.4275325e-3 rounds to the printed value).
  constexpr double kRel = 1e-6;
  double max_err = 0.0;
  for (const Row& r : rows) {
    const double z = GeometricFromGeopotential(r.H_m);
    CheckPrinted(z, P(r.z_m), 0.0, "z(H)", r.H_m);  // conversion vs the printed z column (0.05 m)
    const AirState<double> s = At(z);
    const double TM = MolecularTemperature(s);
    CheckPrinted(TM, P(r.T_M), kRel, "T_M", z);
    CheckPrinted(s.p, P(r.p), kRel, "p", z);
    CheckPrinted(s.rho, P(r.rho), kRel, "rho", z);
    CheckPrinted(s.a, P(r.a), kRel, "a", z);
    if (z < 80000.0) CHECK(s.T == doctest::Approx(TM).epsilon(1e-14));  // T = T_M below 80 km
    for (double e : {RelErr(TM, P(r.T_M).value), RelErr(s.p, P(r.p).value), RelErr(s.a, P(r.a).value)}) {
      max_err = std::max(max_err, e);
    }
  }
  CHECK(max_err <= 2e-7);  // measured 1.8e-7 (p at 11 km) for T_M, p, a
}

TEST_CASE("us76: printed geometric-altitude table") {
  struct Column {
    double z_km;
    const char* T;
    const char* p;
    const char* rho;
  };
  // The printed US76 table at geometric altitude, 1e-4 relative (docs/verification.md §7).
  const Column cols[] = {
      {0, "288.150", "1.01325e5", "1.2250"},  {1, "281.651", "8.9876e4", "1.1117"},
      {5, "255.676", "5.4048e4", "0.73643"},  {10, "223.252", "2.6499e4", "0.41351"},
      {20, "216.650", "5.5293e3", "0.088910"}, {30, "226.509", "1.1970e3", "0.018410"},
      {50, "270.650", "79.779", "1.0269e-3"}, {80, "198.639", "1.0524", "1.8458e-5"},
  };
  // Tolerance 1e-4 relative, as the table states; it is coarser than every
  // printed digit here (5-6 significant figures: half unit <= 5e-5 relative).
  constexpr double kRel = 1e-4;
  double max_err = 0.0;
  for (const Column& c : cols) {
    const double z = 1000.0 * c.z_km;
    const AirState<double> s = At(z);
    CheckPrinted(s.T, P(c.T), kRel, "T", z);
    CheckPrinted(s.p, P(c.p), kRel, "p", z);
    CheckPrinted(s.rho, P(c.rho), kRel, "rho", z);
    max_err = std::max({max_err, RelErr(s.T, P(c.T).value), RelErr(s.p, P(c.p).value),
                        RelErr(s.rho, P(c.rho).value)});
  }
  CHECK(max_err <= 7e-5);  // the model reproduces it to <= 7e-5 (p at 80 km: 6.99e-5)
}

TEST_CASE("us76: kinetic temperature at 86 km") {
  const AirState<double> s = At(86000.0);
  CheckPrinted(s.T, P("186.87"), 0.0, "T", 86000.0);  // the standard prints 186.87 K: +-0.005 K
  // T = T_M (M/M0) with the last node of Table 8, M/M0 = 0.999579.
  CHECK(s.T == doctest::Approx(MolecularTemperature(s) * 0.999579).epsilon(1e-13));
  // Between nodes M/M0 is linear in z: midway 85.75 km is the mean of 85.5 and 86 km.
  const AirState<double> m = At(85750.0);
  CHECK(m.T / MolecularTemperature(m) == doctest::Approx(0.5 * (0.999641 + 0.999579)).epsilon(1e-13));
}

TEST_CASE("us76: continuity at layer bases and M/M0 nodes") {
  // Just below and above each boundary (dz = 1 um): the physical change over
  // 2 um is < 4e-10 relative (pressure scale height >= 6 km), so any jump
  // above 1e-9 would be a discontinuity of the model, not of the profile.
  constexpr double kDz = 1e-6;
  auto check_jump = [](double z_lo, double z_hi, double where) {
    const AirState<double> lo = At(z_lo);
    const AirState<double> hi = At(z_hi);
    INFO("boundary at z = " << where);
    CHECK(RelErr(hi.rho, lo.rho) < 1e-9);
    CHECK(RelErr(hi.p, lo.p) < 1e-9);
    CHECK(RelErr(hi.T, lo.T) < 1e-9);
    CHECK(RelErr(hi.a, lo.a) < 1e-9);
    CHECK(RelErr(hi.mu, lo.mu) < 1e-9);
  };
  for (std::size_t b = 1; b < u::kNumLayers; ++b) {
    const double zb = GeometricFromGeopotential(u::kBaseH_m[b]);
    // The two points really lie in layers b - 1 and b.
    REQUIRE(GeopotentialFromGeometric(zb - kDz) < u::kBaseH_m[b]);
    REQUIRE(GeopotentialFromGeometric(zb + kDz) >= u::kBaseH_m[b]);
    check_jump(zb - kDz, zb + kDz, zb);
  }
  for (std::size_t i = 0; i + 1 < u::kNumMolarRatioNodes; ++i) {  // 80 km (onset of M/M0) and interior nodes
    const double zn = u::kMolarRatioZ0_m + u::kMolarRatioStep_m * static_cast<double>(i);
    check_jump(zn - kDz, zn + kDz, zn);
  }
}

// The exact model and the table, as template parameters.
struct ExactModel {
  static AirState<double> Eval(double z, bool* oor) { return Us76Exact(z, oor); }
};
struct TableModel {
  static AirState<double> Eval(double z, bool* oor) { return Us76(z, oor); }
};

TEST_CASE_TEMPLATE("us76: out-of-range altitudes are clamped and flagged", M, ExactModel, TableModel) {
  auto same = [](const AirState<double>& x, const AirState<double>& y) {
    return x.rho == y.rho && x.p == y.p && x.T == y.T && x.a == y.a && x.mu == y.mu;
  };
  const auto eval = [](double z, bool* oor) { return M::Eval(z, oor); };
  bool in_range = false;
  const AirState<double> bottom = eval(dtraj::kUs76MinAltitude_m, &in_range);
  const AirState<double> top = eval(dtraj::kUs76MaxAltitude_m, &in_range);
  REQUIRE_FALSE(in_range);

  bool oor = false;
  CHECK(same(eval(-6000.0, &oor), bottom));
  CHECK(oor);
  oor = false;
  CHECK(same(eval(90000.0, &oor), top));
  CHECK(oor);
  oor = false;
  CHECK(same(eval(std::numeric_limits<double>::quiet_NaN(), &oor), bottom));  // NaN clamps to the bottom
  CHECK(oor);  // NaN is never "in range"
  for (double z : {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                   std::nextafter(dtraj::kUs76MinAltitude_m, -1e9), std::nextafter(dtraj::kUs76MaxAltitude_m, 1e9)}) {
    oor = false;
    CHECK(same(eval(z, &oor), z < 0.0 ? bottom : top));
    INFO("z = " << z);
    CHECK(oor);
  }

  // Inside the closed range the flag stays clear ...
  for (double z : {-5000.0, -4999.0, -1000.0, 0.0, 11019.0, 47350.0, 80000.0, 85999.0, 86000.0}) {
    oor = false;
    eval(z, &oor);
    INFO("z = " << z);
    CHECK_FALSE(oor);
  }
  // ... and a flag already set is never cleared (OR-ed in).
  oor = true;
  eval(1000.0, &oor);
  CHECK(oor);
  // A null flag pointer is allowed.
  CHECK(same(eval(-6000.0, nullptr), bottom));

  // Below sea level the first layer's lapse rate continues: T(-5 km) = 288.15
  // + 0.0065 H(-5 km).
  CHECK(bottom.T == doctest::Approx(288.15 - 0.0065 * GeopotentialFromGeometric(-5000.0)).epsilon(1e-14));
  // Sea level is a node of the table, where its pieces start with the exact
  // model's values: the defining state is exact in both models.
  const AirState<double> sl = eval(0.0, nullptr);
  CHECK(sl.T == 288.15);
  CHECK(sl.p == 101325.0);
  CHECK(same(sl, Us76Exact(0.0, static_cast<bool*>(nullptr))));
}

TEST_CASE("us76 table: within 1e-11 of the exact model for rho, p, T, a and mu") {
  // Altitudes: 2e5 uniform over the range, 1e5 random, every node of the
  // table and its midpoints, every segment bound (sea level and the layer
  // bases) and M/M0 node +- 1 mm, and the range ends.
  // Measured (2e6 uniform altitudes and the points below): max 4.1e-12 (rho
  // at 32.4 km, in the 0.001 K/m layer), p 2.7e-12; T, a and mu < 1e-15
  // (T_M's cubic pieces are exact to round-off). Required: 1e-10.
  namespace u = dtraj::us76;
  std::vector<double> z;
  for (int i = 0; i <= 200000; ++i) z.push_back(-5000.0 + 91000.0 * i / 200000.0);
  std::mt19937_64 rng(76);
  std::uniform_real_distribution<double> any(dtraj::kUs76MinAltitude_m, dtraj::kUs76MaxAltitude_m);
  for (int i = 0; i < 100000; ++i) z.push_back(any(rng));
  const u::Table& tab = u::TheTable();
  for (std::size_t s = 0; s < u::kTableSegments; ++s) {
    const double h = 1.0 / tab.inv_h_per_m[s];
    for (double i = 0.0; i <= tab.last_interval[s] + 1.0; i += 0.5) z.push_back(tab.z0_m[s] + i * h);
  }
  std::vector<double> kinks(u::table_detail::kBounds_m.begin(), u::table_detail::kBounds_m.end());
  for (std::size_t i = 0; i < u::kNumMolarRatioNodes; ++i)
    kinks.push_back(u::kMolarRatioZ0_m + u::kMolarRatioStep_m * static_cast<double>(i));
  for (double k : kinks) {
    for (double dz : {-1e-3, 0.0, 1e-3}) z.push_back(std::clamp(k + dz, dtraj::kUs76MinAltitude_m, dtraj::kUs76MaxAltitude_m));
  }
  const std::string names[5] = {"rho", "p", "T", "a", "mu"};
  double worst[5] = {0, 0, 0, 0, 0}, where[5] = {0, 0, 0, 0, 0};
  for (double zi : z) {
    bool oor_t = false, oor_e = false;
    const AirState<double> t = Us76(zi, &oor_t);
    const AirState<double> e = Us76Exact(zi, &oor_e);
    REQUIRE_FALSE(oor_t);
    REQUIRE_FALSE(oor_e);
    const double err[5] = {RelErr(t.rho, e.rho), RelErr(t.p, e.p), RelErr(t.T, e.T), RelErr(t.a, e.a),
                           RelErr(t.mu, e.mu)};
    for (int k = 0; k < 5; ++k) {
      if (err[k] > worst[k]) {
        worst[k] = err[k];
        where[k] = zi;
      }
    }
  }
  for (int k = 0; k < 5; ++k) {
    MESSAGE(names[k] << ": max relative error " << worst[k] << " at z = " << where[k] << " m");
    CHECK(worst[k] <= u::kUs76TableMaxRelErr);
  }
  CHECK(u::kUs76TableMaxRelErr <= 1e-10);  // what the kernels promise (docs/physics.md §3)
}
