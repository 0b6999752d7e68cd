// The 13-component rigid-body state and the per-body constants, lane-generic.
#pragma once

#include "kernel/quat.hpp"

namespace dtraj {

// State of one body (or one lane of bodies): r_W, v_W, q_WB, w_B (docs/conventions.md §3).
// Stored flat so that integrators combine stages with one loop.
template <class V>
struct BodyState {
  static constexpr int kPos = 0;   // p_WoBcm_W: CM position from the world origin, in W [m]
  static constexpr int kVel = 3;   // v_WBcm_W: CM velocity relative to W, in W [m/s]
  static constexpr int kQuat = 6;  // q_WB: attitude, scalar first [1]
  static constexpr int kRate = 10; // w_B: angular velocity of B relative to inertial space, in B [rad/s]
  static constexpr int kSize = 13;

  V s[kSize];

  DTRAJ_HD Vec3<V> p_W() const { return {s[0], s[1], s[2]}; }
  DTRAJ_HD Vec3<V> v_W() const { return {s[3], s[4], s[5]}; }
  DTRAJ_HD Quat<V> q_WB() const { return {s[6], s[7], s[8], s[9]}; }
  DTRAJ_HD Vec3<V> w_B() const { return {s[10], s[11], s[12]}; }
  DTRAJ_HD void set_p_W(const Vec3<V>& a) { s[0] = a.x; s[1] = a.y; s[2] = a.z; }
  DTRAJ_HD void set_v_W(const Vec3<V>& a) { s[3] = a.x; s[4] = a.y; s[5] = a.z; }
  DTRAJ_HD void set_q_WB(const Quat<V>& q) { s[6] = q.w; s[7] = q.x; s[8] = q.y; s[9] = q.z; }
  DTRAJ_HD void set_w_B(const Vec3<V>& a) { s[10] = a.x; s[11] = a.y; s[12] = a.z; }
};

template <class V>
DTRAJ_HD BodyState<V> Select(const MaskOf<V>& m, const BodyState<V>& a, const BodyState<V>& b) {
  BodyState<V> r;
  for (int i = 0; i < BodyState<V>::kSize; ++i) r.s[i] = Select(m, a.s[i], b.s[i]);
  return r;
}

template <class V>
DTRAJ_HD MaskOf<V> AllFinite(const BodyState<V>& x) {
  MaskOf<V> ok = IsFinite(x.s[0]);
  for (int i = 1; i < BodyState<V>::kSize; ++i) ok = ok && IsFinite(x.s[i]);
  return ok;
}

// Renormalise the attitude after a step (RK4 keeps its order: docs/physics.md §1).
template <class V>
DTRAJ_HD void NormalizeAttitude(BodyState<V>* x) {
  x->set_q_WB(Normalized(x->q_WB()));
}

template <class V, class F>
DTRAJ_HD void ForEachLaneValue(BodyState<V>& x, F&& f) {
  for (V& c : x.s) f(c);
}

// Per-body constants. They ride with the body when a lane is refilled.
template <class V>
struct BodyParams {
  V mass_kg;            // [kg]
  Mat3<V> I_B;          // inertia tensor about the CM, in B [kg m^2]
  Mat3<V> I_inv_B;      // its inverse [1/(kg m^2)]
  V ref_area_m2;        // aerodynamic reference area S [m^2]
  V ref_length_m;       // aerodynamic reference length L [m]
  Vec3<V> ref_lengths_B;  // per-axis reference lengths (roll, pitch, yaw), e.g. (b, c, b) [m]; read only
                          // when AeroSettings::axis_lengths is set (else L serves all three axes)
  Vec3<V> p_BcmRef_B;   // aero reference point from the CM, in B [m]
  V aero_id;            // table of the AeroTableSet (an exact small integer)
  V cd_3dof;            // drag coefficient of the 3-DOF mode; NaN: -CX(0, 0, M) of the table
  Vec3<V> F_extra_B;    // constant extra force at the CM, in B [N] (verification and tests)
  Vec3<V> M_extra_B;    // constant extra moment about the CM, in B [N m]
};

// Visits every lane value of BodyParams in a fixed order (see the
// LaneIntegrator visitor in kernel/stepper.hpp).
template <class V, class F>
DTRAJ_HD void ForEachLaneValue(BodyParams<V>& b, F&& f) {
  f(b.mass_kg);
  for (V& m : b.I_B.m) f(m);
  for (V& m : b.I_inv_B.m) f(m);
  f(b.ref_area_m2);
  f(b.ref_length_m);
  for (Vec3<V>* v : {&b.ref_lengths_B, &b.p_BcmRef_B, &b.F_extra_B, &b.M_extra_B}) {
    f(v->x);
    f(v->y);
    f(v->z);
  }
  f(b.aero_id);
  f(b.cd_3dof);
}

}  // namespace dtraj
