// Order of accuracy (docs/verification.md §3) and the adaptive controllers: RK4 error
// ratios of ~16 per halving of dt on attitude, rates and position; Dormand-
// Prince ~32; adaptive runs meet their tolerance with fewer steps than a fixed
// step of the same accuracy.
#include <doctest/doctest.h>

#include "support/models.hpp"

namespace dtraj::test {
namespace {

const Quatd kQ0 = Normalized(Quatd{0.9, 0.1, -0.3, 0.2});
constexpr double kIt = 2.0, kIa = 0.5;
const Vec3d kW0{0.3, -0.2, 5.0};

Quatd ExactAttitude(double t) {
  const double lambda = (kIa - kIt) / kIt * kW0.z;
  const Vec3d H_W = Rotate(ToMatrix(kQ0), Vec3d{kIt * kW0.x, kIt * kW0.y, kIa * kW0.z});
  const double H = Norm(H_W);
  return AxisAngle((1.0 / H) * H_W, H / kIt * t) * kQ0 * AxisAngle({0, 0, 1}, -lambda * t);
}
Vec3d ExactRate(double t) {
  const double lambda = (kIa - kIt) / kIt * kW0.z;
  const double c = std::cos(lambda * t), s = std::sin(lambda * t);
  return {kW0.x * c - kW0.y * s, kW0.x * s + kW0.y * c, kW0.z};
}

SimulationModel SpinModel(Method method, double dt, double t_end) {
  SimulationModel m = BaseModel({0, 0, 0}, dt, t_end);
  m.integrator.method = method;
  m.tables.Add(ZeroAero());
  return m;
}
BodyInit SpinBody() {
  return MakeBody(MakeBodyParams(1.0, Diag(kIt, kIt, kIa), 1.0, 1.0, {0, 0, 0}, 0, NAN), {0, 0, 0}, {0, 0, 0}, kQ0,
                  kW0);
}

// A fixed step for an embedded method: the controller may neither change the
// step nor reject it.
void ForceFixedStep(IntegratorSettings* s, double dt) {
  s->dt_s = s->dt_min_s = s->dt_max_s = dt;
  for (int i = 0; i < BodyState<double>::kSize; ++i) s->tol.abs[i] = s->tol.rel[i] = 1e300;
}

// Fall from rest, docs/verification.md §1 (a): x = (v_t^2/g) ln cosh(g t / v_t).
constexpr double kRho = 1.225, kCd = 0.5, kK = 1e-3, kG = 9.80665;
constexpr double kArea = 2.0 * kK / (kRho * kCd);
SimulationModel FallModel(Method method, double dt, double t_end) {
  SimulationModel m = BaseModel({0, 0, -kG}, dt, t_end);
  m.integrator.method = method;
  m.env.uniform.rho_kgpm3 = kRho;
  m.tables.Add(MakeSphereDatabase({0.0}, {kCd}, kArea, 0.1, 90.0, 90.0, "test"));
  return m;
}
BodyInit FallBody() {
  return MakeBody(MakeBodyParams(1.0, Diag(1, 1, 1), kArea, 0.1, {0, 0, 0}, 0, NAN), {0, 0, 5000}, {0, 0, 0},
                  kIdentity, {0, 0, 0});
}
double FallDistance(double t) {
  const double vt = std::sqrt(kG / kK);
  return vt * vt / kG * std::log(std::cosh(kG * t / vt));
}

}  // namespace

TEST_CASE("RK4 is fourth order on attitude and rates (docs/verification.md §3, first vector)") {
  const double dts[] = {0.02, 0.01, 0.005, 0.0025};
  const double published_q[] = {3.2695e-6, 2.0082e-7, 1.2440e-8, 7.7407e-10};
  const double published_w[] = {2.6023e-6, 1.6265e-7, 1.0166e-8, 6.3537e-10};
  double eq[4], ew[4];
  for (int i = 0; i < 4; ++i) {
    const TrajectoryResult r = SimulateTrajectory(SpinModel(Method::kRk4, dts[i], 7.3), SpinBody());
    eq[i] = AttitudeError(r.lane.x.q_WB(), ExactAttitude(7.3));
    ew[i] = Norm(r.lane.x.w_B() - ExactRate(7.3));
    // same method, same problem: the published errors to their 5 digits (a few
    // percent allows for a last step shortened by round-off of t)
    CHECK(RelErr(eq[i], published_q[i]) <= 0.02);
    CHECK(RelErr(ew[i], published_w[i]) <= 0.02);
  }
  for (int i = 1; i < 4; ++i) {
    MESSAGE("RK4 attitude error ratio at dt=" << dts[i] << ": " << eq[i - 1] / eq[i] << ", rate " << ew[i - 1] / ew[i]);
    CHECK(eq[i - 1] / eq[i] >= 14.0);
    CHECK(eq[i - 1] / eq[i] <= 18.0);
    CHECK(ew[i - 1] / ew[i] >= 14.0);
    CHECK(ew[i - 1] / ew[i] <= 18.0);
  }
}

TEST_CASE("RK4 is fourth order on position (docs/verification.md §3, second vector)") {
  const double hs[] = {1.0, 0.5, 0.25, 0.125};
  const double published[] = {5.86e-4, 3.91e-5, 2.52e-6, 1.60e-7};
  double e[4];
  for (int i = 0; i < 4; ++i) {
    const TrajectoryResult r = SimulateTrajectory(FallModel(Method::kRk4, hs[i], 20.0), FallBody());
    e[i] = std::fabs((5000.0 - r.lane.x.p_W().z) - FallDistance(20.0));
    CHECK(RelErr(e[i], published[i]) <= 0.01);  // 3 printed digits
  }
  for (int i = 1; i < 4; ++i) {
    MESSAGE("RK4 position error ratio at h=" << hs[i] << ": " << e[i - 1] / e[i]);
    CHECK(e[i - 1] / e[i] >= 14.0);
    CHECK(e[i - 1] / e[i] <= 18.0);
  }
}

TEST_CASE("Dormand-Prince 5(4) at a fixed step is fifth order") {
  const double dts[] = {0.04, 0.02, 0.01};
  double e[3];
  for (int i = 0; i < 3; ++i) {
    SimulationModel m = SpinModel(Method::kDormandPrince54, dts[i], 7.2);
    ForceFixedStep(&m.integrator, dts[i]);
    const TrajectoryResult r = SimulateTrajectory(m, SpinBody());
    e[i] = AttitudeError(r.lane.x.q_WB(), ExactAttitude(7.2));
    CHECK(r.lane.rejected == 0);
  }
  for (int i = 1; i < 3; ++i) {
    MESSAGE("DP54 attitude error ratio at dt=" << dts[i] << ": " << e[i - 1] / e[i]);
    // 2^5 = 32; the same 14/16..18/16 band as the RK4 test
    CHECK(e[i - 1] / e[i] >= 28.0);
    CHECK(e[i - 1] / e[i] <= 36.0);
  }
}

TEST_CASE("adaptive steps meet the tolerance with fewer steps than a fixed step of the same accuracy") {
  // fall from rest to 20 s: the acceleration decays from g to 0, so a good
  // controller lengthens the step as the body nears terminal speed
  const double t_end = 20.0, exact = FallDistance(t_end);
  for (Method method : {Method::kRk4Doubling, Method::kDormandPrince54}) {
    CAPTURE(static_cast<int>(method));
    SimulationModel m = FallModel(method, 0.01, t_end);
    const double tol = 1e-9;
    for (int i = 0; i < BodyState<double>::kSize; ++i) m.integrator.tol.abs[i] = m.integrator.tol.rel[i] = tol;
    m.integrator.dt_max_s = 10.0;
    const TrajectoryResult ra = SimulateTrajectory(m, FallBody());
    const double err = std::fabs((5000.0 - ra.lane.x.p_W().z) - exact);
    // local errors below tol (abs + rel |x|, |x| ~ 5000 m) over N steps add up to
    // at most N tol (1 + |x|): the global bound the controller promises
    const double bound = ra.lane.steps * tol * (1.0 + 5000.0);
    CHECK(err <= bound);
    CHECK(ra.lane.min_step_steps == 0);
    // the fixed RK4 step as accurate, from the h^4 error law fitted at h = 0.125 s
    // (inside the asymptotic range: the order test above shows ratios of ~15.8 there)
    const TrajectoryResult rf = SimulateTrajectory(FallModel(Method::kRk4, 0.125, t_end), FallBody());
    const double fixed_err = std::fabs((5000.0 - rf.lane.x.p_W().z) - exact);
    const double fixed_steps = rf.lane.steps * std::pow(fixed_err / err, 0.25);
    MESSAGE("adaptive method " << static_cast<int>(method) << ": error " << err << " m in " << ra.lane.steps
                               << " steps (" << ra.lane.evals << " evaluations, " << ra.lane.rejected
                               << " rejected); fixed RK4 needs " << fixed_steps << " steps for the same error");
    CHECK(ra.lane.steps < fixed_steps);
  }
}

}  // namespace dtraj::test
