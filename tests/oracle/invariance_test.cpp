// Invariance oracles of the full 6-DOF path: Galilean wind invariance
// (docs/verification.md §4) and the rotational transformations of a sphere (a
// spinning sphere flies like a non-spinning one and like the 3-DOF point mass).
#include <doctest/doctest.h>

#include "support/models.hpp"

namespace dtraj::test {
namespace {

}  // namespace

TEST_CASE("Galilean wind invariance of the full 6-DOF (docs/verification.md §4)") {
  const Vec3d W{15, -7, 0};
  auto run = [&](bool with_wind, const Vec3d& v0) {
    SimulationModel m = BaseModel({0, 0, -kStandardGravity}, 0.005, 10.0);
    m.env.atmosphere = AtmosphereKind::kUs76;  // rho(h): loads depend on v - W and h only
    if (with_wind) {
      m.env.wind.kind = WindKind::kConstant;
      m.env.wind.v_ref_W = W;
    }
    m.tables.Add(TumblingBodyAero());
    const BodyParams<double> p = MakeBodyParams(2.0, Diag(0.01, 0.03, 0.035), 0.05, 0.2, {0.01, 0.0, 0.002}, 0, NAN);
    const Quatd q0 = LevelFrameFromGravity(m.env.gravity.g_W) * QuatFromEuler321({20 * kDegToRad, 10 * kDegToRad, -30 * kDegToRad});
    return SimulateTrajectory(m, MakeBody(p, {0, 0, 2000}, v0, q0, {2, -1, 3}));
  };
  const Vec3d v0_A{30, 5, -10};
  const TrajectoryResult A = run(true, v0_A);
  const TrajectoryResult B = run(false, v0_A - W);
  REQUIRE(A.status == LaneStatus::kTimeLimit);
  const double t = A.lane.t_s;
  // exact in exact arithmetic; round-off of v - W differs between the runs and
  // grows with the tumbling: 1e-10 relative (docs/verification.md §4)
  const double tol = 1e-10;
  const double ep = Norm(A.lane.x.p_W() - (B.lane.x.p_W() + t * W)) / Norm(A.lane.x.p_W());
  const double ev = Norm(A.lane.x.v_W() - (B.lane.x.v_W() + W)) / Norm(A.lane.x.v_W());
  const double eq = AttitudeError(A.lane.x.q_WB(), B.lane.x.q_WB());
  const double ew = Norm(A.lane.x.w_B() - B.lane.x.w_B()) / Norm(A.lane.x.w_B());
  MESSAGE("Galilean invariance, relative errors: position " << ep << ", velocity " << ev << ", attitude " << eq
                                                            << " rad, rates " << ew);
  CHECK(ep <= tol);
  CHECK(ev <= tol);
  CHECK(eq <= tol);
  CHECK(ew <= tol);
  // the body really tumbled and felt its aero loads
  CHECK(AttitudeError(A.lane.x.q_WB(), LevelFrameFromGravity({0, 0, -1})) > 0.5);
}

TEST_CASE("a spinning sphere follows the non-spinning sphere and the 3-DOF point mass") {
  constexpr double kRho = 1.225, kCd = 0.5, kK = 1e-3, kStepDeg = 5.0;
  const double area = 2.0 * kK / (kRho * kCd);
  const Vec3d g{0, 0, -kStandardGravity}, p0{0, 0, 1000}, v0{70, 0, 70};
  const double t_end = 6.0;
  auto run = [&](Dof dof, const Quatd& q0, const Vec3d& w0) {
    SimulationModel m = BaseModel(g, 0.005, t_end);
    m.dynamics.dof = dof;
    m.env.uniform.rho_kgpm3 = kRho;
    m.tables.Add(MakeSphereDatabase({0.0}, {kCd}, area, 0.1, kStepDeg, kStepDeg, "test"));
    const BodyParams<double> p = MakeBodyParams(1.0, Diag(0.004, 0.004, 0.004), area, 0.1, {0, 0, 0}, 0, NAN);
    return SimulateTrajectory(m, MakeBody(p, p0, v0, q0, w0));
  };
  const TrajectoryResult point = run(Dof::k3, kIdentity, {0, 0, 0});
  const TrajectoryResult still = run(Dof::k6, Normalized(Quatd{0.9, 0.1, -0.3, 0.2}), {0, 0, 0});
  const TrajectoryResult spin = run(Dof::k6, Normalized(Quatd{0.9, 0.1, -0.3, 0.2}), {1, -2, 0.5});
  // Interpolation error of the sphere table: each component of C = -CD x_w is
  // a product of sines and cosines sampled every D = 5 deg; bilinear
  // interpolation errs by at most (D^2/8)(|f_aa| + |f_bb|) <= D^2/4 per
  // component, sqrt(3) D^2/4 CD in |C|. The trajectory deviates by at most about
  // that fraction of the displacement drag causes (twice, for safety).
  const double D = kStepDeg * kDegToRad;
  const double eps = std::sqrt(3.0) * D * D / 4.0;
  const Vec3d p_vacuum = p0 + t_end * v0 + (0.5 * t_end * t_end) * g;
  const double drag_shift = Norm(p_vacuum - point.lane.x.p_W());
  const double tol = 2.0 * eps * drag_shift;
  const double e_still = Norm(still.lane.x.p_W() - point.lane.x.p_W());
  const double e_spin = Norm(spin.lane.x.p_W() - point.lane.x.p_W());
  const double e_spin_still = Norm(spin.lane.x.p_W() - still.lane.x.p_W());
  MESSAGE("sphere vs 3-DOF after " << t_end << " s: non-spinning " << e_still << " m, spinning " << e_spin
                                   << " m, spinning vs non-spinning " << e_spin_still << " m; bound " << tol
                                   << " m (drag displacement " << drag_shift << " m)");
  CHECK(e_still <= tol);
  CHECK(e_spin <= tol);
  CHECK(e_spin_still <= tol);
  // the sphere table has no moments: the spin is unchanged
  CHECK(Norm(spin.lane.x.w_B() - Vec3d{1, -2, 0.5}) <= 1e-12);
}

}  // namespace dtraj::test
