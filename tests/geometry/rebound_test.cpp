// Rebound models (docs/physics.md §8): Thornton's e(V) and yield velocity against the
// oracle tables, the generic point-mass rules, the rigid-body impulse of docs/physics.md §8.4,
// and the SIMD instantiations against the scalar oracle bit for bit.
#include "geometry/rebound.hpp"

#include <doctest/doctest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <vector>

#include "support/native_lanes.hpp"

namespace dtraj {
namespace {

bool Same(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }
bool Same(const Vec3<double>& a, const Vec3<double>& b) { return Same(a.x, b.x) && Same(a.y, b.y) && Same(a.z, b.z); }
double Dist(const Vec3<double>& a, const Vec3<double>& b) { return Norm(a - b); }

// Steel of the V_y values of docs/verification.md §9: E = 210 GPa, nu = 0.3, rho = 7850 for
// body and plate alike (the rows' own E, nu, rho differ for some grades, but the
// column is computed with these; e.g. 52100 with rho = 7810 gives 0.768).
ThorntonMaterials Steel(double Y_Pa) {
  ThorntonMaterials m;
  m.E_body_Pa = 210e9;
  m.nu_body = 0.3;
  m.rho_body_kg_m3 = 7850.0;
  m.E_surface_Pa = 210e9;
  m.nu_surface = 0.3;
  m.yield_stress_Pa = Y_Pa;
  return m;
}

// --- Thornton e(V) and V_y ------------------------------------------------------

TEST_CASE("rebound: Thornton e(V/V_y) equals the closed-form table of docs/physics.md §8.3 to 1e-6") {
  struct Row { double ratio, e; };
  const Row rows[] = {{1.0, 1.000000},   {1.5, 0.971239},  {2.0, 0.930626},  {5.0, 0.773337},
                      {10.0, 0.658558},  {30.0, 0.504389}, {100.0, 0.374299}, {1000.0, 0.210701}};
  for (const double v_y : {1.0, 0.0102, 0.766}) {
    for (const Row& row : rows) {
      CAPTURE(v_y);
      CAPTURE(row.ratio);
      CHECK(std::fabs(ThorntonRestitution(row.ratio * v_y, v_y) - row.e) <= 1e-6);
    }
  }
  // elastic below V_y, including rest; e decreases monotonically above it
  CHECK(ThorntonRestitution(0.0, 0.1) == 1.0);
  CHECK(ThorntonRestitution(0.05, 0.1) == 1.0);
  CHECK(ThorntonRestitution(0.1, 0.1) == 1.0);
  double prev = 1.0;
  for (double ratio = 1.001; ratio < 1e7; ratio *= 1.07) {
    const double e = ThorntonRestitution(ratio, 1.0);
    CHECK(e < prev);
    CHECK(e > 0.0);
    prev = e;
  }
  // continuous at V_y
  CHECK(std::fabs(ThorntonRestitution(1.0 + 1e-9, 1.0) - 1.0) < 1e-6);
  CHECK(ThorntonRestitution(INFINITY, 1.0) == 0.0);
}

TEST_CASE("rebound: Thornton e -> 1.18499 r^(1/4) for V >> V_y") {
  // the constant: sqrt(6 sqrt3/5) (1/(2 sqrt(6/5)))^(1/4) = 1.1849930
  const double c = std::sqrt(6.0 * std::sqrt(3.0) / 5.0) * std::sqrt(std::sqrt(1.0 / (2.0 * std::sqrt(1.2))));
  CHECK(std::fabs(c - 1.18499) < 5e-6);
  // the next term is relative -r/(8 sqrt(6/5)) ~ -0.11 r
  for (const double r : {1e-6, 1e-8, 1e-10, 1e-12}) {
    const double e = ThorntonRestitution(1.0 / r, 1.0);
    CAPTURE(r);
    CHECK(std::fabs(e / (c * std::sqrt(std::sqrt(r))) - 1.0) <= 0.12 * r + 1e-14);
    CHECK(std::fabs(e / (1.18499 * std::sqrt(std::sqrt(r))) - 1.0) <= 5e-6);
  }
}

TEST_CASE("rebound: Thornton yield velocity of structural and bearing steels, to the digits given") {
  struct Row { const char* name; double Y_Pa, v_y, half_digit; };
  const Row rows[] = {
      {"S235", 235e6, 0.0036, 0.00005},          {"S355", 355e6, 0.0102, 0.00005},
      {"stainless 304", 215e6, 0.0029, 0.00005},  // given as "about 0.0029"
      {"AISI 4340", 1000e6, 0.1355, 0.00005},    {"AISI 52100", 2000e6, 0.766, 0.0005}};
  for (const Row& row : rows) {
    CAPTURE(row.name);
    const ReboundModel m = MakeThorntonRebound(Steel(row.Y_Pa));
    CHECK(m.kind == ReboundKind::kThornton);
    CHECK(m.p_y_Pa == 1.6 * row.Y_Pa);
    CHECK(std::fabs(m.v_yield_m_s - row.v_y) <= row.half_digit);
    CHECK(m.v_yield_m_s == ThorntonYieldVelocity(210e9, 0.3, 210e9, 0.3, 7850.0, 1.6 * row.Y_Pa));
  }
  // E* = 1.1538e11 Pa for this steel; V_y = 1.5605 sqrt(p_y^5/(E*^4 rho*))
  const double E_star = 210e9 / (2.0 * (1.0 - 0.09));
  CHECK(std::fabs(E_star / 1.1538e11 - 1.0) < 5e-5);
  const double p_y = 1.6 * 355e6;
  const double v_y = ThorntonYieldVelocity(210e9, 0.3, 210e9, 0.3, 7850.0, p_y);
  CHECK(std::fabs(v_y / (1.5605 * std::sqrt(std::pow(p_y, 5) / (std::pow(E_star, 4) * 7850.0))) - 1.0) < 5e-5);
  // with p_y = 1.6 Y: rho V_y^2 / Y = 25.5 (Y/E*)^4 (exactly pi^4/40 1.6^5 = 25.535)
  const double Y = 355e6;
  CHECK(std::fabs(7850.0 * v_y * v_y / Y / std::pow(Y / E_star, 4) - 25.535) < 5e-3);
  // rho* = 4 rho (two identical spheres) halves V_y
  CHECK(std::fabs(ThorntonYieldVelocity(210e9, 0.3, 210e9, 0.3, 4.0 * 7850.0, p_y) / v_y - 0.5) < 1e-15);
  // a rigid surface: 1/E* = (1 - nu^2)/E of the body alone
  const double v_rigid = ThorntonYieldVelocity(210e9, 0.3, 1e300, 0.3, 7850.0, p_y);
  CHECK(std::fabs(v_rigid / v_y - 0.25) < 1e-12);  // E* doubles: V_y / 2^2
}

TEST_CASE("rebound: Thornton e(V) of steel on steel, the reference rows to 0.001") {
  const double speeds[] = {0.1, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0};
  const double e_hard[] = {1.000, 0.826, 0.707, 0.600, 0.479, 0.404, 0.340, 0.270};  // Y = 1 GPa
  const double e_s355[] = {0.661, 0.447, 0.376, 0.316, 0.252, 0.212, 0.178, 0.142};
  const ReboundModel hard = MakeThorntonRebound(Steel(1e9));
  const ReboundModel s355 = MakeThorntonRebound(Steel(355e6));
  for (int i = 0; i < 8; ++i) {
    CAPTURE(speeds[i]);
    CHECK(std::fabs(RestitutionOf(hard, speeds[i]) - e_hard[i]) <= 0.001);
    CHECK(std::fabs(RestitutionOf(s355, speeds[i]) - e_s355[i]) <= 0.001);
  }
}

TEST_CASE("rebound: p_y given directly, the sensitivity rows (mild steel, Y = 250 MPa)") {
  struct Row { double p_y, v_y, dv_y, e1, e3, e10; };
  const Row rows[] = {{1.6 * 250e6, 0.0042, 0.00005, 0.302, 0.230, 0.170},
                      {3.0 * 250e6, 0.0204, 0.00005, 0.447, 0.340, 0.252},
                      {6.0 * 250e6, 0.115, 0.0005, 0.681, 0.522, 0.388}};
  for (const Row& row : rows) {
    CAPTURE(row.p_y);
    ThorntonMaterials mat = Steel(250e6);
    mat.p_y_Pa = row.p_y;  // overrides 1.6 Y
    const ReboundModel m = MakeThorntonRebound(mat);
    CHECK(m.p_y_Pa == row.p_y);
    CHECK(std::fabs(m.v_yield_m_s - row.v_y) <= row.dv_y);
    CHECK(std::fabs(RestitutionOf(m, 1.0) - row.e1) <= 0.001);
    CHECK(std::fabs(RestitutionOf(m, 3.0) - row.e3) <= 0.001);
    CHECK(std::fabs(RestitutionOf(m, 10.0) - row.e10) <= 0.001);
  }
}

TEST_CASE("rebound: set-up rejects invalid models") {
  CHECK_THROWS_AS(MakeGenericRebound(-0.1), std::invalid_argument);
  CHECK_THROWS_AS(MakeGenericRebound(1.1), std::invalid_argument);
  CHECK_THROWS_AS(MakeGenericRebound(NAN), std::invalid_argument);
  ReboundOptions o;
  o.tangential = {.rule = TangentialRule::kRestitution, .e_t = 1.5};
  CHECK_THROWS_AS(MakeGenericRebound(0.5, o), std::invalid_argument);
  o.tangential = {.rule = TangentialRule::kCoulomb, .mu = -0.2};
  CHECK_THROWS_AS(MakeGenericRebound(0.5, o), std::invalid_argument);
  o.tangential = {.rule = TangentialRule::kCoulomb, .mu = INFINITY};
  CHECK_THROWS_AS(MakeGenericRebound(0.5, o), std::invalid_argument);
  o = {};
  o.v_rest_m_s = -1.0;
  CHECK_THROWS_AS(MakeGenericRebound(0.5, o), std::invalid_argument);
  o = {};
  o.rates = {.rule = RateRule::kScale, .factor = NAN};
  CHECK_THROWS_AS(MakeGenericRebound(0.5, o), std::invalid_argument);
  // the factor is ignored unless the rule scales
  o.rates.rule = RateRule::kKeep;
  CHECK_NOTHROW(MakeGenericRebound(0.5, o));

  ThorntonMaterials mat = Steel(0.0);
  CHECK_THROWS_AS(MakeThorntonRebound(mat), std::invalid_argument);  // neither Y nor p_y
  mat = Steel(-1e6);
  CHECK_THROWS_AS(MakeThorntonRebound(mat), std::invalid_argument);
  mat = Steel(355e6);
  mat.E_surface_Pa = 0.0;
  CHECK_THROWS_AS(MakeThorntonRebound(mat), std::invalid_argument);
  mat = Steel(355e6);
  mat.nu_body = 0.6;
  CHECK_THROWS_AS(MakeThorntonRebound(mat), std::invalid_argument);
  mat = Steel(355e6);
  mat.rho_body_kg_m3 = NAN;
  CHECK_THROWS_AS(MakeThorntonRebound(mat), std::invalid_argument);
  mat = Steel(355e6);
  mat.p_y_Pa = -5.0;
  CHECK_THROWS_AS(MakeThorntonRebound(mat), std::invalid_argument);
  CHECK_THROWS_AS(ThorntonYieldVelocity(210e9, 0.3, 210e9, 0.3, 7850.0, 0.0), std::invalid_argument);
  try {
    MakeGenericRebound(2.0);
    FAIL("no throw");
  } catch (const std::invalid_argument& ex) {
    CHECK(std::string(ex.what()).find("e_n") != std::string::npos);
  }
}

// --- the point-mass rebound ---------------------------------------------------------

const Vec3<double> kUp{0.0, 0.0, 1.0};
const Vec3<double> kZero3{0.0, 0.0, 0.0};

TEST_CASE("rebound: generic normal bounce v_n' = -e v_n") {
  for (const double e_n : {0.0, 0.3, 0.8, 1.0}) {
    const ReboundModel m = MakeGenericRebound(e_n);
    const ReboundResult<double> r = Rebound(m, Vec3<double>{0.0, 0.0, -7.0}, kZero3, kUp, 2.0);
    CHECK(r.hit);
    CHECK(r.e == e_n);
    CHECK(r.normal_speed == 7.0);
    CHECK(Same(r.v_W, Vec3<double>{0.0, 0.0, e_n * 7.0}));
  }
  // any orientation of the surface
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g;
  for (int i = 0; i < 200; ++i) {
    Vec3<double> n{g(rng), g(rng), g(rng)};
    n = (1.0 / Norm(n)) * n;
    const Vec3<double> v{g(rng), g(rng), g(rng)};
    const double v_n = Dot(v, n);
    const ReboundResult<double> r = Rebound(MakeGenericRebound(0.6), v, kZero3, n, 1.0);
    if (v_n < 0.0) {
      CHECK(r.hit);
      CHECK(std::fabs(Dot(r.v_W, n) + 0.6 * v_n) < 1e-14);
      CHECK(Dist(r.v_W - Dot(r.v_W, n) * n, v - v_n * n) < 1e-14);
    } else {
      CHECK_FALSE(r.hit);
    }
  }
}

TEST_CASE("rebound: oblique bounce keeps v_t exactly without friction; e_t scales it") {
  const Vec3<double> v{3.25, -1.5, -4.0};
  const ReboundModel keep = MakeGenericRebound(0.5);
  ReboundResult<double> r = Rebound(keep, v, kZero3, kUp, 1.0);
  CHECK(Same(r.v_W, Vec3<double>{3.25, -1.5, 2.0}));
  // normals along the other axes, either sign
  r = Rebound(keep, Vec3<double>{-4.0, 3.25, -1.5}, kZero3, Vec3<double>{1.0, 0.0, 0.0}, 1.0);
  CHECK(Same(r.v_W, Vec3<double>{2.0, 3.25, -1.5}));
  r = Rebound(keep, Vec3<double>{3.25, 4.0, -1.5}, kZero3, Vec3<double>{0.0, -1.0, 0.0}, 1.0);
  CHECK(Same(r.v_W, Vec3<double>{3.25, -2.0, -1.5}));

  ReboundOptions o;
  o.tangential = {.rule = TangentialRule::kRestitution, .e_t = 0.75};
  r = Rebound(MakeGenericRebound(0.5, o), v, kZero3, kUp, 1.0);
  CHECK(Same(r.v_W, Vec3<double>{0.75 * 3.25, 0.75 * -1.5, 2.0}));
  // Thornton: the same tangential rules, the normal part by e(|v_n|)
  const ReboundModel th = MakeThorntonRebound(Steel(355e6));
  r = Rebound(th, v, kZero3, kUp, 1.0);
  CHECK(r.e == ThorntonRestitution(4.0, th.v_yield_m_s));
  CHECK(Same(r.v_W, Vec3<double>{3.25, -1.5, 4.0 * r.e}));
}

TEST_CASE("rebound: Coulomb friction reduces the tangential speed and never reverses it") {
  ReboundOptions o;
  o.tangential = {.rule = TangentialRule::kCoulomb, .mu = 0.2};
  const ReboundModel m = MakeGenericRebound(0.5, o);
  // sliding: |v_t| = 5 > mu (1 + e) |v_n| = 0.2 * 1.5 * 4 = 1.2
  ReboundResult<double> r = Rebound(m, Vec3<double>{3.0, 4.0, -4.0}, kZero3, kUp, 1.0);
  CHECK(std::fabs(r.v_W.x - 3.0 * (3.8 / 5.0)) < 1e-15);
  CHECK(std::fabs(r.v_W.y - 4.0 * (3.8 / 5.0)) < 1e-15);
  CHECK(r.v_W.z == 2.0);
  // the slide stops: |v_t| = 0.5 < 1.2
  r = Rebound(m, Vec3<double>{0.3, -0.4, -4.0}, kZero3, kUp, 1.0);
  CHECK(Same(r.v_W, Vec3<double>{0.0, 0.0, 2.0}));
  // no tangential velocity at all, and mu = 0: exact
  r = Rebound(m, Vec3<double>{0.0, 0.0, -4.0}, kZero3, kUp, 1.0);
  CHECK(Same(r.v_W, Vec3<double>{0.0, 0.0, 2.0}));
  o.tangential.mu = 0.0;
  r = Rebound(MakeGenericRebound(0.5, o), Vec3<double>{3.25, -1.5, -4.0}, kZero3, kUp, 1.0);
  CHECK(Same(r.v_W, Vec3<double>{3.25, -1.5, 2.0}));

  // random: |v_t'| = max(0, |v_t| - mu (1 + e)|v_n|), along v_t
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int stopped = 0, sliding = 0;
  for (int i = 0; i < 2000; ++i) {
    o.tangential.mu = 2.0 * u(rng);
    const double e_n = u(rng);
    const ReboundModel mi = MakeGenericRebound(e_n, o);
    Vec3<double> n{g(rng), g(rng), g(rng)};
    n = (1.0 / Norm(n)) * n;
    const Vec3<double> v{g(rng), g(rng), g(rng)};
    const double v_n = Dot(v, n);
    if (v_n >= 0.0) continue;
    r = Rebound(mi, v, kZero3, n, 1.0);
    const Vec3<double> v_t = v - v_n * n;
    const Vec3<double> v_t_out = r.v_W - Dot(r.v_W, n) * n;
    const double expect = std::fmax(0.0, Norm(v_t) - o.tangential.mu * (1.0 + e_n) * -v_n);
    CHECK(std::fabs(Norm(v_t_out) - expect) < 1e-13);
    CHECK(Norm(v_t_out) <= Norm(v_t) + 1e-15);
    if (expect > 0.0) CHECK(Dot(v_t_out, v_t) > 0.0);  // never reversed
    CHECK(Norm(Cross(v_t_out, v_t)) <= 1e-13 * (1.0 + Norm(v_t) * Norm(v_t)));
    CHECK(std::fabs(Dot(r.v_W, n) + e_n * v_n) < 1e-14);
    (expect == 0.0 ? stopped : sliding)++;
  }
  CHECK(stopped > 100);
  CHECK(sliding > 100);
}

TEST_CASE("rebound: a body leaving or grazing the surface is untouched") {
  ReboundOptions o;
  o.tangential = {.rule = TangentialRule::kCoulomb, .mu = 0.4};
  o.rates = {.rule = RateRule::kZero};
  for (const ReboundModel& m : {MakeGenericRebound(0.5, o), MakeThorntonRebound(Steel(355e6), o)}) {
    const Vec3<double> w{1.0, -2.0, 3.0};
    for (const Vec3<double> v : {Vec3<double>{3.0, 1.0, 4.0}, Vec3<double>{3.0, 1.0, 0.0}, Vec3<double>{0.0, 0.0, 0.0},
                                 Vec3<double>{3.0, 1.0, -0.0}, Vec3<double>{NAN, 1.0, -1.0}}) {
      const ReboundResult<double> r = Rebound(m, v, w, kUp, 1.0);
      CHECK_FALSE(r.hit);
      CHECK_FALSE(r.at_rest);
      CHECK(r.normal_speed == 0.0);
      CHECK(Same(r.v_W, v));
      CHECK(Same(r.w_B, w));
    }
  }
}

TEST_CASE("rebound: the rest threshold") {
  const ReboundModel m = MakeGenericRebound(0.5);  // v_rest = 0.05 m/s by default
  CHECK(m.v_rest_m_s == 0.05);
  ReboundResult<double> r = Rebound(m, Vec3<double>{1.0, 0.0, -0.09}, kZero3, kUp, 1.0);
  CHECK(r.hit);
  CHECK(r.at_rest);  // outgoing 0.045 m/s
  r = Rebound(m, Vec3<double>{1.0, 0.0, -0.11}, kZero3, kUp, 1.0);
  CHECK_FALSE(r.at_rest);  // outgoing 0.055 m/s
  // a plastic surface (e = 0) stops every bounce; a zero threshold none
  CHECK(Rebound(MakeGenericRebound(0.0), Vec3<double>{0.0, 0.0, -50.0}, kZero3, kUp, 1.0).at_rest);
  ReboundOptions o;
  o.v_rest_m_s = 0.0;
  CHECK_FALSE(Rebound(MakeGenericRebound(0.0, o), Vec3<double>{0.0, 0.0, -50.0}, kZero3, kUp, 1.0).at_rest);
  o.v_rest_m_s = 1.0;
  r = Rebound(MakeThorntonRebound(Steel(355e6), o), Vec3<double>{0.0, 0.0, -2.0}, kZero3, kUp, 1.0);
  CHECK(std::fabs(r.e - 0.316) < 0.001);
  CHECK(r.at_rest);  // outgoing 2 m/s * 0.316
}

TEST_CASE("rebound: body-rate rules") {
  const Vec3<double> v{1.0, 2.0, -3.0};
  const Vec3<double> w{4.0, -5.0, 6.5};
  ReboundOptions o;
  CHECK(Same(Rebound(MakeGenericRebound(0.5, o), v, w, kUp, 1.0).w_B, w));
  o.rates = {.rule = RateRule::kZero};
  CHECK(Same(Rebound(MakeGenericRebound(0.5, o), v, w, kUp, 1.0).w_B, kZero3));
  o.rates = {.rule = RateRule::kScale, .factor = 0.25};
  CHECK(Same(Rebound(MakeGenericRebound(0.5, o), v, w, kUp, 1.0).w_B, Vec3<double>{1.0, -1.25, 1.625}));
  // no bounce: the rule does not apply
  CHECK(Same(Rebound(MakeGenericRebound(0.5, o), Vec3<double>{1.0, 2.0, 3.0}, w, kUp, 1.0).w_B, w));
}

TEST_CASE("rebound: a dropped ball's bounce heights fall by e^2 until it comes to rest") {
  // ballistic flights between bounces, in closed form: apex height h = v^2/(2 g)
  const ReboundModel m = MakeGenericRebound(0.8);
  double v_up = std::sqrt(2.0 * kStandardGravity * 10.0);  // dropped from 10 m
  double h = 10.0;
  int bounces = 0;
  for (; bounces < 1000; ++bounces) {
    const ReboundResult<double> r = Rebound(m, Vec3<double>{0.0, 0.0, -v_up}, kZero3, kUp, 1.0);
    REQUIRE(r.hit);
    const double h_next = r.v_W.z * r.v_W.z / (2.0 * kStandardGravity);
    CHECK(std::fabs(h_next / h - 0.64) < 1e-12);
    h = h_next;
    v_up = r.v_W.z;
    if (r.at_rest) break;
  }
  // comes to rest at the first bounce k with 0.8^k sqrt(2 g 10) < 0.05: k = 26
  CHECK(bounces + 1 == 26);
  CHECK(std::pow(0.8, 26) * std::sqrt(2.0 * kStandardGravity * 10.0) < 0.05);
  CHECK(std::pow(0.8, 25) * std::sqrt(2.0 * kStandardGravity * 10.0) > 0.05);
}

// --- the rigid-body impulse (docs/physics.md §8.4) -----------------------------------------------

Mat3<double> Diag(double a, double b, double c) { return {{a, 0, 0, 0, b, 0, 0, 0, c}}; }
Mat3<double> Mul(const Mat3<double>& A, const Mat3<double>& B) {
  Mat3<double> C{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) C.m[3 * i + j] += A.m[3 * i + k] * B.m[3 * k + j];
  return C;
}
Mat3<double> Transpose(const Mat3<double>& A) {
  return {{A.m[0], A.m[3], A.m[6], A.m[1], A.m[4], A.m[7], A.m[2], A.m[5], A.m[8]}};
}
// A random rotation matrix (from a random unit quaternion).
Mat3<double> RandomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  double q[4] = {g(rng), g(rng), g(rng), g(rng)};
  const double s = 1.0 / std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  const double w = q[0] * s, x = q[1] * s, y = q[2] * s, z = q[3] * s;
  return {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y), 2 * (x * y + w * z),
           1 - 2 * (x * x + z * z), 2 * (y * z - w * x), 2 * (x * z - w * y), 2 * (y * z + w * x),
           1 - 2 * (x * x + y * y)}};
}

