// Equations of motion of one debris body (docs/physics.md §1), lane-generic: the
// single source of the per-body physics for the scalar and batch paths.
#pragma once

#include "kernel/aero_loads.hpp"
#include "kernel/environment.hpp"

namespace dtraj {

enum class Dof { k6, k3 };

// What the equations need from the environment at one point.
template <class V>
struct LocalAir {
  AirState<V> air;
  Vec3<V> v_air_W;  // [m/s]
  Vec3<V> g_W;      // gravity (gravitation only with the Earth model) [m/s^2]
};

// Uniform (per-case) settings of the equations.
struct DynamicsSettings {
  Dof dof = Dof::k6;
  bool inertia_diagonal = true;  // every body's I_B is diagonal: use the fast path
  AeroSettings aero;
};

// I_B^-1 (M - w x I w): Euler's rotational equations.
template <class V>
DTRAJ_HD Vec3<V> AngularAcceleration(const BodyParams<V>& b, bool diagonal, const Vec3<V>& w_B, const Vec3<V>& M_B) {
  if (diagonal) {
    const V Ix = b.I_B.m[0], Iy = b.I_B.m[4], Iz = b.I_B.m[8];
    return {(M_B.x - (Iz - Iy) * w_B.y * w_B.z) * b.I_inv_B.m[0],
            (M_B.y - (Ix - Iz) * w_B.z * w_B.x) * b.I_inv_B.m[4],
            (M_B.z - (Iy - Ix) * w_B.x * w_B.y) * b.I_inv_B.m[8]};
  }
  const Vec3<V> H_B = b.I_B * w_B;
  return b.I_inv_B * (M_B - Cross(w_B, H_B));
}

// Time derivative of the body state. `eval` receives the aero quantities.
// With a rotating Earth model (earth.rotating; W is Earth-fixed, w_B stays
// relative to inertial space, docs/physics.md §1):
//   v_dot = R F_B/m + g - 2 w_E x v_W - w_E x (w_E x r_E)
//   q_dot = 1/2 q (x) (0, w_B - R^T w_E)   (= 1/2 q (x) (0, w_B) - 1/2 (0, w_E) (x) q)
//   aero rates (p, q, r)_air = w_B - R^T (w_air + w_E)
// and Euler's equations unchanged. Otherwise the equations are the flat
// ones, evaluated exactly as before the Earth model existed.
template <class V>
DTRAJ_HD BodyState<V> Derivatives(const AeroTableSet& tables, const DynamicsSettings& s, const BodyParams<V>& b,
                                  const BodyState<V>& x, const LocalAir<V>& env, const EarthModel& earth,
                                  AeroEval<V>* eval) {
  const Quat<V> q_WB = x.q_WB();
  const Mat3<V> R_WB = ToMatrix(q_WB);
  const Vec3<V> v_W = x.v_W();
  const Vec3<V> w_B = x.w_B();
  const Vec3<V> v_rel_W = v_W - env.v_air_W;
  const V inv_m = V(1.0) / b.mass_kg;
  const bool rotating = earth.rotating;  // uniform over lanes: one branch per call
  BodyState<V> dx;
  dx.set_p_W(v_W);

  if (s.dof == Dof::k3) {
    // point mass: drag along the relative wind, attitude and rates frozen (in W)
    const Vec3<V> F_W = PointMassDrag(tables, s.aero, b, v_rel_W, env.air, eval) + Rotate(R_WB, b.F_extra_B);
    eval->F_B = RotateInv(R_WB, F_W);
    Vec3<V> a_W = inv_m * F_W + env.g_W;
    if (rotating) a_W = a_W + FrameAccelerationW(earth, x.p_W(), v_W);
    dx.set_v_W(a_W);
    dx.set_q_WB({V(0.0), V(0.0), V(0.0), V(0.0)});
    dx.set_w_B({V(0.0), V(0.0), V(0.0)});
    return dx;
  }

  const Vec3<V> v_rel_B = RotateInv(R_WB, v_rel_W);
  // rates relative to W, which are those relative to the air: the air
  // co-rotates with the Earth and no model rotates it further (docs/physics.md §5)
  const Vec3<V> w_WB_B = rotating ? w_B - RotateInv(R_WB, Splat<V>(earth.w_IE_W)) : w_B;
  const Vec3<V>& w_rel_B = w_WB_B;
  *eval = AeroLoads(tables, s.aero, b, v_rel_B, w_rel_B, env.air);
  const Vec3<V> F_B = eval->F_B + b.F_extra_B;
  const Vec3<V> M_B = eval->M_B + b.M_extra_B;
  Vec3<V> a_W = inv_m * Rotate(R_WB, F_B) + env.g_W;
  if (rotating) a_W = a_W + FrameAccelerationW(earth, x.p_W(), v_W);
  dx.set_v_W(a_W);
  dx.set_q_WB(QuatRate(q_WB, w_WB_B));
  dx.set_w_B(AngularAcceleration(b, s.inertia_diagonal, w_B, M_B));
  return dx;
}

}  // namespace dtraj
