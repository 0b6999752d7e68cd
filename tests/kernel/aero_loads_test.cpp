// Aerodynamic loads: angle conventions, the reference-point transfer, damping
// in its regular form, the legacy low-speed guard and the rate clamp (docs/physics.md §2).
#include <doctest/doctest.h>

#include "support/models.hpp"

namespace dtraj::test {
namespace {

AeroDatabase ConstantAero(const double (&c)[6]) {
  AeroDatabase db = ZeroAero();
  for (int k = 0; k < 6; ++k) db.statics[k].value = c[k];
  return db;
}

AirState<double> Air() { return {1.2, 101325.0, 288.15, 340.0, 1.8e-5}; }

}  // namespace

TEST_CASE("alpha, beta and Mach of the body-axis relative velocity") {
  AeroEval<double> e;
  const double V = 120.0;
  for (double a_deg = -170; a_deg <= 180; a_deg += 10)
    for (double b_deg = -80; b_deg <= 80; b_deg += 20) {
      const double a = a_deg * kDegToRad, b = b_deg * kDegToRad;
      AirAngles(Vec3d{V * std::cos(a) * std::cos(b), V * std::sin(b), V * std::sin(a) * std::cos(b)}, 340.0, &e);
      CHECK(e.alpha_rad == doctest::Approx(a).epsilon(1e-13));
      CHECK(e.beta_rad == doctest::Approx(b).epsilon(1e-13));
      CHECK(e.mach == doctest::Approx(V / 340.0).epsilon(1e-15));
    }
  AirAngles(Vec3d{-10.0, 0.0, -0.0}, 340.0, &e);
  CHECK(e.alpha_rad == kPi);  // -180 maps to +180
  AirAngles(Vec3d{1e-9, 5.0, 0.0}, 340.0, &e);
  CHECK(e.alpha_rad == 0.0);  // along body y alpha is undefined: 0
  CHECK(e.beta_rad == doctest::Approx(kPi / 2));
}

TEST_CASE("moments about the CM: reference-point transfer (docs/conventions.md §9)") {
  const double C[6] = {-0.3, 0.1, -0.8, 0.01, 0.02, -0.03};
  AeroTableSet set;
  set.Add(ConstantAero(C));
  const double S = 0.3, L = 0.5;
  const Vec3d delta{0.2, -0.1, 0.05};  // reference point from the CM, body axes [m]
  const BodyParams<double> b = MakeBodyParams(1.0, Diag(1, 1, 1), S, L, delta, 0, NAN);
  const Vec3d v_rel_B{50.0, 3.0, 8.0};
  const AeroEval<double> e = AeroLoads(set, AeroSettings{}, b, v_rel_B, Vec3d{0, 0, 0}, Air());
  const double qbar = 0.5 * 1.2 * Dot(v_rel_B, v_rel_B);
  CHECK(e.qbar_Pa == doctest::Approx(qbar).epsilon(1e-15));
  // docs/conventions.md §9 in coefficient form
  const double Cl = C[3] + (delta.y * C[2] - delta.z * C[1]) / L;
  const double Cm = C[4] + (delta.z * C[0] - delta.x * C[2]) / L;
  const double Cn = C[5] + (delta.x * C[1] - delta.y * C[0]) / L;
  const double qSL = qbar * S * L;
  CHECK(e.M_B.x == doctest::Approx(qSL * Cl).epsilon(1e-14));
  CHECK(e.M_B.y == doctest::Approx(qSL * Cm).epsilon(1e-14));
  CHECK(e.M_B.z == doctest::Approx(qSL * Cn).epsilon(1e-14));
  CHECK(e.F_B.z == doctest::Approx(qbar * S * C[2]).epsilon(1e-15));
  // reference ahead of the CG (dx > 0): Cm_cg = Cm_ref + dx CN / L, CN = -CZ
  const BodyParams<double> ahead = MakeBodyParams(1.0, Diag(1, 1, 1), S, L, {0.2, 0, 0}, 0, NAN);
  const AeroEval<double> f = AeroLoads(set, AeroSettings{}, ahead, v_rel_B, Vec3d{0, 0, 0}, Air());
  CHECK(f.M_B.y / qSL == doctest::Approx(C[4] + 0.2 * (-C[2]) / L).epsilon(1e-14));
}

// The history's coefficient columns ([output] history_coefficients): the body-axis
// coefficients divided back out of the loads, and the wind-axis drag, side force and lift
// against a hand rotation of body axes into wind axes (docs/conventions.md §6: rotate B by
// -alpha about y_B, then by beta about the new z; x_w along v_rel; CD = -C.x_w, CYw = C.y_w,
// CL = -C.z_w) at non-zero alpha and beta in every quadrant.
TEST_CASE("coefficient columns: CX..Cn as applied and CD, CYw, CL in wind axes by a hand rotation") {
  const double C[6] = {-0.3, 0.1, -0.8, 0.01, 0.02, -0.03};
  AeroTableSet set;
  set.Add(ConstantAero(C));
  const double S = 0.3, L = 0.5, V = 80.0;
  const BodyParams<double> b = MakeBodyParams(1.0, Diag(1, 1, 1), S, L, {0.2, -0.1, 0.05}, 0, NAN);
  const double angles_deg[][2] = {{25, -15}, {-40, 30}, {150, 60}, {-120, -70}, {90, 10}, {5, 80}};
  for (const auto& ab : angles_deg) {
    const double a = ab[0] * kDegToRad, be = ab[1] * kDegToRad;
    CAPTURE(ab[0]);
    CAPTURE(ab[1]);
    const Vec3d v_rel_B{V * std::cos(a) * std::cos(be), V * std::sin(be), V * std::sin(a) * std::cos(be)};
    const AeroEval<double> e = AeroLoads(set, AeroSettings{}, b, v_rel_B, Vec3d{0, 0, 0}, Air());
    REQUIRE(e.alpha_rad == doctest::Approx(a).epsilon(1e-13));
    REQUIRE(e.beta_rad == doctest::Approx(be).epsilon(1e-13));
    const AeroCoefficients c = CoefficientsOf(e, b, false);
    // body axes: the table's statics (no rates), the moments about the reference point
    const double got[6] = {c.CX, c.CY, c.CZ, c.Cl, c.Cm, c.Cn};
    for (int k = 0; k < 6; ++k) CHECK(got[k] == doctest::Approx(C[k]).epsilon(1e-13));
    // wind axes by hand: q_BW = q(y_B, -alpha) (x) q(z, beta); the axes of W in B
    const Quatd q_BW = AxisAngle({0, 1, 0}, -a) * AxisAngle({0, 0, 1}, be);
    const Mat3d R = ToMatrix(q_BW);
    const Vec3d x_w = Rotate(R, Vec3d{1, 0, 0}), y_w = Rotate(R, Vec3d{0, 1, 0}), z_w = Rotate(R, Vec3d{0, 0, 1});
    CHECK(Norm(x_w - (1.0 / V) * v_rel_B) < 1e-15);  // x_w is the direction of the relative velocity
    CHECK(std::fabs(y_w.y) == doctest::Approx(std::cos(be)).epsilon(1e-14));
    CHECK(std::fabs(z_w.y) < 1e-15);  // z_w (the lift's axis) lies in the body x-z plane
    const Vec3d Cf{C[0], C[1], C[2]};
    CHECK(c.CD == doctest::Approx(-Dot(Cf, x_w)).epsilon(1e-13));
    CHECK(c.CYw == doctest::Approx(Dot(Cf, y_w)).epsilon(1e-13));
    CHECK(c.CL == doctest::Approx(-Dot(Cf, z_w)).epsilon(1e-13));
    // the three wind-axis components rebuild the force
    const double qS = e.qbar_Pa * S;
    CHECK(Norm(qS * (-c.CD * x_w + c.CYw * y_w - c.CL * z_w) - e.F_B) < 1e-12 * qS);
  }
  // signs on simple bodies: a flat plate at +10 deg (normal force up, CZ < 0) has lift up and
  // drag along -v; a body pushed left in a flow from the right (beta > 0, CY < 0) has CYw < 0
  const double plate[6] = {0.0, 0.0, -1.0, 0.0, 0.0, 0.0};
  const double side[6] = {0.0, -1.0, 0.0, 0.0, 0.0, 0.0};
  AeroTableSet simple;
  simple.Add(ConstantAero(plate));
  simple.Add(ConstantAero(side));
  const double ten = 10 * kDegToRad, twenty = 20 * kDegToRad;
  const BodyParams<double> p = MakeBodyParams(1.0, Diag(1, 1, 1), S, L, {0, 0, 0}, 0, NAN);
  const AeroCoefficients cp = CoefficientsOf(
      AeroLoads(simple, AeroSettings{}, p, Vec3d{V * std::cos(ten), 0, V * std::sin(ten)}, Vec3d{0, 0, 0}, Air()), p, false);
  CHECK(cp.CL == doctest::Approx(std::cos(ten)).epsilon(1e-14));
  CHECK(cp.CD == doctest::Approx(std::sin(ten)).epsilon(1e-14));
  CHECK(std::fabs(cp.CYw) < 1e-15);
  const BodyParams<double> q = MakeBodyParams(1.0, Diag(1, 1, 1), S, L, {0, 0, 0}, 1, NAN);
  const AeroCoefficients cq = CoefficientsOf(
      AeroLoads(simple, AeroSettings{}, q, Vec3d{V * std::cos(twenty), V * std::sin(twenty), 0}, Vec3d{0, 0, 0}, Air()), q,
      false);
  CHECK(cq.CYw == doctest::Approx(-std::cos(twenty)).epsilon(1e-14));
  CHECK(cq.CD == doctest::Approx(std::sin(twenty)).epsilon(1e-14));
  CHECK(std::fabs(cq.CL) < 1e-15);
}

TEST_CASE("damping: the exact form 1/4 rho V S L^2 C p at every airspeed, the legacy guard, the rate clamp") {
  AeroDatabase db = ZeroAero();
  db.damping[kClp] = {true, true, -0.4, {}};
  db.damping[kCmq] = {true, true, -0.6, {}};
  db.damping[kCnr] = {true, true, -0.7, {}};
  db.damping[kClr] = {true, true, 0.05, {}};
  db.damping[kCnp] = {true, true, -0.02, {}};
  AeroTableSet set;
  set.Add(db);
  db.rate_hat_max = 0.01;
  set.Add(db);
  const double S = 0.2, L = 0.4, rho = 1.2;
  const AeroSettings exact;  // the default: no guard
  CHECK(exact.v_min_damping_mps == 0.0);
  const BodyParams<double> b = MakeBodyParams(1.0, Diag(1, 1, 1), S, L, {0, 0, 0}, 0, NAN);
  const Vec3d w{2.0, -1.0, 0.5};
  // M = (rho V S L^2 / 4)(Clp p + Clr r, Cmq q, Cnr r + Cnp p) down to the smallest airspeed
  // with loads: the moment falls like V, with no guard and nothing divided by V
  for (double V : {30.0, 1.0, 0.1, 1e-3, 2e-6}) {
    CAPTURE(V);
    const AeroEval<double> e = AeroLoads(set, exact, b, Vec3d{V, 0, 0}, w, Air());
    const double k = rho * V * S * L * L / 4.0;
    CHECK(e.M_B.x == doctest::Approx(k * (-0.4 * w.x + 0.05 * w.z)).epsilon(1e-14));
    CHECK(e.M_B.y == doctest::Approx(k * (-0.6 * w.y)).epsilon(1e-14));
    CHECK(e.M_B.z == doctest::Approx(k * (-0.7 * w.z - 0.02 * w.x)).epsilon(1e-14));
    CHECK_FALSE(e.rate_clamped);
  }
  // the legacy guard (v_min_damping = 1 m/s): V_d = V_min below it, so the moment vanishes like V^2
  AeroSettings guarded;
  guarded.v_min_damping_mps = 1.0;
  const double v_slow = 0.1;
  const AeroEval<double> slow = AeroLoads(set, guarded, b, Vec3d{v_slow, 0, 0}, w, Air());
  const double qSL = 0.5 * rho * v_slow * v_slow * S * L;
  CHECK(slow.M_B.y == doctest::Approx(qSL * -0.6 * w.y * L / (2.0 * 1.0)).epsilon(1e-14));
  // above V_min the guard changes nothing
  const AeroEval<double> fast = AeroLoads(set, guarded, b, Vec3d{30.0, 0, 0}, w, Air());
  CHECK(fast.M_B.y == doctest::Approx(rho * 30.0 * S * L * L / 4.0 * (-0.6 * w.y)).epsilon(1e-14));
  // below V_0: no loads at all, and nothing non-finite
  for (const AeroSettings& s : {exact, guarded}) {
    for (double v_tiny : {0.0, 1e-9}) {
      const AeroEval<double> z = AeroLoads(set, s, b, Vec3d{v_tiny, 0, 0}, w, Air());
      CHECK(Norm(z.F_B) == 0.0);
      CHECK(Norm(z.M_B) == 0.0);
      CHECK(z.alpha_rad == 0.0);
      CHECK(z.beta_rad == 0.0);
      CHECK_FALSE(z.rate_clamped);
    }
  }
  // rate clamp: |p^| = 2 * 0.4 / 60 > 0.01
  const BodyParams<double> c = MakeBodyParams(1.0, Diag(1, 1, 1), S, L, {0, 0, 0}, 1, NAN);
  const double V = 30.0;
  const AeroEval<double> cl = AeroLoads(set, exact, c, Vec3d{V, 0, 0}, w, Air());
  CHECK(cl.rate_clamped);
  const double qSLV = 0.5 * rho * V * V * S * L;
  const double r_hat = w.z * L / (2.0 * V), q_hat = w.y * L / (2.0 * V);  // both inside the range
  CHECK(cl.M_B.x == doctest::Approx(qSLV * (-0.4 * 0.01 + 0.05 * r_hat)).epsilon(1e-14));
  CHECK(cl.M_B.y == doctest::Approx(qSLV * -0.6 * q_hat).epsilon(1e-14));
  // at low airspeed the clamp holds |p^| at rate_hat_max: the moment is qbar S L Clp rate_hat_max,
  // falling like V^2 (what docs/physics.md warns of), not the linear law's V
  const double v_low = 0.5;
  const AeroEval<double> low = AeroLoads(set, exact, c, Vec3d{v_low, 0, 0}, w, Air());
  CHECK(low.rate_clamped);
  CHECK(low.M_B.y == doctest::Approx(0.5 * rho * v_low * v_low * S * L * -0.6 * -0.01).epsilon(1e-14));
}

TEST_CASE("3-DOF drag uses cd_3dof or -CX at zero incidence") {
  AeroTableSet set;
  set.Add(MakeSphereDatabase({0.0, 1.0}, {0.4, 0.8}, 0.01, 0.1, 30.0, 30.0, "test"));
  const AirState<double> air = Air();
  AeroEval<double> e;
  const Vec3d v{0.0, 0.0, -170.0};  // Mach 0.5: CD = 0.6
  const Vec3d F = PointMassDrag(set, AeroSettings{}, MakeBodyParams(1, Diag(1, 1, 1), 0.01, 0.1, {0, 0, 0}, 0, NAN),
                                v, air, &e);
  CHECK(F.z == doctest::Approx(0.5 * 1.2 * 170.0 * 170.0 * 0.01 * 0.6).epsilon(1e-14));
  const Vec3d G = PointMassDrag(set, AeroSettings{}, MakeBodyParams(1, Diag(1, 1, 1), 0.01, 0.1, {0, 0, 0}, 0, 1.1),
                                v, air, &e);
  CHECK(G.z == doctest::Approx(0.5 * 1.2 * 170.0 * 170.0 * 0.01 * 1.1).epsilon(1e-14));
}

TEST_CASE("forces = drag: the 6-DOF force is the sphere's drag along the relative wind at any incidence") {
  AeroTableSet set;
  // a coarse 30 deg table: its interpolated body-axis forces bend the drag between nodes
  set.Add(MakeSphereDatabase({0.0, 1.0}, {0.4, 0.8}, 0.01, 0.1, 30.0, 30.0, "test"));
  const AirState<double> air = Air();
  const BodyParams<double> b = MakeBodyParams(1, Diag(1, 1, 1), 0.01, 0.1, {0, 0, 0}, 0, NAN);
  AeroSettings drag;
  drag.drag_along_wind = true;
  const Vec3d v_rel_B = Vec3d{120.0, -60.0, 75.0};  // between the table's alpha and beta nodes
  const double V = Norm(v_rel_B), qS = 0.5 * 1.2 * V * V * 0.01;
  const double cd = 0.4 + (0.8 - 0.4) * (V / 340.0);  // CD(M) linear between the Mach nodes
  const AeroEval<double> e = AeroLoads(set, drag, b, v_rel_B, Vec3d{0, 0, 0}, air);
  for (int i = 0; i < 3; ++i) {
    const double want = -qS * cd * (&v_rel_B.x)[i] / V;
    CHECK((&e.F_B.x)[i] == doctest::Approx(want).epsilon(1e-14));
  }
  // the table's own forces differ there (the reason for the option)
  const AeroEval<double> t = AeroLoads(set, AeroSettings{}, b, v_rel_B, Vec3d{0, 0, 0}, air);
  CHECK(std::fabs(Dot(t.F_B, Vec3d{-v_rel_B.y, v_rel_B.x, 0.0})) > 1e-3 * qS * cd * V);
  // at rest: no force, no NaN
  const AeroEval<double> z = AeroLoads(set, drag, b, Vec3d{0, 0, 0}, Vec3d{0, 0, 0}, air);
  CHECK(z.F_B.x == 0.0);
  CHECK(z.F_B.z == 0.0);
}

}  // namespace dtraj::test
