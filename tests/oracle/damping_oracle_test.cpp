// Damping of a body released from rest (issue 14, item 1): dtraj against
// independent high-accuracy integrations of the exact damping law
//   M_i = qbar S L_i C_i p_i L_i / (2V) = 1/4 rho V S L_i^2 C_i p_i,
// written here from scratch (own state, own RK4 at a step 20x finer, own
// gravity and geodetic height for the Earth case). Only the US76 density
// function is shared with the engine; it is checked against the standard's
// tables in tests/kernel/atmosphere_test.cpp.
//
// The airspeed starts at 0: a guard on V (the old default max(V, 1 m/s))
// weakens the damping while V < 1 m/s and shifts the attitude for the rest of
// the flight; the exact law has no such error. dtraj's fixed-step RK4 has a
// global error O(dt^4), so halving its step must cut the difference to the
// reference by about 16.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "io/case_reader.hpp"
#include "kernel/atmosphere_us76.hpp"
#include "support/models.hpp"

namespace dtraj::test {
namespace {

using Vec = std::array<double, 3>;

// Rotational state of the reference: attitude q (of B in the reference's
// frame) and body rates w_B; plus a translational state where it has one.
struct RefState {
  std::array<double, 3> r{}, v{};
  Quatd q{1, 0, 0, 0};
  Vec3d w{0, 0, 0};
};

struct RefBody {
  Vec3d I;       // principal inertia [kg m^2]
  double S;      // reference area [m^2]
  Vec3d L;       // per-axis lengths (roll, pitch, yaw) [m]
  Vec3d C;       // Clp, Cmq, Cnr [1/rad]
};

// Euler's equations with the exact damping moment, for air-relative rates w_rel.
Vec3d AngularAcceleration(const RefBody& b, double rho, double V, const Vec3d& w, const Vec3d& w_rel) {
  const double k = 0.25 * rho * V * b.S;
  const Vec3d M{k * b.L.x * b.L.x * b.C.x * w_rel.x, k * b.L.y * b.L.y * b.C.y * w_rel.y,
                k * b.L.z * b.L.z * b.C.z * w_rel.z};
  return {(M.x - (b.I.z - b.I.y) * w.y * w.z) / b.I.x, (M.y - (b.I.x - b.I.z) * w.z * w.x) / b.I.y,
          (M.z - (b.I.y - b.I.x) * w.x * w.y) / b.I.z};
}

Quatd QuatDot(const Quatd& q, const Vec3d& w) { return Quatd{0.5, 0, 0, 0} * (q * Quatd{0.0, w.x, w.y, w.z}); }

// RefState arithmetic for the RK4 stages.
RefState Axpy(const RefState& x, double h, const RefState& k) {
  RefState y = x;
  for (int i = 0; i < 3; ++i) y.r[i] += h * k.r[i], y.v[i] += h * k.v[i];
  y.q = {x.q.w + h * k.q.w, x.q.x + h * k.q.x, x.q.y + h * k.q.y, x.q.z + h * k.q.z};
  y.w = x.w + h * k.w;
  return y;
}

template <class F>
RefState Rk4(const F& f, double t, const RefState& x, double h) {
  const RefState k1 = f(t, x), k2 = f(t + h / 2, Axpy(x, h / 2, k1)), k3 = f(t + h / 2, Axpy(x, h / 2, k2)),
                 k4 = f(t + h, Axpy(x, h, k3));
  RefState y = x;
  for (int i = 0; i < 3; ++i) {
    y.r[i] += h / 6 * (k1.r[i] + 2 * k2.r[i] + 2 * k3.r[i] + k4.r[i]);
    y.v[i] += h / 6 * (k1.v[i] + 2 * k2.v[i] + 2 * k3.v[i] + k4.v[i]);
  }
  y.q = Normalized(Quatd{x.q.w + h / 6 * (k1.q.w + 2 * k2.q.w + 2 * k3.q.w + k4.q.w),
                         x.q.x + h / 6 * (k1.q.x + 2 * k2.q.x + 2 * k3.q.x + k4.q.x),
                         x.q.y + h / 6 * (k1.q.y + 2 * k2.q.y + 2 * k3.q.y + k4.q.y),
                         x.q.z + h / 6 * (k1.q.z + 2 * k2.q.z + 2 * k3.q.z + k4.q.z)});
  y.w = x.w + (h / 6) * (k1.w + 2.0 * k2.w + 2.0 * k3.w + k4.w);
  return y;
}

// The check-case brick (NASA/TM-2015-218675 case 3) in SI.
constexpr double kFt = 0.3048, kSlug = 14.593902937206364;
const RefBody kBrick{{0.001894220 * kSlug * kFt * kFt, 0.006211019 * kSlug * kFt * kFt,
                      0.007194665 * kSlug * kFt * kFt},
                     0.22222 * kFt * kFt,
                     {0.33333 * kFt, 0.66667 * kFt, 0.33333 * kFt},
                     {-1.0, -1.0, -1.0}};

double Density30kft() { return Us76(9144.0, static_cast<bool*>(nullptr)).rho; }

// dtraj's model of the brick falling from rest in uniform air, flat Earth:
// with no static loads V = g t exactly, so the reference needs no translation.
SimulationModel FallingBrickModel(double dt_s, double v_min_damping) {
  SimulationModel m = BaseModel({0, 0, -kStandardGravity}, dt_s, 30.0);
  AeroDatabase db = ZeroAero();
  db.damping[kClp] = {true, true, kBrick.C.x, {}};
  db.damping[kCmq] = {true, true, kBrick.C.y, {}};
  db.damping[kCnr] = {true, true, kBrick.C.z, {}};
  m.tables.Add(db);
  m.env.uniform.rho_kgpm3 = Density30kft();
  m.dynamics.aero.axis_lengths = true;
  m.dynamics.aero.v_min_damping_mps = v_min_damping;
  return m;
}

BodyInit FallingBrick() {
  BodyParams<double> p = MakeBodyParams(1.0, Diag(kBrick.I.x, kBrick.I.y, kBrick.I.z), kBrick.S, kBrick.L.y,
                                        {0, 0, 0}, 0, NAN);
  p.ref_lengths_B = kBrick.L;
  return MakeBody(p, {0, 0, 10000}, {0, 0, 0}, kIdentity, Vec3d{10, 20, 30} * kDegToRad);
}

struct Row {
  double t;
  Quatd q;
  Vec3d w;
};

// The reference for the flat-Earth fall: rows every 0.1 s.
std::vector<Row> FallingBrickReference(double rho) {
  const double g = kStandardGravity;
  auto f = [&](double t, const RefState& x) {
    RefState d;
    d.q = QuatDot(x.q, x.w);
    d.w = AngularAcceleration(kBrick, rho, g * t, x.w, x.w);  // still air: air-relative = inertial rates
    return d;
  };
  RefState x;
  x.w = Vec3d{10, 20, 30} * kDegToRad;
  std::vector<Row> rows{{0.0, x.q, x.w}};
  const double h = 5e-4;  // 20x finer than the check case's 0.01 s
  for (int n = 1; n <= 60000; ++n) {
    x = Rk4(f, (n - 1) * h, x, h);
    if (n % 200 == 0) rows.push_back({n * h, x.q, x.w});
  }
  return rows;
}

// Largest attitude [deg] and rate [rad/s] differences of a dtraj history to
// the reference rows, over rows with t <= t_upto.
struct Diff {
  double attitude_deg = 0, rate = 0;
};
Diff Compare(const std::vector<HistoryRow>& h, const std::vector<Row>& ref, double t_upto,
             const std::function<Quatd(double, const Quatd&)>& q_of = nullptr) {
  Diff d;
  std::size_t j = 0;
  for (const HistoryRow& row : h) {
    if (row.t_s > t_upto + 1e-9) break;
    while (j < ref.size() && ref[j].t < row.t_s - 1e-9) ++j;
    if (j == ref.size() || std::fabs(ref[j].t - row.t_s) > 1e-9) continue;
    const Quatd q_ref = q_of ? q_of(ref[j].t, ref[j].q) : ref[j].q;
    d.attitude_deg = std::max(d.attitude_deg, AttitudeError(row.x.q_WB(), q_ref) * kRadToDeg);
    d.rate = std::max(d.rate, Norm(row.x.w_B() - ref[j].w));
  }
  return d;
}

std::vector<HistoryRow> Fly(const SimulationModel& m, const BodyInit& b) {
  HistoryOptions h;
  h.enabled = true;
  h.every_n_steps = static_cast<int>(std::lround(0.1 / m.integrator.dt_s));
  return SimulateTrajectory(m, b, h).history;
}

}  // namespace

TEST_CASE("damping from rest: a brick falling in still air against an independent integration of the exact law") {
  const double rho = Density30kft();
  const std::vector<Row> ref = FallingBrickReference(rho);
  const Diff d = Compare(Fly(FallingBrickModel(0.01, 0.0), FallingBrick()), ref, 30.0);
  const Diff first = Compare(Fly(FallingBrickModel(0.01, 0.0), FallingBrick()), ref, 1.0);
  const Diff half = Compare(Fly(FallingBrickModel(0.005, 0.0), FallingBrick()), ref, 30.0);
  MESSAGE("dt 0.01: attitude " << d.attitude_deg << " deg, rates " << d.rate << " rad/s; first second "
                               << first.attitude_deg << " deg; dt 0.005: " << half.attitude_deg << " deg");
  // the default (no guard) agrees to RK4's error at the check case's step
  CHECK(first.attitude_deg < 1e-8);
  CHECK(d.attitude_deg < 1e-8);
  CHECK(d.rate < 1e-10);
  // and that error is RK4's: O(dt^4)
  CHECK(d.attitude_deg / half.attitude_deg > 8.0);
  // the old default guard (V_min = 1 m/s) is visibly wrong: the test would have caught it
  const Diff guarded = Compare(Fly(FallingBrickModel(0.01, 1.0), FallingBrick()), ref, 30.0);
  MESSAGE("with the legacy guard V_min = 1 m/s: attitude " << guarded.attitude_deg << " deg");
  CHECK(guarded.attitude_deg > 1e-3);
}

TEST_CASE("damping from rest: check case 03 at its default settings against an independent inertial integration") {
  const Case c = ReadCase(std::string(DTRAJ_SOURCE_DIR) + "/examples/checkcases/03_tumbling_brick_damping.toml");
  REQUIRE(c.releases.size() == 1);
  const EarthModel& e = c.model.env.earth;
  REQUIRE(e.on);
  REQUIRE(e.rotating);
  const BodyInit& init = c.releases[0].init;
  const double w_E = e.omega_radps;

  // the reference, in the inertial frame I (= E at t = 0, the polar axis z)
  const Vec3d r0_E = e.p_EoWo_E + e.R_EW * init.x0.p_W();
  const Vec3d v0_E = e.R_EW * init.x0.v_W() + Cross(Vec3d{0, 0, w_E}, r0_E);  // v_W is Earth-relative
  const Quatd q_EW = QuatFromMatrix(e.R_EW);
  auto geodetic_height = [&](const Vec3d& p_E) {
    // Bowring's iteration on the ellipsoid of the case (a, b)
    const double a = e.a_m, b = e.b_m, e2 = 1 - (b / a) * (b / a);
    const double rho_xy = std::hypot(p_E.x, p_E.y);
    double lat = std::atan2(p_E.z, rho_xy * (1 - e2));
    for (int i = 0; i < 8; ++i) {
      const double N = a / std::sqrt(1 - e2 * std::sin(lat) * std::sin(lat));
      lat = std::atan2(p_E.z + e2 * N * std::sin(lat), rho_xy);
    }
    const double N = a / std::sqrt(1 - e2 * std::sin(lat) * std::sin(lat));
    return std::fabs(std::cos(lat)) > 1e-3 ? rho_xy / std::cos(lat) - N : std::fabs(p_E.z) / std::fabs(std::sin(lat)) - N * (1 - e2);
  };
  const RefBody brick{{init.params.I_B.m[0], init.params.I_B.m[4], init.params.I_B.m[8]},
                      init.params.ref_area_m2,
                      init.params.ref_lengths_B,
                      {-1, -1, -1}};
  auto f = [&](double t, const RefState& x) {
    RefState d;
    const Vec3d r{x.r[0], x.r[1], x.r[2]}, v{x.v[0], x.v[1], x.v[2]};
    // J2 gravitation, z the polar axis
    const double rr = Norm(r), z2 = r.z * r.z / (rr * rr), k = 1.5 * e.j2 * (e.a_m / rr) * (e.a_m / rr);
    const double mu_r3 = e.gm_m3ps2 / (rr * rr * rr);
    const Vec3d g{-mu_r3 * r.x * (1 + k * (1 - 5 * z2)), -mu_r3 * r.y * (1 + k * (1 - 5 * z2)),
                  -mu_r3 * r.z * (1 + k * (3 - 5 * z2))};
    for (int i = 0; i < 3; ++i) d.r[i] = x.v[i];
    d.v = {g.x, g.y, g.z};
    // the air turns with the Earth; its density at the geodetic height
    const Vec3d w_I{0, 0, w_E};
    const double V = Norm(v - Cross(w_I, r));
    const double ct = std::cos(w_E * t), st = std::sin(w_E * t);
    const Vec3d r_E{ct * r.x + st * r.y, -st * r.x + ct * r.y, r.z};
    const double rho = Us76(geodetic_height(r_E), static_cast<bool*>(nullptr)).rho;
    const Vec3d w_rel = x.w - RotateInv(ToMatrix(x.q), w_I);  // rates relative to the air, in B
    d.q = QuatDot(x.q, x.w);
    d.w = AngularAcceleration(brick, rho, V, x.w, w_rel);
    return d;
  };
  RefState x;
  x.r = {r0_E.x, r0_E.y, r0_E.z};
  x.v = {v0_E.x, v0_E.y, v0_E.z};
  x.q = q_EW * Normalized(init.x0.q_WB());
  x.w = init.x0.w_B();
  std::vector<Row> ref{{0.0, x.q, x.w}};
  const double h = 5e-4;
  for (int n = 1; n <= 60000; ++n) {
    x = Rk4(f, (n - 1) * h, x, h);
    if (n % 200 == 0) ref.push_back({n * h, x.q, x.w});
  }
  // q_WB = q_WE q_EI(t) q_IB, E turned by w_E t about z from I
  auto q_world = [&](double t, const Quatd& q_IB) {
    return Conj(q_EW) * (AxisAngle({0, 0, 1}, -w_E * t) * q_IB);
  };
  HistoryOptions ho;
  ho.enabled = true;
  ho.every_n_steps = c.output.history_every;
  const TrajectoryResult r = SimulateTrajectory(c.model, init, ho);
  CHECK(r.status == LaneStatus::kTimeLimit);
  const Diff first = Compare(r.history, ref, 1.0, q_world);
  const Diff all = Compare(r.history, ref, 30.0, q_world);
  MESSAGE("check case 03 at dt " << c.model.integrator.dt_s << ": attitude " << all.attitude_deg
                                 << " deg over 30 s, " << first.attitude_deg << " deg over the first second; rates "
                                 << all.rate << " rad/s");
  // RK4 at 0.01 s is ~1e-10 deg from the reference (the check cases' tolerance is ~0.01 deg)
  CHECK(first.attitude_deg < 1e-8);
  CHECK(all.attitude_deg < 1e-8);
  CHECK(all.rate < 1e-10);
  // the old default guard V_min = 1 m/s cost ~0.02 deg here
  SimulationModel guarded = c.model;
  guarded.dynamics.aero.v_min_damping_mps = 1.0;
  const Diff old = Compare(SimulateTrajectory(guarded, init, ho).history, ref, 30.0, q_world);
  MESSAGE("with the legacy guard: " << old.attitude_deg << " deg");
  CHECK(old.attitude_deg > 1e-3);
}

}  // namespace dtraj::test
