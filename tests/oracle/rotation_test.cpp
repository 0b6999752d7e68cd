// Rotational oracles (docs/verification.md §2): torque-free axisymmetric body, the
// sphere with and without applied moments, and the Dzhanibekov flip of a
// general body, all with aero loads off (zero table) and no gravity.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "support/models.hpp"

namespace dtraj::test {
namespace {

const Quatd kQ0 = Normalized(Quatd{0.9, 0.1, -0.3, 0.2});

TrajectoryResult Spin(const Mat3d& I_B, const Vec3d& w0_B, const Quatd& q0, const Vec3d& M_B, double t_end,
                      double dt, bool diagonal, const HistoryOptions& hist = {}) {
  SimulationModel m = BaseModel({0, 0, 0}, dt, t_end);
  m.dynamics.inertia_diagonal = diagonal;
  const int id = m.tables.Add(ZeroAero());
  BodyParams<double> p = MakeBodyParams(1.0, I_B, 1.0, 1.0, {0, 0, 0}, id, NAN);
  p.M_extra_B = M_B;
  return SimulateTrajectory(m, MakeBody(p, {0, 0, 0}, {0, 0, 0}, q0, w0_B), hist);
}

// docs/verification.md §2: q(t) = q(h, Omega_p t) (x) q0 (x) q(z, -lambda t).
Quatd AxisymmetricAttitude(double It, double Ia, const Vec3d& w0, const Quatd& q0, double t) {
  const double lambda = (Ia - It) / It * w0.z;
  const Vec3d H_B0{It * w0.x, It * w0.y, Ia * w0.z};
  const Vec3d H_W = Rotate(ToMatrix(q0), H_B0);
  const double H = Norm(H_W);
  return AxisAngle((1.0 / H) * H_W, H / It * t) * q0 * AxisAngle({0, 0, 1}, -lambda * t);
}

void CheckQuat(const Quatd& got, const Quatd& want, double tol) {
  CHECK(AttitudeError(got, want) <= tol);
}

}  // namespace

TEST_CASE("torque-free axisymmetric body follows the exact precession (docs/verification.md §2)") {
  const double It = 2.0, Ia = 0.5;
  const Vec3d w0{0.3, -0.2, 5.0};
  // the published vector, to its 10 printed digits
  struct Row { double t; Vec3d w; Quatd q; };
  const Row rows[] = {{1.0, {-0.1318555435, 0.3355802671, 5.0}, {-0.8717560147, -0.3604839847, 0.0601334673, 0.3263076980}},
                      {7.3, {-0.3432220196, -0.1104474775, 5.0}, {0.9724702379, 0.1877613312, 0.0296259047, -0.1347947501}}};
  for (bool diagonal : {true, false}) {
    double worst = 0;
    for (const Row& row : rows) {
      const TrajectoryResult r = Spin(Diag(It, It, Ia), w0, kQ0, {0, 0, 0}, row.t, 1e-3, diagonal);
      CHECK(Norm(r.lane.x.w_B() - row.w) <= 2e-10);
      // an independent integration: attitude error <= 1e-10 rad at 7.3 s with RK4 at dt = 1e-3 s
      CheckQuat(r.lane.x.q_WB(), AxisymmetricAttitude(It, Ia, w0, kQ0, row.t), 1e-10);
      worst = std::max(worst, AttitudeError(r.lane.x.q_WB(), AxisymmetricAttitude(It, Ia, w0, kQ0, row.t)));
      const Quatd& q = r.lane.x.q_WB();
      const Quatd& e = row.q;
      const double s = (q.w * e.w + q.x * e.x + q.y * e.y + q.z * e.z) < 0 ? -1.0 : 1.0;
      CHECK(std::fabs(q.w - s * e.w) <= 2e-10);
      CHECK(std::fabs(q.x - s * e.x) <= 2e-10);
      CHECK(std::fabs(q.y - s * e.y) <= 2e-10);
      CHECK(std::fabs(q.z - s * e.z) <= 2e-10);
    }
    MESSAGE("axisymmetric torque-free, max attitude error [rad]: " << worst << std::string(diagonal ? " (diagonal path)" : " (full tensor)"));
  }
}

TEST_CASE("sphere: torque-free, constant body moment, moment parallel to the rate (docs/verification.md §2)") {
  const double I = 0.7;
  const Vec3d w0{1, -2, 0.5};
  SUBCASE("torque-free") {
    const TrajectoryResult r = Spin(Diag(I, I, I), w0, kQ0, {0, 0, 0}, 3.0, 1e-3, true);
    const Quatd exact = kQ0 * AxisAngle((1.0 / Norm(w0)) * w0, Norm(w0) * 3.0);
    // 3000 steps of round-off on a problem RK4 integrates to 1.5e-14 rad
    CheckQuat(r.lane.x.q_WB(), exact, 1e-12);
    CheckQuat(exact, {-0.7791366224, -0.2480362751, 0.5095131539, -0.2679934252}, 2e-10);
    CHECK(Norm(r.lane.x.w_B() - w0) <= 1e-13);
    MESSAGE("sphere torque-free attitude error [rad]: " << AttitudeError(r.lane.x.q_WB(), exact));
  }
  SUBCASE("constant body moment: w = w0 + M t / I exactly") {
    const Vec3d M{0.2, 0, -0.1};
    const TrajectoryResult r = Spin(Diag(I, I, I), w0, kQ0, M, 3.0, 1e-3, true);
    const Vec3d w_exact = w0 + (3.0 / I) * M;
    CHECK(Norm(r.lane.x.w_B() - w_exact) <= 1e-12);
    CHECK(Norm(w_exact - Vec3d{1.8571428571, -2, 0.0714285714}) <= 1e-10);
    MESSAGE("sphere constant moment, rate error [rad/s]: " << Norm(r.lane.x.w_B() - w_exact));
  }
  SUBCASE("moment parallel to w0") {
    const Vec3d n = (1.0 / Norm(w0)) * w0;
    const Vec3d M = 0.35 * n;
    const double t = 3.0, angle = Norm(w0) * t + 0.35 * t * t / (2 * I);
    CHECK(std::fabs(angle - 9.1238635424) <= 1e-9);
    const TrajectoryResult r = Spin(Diag(I, I, I), w0, kQ0, M, t, 1e-3, true);
    const Quatd exact = kQ0 * AxisAngle(n, angle);
    CheckQuat(exact, {0.2157663227, -0.5245006674, 0.7766149894, -0.2742500723}, 2e-10);
    // RK4's own error is 1.7e-12 rad; allow for round-off of 3000 steps
    CheckQuat(r.lane.x.q_WB(), exact, 1e-11);
    MESSAGE("sphere parallel moment attitude error [rad]: " << AttitudeError(r.lane.x.q_WB(), exact));
  }
}

TEST_CASE("Dzhanibekov flip: invariants conserved and the flip interval (docs/verification.md §2)") {
  const Mat3d I_B = Diag(1, 2, 3);
  const Vec3d w0{0.02, 1.0, 0.02};
  HistoryOptions hist;
  hist.enabled = true;
  hist.every_n_steps = 1;
  for (bool diagonal : {true, false}) {
    const TrajectoryResult r = Spin(I_B, w0, test::kIdentity, {0, 0, 0}, 62.0, 1e-3, diagonal, hist);
    REQUIRE(r.history.size() > 60000);
    auto invariants = [&](const BodyState<double>& x, double* two_T, double* H2, Vec3d* H_W) {
      const Vec3d w = x.w_B();
      const Vec3d H_B{w.x, 2 * w.y, 3 * w.z};
      *two_T = Dot(w, H_B);
      *H2 = Dot(H_B, H_B);
      *H_W = Rotate(ToMatrix(x.q_WB()), H_B);
    };
    double T0, H20, T, H2;
    Vec3d HW0, HW;
    invariants(r.history.front().x, &T0, &H20, &HW0);
    double drift = 0;
    std::vector<double> flips;
    for (std::size_t i = 1; i < r.history.size(); ++i) {
      const HistoryRow& a = r.history[i - 1];
      const HistoryRow& b = r.history[i];
      if (b.t_s <= 40.0) {
        invariants(b.x, &T, &H2, &HW);
        drift = std::max({drift, std::fabs(T / T0 - 1), std::fabs(H2 / H20 - 1), Norm(HW - HW0) / Norm(HW0)});
      }
      const double w2a = a.x.w_B().y, w2b = b.x.w_B().y;
      if ((w2a > 0) != (w2b > 0)) flips.push_back(a.t_s + (b.t_s - a.t_s) * w2a / (w2a - w2b));
    }
    // an independent integration: drift of 2T, |H|^2 and H_W over 40 s at dt = 1e-3 s <= 1e-12 (observed 3e-14)
    CHECK(drift <= 1e-12);
    const double expected[] = {9.714298, 26.862170, 44.010041, 61.157913};
    REQUIRE(flips.size() == 4);
    double worst = 0;
    for (int i = 0; i < 4; ++i) {
      CHECK(std::fabs(flips[i] - expected[i]) <= 1e-5);
      worst = std::max(worst, std::fabs(flips[i] - expected[i]));
      if (i > 0) CHECK(std::fabs(flips[i] - flips[i - 1] - 17.147871) <= 1e-5);
    }
    MESSAGE("Dzhanibekov: invariant drift " << drift << ", max flip-time error [s] " << worst);
  }
}

}  // namespace dtraj::test

