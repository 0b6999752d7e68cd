// The trilinear cell map and its Newton inversion (geometry/trilinear.hpp):
// the remainder bound that ends the iteration, the accuracy it leaves, and
// the iterations it takes, for the scalar instantiation and every lane width.
#include "geometry/trilinear.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "kernel/quat.hpp"  // Vec3d
#include "support/native_lanes.hpp"

namespace dtraj {
namespace {

// The unit cube's corners (a + 2b + 4c at (a, b, c)) scaled by h, sheared by
// a random affine map, placed up to 100 m from the origin, and each moved by
// a random offset of up to `bend` h (0: a parallelepiped).
void Corners(std::mt19937_64& rng, double h, double bend, Vec3d X[8]) {
  std::uniform_real_distribution<double> u(-1, 1);
  const Vec3d o{100 * u(rng), 100 * u(rng), 100 * u(rng)};
  const double A[9] = {1, 0.3 * u(rng), 0.2 * u(rng), 0.25 * u(rng), 1, 0.3 * u(rng), 0.2 * u(rng), 0.1 * u(rng), 1};
  for (int c = 0; c < 8; ++c) {
    const Vec3d q{h * (c & 1), h * ((c >> 1) & 1), h * ((c >> 2) & 1)};
    X[c] = o + Vec3d{A[0] * q.x + A[1] * q.y + A[2] * q.z, A[3] * q.x + A[4] * q.y + A[5] * q.z,
                     A[6] * q.x + A[7] * q.y + A[8] * q.z} +
           Vec3d{u(rng), u(rng), u(rng)} * (bend * h);
  }
}

TEST_CASE("the trilinear map's remainder beyond its Jacobian stays within the bend and twist bound") {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  double tightest = 0;  // the largest remainder over its bound seen
  for (int n = 0; n < 20000; ++n) {
    Vec3d X[8];
    Corners(rng, 0.4, 0.3, X);
    const TrilinearMap<double> map(X);
    const Vec3d s{0.5 + 2 * u(rng), 0.5 + 2 * u(rng), 0.5 + 2 * u(rng)};
    const double size = std::pow(10.0, -4 + 4 * (u(rng) + 1) / 2);  // 1e-4 .. 1e0
    const Vec3d d = Vec3d{u(rng), u(rng), u(rng)} * size;
    Vec3d x, x_d, J[3], J_d[3];
    map.Evaluate(s, &x, J);
    map.Evaluate(s + d, &x_d, J_d);
    const Vec3d rest = x_d - x - (J[0] * d.x + J[1] * d.y + J[2] * d.z);
    const double dmax = std::max({std::fabs(d.x), std::fabs(d.y), std::fabs(d.z)});
    const double bound =
        dmax * dmax * (map.Bend() + map.Twist() * (std::fabs(s.x) + std::fabs(s.y) + std::fabs(s.z) + dmax));
    const double worst = std::max({std::fabs(rest.x), std::fabs(rest.y), std::fabs(rest.z)});
    // the round-off of x(s) near 100 m, beside the bound
    CHECK(worst <= bound * (1 + 1e-9) + 1e-12);
    if (bound > 1e-9) tightest = std::max(tightest, worst / bound);
  }
  // and the bound is no loose constant: some remainder comes within half of it
  CHECK(tightest > 0.5);
}

// Newton from the cell centre to a point x(s_true) of the cell, lane by lane.
template <class V>
void InvertCells(double bend, int expected_iterations, double tolerance) {
  constexpr int W = LaneTraits<V>::kWidth;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u01(0, 1);
  for (int n = 0; n < 500; ++n) {
    alignas(64) double corner[8][3][W], target[3][W], s_true[3][W];
    Vec3d X_l[W][8];
    for (int l = 0; l < W; ++l) {
      Corners(rng, 0.4, bend, X_l[l]);
      const Vec3d s{u01(rng), u01(rng), u01(rng)};
      Vec3d x, J[3];
      TrilinearMap<double>(X_l[l]).Evaluate(s, &x, J);
      for (int c = 0; c < 8; ++c) corner[c][0][l] = X_l[l][c].x, corner[c][1][l] = X_l[l][c].y, corner[c][2][l] = X_l[l][c].z;
      target[0][l] = x.x, target[1][l] = x.y, target[2][l] = x.z;
      s_true[0][l] = s.x, s_true[1][l] = s.y, s_true[2][l] = s.z;
    }
    Vec3<V> X[8];
    for (int c = 0; c < 8; ++c) X[c] = {LoadLanes<V>(corner[c][0]), LoadLanes<V>(corner[c][1]), LoadLanes<V>(corner[c][2])};
    const Vec3<V> t{LoadLanes<V>(target[0]), LoadLanes<V>(target[1]), LoadLanes<V>(target[2])};
    Vec3<V> s{V(0.5), V(0.5), V(0.5)}, J[3];
    for (Vec3<V>& Jc : J) Jc = {V(0.0), V(0.0), V(0.0)};
    int iterations = 0;
    const MaskOf<V> done = InvertTrilinear(TrilinearMap<V>(X), t, &s, J, &iterations);
    REQUIRE(AllOf(done));
    if (expected_iterations > 0) CHECK(iterations == expected_iterations);
    CHECK(iterations <= 8);
    alignas(64) double got[3][W];
    StoreLanes(s.x, got[0]);
    StoreLanes(s.y, got[1]);
    StoreLanes(s.z, got[2]);
    for (int l = 0; l < W; ++l) {
      for (int q = 0; q < 3; ++q) CHECK(std::fabs(got[q][l] - s_true[q][l]) <= tolerance);
      // each lane as the scalar instantiation, to the bit
      Vec3d s1{0.5, 0.5, 0.5}, J1[3] = {};
      REQUIRE(InvertTrilinear(TrilinearMap<double>(X_l[l]), Vec3d{target[0][l], target[1][l], target[2][l]}, &s1, J1));
      CHECK(std::memcmp(&got[0][l], &s1.x, sizeof(double)) == 0);
      CHECK(std::memcmp(&got[1][l], &s1.y, sizeof(double)) == 0);
      CHECK(std::memcmp(&got[2][l], &s1.z, sizeof(double)) == 0);
    }
  }
}

// The round-off of x(s) near 100 m over a 0.4 m cell is ~5e-14 in s (times
// the shear's condition); the bound's 1e-12 comes on top of it.
TEST_CASE_TEMPLATE("Newton's inversion of a parallelepiped: one iteration, exact to round-off", V, double,
                   FixedLanes<2>, SimdD) {
  InvertCells<V>(0.0, 1, 3e-13);
}

TEST_CASE_TEMPLATE("Newton's inversion of a smoothly curved cell: two iterations, within 1e-12", V, double,
                   FixedLanes<2>, SimdD) {
  InvertCells<V>(1e-5, 2, 1e-12);
}

TEST_CASE_TEMPLATE("Newton's inversion of a strongly curved cell: within 1e-12, every lane as the scalar one", V,
                   double, FixedLanes<2>, SimdD) {
  InvertCells<V>(0.15, 0, 1e-12);
}

// Newton from the centre of one cell in every lane; returns whether any lane
// converged, and the iterations and the lanes' first local coordinate.
template <class V>
bool InvertEverywhere(const Vec3d X1[8], const Vec3d& target, int* iterations, double* s_x) {
  Vec3<V> X[8];
  for (int c = 0; c < 8; ++c) X[c] = {V(X1[c].x), V(X1[c].y), V(X1[c].z)};
  Vec3<V> s{V(0.5), V(0.5), V(0.5)}, J[3];
  for (Vec3<V>& Jc : J) Jc = {V(0.0), V(0.0), V(0.0)};
  const MaskOf<V> done = InvertTrilinear(TrilinearMap<V>(X), Vec3<V>{V(target.x), V(target.y), V(target.z)}, &s, J,
                                         iterations);
  StoreLanes(s.x, s_x);
  return !NoneOf(done);
}

// Hostile input claims no convergence: a non-finite point, a flat cell (its
// Jacobian singular), and a point far outside a parallelepiped, where every
// step is clamped and the bound (0 there) must not be trusted.
TEST_CASE_TEMPLATE("Newton's inversion of hostile input: a non-finite point, a flat cell, a clamped step", V, double,
                   FixedLanes<2>, SimdD) {
  constexpr int W = LaneTraits<V>::kWidth;
  std::mt19937_64 rng(9);
  Vec3d X[8];
  Corners(rng, 0.4, 0.0, X);
  alignas(64) double s_x[W];
  int iterations = 0;
  SUBCASE("a non-finite point") {
    for (double bad : {std::nan(""), HUGE_VAL, -HUGE_VAL}) {
      CHECK_FALSE(InvertEverywhere<V>(X, {bad, X[0].y, X[0].z}, &iterations, s_x));
      for (int l = 0; l < W; ++l) CHECK((s_x[l] >= -20.0 && s_x[l] <= 21.0));  // held within the clamp
    }
  }
  SUBCASE("a flat cell") {
    Vec3d flat[8];
    for (int c = 0; c < 8; ++c) flat[c] = {X[c].x, X[c].y, X[0].z};
    CHECK_FALSE(InvertEverywhere<V>(flat, flat[0], &iterations, s_x));
    CHECK(iterations == 1);  // stopped where it is
    for (int l = 0; l < W; ++l) CHECK(s_x[l] == 0.5);
  }
  SUBCASE("a point 50 cells away along the first axis") {
    // a sheared box of dyadic corners: its bend and twist are exactly 0, so
    // the bound alone would call any step converged
    Vec3d box[8];
    for (int c = 0; c < 8; ++c) {
      const double a = c & 1, b = (c >> 1) & 1, k = (c >> 2) & 1;
      box[c] = {10 + 0.5 * a + 0.125 * b, 20 + 0.25 * b, 30 + 0.5 * k + 0.0625 * a};
    }
    const TrilinearMap<double> box_map(box);
    REQUIRE(box_map.Bend() == 0.0);
    REQUIRE(box_map.Twist() == 0.0);
    Vec3d far, J[3];
    box_map.Evaluate({50.0, 0.5, 0.5}, &far, J);
    CHECK_FALSE(InvertEverywhere<V>(box, far, &iterations, s_x));
    CHECK(iterations == 12);
    for (int l = 0; l < W; ++l) CHECK(s_x[l] == 21.0);  // clamped: the walk only takes the direction
  }
}

}  // namespace
}  // namespace dtraj
