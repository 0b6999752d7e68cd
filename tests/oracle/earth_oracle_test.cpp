// Rotating-Earth oracles (issue 7; docs/verification.md §5): the eastward deflection
// of a body dropped in vacuum, the Coriolis deflection of a horizontal
// launch, the torque-free tumbling brick of check case 2 (energy and inertial
// angular momentum), and the rotating and non-rotating equations agreeing in
// inertial space.
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "support/models.hpp"

namespace dtraj::test {
namespace {

constexpr double kSlug_kg = 14.593902937206364;
constexpr double kFt_m = 0.3048;
constexpr double kSlugFt2_kgm2 = kSlug_kg * kFt_m * kFt_m;

EarthModel Earth(EarthShape shape, double lat_deg, double h_m, double azimuth_deg, bool rotating,
                 EarthGravity g = EarthGravity::kJ2) {
  EarthSpec s;
  s.shape = shape;
  s.rotating = rotating;
  s.gravity = g;
  s.anchor = {lat_deg * kDegToRad, 0.0, h_m};
  s.azimuth_rad = azimuth_deg * kDegToRad;
  return MakeEarthModel(s);
}

// A vacuum model (zero aero table) on the given Earth; fixed-step RK4, no ground.
SimulationModel VacuumModel(const EarthModel& e, double dt_s, double t_end_s) {
  SimulationModel m = BaseModel({0, 0, 0}, dt_s, t_end_s);
  m.env.earth = e;
  m.tables.Add(ZeroAero());
  return m;
}

BodyParams<double> PointBody() { return MakeBodyParams(1.0, Diag(1, 1, 1), 1.0, 1.0, {0, 0, 0}, 0, NAN); }

// the small-time solution in a frame rotating at w with uniform gravity g:
// r = r0 + v0 t + g t^2/2 - (w x v0) t^2 - (w x g) t^3/3 + O(w^2 t^2, gradients)
Vec3d SmallTime(const Vec3d& r0, const Vec3d& v0, const Vec3d& g, const Vec3d& w, double t) {
  return r0 + t * v0 + (0.5 * t * t) * g - (t * t) * Cross(w, v0) - (t * t * t / 3.0) * Cross(w, g);
}

}  // namespace

TEST_CASE("a body dropped in vacuum is deflected east by omega g t^3 cos(lat) / 3") {
  // Round Earth, inverse-square gravitation, W = east-north-up at the anchor.
  const double H = 1000.0, T = 10.0;
  SUBCASE("at the equator") {
    const EarthModel e = Earth(EarthShape::kRound, 0.0, 0.0, 90.0, true, EarthGravity::kInverseSquare);
    const TrajectoryResult r =
        SimulateTrajectory(VacuumModel(e, 0.01, T), MakeBody(PointBody(), {0, 0, H}, {0, 0, 0}, kIdentity, {0, 0, 0}));
    REQUIRE(r.status == LaneStatus::kTimeLimit);
    const double r0 = kRoundEarthRadius_m + H, w = kWgs84Omega_radps;
    // at the equator the centrifugal term is radial: g is the effective gravity at the release point
    const double g = kWgs84Gm_m3ps2 / (r0 * r0) - w * w * r0;
    const double x_lead = w * g * T * T * T / 3.0;
    // Tolerance from the neglected terms, relative to x_lead (d: distance fallen, r0 = R + H):
    //  - gravity grows as the body falls, d'' = g (1 + 2 d/r0): x gains g T^2/(10 r0) = +1.54e-5;
    //  - the horizontal component of the central field, -g x/r0: -g T^2/(20 r0) = -7.7e-6;
    //  - the Eotvos lift of the eastward velocity, second order in omega: -(2 omega T)^2/20 = -1.1e-7;
    //  - RK4 at 0.01 s is exact for this nearly polynomial motion to ~1e-13.
    // The leading formula is held to 2.5e-5 (the sum of the magnitudes, 2.3e-5, with margin);
    // with the two gradient terms added (net +g T^2/(20 r0)), what is left, the
    // Eotvos term of 1.1e-7 and higher orders, is held to 3e-7.
    const double x = r.lane.x.p_W().x;
    const double rel = (x - x_lead) / x_lead;
    const double rel2 = (x - x_lead * (1 + g * T * T / (20 * r0))) / x_lead;
    MESSAGE("eastward deflection " << x << " m vs omega g t^3/3 = " << x_lead << " m: relative " << rel
                                   << " (2.5e-5); with the gravity-gradient terms " << rel2 << " (3e-7)");
    CHECK(std::fabs(rel) <= 2.5e-5);
    CHECK(std::fabs(rel2) <= 3e-7);
    CHECK(std::fabs(r.lane.x.p_W().y) <= 1e-9);  // no north-south drift at the equator
  }
  SUBCASE("at latitude 60 deg: the cos(lat) factor") {
    const EarthModel e = Earth(EarthShape::kRound, 60.0, 0.0, 90.0, true, EarthGravity::kInverseSquare);
    const TrajectoryResult r =
        SimulateTrajectory(VacuumModel(e, 0.01, T), MakeBody(PointBody(), {0, 0, H}, {0, 0, 0}, kIdentity, {0, 0, 0}));
    // effective gravity at the release point (it leans towards the equator by ~1.5 mrad)
    const Vec3d g = ApparentGravityW(e, {0, 0, H});
    const double x_lead = kWgs84Omega_radps * (-g.z) * std::cos(60 * kDegToRad) * T * T * T / 3.0;
    const double x_vec = SmallTime({0, 0, H}, {0, 0, 0}, g, EarthRateW(e), T).x;
    const double x = r.lane.x.p_W().x;
    MESSAGE("latitude 60: eastward " << x << " m, omega g cos(lat) t^3/3 = " << x_lead << " m, with the leaning g "
                                     << x_vec << " m");
    // same neglected terms as at the equator (2.3e-5); the leaning of g adds
    // g_north tan(lat)/g_up = 2.6e-3 to the scalar formula, which the vector one includes
    CHECK(std::fabs(x - x_vec) / x_vec <= 2.5e-5);
    CHECK(std::fabs(x - x_lead) / x_lead <= 4e-3);
  }
}

TEST_CASE("the Coriolis deflection of a horizontal launch (small-time formula)") {
  // WGS-84, J2, latitude 45 deg, W = east-north-up; 100 m/s horizontally for 5 s.
  const double T = 5.0, v0 = 100.0, lat = 45 * kDegToRad;
  const EarthModel e = Earth(EarthShape::kWgs84, 45.0, 0.0, 90.0, true);
  const Vec3d g = ApparentGravityW(e, {0, 0, 0}), w = EarthRateW(e);
  // Tolerance: the east (north) component of the small-time formula for a
  // northward (eastward) launch has no O(w^2) term (w x (w x v0) and the
  // centrifugal gradient lie in the meridian plane), and the gravity gradient
  // has no east-north or east-up coupling (the field is symmetric about the
  // meridian plane). What is left: the gradient along the deflection itself,
  // (g/r) x t^2/12 = 5e-7 m, and Coriolis on the gradient-induced velocity,
  // 2 w sin(lat) (g/r) v0 t^5/120 = 4e-7 m: 9e-7 m together, held to 3e-6 m.
  SUBCASE("northward: deflected to the right (east)") {
    const TrajectoryResult r = SimulateTrajectory(
        VacuumModel(e, 0.01, T), MakeBody(PointBody(), {0, 0, 0}, {0, v0, 0}, kIdentity, {0, 0, 0}));
    const double x = r.lane.x.p_W().x;
    const double x_formula = SmallTime({0, 0, 0}, {0, v0, 0}, g, w, T).x;
    const double x_coriolis = kWgs84Omega_radps * std::sin(lat) * v0 * T * T;  // the horizontal-motion part
    MESSAGE("northward launch: east " << x << " m, formula " << x_formula << " m (of which omega sin(lat) v0 t^2 = "
                                      << x_coriolis << " m), difference " << x - x_formula << " m (3e-6)");
    CHECK(std::fabs(x - x_formula) <= 3e-6);
  }
  SUBCASE("eastward: deflected to the right (south)") {
    const TrajectoryResult r = SimulateTrajectory(
        VacuumModel(e, 0.01, T), MakeBody(PointBody(), {0, 0, 0}, {v0, 0, 0}, kIdentity, {0, 0, 0}));
    const double y = r.lane.x.p_W().y;
    const double y_formula = SmallTime({0, 0, 0}, {v0, 0, 0}, g, w, T).y;
    MESSAGE("eastward launch: north " << y << " m, formula " << y_formula << " m (-omega sin(lat) v0 t^2 = "
                                      << -kWgs84Omega_radps * std::sin(lat) * v0 * T * T << " m), difference "
                                      << y - y_formula << " m (3e-6)");
    CHECK(y < 0);
    CHECK(std::fabs(y - y_formula) <= 3e-6);
  }
}

namespace {

// Check case 2: the tumbling brick, no aero, WGS-84 rotating with J2, from
// 30,000 ft at latitude 0, longitude 0, Euler angles zero relative to NED,
// inertial body rates (10, 20, 30) deg/s, 30 s.
struct BrickRun {
  double max_dT, max_dH, drift_H_W;  // relative: energy, inertial angular momentum, momentum in W
};

BrickRun Brick(double dt) {
  const EarthModel e = Earth(EarthShape::kWgs84, 0.0, 0.0, 90.0, true);
  SimulationModel m = VacuumModel(e, dt, 30.0);
  const Mat3d I = Diag(0.001894220 * kSlugFt2_kgm2, 0.006211019 * kSlugFt2_kgm2, 0.007194665 * kSlugFt2_kgm2);
  const BodyParams<double> p = MakeBodyParams(0.155404754 * kSlug_kg, I, 0.22222 * kFt_m * kFt_m, 0.33333 * kFt_m,
                                              {0, 0, 0}, 0, NAN);
  const Vec3d p0_W{0, 0, 30000 * kFt_m};
  const Quatd q0 = NedFrameAt(e, p0_W);  // Euler angles zero relative to NED
  HistoryOptions hist;
  hist.enabled = true;
  const TrajectoryResult r = SimulateTrajectory(
      m, MakeBody(p, p0_W, {0, 0, 0}, q0, Vec3d{10, 20, 30} * kDegToRad), hist);
  REQUIRE(r.status == LaneStatus::kTimeLimit);
  const Quatd q_EW = QuatFromMatrix(e.R_EW);
  auto energy = [&](const Vec3d& w) { return 0.5 * Dot(w, I * w); };
  auto h_inertial = [&](const HistoryRow& row) {
    const Quatd q_IB = AxisAngle({0, 0, 1}, kWgs84Omega_radps * row.t_s) * q_EW * row.x.q_WB();
    return Rotate(ToMatrix(q_IB), I * row.x.w_B());
  };
  const double T0 = energy(r.history.front().x.w_B());
  const Vec3d H0 = h_inertial(r.history.front());
  BrickRun out{0, 0, 0};
  for (const HistoryRow& row : r.history) {
    out.max_dT = std::max(out.max_dT, std::fabs(energy(row.x.w_B()) - T0) / T0);
    out.max_dH = std::max(out.max_dH, Norm(h_inertial(row) - H0) / Norm(H0));
  }
  const HistoryRow& a = r.history.front();
  const HistoryRow& b = r.history.back();
  out.drift_H_W = Norm(Rotate(ToMatrix(b.x.q_WB()), I * b.x.w_B()) - Rotate(ToMatrix(a.x.q_WB()), I * a.x.w_B())) /
                  Norm(H0);
  return out;
}

}  // namespace

TEST_CASE("torque-free tumbling brick on a rotating WGS-84 Earth (check case 2): energy and inertial momentum") {
  std::vector<BrickRun> runs;
  const double dts[] = {0.04, 0.02, 0.01};
  for (double dt : dts) {
    runs.push_back(Brick(dt));
    MESSAGE("dt " << dt << " s: max |dT|/T " << runs.back().max_dT << ", max |dH_I|/|H| " << runs.back().max_dH
                  << "; |dH_W|/|H| " << runs.back().drift_H_W);
  }
  // RK4: both invariants' errors fall by 2^4 per halving of the step (12 allowed);
  // at dt = 0.01 s (the case files' step) they are below 1e-9.
  for (int i = 1; i < 3; ++i) {
    CHECK(runs[i - 1].max_dT / runs[i].max_dT >= 12.0);
    CHECK(runs[i - 1].max_dH / runs[i].max_dH >= 12.0);
  }
  CHECK(runs[2].max_dT <= 1e-9);
  CHECK(runs[2].max_dH <= 1e-9);
  // the test can tell: in the rotating W the momentum turns at the Earth rate,
  // |dH_W| = 2 sin(omega t/2) |H x k|/|H| ~ omega t = 2.2e-3 at most
  CHECK(runs[2].drift_H_W >= 1e-4);
  CHECK(runs[2].drift_H_W <= kWgs84Omega_radps * 30.0 * 1.0001);
}

TEST_CASE("rotating and non-rotating Earth agree in inertial space") {
  // The same flight in vacuum computed in the rotating W (Coriolis, centrifugal,
  // frame rotation of the attitude) and in a non-rotating W anchored at the
  // same point (the J2 field is symmetric about the axis, so inertial space
  // sees the same field): mapped to ECI, they must agree to the integration
  // error (RK4 at 0.01 s: ~1e-12 relative here, 1e-8 m on the ~1e4 m flown)
  // plus round-off (6000 steps of ulp(1e4 m) ~ 2e-12 m each, and one ulp of
  // 6.4e6 m, 9e-10 m, in the ECEF mapping): 2e-8 m, and alike 1e-10 m/s,
  // 1e-11 rad. The body rates obey the same Euler equations in both.
  const double T = 60.0;
  const EarthModel rot = Earth(EarthShape::kWgs84, 35.0, 100.0, 20.0, true);
  const EarthModel fix = Earth(EarthShape::kWgs84, 35.0, 100.0, 20.0, false);
  const Mat3d I = Diag(0.02, 0.05, 0.06);
  const BodyParams<double> p = MakeBodyParams(3.0, I, 1.0, 1.0, {0, 0, 0}, 0, NAN);
  const Vec3d p0{10, -20, 500}, v0{150, 40, 80}, w0{0.7, -1.1, 0.4};
  const Quatd q0 = Normalized(Quatd{0.8, 0.2, -0.4, 0.3});
  const TrajectoryResult a = SimulateTrajectory(VacuumModel(rot, 0.01, T), MakeBody(p, p0, v0, q0, w0));
  // inertial initial velocity: v_W + w x r, in the (momentarily coincident) W axes
  const Vec3d v0_I = v0 + Cross(EarthRateW(rot), rot.p_EoWo_W + p0);
  const TrajectoryResult b = SimulateTrajectory(VacuumModel(fix, 0.01, T), MakeBody(p, p0, v0_I, q0, w0));
  const InertialState sa = InertialFromWorld(rot, T, a.lane.x.p_W(), a.lane.x.v_W());
  const InertialState sb = InertialFromWorld(fix, T, b.lane.x.p_W(), b.lane.x.v_W());
  const Quatd q_EW = QuatFromMatrix(rot.R_EW);
  const Quatd qa = AxisAngle({0, 0, 1}, kWgs84Omega_radps * T) * q_EW * a.lane.x.q_WB();
  const Quatd qb = q_EW * b.lane.x.q_WB();
  const double dp = Norm(sa.p_I - sb.p_I), dv = Norm(sa.v_I - sb.v_I), dq = AttitudeError(qa, qb);
  MESSAGE("inertial difference after " << T << " s: position " << dp << " m (2e-8), velocity " << dv
                                       << " m/s (1e-10), attitude " << dq << " rad (1e-11); rates "
                                       << Norm(a.lane.x.w_B() - b.lane.x.w_B()));
  CHECK(dp <= 2e-8);
  CHECK(dv <= 1e-10);
  CHECK(dq <= 1e-11);
  CHECK(Norm(a.lane.x.w_B() - b.lane.x.w_B()) == 0.0);
  // and the flight moved the body far enough to make Coriolis matter: the
  // rotating-frame positions differ from the non-rotating ones by metres
  CHECK(Norm(a.lane.x.p_W() - b.lane.x.p_W()) > 1.0);
}

}  // namespace dtraj::test