namespace dtraj::test {

TEST_CASE("full inertia tensor: a body described in rotated axes flies the same motion") {
  // B' = B rotated by the constant C: I' = C I C^T, w' = C w, q_WB' = q_WB (x) C*.
  // The full-tensor path in B' must reproduce the diagonal path in B.
  const Mat3d I_B = Diag(1, 2, 3);
  const Vec3d w0{0.02, 1.0, 0.02};
  const Quatd q_BBp = Normalized(Quatd{0.8, 0.3, -0.4, 0.2});  // B' relative to B
  const Mat3d C = ToMatrix(Conj(q_BBp));                          // maps B vectors to B'
  Mat3d I_Bp{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += C.m[3 * i + k] * I_B.m[4 * k] * C.m[3 * j + k];
      I_Bp.m[3 * i + j] = s;
    }
  const TrajectoryResult a = Spin(I_B, w0, kQ0, {0, 0, 0}, 20.0, 1e-3, true);
  const TrajectoryResult b = Spin(I_Bp, Rotate(C, w0), kQ0 * q_BBp, {0, 0, 0}, 20.0, 1e-3, false);
  const double eq = AttitudeError(b.lane.x.q_WB(), a.lane.x.q_WB() * q_BBp);
  const double ew = Norm(b.lane.x.w_B() - Rotate(C, a.lane.x.w_B()));
  MESSAGE("full tensor vs diagonal in rotated axes after 20 s: attitude " << eq << " rad, rates " << ew << " rad/s");
  // both runs are RK4 at dt = 1e-3 on the same motion; they differ by round-off,
  // amplified by the unstable intermediate-axis spin (about e^(0.58 t) over one flip)
  CHECK(eq <= 1e-10);
  CHECK(ew <= 1e-10);
}

}  // namespace dtraj::test