struct RandomBody {
  double m;
  Mat3<double> I_W, I_inv_W;
};
// principal moments of a box with random sides, rotated at random
RandomBody MakeRandomBody(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.05, 2.0);
  const double m = u(rng), a = u(rng), b = u(rng), c = u(rng);
  const double Ix = m * (b * b + c * c) / 12.0, Iy = m * (a * a + c * c) / 12.0, Iz = m * (a * a + b * b) / 12.0;
  const Mat3<double> R = RandomRotation(rng);
  return {m, Mul(Mul(R, Diag(Ix, Iy, Iz)), Transpose(R)), Mul(Mul(R, Diag(1 / Ix, 1 / Iy, 1 / Iz)), Transpose(R))};
}
double KineticEnergy(const RandomBody& b, const Vec3<double>& v, const Vec3<double>& w) {
  return 0.5 * b.m * Dot(v, v) + 0.5 * Dot(w, b.I_W * w);
}

TEST_CASE("rebound: rigid impulse, the solid-sphere vector (mu = 0.1 slides, mu = 0.5 sticks)") {
  // solid sphere m = 1, R = 0.1, I = 0.4 m R^2, touching the floor at r = (0, 0, -R)
  const double I = 0.4 * 0.1 * 0.1;
  const Mat3<double> I_inv_W = Diag(1.0 / I, 1.0 / I, 1.0 / I);
  const Vec3<double> r{0.0, 0.0, -0.1}, v{3.0, 0.0, -4.0};
  struct Row { double mu; bool sliding; Vec3<double> v, w, v_c; };
  const Row rows[] = {{0.1, true, {2.4, 0.0, 2.0}, {0.0, 15.0, 0.0}, {0.9, 0.0, 2.0}},
                      {0.5, false, {15.0 / 7.0, 0.0, 2.0}, {0.0, 150.0 / 7.0, 0.0}, {0.0, 0.0, 2.0}},
                      // just either side of mu_c = 2 v_t/(7 (1 + e)|v_n|) = 1/7
                      {1.0 / 7.0 - 1e-9, true, {15.0 / 7.0, 0.0, 2.0}, {0.0, 150.0 / 7.0, 0.0}, {0.0, 0.0, 2.0}},
                      {1.0 / 7.0 + 1e-9, false, {15.0 / 7.0, 0.0, 2.0}, {0.0, 150.0 / 7.0, 0.0}, {0.0, 0.0, 2.0}}};
  for (const Row& row : rows) {
    CAPTURE(row.mu);
    const RigidImpulseResult<double> o = RigidBodyImpulse(v, kZero3, r, kUp, 1.0, I_inv_W, 0.5, row.mu);
    CHECK(o.hit);
    CHECK(o.sliding == row.sliding);
    CHECK(o.normal_speed == 4.0);
    CHECK(std::fabs(Dot(o.J_W, kUp) - 6.0) < 1e-12);  // J_n = 6
    CHECK(Dist(o.v_W, row.v) < 1e-8);
    CHECK(Dist(o.w_W, row.w) < 1e-6);
    CHECK(Dist(o.v_W + Cross(o.w_W, r), row.v_c) < 1e-7);  // slip speed 21 (1/7 - mu)
  }
  // the two exact rows to round-off
  for (const Row& row : {rows[0], rows[1]}) {
    const RigidImpulseResult<double> o = RigidBodyImpulse(v, kZero3, r, kUp, 1.0, I_inv_W, 0.5, row.mu);
    CHECK(Dist(o.v_W, row.v) < 1e-14);
    CHECK(Dist(o.w_W, row.w) < 1e-13);
    CHECK(Dist(o.v_W + Cross(o.w_W, r), row.v_c) < 1e-14);
  }
  // the model-level call: generic e = 0.5 with Coulomb mu = 0.1
  ReboundOptions opt;
  opt.tangential = {.rule = TangentialRule::kCoulomb, .mu = 0.1};
  const RigidImpulseResult<double> o = RigidBodyImpulse(MakeGenericRebound(0.5, opt), v, kZero3, r, kUp, 1.0, I_inv_W);
  CHECK(o.sliding);
  CHECK(Dist(o.v_W, rows[0].v) < 1e-14);
  // separating contact: no impulse
  const RigidImpulseResult<double> away = RigidBodyImpulse(Vec3<double>{3.0, 0.0, 4.0}, Vec3<double>{1.0, 2.0, 3.0}, r,
                                                           kUp, 1.0, I_inv_W, 0.5, 0.3);
  CHECK_FALSE(away.hit);
  CHECK(Same(away.v_W, Vec3<double>{3.0, 0.0, 4.0}));
  CHECK(Same(away.w_W, Vec3<double>{1.0, 2.0, 3.0}));
  CHECK(Same(away.J_W, kZero3));
}

