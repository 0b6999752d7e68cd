// A cylinder database and trajectories flown with it, for the estimation
// tests (tests/aero/estimate_test.cpp, tests/app/aero_estimate_cli_test.cpp):
// analytic modified-Newtonian loads of a right circular cylinder as a beta = 0
// alpha sweep, expanded by rotational symmetry (docs/physics.md §10.2), flown by the
// scalar reference driver with a fine fixed-step RK4 history.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "aero/angles.hpp"
#include "aero/symmetry.hpp"
#include "kernel/euler.hpp"
#include "kernel/trajectory.hpp"
#include "support/aero_meshes.hpp"
#include "support/models.hpp"

namespace dtraj::test::cylinder {

// radius, length, moment point of the sweep (from the centre, on the axis), reference values
inline constexpr double kR = 0.05, kLen = 0.3, kXRef = -0.04, kS = 2 * kR * kLen, kL = kLen;
// body: mass, CM relative to the aero reference point (on the axis), inertia of a solid cylinder
inline constexpr double kMass = 2.0, kCmX = 0.02;
inline constexpr double kIxx = 0.5 * kMass * kR * kR, kIyy = kMass * (3 * kR * kR + kLen * kLen) / 12.0;
inline constexpr double kCmqValue = -1.0;     // constant pitch damping (isotropic: Cnr = Cmq)
inline constexpr double kStepDeg = 5.0;   // table grid

// Stagnation Cp, linear in Mach so that the table's Mach interpolation is exact.
inline double CpOf(double mach) { return 1.0 + 0.2 * mach; }

// Modified Newtonian loads (same model as tests/aero/symmetry_test.cpp): the
// windward end cap takes Cp u_x^2 pi r^2 at its centre, the lateral surface
// Cp (4/3) r l |u_perp| u_perp against the crossflow, at the centre; moments
// about (kXRef, 0, 0). u: unit (u, v, w)/V in body axes.
inline std::array<double, 6> Coefs(const Vec3d& u, double cp) {
  return CylinderCoefs(u, cp, kR, kLen, kXRef, kS, kL);
}

// The full database (alpha -180..180, beta -90..90 deg in 5 deg steps, Mach 0 and 1.5).
inline AeroDatabase Database() {
  aero::CoefficientRows rows;
  rows.source = "cylinder_sweep.csv";
  rows.damping_present[kCmq] = true;
  for (double mach : {0.0, 1.5}) {
    for (double at = 0.0; at <= 180.0; at += kStepDeg) {
      const aero::SinCos sc = aero::SinCosDeg(at);
      aero::CoefficientRow row;
      row.alpha_deg = at;
      row.mach = mach;
      row.c = Coefs({sc.c, 0, sc.s}, CpOf(mach));
      for (double& c : row.c) c += 0.0;
      row.d[kCmq] = kCmqValue;
      rows.rows.push_back(row);
    }
  }
  aero::ExpandOptions o;
  o.symmetry = aero::Symmetry::kRevolution;
  o.alpha_step_deg = o.beta_step_deg = kStepDeg;
  o.ref_area_m2 = kS;
  o.ref_length_m = kL;
  o.tolerance = 1e-12;
  o.shape = "cylinder";
  o.provenance = "tests: analytic modified Newtonian cylinder, Cp = 1 + 0.2 M";
  return aero::ExpandRevolution(rows, o);
}

struct Flight {
  Vec3d v_W;
  Vec3d euler_deg;  // psi, theta, phi
  Vec3d w_B;        // [rad/s]
};

// A set of cylinder trajectories: nose-on with a small incidence, a yawed and
// rolling release, a tumbling one crossing alpha = +-180 deg.
inline std::vector<Flight> Flights() {
  return {{{120, 0, 0}, {0, 20, 0}, {0, 0, 0}},
          {{90, 10, 15}, {30, -10, 45}, {5, 2, -3}},
          {{70, 0, -5}, {10, 150, 20}, {20, 0, 8}}};
}

inline constexpr double kDt = 1e-3;   // fixed RK4 step [s]
inline constexpr double kTMax = 1.0;  // flight time [s]

inline SimulationModel Model(const AeroDatabase& db) {
  SimulationModel m = BaseModel({0, 0, -9.80665}, kDt, kTMax);
  m.tables.Add(db);
  return m;
}

// The history of one flight, every step recorded.
inline TrajectoryResult Fly(const SimulationModel& m, const Flight& f) {
  const BodyParams<double> p = MakeBodyParams(kMass, Diag(kIxx, kIyy, kIyy), kS, kL, {-kCmX, 0, 0}, 0, NAN);
  const double d = kDegToRad;
  const Quatd q_WL{0, 1, 0, 0};  // default gravity: x_L = x_W, z_L = -z_W
  const Quatd q_WB = q_WL * QuatFromEuler321({f.euler_deg.x * d, f.euler_deg.y * d, f.euler_deg.z * d});
  HistoryOptions h;
  h.enabled = true;
  h.every_n_steps = 1;
  return SimulateTrajectory(m, MakeBody(p, {0, 0, 200}, f.v_W, q_WB, f.w_B), h);
}

}  // namespace dtraj::test::cylinder
