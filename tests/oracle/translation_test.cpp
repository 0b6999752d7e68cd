// Translational oracles (docs/verification.md §1): 1-DOF quadratic drag with constant
// CD through a sphere table built from that CD, in the full 6-DOF path and
// in the 3-DOF point-mass mode; and drag-free motion, which RK4 integrates
// exactly.
#include <doctest/doctest.h>

#include "support/models.hpp"

namespace dtraj::test {
namespace {

// k = rho CD A / (2 m) = 1e-3 1/m with rho = 1.225, CD = 0.5, m = 1.
constexpr double kRho = 1.225, kCd = 0.5, kMass = 1.0, kK = 1e-3;
constexpr double kArea = 2.0 * kMass * kK / (kRho * kCd);
constexpr double kG = 9.80665;
// docs/verification.md §1: 1e-9 relative, 1e-8 absolute for zero entries, with fixed-step
// RK4 at dt <= 0.01 s (observed within 1.7e-9 m and 3e-10 m/s).
constexpr double kRelTol = 1e-9, kAbsTolZero = 1e-8;

// largest relative (or, for zero entries, absolute) deviation seen, for the report
double g_worst_rel = 0.0, g_worst_abs = 0.0;

void CheckValue(double got, double want) {
  if (want == 0.0) {
    g_worst_abs = std::max(g_worst_abs, std::fabs(got));
    CHECK(std::fabs(got) <= kAbsTolZero);
  } else {
    g_worst_rel = std::max(g_worst_rel, RelErr(got, want));
    CHECK(RelErr(got, want) <= kRelTol);
  }
}

struct Run {
  SimulationModel model;
  BodyInit body;
};

Run Sphere1Dof(Dof dof, const Vec3d& g_W, const Vec3d& wind_W, const Vec3d& p0, const Vec3d& v0, double t_end) {
  Run r;
  r.model = BaseModel(g_W, 0.01, t_end);
  r.model.dynamics.dof = dof;
  r.model.env.uniform.rho_kgpm3 = kRho;
  if (wind_W.x != 0 || wind_W.y != 0 || wind_W.z != 0) {
    r.model.env.wind.kind = WindKind::kConstant;
    r.model.env.wind.v_ref_W = wind_W;
  }
  const int id = r.model.tables.Add(MakeSphereDatabase({0.0}, {kCd}, kArea, 0.1, 10.0, 10.0, "test"));
  const BodyParams<double> p = MakeBodyParams(kMass, Diag(1e-3, 1e-3, 1e-3), kArea, 0.1, {0, 0, 0}, id, NAN);
  r.body = MakeBody(p, p0, v0, kIdentity, {0, 0, 0});
  return r;
}

TrajectoryResult Fly(const Run& r) { return SimulateTrajectory(r.model, r.body); }

}  // namespace

TEST_CASE("1-DOF drag oracles through the sphere table (6-DOF and 3-DOF)") {
  for (Dof dof : {Dof::k6, Dof::k3}) {
    CAPTURE(static_cast<int>(dof));
    const Vec3d g{0, 0, -kG}, none{0, 0, 0};
    SUBCASE("(a) fall from rest") {
      const double t[] = {1, 5, 10, 20};
      const double v[] = {9.7747184560, 45.3836416374, 75.0125235831, 95.3277217371};
      const double x[] = {4.8953316971, 117.8791365659, 426.4020967480, 1306.2857972386};
      for (int i = 0; i < 4; ++i) {
        const TrajectoryResult r = Fly(Sphere1Dof(dof, g, none, {0, 0, 5000}, {0, 0, 0}, t[i]));
        CHECK(r.status == LaneStatus::kTimeLimit);
        CHECK(r.lane.t_s == t[i]);
        CheckValue(-r.lane.x.v_W().z, v[i]);
        CheckValue(5000.0 - r.lane.x.p_W().z, x[i]);
      }
    }
    SUBCASE("(a) thrown down below and above terminal speed") {
      const double v0[] = {50, 200}, v[] = {68.5880702703, 144.4037776212}, x[] = {179.5441286756, 502.7856732517};
      for (int i = 0; i < 2; ++i) {
        const TrajectoryResult r = Fly(Sphere1Dof(dof, g, none, {0, 0, 5000}, {0, 0, -v0[i]}, 3.0));
        CheckValue(-r.lane.x.v_W().z, v[i]);
        CheckValue(5000.0 - r.lane.x.p_W().z, x[i]);
      }
    }
    SUBCASE("(b) launch up: climb, apex and landing on the ground plane") {
      const double t[] = {1, 5, 7.9803180706}, v[] = {81.9402510507, 30.1061938659, 0.0},
                   y[] = {90.6971166494, 307.2783553694, 351.4785064594};
      for (int i = 0; i < 3; ++i) {
        const TrajectoryResult r = Fly(Sphere1Dof(dof, g, none, {0, 0, 0}, {0, 0, 100}, t[i]));
        CheckValue(r.lane.x.v_W().z, v[i]);
        CheckValue(r.lane.x.p_W().z, y[i]);
      }
      Run run = Sphere1Dof(dof, g, none, {0, 0, 0}, {0, 0, 100}, 30.0);
      run.model.end.ground = true;
      const TrajectoryResult r = Fly(run);
      CHECK(r.status == LaneStatus::kGround);
      CheckValue(r.lane.t_s, 16.9503926638);
      CheckValue(r.lane.x.v_W().z, -70.3646973664);
      CHECK(std::fabs(r.lane.x.p_W().z) <= run.model.end.event_tolerance_m);
    }
    SUBCASE("(c) horizontal without gravity") {
      const double t[] = {1, 10}, v[] = {230.7692307692, 75.0}, x[] = {262.3642644675, 1386.2943611199};
      for (int i = 0; i < 2; ++i) {
        const TrajectoryResult r = Fly(Sphere1Dof(dof, none, none, {0, 0, 0}, {300, 0, 0}, t[i]));
        CheckValue(r.lane.x.v_W().x, v[i]);
        CheckValue(r.lane.x.p_W().x, x[i]);
        CheckValue(r.lane.x.p_W().z, 0.0);
      }
    }
    SUBCASE("(d) from rest into a uniform wind without gravity") {
      const double t[] = {10, 50}, v[] = {3.3333333333, 10.0}, x[] = {17.6784432060, 306.8528194401};
      for (int i = 0; i < 2; ++i) {
        const TrajectoryResult r = Fly(Sphere1Dof(dof, none, {20, 0, 0}, {0, 0, 0}, {0, 0, 0}, t[i]));
        CheckValue(r.lane.x.v_W().x, v[i]);
        CheckValue(r.lane.x.p_W().x, x[i]);
      }
    }
    SUBCASE("(e) fall from rest in an updraft") {
      const double t[] = {1, 10, 20}, v[] = {-9.7014505510, -72.0651111303, -90.6774520110},
                   z[] = {-4.8666735182, -413.9346003280, -1253.7451826964};
      for (int i = 0; i < 3; ++i) {
        const TrajectoryResult r = Fly(Sphere1Dof(dof, g, {0, 0, 5}, {0, 0, 5000}, {0, 0, 0}, t[i]));
        CheckValue(r.lane.x.v_W().z, v[i]);
        CheckValue(r.lane.x.p_W().z - 5000.0, z[i]);
      }
    }
  }
  MESSAGE("1-DOF drag oracles: max relative error " << g_worst_rel << ", max absolute error on zero entries "
                                                     << g_worst_abs);
}

TEST_CASE("drag-free motion is integrated exactly: constant velocity and constant acceleration") {
  // RK4 is exact for solutions polynomial of degree <= 4 in t; what remains is
  // round-off, accumulated over N = 1000 steps: N eps |p| ~ 2e-13 |p|.
  const double tol = 1e-12;
  for (const Vec3d g : {Vec3d{0, 0, 0}, Vec3d{0.3, -1.2, -9.80665}}) {
    SimulationModel m = BaseModel(g, 0.01, 10.0);
    const int id = m.tables.Add(ZeroAero());
    const BodyParams<double> p = MakeBodyParams(2.0, Diag(1, 2, 3), 1.0, 1.0, {0, 0, 0}, id, NAN);
    const Vec3d p0{10, -20, 300}, v0{12, 3, 40};
    const TrajectoryResult r = SimulateTrajectory(m, MakeBody(p, p0, v0, kIdentity, {0.1, 0.2, 0.3}));
    const double t = r.lane.t_s;
    CHECK(t == 10.0);
    const Vec3d p_exact = p0 + t * v0 + (0.5 * t * t) * g;
    const Vec3d v_exact = v0 + t * g;
    CHECK(Norm(r.lane.x.p_W() - p_exact) <= tol * Norm(p_exact));
    CHECK(Norm(r.lane.x.v_W() - v_exact) <= tol * Norm(v_exact));
    MESSAGE("drag-free, |g| = " << Norm(g) << ": relative position error "
                                << Norm(r.lane.x.p_W() - p_exact) / Norm(p_exact) << ", velocity "
                                << Norm(r.lane.x.v_W() - v_exact) / Norm(v_exact));
  }
}

}  // namespace dtraj::test
