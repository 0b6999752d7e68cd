// Body parameters and release attitudes (model/body.hpp).
#include "model/body.hpp"

#include "kernel/euler.hpp"

namespace dtraj {

BodyParams<double> MakeBody(const BodySpec& b) {
  BodyParams<double> p =
      MakeBodyParams(b.mass_kg, b.I_B, b.ref_area_m2, b.ref_length_m, -b.cm_offset_B_m, b.aero_id, b.cd_3dof);
  p.ref_lengths_B = b.ref_lengths_m;
  return p;
}

BodySpec BodySpecOf(const BodyParams<double>& p) {
  BodySpec b;
  b.aero_id = static_cast<int>(p.aero_id);
  b.mass_kg = p.mass_kg;
  b.I_B = p.I_B;
  b.ref_area_m2 = p.ref_area_m2;
  b.ref_length_m = p.ref_length_m;
  b.ref_lengths_m = p.ref_lengths_B;
  b.cm_offset_B_m = -p.p_BcmRef_B;
  b.cd_3dof = p.cd_3dof;
  return b;
}

Quatd ReleaseAttitude(const Environment& env, const Vec3d& p_W, const Vec3d& euler_deg) {
  return AttitudeFrom(LevelFrameAt(env, p_W), euler_deg);
}

Quatd AttitudeFrom(const Quatd& q_W_ref, const Vec3d& euler_deg) {
  const Euler321 e{euler_deg.x * kDegToRad, euler_deg.y * kDegToRad, euler_deg.z * kDegToRad};
  return Normalized(q_W_ref * QuatFromEuler321(e));
}

}  // namespace dtraj
