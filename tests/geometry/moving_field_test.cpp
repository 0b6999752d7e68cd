// Fields that move with a prescribed motion (geometry/moving_field.hpp): a
// uniform flow in a moving, rotating grid equals the analytic flow in either
// velocity convention, a linear field carried by the grid is reproduced to
// round-off, and the rigid fit of a grid that moves between snapshots.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

#include "geometry/layered_field.hpp"
#include "geometry/moving_field.hpp"
#include "geometry/rigid_fit.hpp"
#include "geometry/structured_field.hpp"
#include "kernel/euler.hpp"
#include "support/grids.hpp"
#include "support/models.hpp"

namespace dtraj {
namespace {

// A rising, rolling, drifting frame (the lift-off law), released at 0.5 s.
std::shared_ptr<const Motion> Rising() {
  LiftoffLaw law;
  law.release_time_s = 0.5;
  law.acceleration_mps2 = 12.0;
  law.drift_mps2_W = {0.8, -0.3, 0};
  law.roll_rate_radps = 0.2;
  return std::make_shared<const Motion>(
      Motion::Liftoff("vehicle", {5, -2, 1}, QuatFromEuler321({0.3, 0.0, 0.0}), law));
}

std::shared_ptr<const FlowField> Grid(const NodalGas& gas, StructuredBlock b) {
  GasSnapshots s;
  s.Add(0.0, gas, 0, gas.size());
  return std::make_shared<StructuredField>(std::vector<StructuredBlock>{std::move(b)}, std::move(s));
}

TEST_CASE("moving field: a uniform flow in a moving, rotating grid equals the analytic flow") {
  const Vec3d u_F{12, -4, 3};
  StructuredBlock b = test::DistortedBlock(9, 9, 9, 2.5, {-10, -10, -10}, 20.0);
  const NodalGas gas = test::UniformGas(b.num_nodes(), 1.1, 9e4, 280, 335, u_F);
  const std::shared_ptr<const FlowField> grid = Grid(gas, std::move(b));
  const std::shared_ptr<const Motion> motion = Rising();
  const MovingField world(grid, motion, GasVelocityFrame::kWorld), relative(grid, motion, GasVelocityFrame::kGrid);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  double err = 0;
  int served = 0;
  for (int n = 0; n < 2000; ++n) {
    const double t = 3.0 * (u(rng) + 1);  // before and after the release
    const FramePose P = motion->At(t);
    const Vec3d p_F{6 * u(rng), 6 * u(rng), 6 * u(rng)};
    const Vec3d p_W = P.PointW(p_F);
    FieldHint h1, h2;
    GasSample a, r;
    REQUIRE(world.Sample(p_W, t, &h1, &a));
    REQUIRE(relative.Sample(p_W, t, &h2, &r));
    ++served;
    // the grid's velocities are absolute (rotated into W), or relative to the grid's point
    const Vec3d v_abs = P.VectorW(u_F), v_rel = v_abs + P.PointVelocityW(p_W);
    err = std::max({err, Norm(a.v_air_W - v_abs), Norm(r.v_air_W - v_rel), std::abs(a.rho_kgpm3 - 1.1),
                    std::abs(r.T_K - 280.0) / 280.0});
    // a point that is in the grid's place at t = 0 but not at t is outside once the grid has moved away
  }
  FieldHint h;
  GasSample g;
  CHECK_FALSE(world.Sample(motion->At(0.0).PointW({0, 0, 0}), 8.0, &h, &g));  // the grid has risen 350 m by 8 s
  std::printf("moving field, uniform flow: %d samples, largest error %.2e\n", served, err);
  CHECK(err < 1e-12);
}

TEST_CASE("moving field: a linear field carried by a grid at constant velocity is reproduced to round-off") {
  const test::LinearGas lin;
  StructuredBlock b = test::DistortedBlock(11, 11, 11, 0.1, {0, 0, 0}, 1.0);  // the unit cube, distorted
  const NodalGas gas = lin.At(b.p_W);
  const Vec3d U{30, -12, 4}, p0{100, 50, 0};
  const auto motion = std::make_shared<const Motion>(
      Motion::Table("carrier", {0.0, 10.0}, {p0, p0 + 10.0 * U}, {test::kIdentity, test::kIdentity}, {U, U}));
  const MovingField f(Grid(gas, std::move(b)), motion, GasVelocityFrame::kWorld);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.25, 0.75);  // inside the distorted cube
  double err = 0;
  for (int n = 0; n < 2000; ++n) {
    const double t = 12.0 * u(rng);
    const Vec3d x_F{u(rng), u(rng), u(rng)};
    FieldHint h;
    GasSample g;
    REQUIRE(f.Sample(p0 + t * U + x_F, t, &h, &g));
    err = std::max(err, lin.Error(g, x_F));
  }
  std::printf("moving field, linear field at constant velocity: largest error %.2e\n", err);
  CHECK(err < 1e-10);
}

TEST_CASE("layered field: a rising plume block over a fixed pad block serves where it is, the pad elsewhere") {
  // the pad: a 40 m box of still air; the plume: a 10 m box of a hot jet
  // rising with the vehicle from 5 m up; where the plume is, it serves
  StructuredBlock pad = test::DistortedBlock(9, 9, 9, 5.0, {-20, -20, 0}, 40.0);
  StructuredBlock jet = test::DistortedBlock(6, 6, 6, 2.0, {-5, -5, 5}, 10.0);
  const NodalGas still = test::UniformGas(pad.num_nodes(), 1.2, 101325, 288, 340, {0, 0, 0});
  const NodalGas hot = test::UniformGas(jet.num_nodes(), 0.4, 101325, 900, 600, {0, 0, -200});
  const std::shared_ptr<const Motion> motion = Rising();
  const auto plume = std::make_shared<MovingField>(Grid(hot, std::move(jet)), motion, GasVelocityFrame::kWorld);
  const LayeredField f({plume, Grid(still, std::move(pad))});
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1, 1);
  int in_plume = 0, in_pad = 0, outside = 0;
  FieldHint h;  // one hint for every query: the layers keep theirs apart
  for (int n = 0; n < 3000; ++n) {
    const double t = 2.0 * (u(rng) + 1);
    // half the points about the plume, half over the whole scene
    const Vec3d p = n % 2 ? motion->At(t).PointW({6 * u(rng), 6 * u(rng), 10 + 6 * u(rng)})
                          : Vec3d{35 * u(rng), 35 * u(rng), 20 + 35 * u(rng)};
    const Vec3d p_F = motion->At(t).PointF(p);
    // well inside each (distorted) block
    const bool plume_covers = std::abs(p_F.x) < 2.5 && std::abs(p_F.y) < 2.5 && p_F.z > 7.5 && p_F.z < 12.5;
    const bool pad_covers = std::abs(p.x) < 13 && std::abs(p.y) < 12 && p.z > 7 && p.z < 32;
    const bool pad_misses = std::abs(p.x) > 27 || std::abs(p.y) > 27 || p.z < -7 || p.z > 47;
    const bool plume_misses = std::abs(p_F.x) > 7.5 || std::abs(p_F.y) > 7.5 || p_F.z < 3 || p_F.z > 17;
    GasSample g;
    const bool served = f.Sample(p, t, &h, &g);
    if (plume_covers) {
      REQUIRE(served);
      CHECK(g.T_K == doctest::Approx(900));
      ++in_plume;
    } else if (pad_covers && plume_misses) {
      REQUIRE(served);
      CHECK(g.T_K == doctest::Approx(288));
      ++in_pad;
    } else if (pad_misses && plume_misses) {
      outside += !served;
    }
  }
  CHECK(in_plume > 80);
  CHECK(in_pad > 30);
  CHECK(outside > 200);
}

TEST_CASE("rigid fit: a rotated and shifted grid is fitted to round-off; a stretched one is not rigid") {
  StructuredBlock b = test::DistortedBlock(7, 6, 5, 3.0, {-9, -7, -6}, 20.0);
  const Quatd q = Normalized(Quatd{0.9, 0.1, -0.3, 0.2});
  const Vec3d c{120, -40, 7};
  std::vector<Vec3d> moved, stretched;
  for (const Vec3d& p : b.p_W) moved.push_back(ToMatrix(q) * p + c), stretched.push_back(moved.back() * 1.001);
  const RigidFit fit = FitRigid(b.p_W, moved);
  CHECK(AttitudeError(fit.q, q) < 1e-14);
  CHECK(Norm(fit.c - c) < 1e-12);
  CHECK(fit.residual_m < 1e-12 * fit.extent_m);
  CHECK(FitRigid(b.p_W, stretched).residual_m > 1e-4 * fit.extent_m);
  CHECK_THROWS_AS(FitRigid({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}}, {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}}), std::invalid_argument);
  CHECK_THROWS_AS(FitRigid(b.p_W, std::vector<Vec3d>(3)), std::invalid_argument);
}

}  // namespace
}  // namespace dtraj