TEST_CASE("rebound: rigid impulse, both branches give v_c'.n = -e v_n; a sphere decouples") {
  std::mt19937_64 rng(99);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int slides = 0, sticks = 0, jams = 0;
  for (int i = 0; i < 4000; ++i) {
    const RandomBody b = MakeRandomBody(rng);
    Vec3<double> n{g(rng), g(rng), g(rng)};
    n = (1.0 / Norm(n)) * n;
    const Vec3<double> r{0.5 * g(rng), 0.5 * g(rng), 0.5 * g(rng)};
    const Vec3<double> v{g(rng), g(rng), g(rng)}, w{g(rng), g(rng), g(rng)};
    const double e = u(rng), mu = i % 4 == 0 ? 0.0 : 1.5 * u(rng);
    const Vec3<double> v_c = v + Cross(w, r);
    const double v_n = Dot(v_c, n);
    const RigidImpulseResult<double> o = RigidBodyImpulse(v, w, r, n, b.m, b.I_inv_W, e, mu);
    CHECK(o.hit == (v_n < 0.0));
    if (!o.hit) continue;
    const Vec3<double> v_c_out = o.v_W + Cross(o.w_W, r);
    const double scale = 1.0 + Norm(v_c) + Norm(v) + Norm(w) * Norm(r);
    CHECK(std::fabs(Dot(v_c_out, n) + e * v_n) < 1e-12 * scale * (1.0 + Norm(r) * Norm(r) / b.m));
    CHECK_FALSE((o.sliding && o.jammed));
    if (o.jammed) {
      // stuck instead of an impossible slide: the contact leaves along n
      ++jams;
      CHECK(Norm(v_c_out - Dot(v_c_out, n) * n) < 1e-12 * scale);
      continue;
    }
    // Coulomb's cone holds in both branches: |J_t| <= mu J_n
    const double J_n = Dot(o.J_W, n);
    CHECK(J_n >= 0.0);
    CHECK(Norm(o.J_W - J_n * n) <= mu * J_n + 1e-14 * Norm(o.J_W));
    (o.sliding ? slides : sticks)++;
  }
  CHECK(slides > 200);
  CHECK(sticks > 200);
  CHECK(jams > 0);   // the fallback is exercised (2 of these contacts)
  CHECK(jams < 10);  // and rare with these bodies

  // a solid sphere (any radius, contact point -R n): v_n' = -e v_n, K = diag(3.5/m, 3.5/m, 1/m) in contact axes
  for (int i = 0; i < 200; ++i) {
    std::uniform_real_distribution<double> pos(0.1, 2.0);
    const double m = pos(rng), R = pos(rng), I = 0.4 * m * R * R;
    const Mat3<double> I_inv_W = Diag(1.0 / I, 1.0 / I, 1.0 / I);
    Vec3<double> n{g(rng), g(rng), g(rng)};
    n = (1.0 / Norm(n)) * n;
    const Vec3<double> r = -R * n;
    const Vec3<double> a{g(rng), g(rng), g(rng)};
    const Vec3<double> v = a - (Dot(a, n) + 0.5 + std::fabs(g(rng))) * n, w{0.0, 0.0, 0.0};
    const double e = u(rng), mu = u(rng);
    const RigidImpulseResult<double> o = RigidBodyImpulse(v, w, r, n, m, I_inv_W, e, mu);
    REQUIRE(o.hit);
    CHECK(std::fabs(Dot(o.v_W, n) + e * Dot(v, n)) < 1e-13 * (1.0 + Norm(v)));
    // K n = n/m: the normal impulse is the point-mass one
    CHECK(std::fabs(Dot(o.J_W, n) - (1.0 + e) * m * -Dot(v, n)) < 1e-12 * m * (1.0 + Norm(v)));
    const Vec3<double> Kn = rebound_detail::ApplyK(1.0 / m, I_inv_W, r, n);
    CHECK(Dist(Kn, (1.0 / m) * n) < 1e-14 / m);
    // a tangent t: K t = 3.5 t / m
    Vec3<double> t = Cross(n, Vec3<double>{1.0, 0.0, 0.0});
    if (Norm(t) < 0.1) t = Cross(n, Vec3<double>{0.0, 1.0, 0.0});
    t = (1.0 / Norm(t)) * t;
    CHECK(Dist(rebound_detail::ApplyK(1.0 / m, I_inv_W, r, t), (3.5 / m) * t) < 1e-13 / m);
  }
}

