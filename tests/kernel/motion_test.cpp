// Prescribed rigid motions (kernel/motion.hpp) against closed forms: the
// cubic Hermite position reproduces cubics (given velocities) and quadratics
// (estimated ones) to round-off, the velocity and angular velocity are the
// derivatives of the pose, a constant-rate rotation is reproduced between the
// table's times, and the lift-off law is its formula.
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "kernel/euler.hpp"
#include "kernel/motion.hpp"

namespace dtraj {
namespace {

Vec3d Cubic(double t) { return {1.0 + 2.0 * t - 0.5 * t * t + 0.25 * t * t * t, -3.0 + 0.1 * t * t * t, 5.0 - t * t}; }
Vec3d CubicRate(double t) { return {2.0 - t + 0.75 * t * t, 0.3 * t * t, -2.0 * t}; }
Vec3d Quadratic(double t) { return {4.0 - 2.0 * t + 3.0 * t * t, 0.5 * t * t, 7.0 + t}; }
Vec3d QuadraticRate(double t) { return {-2.0 + 6.0 * t, t, 1.0}; }

const std::vector<double> kTimes = {0.0, 0.3, 1.0, 1.25, 2.5, 4.0};  // uneven

double Dist(const Vec3d& a, const Vec3d& b) { return Norm(a - b); }

TEST_CASE("motion: Hermite positions reproduce a cubic with its velocities, a quadratic without") {
  std::vector<Vec3d> p, v, pq;
  std::vector<Quatd> q(kTimes.size(), Quatd{1, 0, 0, 0});
  for (double t : kTimes) {
    p.push_back(Cubic(t));
    v.push_back(CubicRate(t));
    pq.push_back(Quadratic(t));
  }
  const Motion cubic = Motion::Table("cubic", kTimes, p, q, v);
  const Motion quad = Motion::Table("quadratic", kTimes, pq, q);
  for (double t = 0.0; t <= 4.0; t += 0.0137) {
    CAPTURE(t);
    CHECK(Dist(cubic.At(t).p_W, Cubic(t)) < 1e-13);
    CHECK(Dist(cubic.At(t).v_W, CubicRate(t)) < 1e-12);
    CHECK(Dist(quad.At(t).p_W, Quadratic(t)) < 1e-13);
    CHECK(Dist(quad.At(t).v_W, QuadraticRate(t)) < 1e-12);
  }
  for (std::size_t i = 0; i < kTimes.size(); ++i) CHECK(Dist(quad.velocities()[i], QuadraticRate(kTimes[i])) < 1e-12);
}

TEST_CASE("motion: the velocities are the pose's derivatives (central differences, O(h^2))") {
  std::vector<Vec3d> p;
  std::vector<Quatd> q;
  for (std::size_t i = 0; i < kTimes.size(); ++i) {
    const double t = kTimes[i];
    p.push_back({std::sin(t), std::cos(2 * t), t * t * t});
    q.push_back(QuatFromEuler321({0.3 * t * t, 0.2 * std::sin(t), 0.1 * t}));
  }
  const Motion m = Motion::Table("wobble", kTimes, p, q);
  const double h = 1e-5;
  for (double t = 0.05; t < 3.95; t += 0.0913) {
    if (std::fabs(std::remainder(t, 1.0)) < 2 * h) continue;
    bool at_node = false;
    for (double tk : kTimes) at_node = at_node || std::fabs(t - tk) < 2 * h;  // the derivative jumps there (C1 in p only)
    if (at_node) continue;
    CAPTURE(t);
    const FramePose f = m.At(t), a = m.At(t - h), b = m.At(t + h);
    CHECK(Dist((1.0 / (2 * h)) * (b.p_W - a.p_W), f.v_W) < 1e-8);
    // dq/dt = 1/2 q (x) (0, w_F), w_F = R^T w_W
    const Vec3d w_F = RotateInv(ToMatrix(f.q_WF), f.w_W);
    const Quatd dq = QuatRate(f.q_WF, w_F);
    CHECK(std::fabs((b.q_WF.w - a.q_WF.w) / (2 * h) - dq.w) < 1e-8);
    CHECK(std::fabs((b.q_WF.x - a.q_WF.x) / (2 * h) - dq.x) < 1e-8);
    CHECK(std::fabs((b.q_WF.z - a.q_WF.z) / (2 * h) - dq.z) < 1e-8);
  }
  // position is C1 across a node: the velocity is continuous there
  CHECK(Dist(m.At(1.0 - 1e-9).v_W, m.At(1.0 + 1e-9).v_W) < 1e-6);
}

TEST_CASE("motion: a constant-rate rotation is reproduced between the table's times; the shorter arc is taken") {
  const Vec3d n = (1.0 / std::sqrt(3.0)) * Vec3d{1, -1, 1};
  const double omega = 0.7;  // rad/s
  const Quatd q0 = QuatFromEuler321({0.4, -0.2, 1.1});
  std::vector<Quatd> q;
  std::vector<Vec3d> p(kTimes.size(), Vec3d{0, 0, 0});
  for (std::size_t i = 0; i < kTimes.size(); ++i) {
    Quatd qi = q0 * AxisAngle(n, omega * kTimes[i]);
    if (i % 2 == 1) qi = {-qi.w, -qi.x, -qi.y, -qi.z};  // the same attitudes, signs flipped: no effect
    q.push_back(qi);
  }
  const Motion m = Motion::Table("spin", kTimes, p, q);
  for (double t = 0.0; t <= 4.0; t += 0.031) {
    CAPTURE(t);
    const FramePose f = m.At(t);
    CHECK(AttitudeError(f.q_WF, q0 * AxisAngle(n, omega * t)) < 1e-12);
    CHECK(Dist(f.w_W, omega * Rotate(ToMatrix(q0), n)) < 1e-12);
  }
}

TEST_CASE("motion: at rest before the first time, on with the last rates after the last") {
  const Motion m = Motion::Table("line", {1.0, 3.0}, {{0, 0, 0}, {4, 0, 2}},
                                 {Quatd{1, 0, 0, 0}, AxisAngle({0, 0, 1}, 0.5)});
  const FramePose before = m.At(0.5);
  CHECK(Dist(before.p_W, {0, 0, 0}) == 0.0);
  CHECK(Norm(before.v_W) == 0.0);
  CHECK(Norm(before.w_W) == 0.0);
  const FramePose after = m.At(5.0);
  CHECK(Dist(after.p_W, {8, 0, 4}) < 1e-14);
  CHECK(Dist(after.v_W, {2, 0, 1}) < 1e-14);
  CHECK(AttitudeError(after.q_WF, AxisAngle({0, 0, 1}, 1.0)) < 1e-14);
  CHECK(Dist(after.w_W, {0, 0, 0.25}) < 1e-14);
  const Motion fixed = Motion::Fixed("pad", {1, 2, 3}, AxisAngle({1, 0, 0}, 0.3));
  CHECK(Dist(fixed.At(100.0).p_W, {1, 2, 3}) == 0.0);
  CHECK(Norm(fixed.At(100.0).v_W) == 0.0);
}

TEST_CASE("motion: the lift-off law is its closed form") {
  LiftoffLaw law;
  law.release_time_s = 1.5;
  law.acceleration_mps2 = 11.8;
  law.direction_W = {0, 0, 2};  // normalised
  law.drift_mps2_W = {0.2, -0.1, 0};
  law.roll_rate_radps = 0.05;
  const Vec3d p0{0, 0, 10};
  const Quatd q0 = AxisAngle({0, 0, 1}, 0.25);
  const Motion m = Motion::Liftoff("vehicle", p0, q0, law);
  const FramePose held = m.At(1.0);
  CHECK(Dist(held.p_W, p0) == 0.0);
  CHECK(Norm(held.v_W) == 0.0);
  CHECK(Norm(held.w_W) == 0.0);
  const double tau = 3.0;
  const FramePose f = m.At(1.5 + tau);
  const Vec3d a{0.2, -0.1, 11.8};
  CHECK(Dist(f.p_W, p0 + (0.5 * tau * tau) * a) < 1e-12);
  CHECK(Dist(f.v_W, tau * a) < 1e-13);
  CHECK(AttitudeError(f.q_WF, AxisAngle({0, 0, 1}, 0.25 + 0.05 * tau)) < 1e-14);
  CHECK(Dist(f.w_W, {0, 0, 0.05}) < 1e-15);
  // a point on the vehicle moves with it: its velocity is v + w x r
  const Vec3d r_W = f.PointW({3.7, 0, 20}) - f.p_W;
  CHECK(Dist(f.PointVelocityW(f.PointW({3.7, 0, 20})), f.v_W + Cross(f.w_W, r_W)) == 0.0);
}

TEST_CASE("motion: bad tables are refused, naming the entry") {
  const Quatd I{1, 0, 0, 0};
  CHECK_THROWS_WITH_AS(Motion::Table("m", {0.0, 1.0, 1.0}, {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {I, I, I}),
                       "motion 'm', entry 3: times must increase (this one is not after the one before)",
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(Motion::Table("m", {0.0, 1.0}, {{0, 0, 0}, {1, 0, 0}}, {I, Quatd{0, 0, 0, 0}}),
                       "motion 'm', entry 2: attitude quaternion is zero", std::invalid_argument);
  CHECK_THROWS_AS(Motion::Table("m", {0.0, 1.0}, {{0, 0, 0}}, {I, I}), std::invalid_argument);
  CHECK_THROWS_AS(Motion::Table("m", {}, {}, {}), std::invalid_argument);
  CHECK_THROWS_AS(Motion::Table("m", {0.0, NAN}, {{0, 0, 0}, {1, 0, 0}}, {I, I}), std::invalid_argument);
  LiftoffLaw law;
  law.direction_W = {0, 0, 0};
  CHECK_THROWS_AS(Motion::Liftoff("m", {0, 0, 0}, I, law), std::invalid_argument);
}

}  // namespace
}  // namespace dtraj
