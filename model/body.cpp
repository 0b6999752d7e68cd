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

Quatd ReleaseAttitude(const Environment& env, const Vec3d& p_W, const Vec3d& euler_deg) {
  const Euler321 e{euler_deg.x * kDegToRad, euler_deg.y * kDegToRad, euler_deg.z * kDegToRad};
  return Normalized(LevelFrameAt(env, p_W) * QuatFromEuler321(e));
}

}  // namespace dtraj
