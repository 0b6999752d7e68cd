// End conditions and step control of the lane stepper, through the scalar driver.
#include <doctest/doctest.h>

#include "support/models.hpp"

namespace dtraj::test {
namespace {

BodyInit Ball(const Vec3d& p0, const Vec3d& v0, double mass = 1.0) {
  return MakeBody(MakeBodyParams(mass, Diag(1, 1, 1), 0.01, 0.1, {0, 0, 0}, 0, NAN), p0, v0, kIdentity, {0, 0, 0});
}

SimulationModel SphereModel(Method method, double t_max) {
  SimulationModel m = BaseModel({0, 0, -kStandardGravity}, 0.01, t_max);
  m.integrator.method = method;
  for (int i = 0; i < BodyState<double>::kSize; ++i) m.integrator.tol.abs[i] = m.integrator.tol.rel[i] = 1e-8;
  m.tables.Add(MakeSphereDatabase({0.0, 0.5, 2.0}, {0.5, 0.55, 1.0}, 0.01, 0.1, 30.0, 30.0, "test"));
  return m;
}

// A uniform gas in a finite box, through the FlowField interface.
class BoxField : public FlowField {
 public:
  bool Sample(const Vec3d& p_W, double, FieldHint* hint, GasSample* out) const override {
    if (p_W.x < -1e3 || p_W.x > 1e3) return false;
    hint->cell = 1;
    *out = {1.225, 101325.0, 288.15, 340.29398744, {8.0, -3.0, 0.0}, 1.0};
    return true;
  }
};

}  // namespace

TEST_CASE("the last step lands exactly on the time limit") {
  SimulationModel m = SphereModel(Method::kRk4, 1.234);
  m.integrator.dt_s = 0.1;
  const TrajectoryResult r = SimulateTrajectory(m, Ball({0, 0, 100}, {1, 0, 0}));
  CHECK(r.status == LaneStatus::kTimeLimit);
  CHECK(r.lane.t_s == 1.234);
  CHECK(r.lane.steps == 13);
}

TEST_CASE("fixed-step times are n dt exactly: no drift, no extra step, the last row at t_max") {
  // accumulated sums of dt drift (0.1 + 0.1 + 0.1 = 0.30000000000000004) and
  // used to end such runs with an extra ~2e-13 s step and a near-duplicate row
  for (double dt : {0.1, 0.01, 0.002, 0.0005, 0.003}) {
    CAPTURE(dt);
    SimulationModel m = SphereModel(Method::kRk4, 1.0);
    m.integrator.dt_s = dt;
    HistoryOptions h;
    h.enabled = true;
    const TrajectoryResult r = SimulateTrajectory(m, Ball({0, 0, 100}, {3, 0, 1}), h);
    CHECK(r.status == LaneStatus::kTimeLimit);
    CHECK(r.lane.t_s == 1.0);
    const double n = std::ceil(1.0 / dt - 1e-9);  // 0.003 does not divide 1: one shorter last step
    CHECK(r.lane.steps == n);
    REQUIRE(r.history.size() == std::size_t(n) + 1);
    for (std::size_t i = 0; i + 1 < r.history.size(); ++i) CHECK(r.history[i].t_s == double(i) * dt);
    CHECK(r.history.back().t_s == 1.0);
    CHECK(r.history.back().t_s - r.history[r.history.size() - 2].t_s > 0.5 * std::fmod(1.0, dt) - 1e-12);
  }
}

TEST_CASE("a body released at t0 keeps the grid t0 + n dt") {
  SimulationModel m = SphereModel(Method::kRk4, 2.0);
  m.integrator.dt_s = 0.01;
  BodyInit b = Ball({0, 0, 100}, {3, 0, 1});
  b.t0_s = 0.25;
  HistoryOptions h;
  h.enabled = true;
  const TrajectoryResult r = SimulateTrajectory(m, b, h);
  CHECK(r.lane.t_s == 2.0);
  for (std::size_t i = 0; i + 1 < r.history.size(); ++i) CHECK(r.history[i].t_s == 0.25 + double(i) * 0.01);
}

TEST_CASE("output times: every method writes its rows at t0 + k history_dt exactly, and the last at t_max") {
  for (Method method : {Method::kRk4, Method::kRk4Doubling, Method::kDormandPrince54}) {
    CAPTURE(static_cast<int>(method));
    SimulationModel m = SphereModel(method, 1.0);
    m.integrator.dt_s = 0.03;           // does not divide the output interval
    m.integrator.output_dt_s = 0.125;
    HistoryOptions h;
    h.enabled = true;
    h.every_n_steps = 1000;             // not used with output times
    const TrajectoryResult r = SimulateTrajectory(m, Ball({0, 0, 100}, {30, 0, 10}), h);
    CHECK(r.status == LaneStatus::kTimeLimit);
    REQUIRE(r.history.size() == 9);
    for (std::size_t i = 0; i < r.history.size(); ++i) CHECK(r.history[i].t_s == 0.125 * double(i));
    // the rows are integrator states: against an unclipped run of the same
    // method the state agrees to the method's accuracy (the sphere's drag is smooth)
    SimulationModel fine = m;
    fine.integrator.output_dt_s = 0;
    fine.integrator.dt_s = 1e-3;
    SetTolerances(&fine, 1e-12);
    const TrajectoryResult ref = SimulateTrajectory(fine, Ball({0, 0, 100}, {30, 0, 10}));
    CHECK(r.lane.x.s[0] == doctest::Approx(ref.lane.x.s[0]).epsilon(method == Method::kRk4 ? 1e-7 : 1e-6));
    CHECK(r.lane.x.s[2] == doctest::Approx(ref.lane.x.s[2]).epsilon(method == Method::kRk4 ? 1e-7 : 1e-6));
  }
}

TEST_CASE("ground and box crossings are located inside the step, for every method") {
  for (Method method : {Method::kRk4, Method::kRk4Doubling, Method::kDormandPrince54}) {
    CAPTURE(static_cast<int>(method));
    SimulationModel m = SphereModel(method, 100.0);
    m.integrator.dt_s = 0.5;  // long steps: the crossing must be found inside one
    m.end.ground = true;
    m.end.ground_altitude_m = 3.0;
    const TrajectoryResult g = SimulateTrajectory(m, Ball({0, 0, 50}, {5, 0, 0}));
    CHECK(g.status == LaneStatus::kGround);
    CHECK(std::fabs(g.lane.x.p_W().z - 3.0) <= m.end.event_tolerance_m);
    m.end.box = true;
    m.end.box_min_W = {-10, -10, -10};
    m.end.box_max_W = {20, 10, 100};
    const TrajectoryResult b = SimulateTrajectory(m, Ball({0, 0, 50}, {60, 0, 0}));
    CHECK(b.status == LaneStatus::kExitedDomain);
    CHECK(std::fabs(b.lane.x.p_W().x - 20.0) <= m.end.event_tolerance_m);
  }
}

TEST_CASE("a body released below the ground ends at once, one on it may lift off") {
  SimulationModel m = SphereModel(Method::kRk4, 10.0);
  m.end.ground = true;
  CHECK(SimulateTrajectory(m, Ball({0, 0, -1}, {0, 0, 10})).status == LaneStatus::kGround);
  const TrajectoryResult up = SimulateTrajectory(m, Ball({0, 0, 0}, {0, 0, 10}));
  CHECK(up.status == LaneStatus::kGround);
  CHECK(up.lane.t_s > 1.5);
}

TEST_CASE("out-of-table: counted under clamp, ends the trajectory under stop") {
  SimulationModel m = SphereModel(Method::kRk4, 60.0);
  m.tables = AeroTableSet();
  m.tables.Add(MakeSphereDatabase({0.0, 0.1}, {0.5, 0.5}, 0.01, 0.1, 30.0, 30.0, "test"));
  // a dense body falling from 8 km passes Mach 0.1 (34 m/s) within seconds
  const BodyInit b = Ball({0, 0, 8000}, {0, 0, 0}, 50.0);
  m.dynamics.aero.out_of_table = OutOfTablePolicy::kClamp;
  const TrajectoryResult clamp = SimulateTrajectory(m, b);
  CHECK(clamp.status == LaneStatus::kTimeLimit);
  CHECK(clamp.lane.out_of_table_steps > 100);
  m.dynamics.aero.out_of_table = OutOfTablePolicy::kStop;
  const TrajectoryResult stop = SimulateTrajectory(m, b);
  CHECK(stop.status == LaneStatus::kOutOfTable);
  CHECK(Norm(stop.lane.x.v_W()) <= 0.1 * 340.3);  // the last state inside the table
  CHECK(stop.lane.t_s < 5.0);
}

TEST_CASE("a non-finite state ends the lane with its last finite state") {
  for (Method method : {Method::kRk4, Method::kDormandPrince54}) {
    SimulationModel m = SphereModel(method, 10.0);
    BodyInit b = Ball({0, 0, 100}, {1, 0, 0});
    b.params.F_extra_B = {NAN, 0, 0};
    const TrajectoryResult r = SimulateTrajectory(m, b);
    CHECK(r.status == LaneStatus::kNonFinite);
    CHECK(AllFinite(r.lane.x));
  }
}

TEST_CASE("Dormand-Prince reuses its last stage: 6 evaluations per attempt") {
  SimulationModel m = SphereModel(Method::kDormandPrince54, 20.0);
  const TrajectoryResult r = SimulateTrajectory(m, Ball({0, 0, 5000}, {30, 0, 0}));
  CHECK(r.lane.steps > 10);
  CHECK(r.lane.evals == 1 + 6 * (r.lane.steps + r.lane.rejected));
  SimulationModel d = SphereModel(Method::kRk4Doubling, 20.0);
  const TrajectoryResult rd = SimulateTrajectory(d, Ball({0, 0, 5000}, {30, 0, 0}));
  CHECK(rd.lane.evals == 11 * (rd.lane.steps + rd.lane.rejected));
}

TEST_CASE("a CFD field overrides the ambient air, and the steps-per-cell limit holds") {
  BoxField field;
  SimulationModel m = SphereModel(Method::kRk4, 3.0);
  m.env.atmosphere = AtmosphereKind::kUniform;
  m.env.field = &field;
  const TrajectoryResult f = SimulateTrajectory(m, Ball({0, 0, 100}, {20, 0, 0}));
  // the same flow as an analytic constant wind in uniform air: identical numbers
  SimulationModel a = SphereModel(Method::kRk4, 3.0);
  a.env.atmosphere = AtmosphereKind::kUniform;
  a.env.wind.kind = WindKind::kConstant;
  a.env.wind.v_ref_W = {8.0, -3.0, 0.0};
  const TrajectoryResult w = SimulateTrajectory(a, Ball({0, 0, 100}, {20, 0, 0}));
  for (int i = 0; i < 13; ++i) CHECK(f.lane.x.s[i] == w.lane.x.s[i]);
  // cells of 1 m, at least 4 steps per cell: every step h <= 1 m / (4 |v|),
  // |v| the speed at the step's start
  m.integrator.steps_per_cell = 4.0;
  m.integrator.dt_s = 1.0;
  HistoryOptions every_step;
  every_step.enabled = true;
  const TrajectoryResult c = SimulateTrajectory(m, Ball({0, 0, 100}, {20, 0, 0}), every_step);
  REQUIRE(c.history.size() > 100);
  double worst = 0;
  for (std::size_t i = 1; i < c.history.size(); ++i)
    worst = std::max(worst, (c.history[i].t_s - c.history[i - 1].t_s) * Norm(c.history[i - 1].x.v_W()));
  CHECK(worst <= 0.25 * (1 + 1e-12));
  CHECK(worst >= 0.25 * (1 - 1e-12));  // the limit, not the 1 s step, set the steps
}

}  // namespace dtraj::test