TEST_CASE("rebound: rigid impulse with e = 1, mu = 0 conserves kinetic energy for a random body") {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  int hits = 0;
  for (int i = 0; i < 2000; ++i) {
    const RandomBody b = MakeRandomBody(rng);
    Vec3<double> n{g(rng), g(rng), g(rng)};
    n = (1.0 / Norm(n)) * n;
    const Vec3<double> r{0.5 * g(rng), 0.5 * g(rng), 0.5 * g(rng)};
    const Vec3<double> v{g(rng), g(rng), g(rng)}, w{g(rng), g(rng), g(rng)};
    const RigidImpulseResult<double> o = RigidBodyImpulse(v, w, r, n, b.m, b.I_inv_W, 1.0, 0.0);
    if (!o.hit) continue;
    ++hits;
    const double ke = KineticEnergy(b, v, w), ke_out = KineticEnergy(b, o.v_W, o.w_W);
    CHECK(std::fabs(ke_out / ke - 1.0) < 1e-11);
    // frictionless: the impulse is along n
    CHECK(Norm(Cross(o.J_W, n)) <= 1e-15 * Norm(o.J_W));
  }
  CHECK(hits > 500);
  // and with e < 1 or friction the energy never grows for central (sphere) contacts
}

// --- SIMD instantiations against the scalar oracle, bit for bit ------------------

