// A debris body's parameters and a release's attitude: the one construction
// of each that the model builder (model/build_model.cpp) and the sample source
// (model/sample_source.cpp) share, so that a sample with no dispersion is
// its release exactly.
#pragma once

#include <limits>

#include "kernel/environment.hpp"
#include "kernel/trajectory.hpp"

namespace dtraj {

// The physical description of one body, resolved (SI, defaults applied).
struct BodySpec {
  int aero_id = 0;           // table id in Case::model.tables (= index into Case::databases)
  double mass_kg = 0.0;
  Mat3d I_B{};               // inertia tensor about the CM, body axes [kg m^2]
  double ref_area_m2 = 0.0;  // S [m^2]
  double ref_length_m = 0.0; // L [m]
  Vec3d ref_lengths_m{0, 0, 0};  // per-axis lengths (roll, pitch, yaw) [m]; all ref_length_m without per-axis ones
  Vec3d cm_offset_B_m{0, 0, 0};  // CM position relative to the aero reference point, body axes [m]
  double cd_3dof = std::numeric_limits<double>::quiet_NaN();  // 3-DOF drag coefficient; NaN: -CX(0, 0, M) of the table
  // per-axis lengths that differ from one another ([debris] ref_lengths)
  bool axis_lengths() const { return !(ref_lengths_m.x == ref_lengths_m.y && ref_lengths_m.y == ref_lengths_m.z); }
};

// The kernel's body constants of `b`. BodyParams holds the reference point
// seen from the CM: the negated CM offset (the CM transfer sign of
// docs/physics.md §2).
BodyParams<double> MakeBody(const BodySpec& b);

// The description MakeBody made `p` from (MakeBody(BodySpecOf(p)) == p).
BodySpec BodySpecOf(const BodyParams<double>& p);

// The attitude q_WB of a release at p_W given as 3-2-1 Euler angles
// (psi, theta, phi) [deg] relative to the level frame there (local NED with
// the Earth model, docs/conventions.md).
Quatd ReleaseAttitude(const Environment& env, const Vec3d& p_W, const Vec3d& euler_deg);
// The attitude of 3-2-1 angles `euler_deg` relative to the frame q_W_ref.
Quatd AttitudeFrom(const Quatd& q_W_ref, const Vec3d& euler_deg);

}  // namespace dtraj