template <class V>
V Pack(const std::vector<double>& x, std::size_t first) {
  alignas(64) double buf[16] = {};
  for (int j = 0; j < LaneTraits<V>::kWidth; ++j) buf[j] = x[first + static_cast<std::size_t>(j)];
  return LoadLanes<V>(buf);
}
template <class V>
double LaneOf(const V& x, int j) {
  alignas(64) double buf[16];
  StoreLanes(x, buf);
  return buf[j];
}
template <class V>
bool MaskLane(const MaskOf<V>& m, int j) {
  return LaneOf(Select(m, V(1.0), V(0.0)), j) != 0.0;
}
template <class V>
bool SameLane(const Vec3<V>& a, int j, const Vec3<double>& b) {
  return Same(LaneOf(a.x, j), b.x) && Same(LaneOf(a.y, j), b.y) && Same(LaneOf(a.z, j), b.z);
}

// Random inputs, one per lane: speeds over five decades (around Thornton's V_y),
// random normals, some lanes leaving the surface, some with no tangential part.
struct Inputs {
  std::vector<double> vx, vy, vz, wx, wy, wz, nx, ny, nz, rx, ry, rz, m, e;
  std::vector<double> I[9];
};
Inputs RandomInputs(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Inputs in;
  for (std::size_t i = 0; i < n; ++i) {
    Vec3<double> nn{g(rng), g(rng), g(rng)};
    if (i % 7 == 3) nn = {0.0, 0.0, 1.0};
    nn = (1.0 / Norm(nn)) * nn;
    const double scale = std::pow(10.0, -3.0 + 4.0 * u(rng));
    Vec3<double> v = scale * Vec3<double>{g(rng), g(rng), g(rng)};
    if (i % 7 == 3) v.x = v.y = 0.0;
    if (i % 11 == 5) v = {0.0, 0.0, 0.0};
    in.vx.push_back(v.x), in.vy.push_back(v.y), in.vz.push_back(v.z);
    in.wx.push_back(g(rng)), in.wy.push_back(g(rng)), in.wz.push_back(g(rng));
    in.nx.push_back(nn.x), in.ny.push_back(nn.y), in.nz.push_back(nn.z);
    in.rx.push_back(0.3 * g(rng)), in.ry.push_back(0.3 * g(rng)), in.rz.push_back(0.3 * g(rng));
    in.e.push_back(u(rng));
    std::mt19937_64 body_rng(seed * 1000003u + i);
    const RandomBody b = MakeRandomBody(body_rng);
    in.m.push_back(b.m);
    for (int k = 0; k < 9; ++k) in.I[k].push_back(b.I_inv_W.m[k]);
  }
  return in;
}

std::vector<ReboundModel> ModelVariants() {
  std::vector<ReboundModel> out;
  for (const TangentialModel& t : {TangentialModel{}, TangentialModel{.rule = TangentialRule::kRestitution, .e_t = 0.6},
                                   TangentialModel{.rule = TangentialRule::kCoulomb, .mu = 0.35}}) {
    for (const RateModel& w :
         {RateModel{}, RateModel{.rule = RateRule::kZero}, RateModel{.rule = RateRule::kScale, .factor = -0.7}}) {
      const ReboundOptions o{.tangential = t, .v_rest_m_s = 0.02, .rates = w};
      out.push_back(MakeGenericRebound(0.55, o));
      out.push_back(MakeThorntonRebound(Steel(355e6), o));
      out.push_back(MakeThorntonRebound(Steel(2e9), o));
    }
  }
  return out;
}

TEST_CASE_TEMPLATE("rebound: SIMD lanes equal the scalar path bit for bit", V, FixedLanes<2>, FixedLanes<4>, SimdD) {
  constexpr int W = LaneTraits<V>::kWidth;
  const std::size_t groups = 64;
  const Inputs in = RandomInputs(groups * W, 31u + static_cast<unsigned>(W));
  const std::vector<ReboundModel> models = ModelVariants();
  const double mus[] = {0.0, 0.15, 0.6};
  for (std::size_t gi = 0; gi < groups; ++gi) {
    const std::size_t f = gi * W;
    const Vec3<V> v{Pack<V>(in.vx, f), Pack<V>(in.vy, f), Pack<V>(in.vz, f)};
    const Vec3<V> w{Pack<V>(in.wx, f), Pack<V>(in.wy, f), Pack<V>(in.wz, f)};
    const Vec3<V> n{Pack<V>(in.nx, f), Pack<V>(in.ny, f), Pack<V>(in.nz, f)};
    const Vec3<V> r{Pack<V>(in.rx, f), Pack<V>(in.ry, f), Pack<V>(in.rz, f)};
    const V m = Pack<V>(in.m, f), e = Pack<V>(in.e, f);
    Mat3<V> I_inv;
    for (int k = 0; k < 9; ++k) I_inv.m[k] = Pack<V>(in.I[k], f);
    const V speed = Abs(v.z) * V(100.0);

    // Thornton e(V)
    const V e_th = ThorntonRestitutionT(speed, 0.0102);
    for (int j = 0; j < W; ++j) CHECK(Same(LaneOf(e_th, j), ThorntonRestitution(LaneOf(speed, j), 0.0102)));

    // the point-mass rebound, every model variant
    for (const ReboundModel& model : models) {
      const ReboundResult<V> out = Rebound(model, v, w, n, m);
      for (int j = 0; j < W; ++j) {
        const std::size_t i = f + static_cast<std::size_t>(j);
        const ReboundResult<double> ref = Rebound(model, Vec3<double>{in.vx[i], in.vy[i], in.vz[i]},
                                                  Vec3<double>{in.wx[i], in.wy[i], in.wz[i]},
                                                  Vec3<double>{in.nx[i], in.ny[i], in.nz[i]}, in.m[i]);
        CHECK(SameLane(out.v_W, j, ref.v_W));
        CHECK(SameLane(out.w_B, j, ref.w_B));
        CHECK(MaskLane<V>(out.at_rest, j) == ref.at_rest);
        CHECK(MaskLane<V>(out.hit, j) == ref.hit);
        CHECK(Same(LaneOf(out.e, j), ref.e));
        CHECK(Same(LaneOf(out.normal_speed, j), ref.normal_speed));
      }
    }

    // the rigid impulse
    for (const double mu : mus) {
      const RigidImpulseResult<V> out = RigidBodyImpulse(v, w, r, n, m, I_inv, e, mu);
      for (int j = 0; j < W; ++j) {
        const std::size_t i = f + static_cast<std::size_t>(j);
        Mat3<double> I1;
        for (int k = 0; k < 9; ++k) I1.m[k] = in.I[k][i];
        const RigidImpulseResult<double> ref =
            RigidBodyImpulse(Vec3<double>{in.vx[i], in.vy[i], in.vz[i]}, Vec3<double>{in.wx[i], in.wy[i], in.wz[i]},
                             Vec3<double>{in.rx[i], in.ry[i], in.rz[i]}, Vec3<double>{in.nx[i], in.ny[i], in.nz[i]},
                             in.m[i], I1, in.e[i], mu);
        CHECK(SameLane(out.v_W, j, ref.v_W));
        CHECK(SameLane(out.w_W, j, ref.w_W));
        CHECK(SameLane(out.J_W, j, ref.J_W));
        CHECK(MaskLane<V>(out.hit, j) == ref.hit);
        CHECK(MaskLane<V>(out.sliding, j) == ref.sliding);
        CHECK(MaskLane<V>(out.jammed, j) == ref.jammed);
        CHECK(Same(LaneOf(out.normal_speed, j), ref.normal_speed));
      }
    }
  }
}

}  // namespace
}  // namespace dtraj
