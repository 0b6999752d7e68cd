// Aerodynamic loads on one body from its air-relative motion (docs/physics.md §2).
#pragma once

#include "kernel/aero_table.hpp"
#include "kernel/atmosphere_us76.hpp"
#include "kernel/body_state.hpp"

namespace dtraj {

enum class OutOfTablePolicy { kClamp, kStop };

// Per-case aerodynamic settings (uniform over lanes).
struct AeroSettings {
  double v_zero_mps = 1e-6;         // below this airspeed the aero loads are zero (V_0)
  double v_min_damping_mps = 1.0;   // damping uses V_d = max(V, V_min) (PHYSICS.md §2.3)
  OutOfTablePolicy out_of_table = OutOfTablePolicy::kClamp;
  // Some body has per-axis reference lengths (BodyParams::ref_lengths_B: roll,
  // pitch, yaw, e.g. span, chord, span): M = qbar S (L_x Cl, L_y Cm, L_z Cn) and
  // p^ = p L_x / 2V, q^ = q L_y / 2V, r^ = r L_z / 2V. Off: L for all three.
  bool axis_lengths = false;
  // The force of a sphere in 6-DOF: drag exactly along the relative wind,
  // -qbar S CD v_rel/|v_rel| with CD the body's cd_3dof or -CX(0, 0, M) of its
  // table, instead of the table's body-axis forces (whose interpolation
  // between alpha/beta nodes bends the drag by up to ~1e-3 of CD); moments as
  // usual. Uniform over lanes: one branch per call.
  bool drag_along_wind = false;
};

// Everything a load evaluation knows; also the diagnostic outputs of a history row.
template <class V>
struct AeroEval {
  V airspeed_mps;     // V = |v_rel_B|
  V alpha_rad;        // atan2(w, u) in (-pi, pi]
  V beta_rad;         // asin(v / V) in [-pi/2, pi/2]
  V mach;
  V qbar_Pa;          // 1/2 rho V^2
  Vec3<V> F_B;        // aero force, in B [N]
  Vec3<V> M_B;        // aero moment about the CM, in B [N m]
  MaskOf<V> out_of_table;
  MaskOf<V> rate_clamped;  // |p^|, |q^| or |r^| exceeded the damping data range
};

// Air-relative angles and Mach of the body-axis velocity relative to the air.
template <class V>
DTRAJ_HD void AirAngles(const Vec3<V>& v_rel_B, const V& a_mps, AeroEval<V>* e) {
  const V uw2 = v_rel_B.x * v_rel_B.x + v_rel_B.z * v_rel_B.z;
  const V speed = Sqrt(uw2 + v_rel_B.y * v_rel_B.y);
  // alpha is undefined at |beta| = 90 deg: use 0 there (tables are alpha-independent).
  const MaskOf<V> along_y = uw2 < V(1e-12) * speed * speed;
  V alpha = Select(along_y, V(0.0), Atan2(v_rel_B.z, v_rel_B.x));
  alpha = Select(alpha <= V(-kPi), V(kPi), alpha);  // (-180, 180]
  e->airspeed_mps = speed;
  e->alpha_rad = alpha;
  e->beta_rad = Atan2(v_rel_B.y, Sqrt(uw2));
  e->mach = speed / a_mps;
}

// Loads about the CM from the table of the body, its air-relative velocity
// v_rel_B and air-relative rates w_rel_B (both in B), and the local air.
template <class V>
DTRAJ_HD AeroEval<V> AeroLoads(const AeroTableSet& tables, const AeroSettings& s, const BodyParams<V>& body,
                               const Vec3<V>& v_rel_B, const Vec3<V>& w_rel_B, const AirState<V>& air) {
  AeroEval<V> e;
  AirAngles(v_rel_B, air.a, &e);
  const MaskOf<V> moving = e.airspeed_mps >= V(s.v_zero_mps);
  e.alpha_rad = Select(moving, e.alpha_rad, V(0.0));
  e.beta_rad = Select(moving, e.beta_rad, V(0.0));
  e.qbar_Pa = V(0.5) * air.rho * e.airspeed_mps * e.airspeed_mps;

  const AeroCoefs<V> c = LookupAero(tables, body.aero_id, e.alpha_rad, e.beta_rad, e.mach);
  e.out_of_table = c.out_of_table && moving;

  // damping with the low-speed guard: p^ = p L / (2 max(V, V_min)), clamped to the data range.
  // With per-axis lengths (s.axis_lengths, uniform over lanes) roll, pitch and yaw use
  // their own L_x, L_y, L_z in p^, q^, r^ and in the moments, each formed as the single
  // length would be (L_x / (2 V_d) etc.), so lengths all equal to L give the same bits.
  const V L = body.ref_length_m;
  const V rate_max = Gather(tables.desc(), ToIndex(body.aero_id * V(double(AeroTableSet::kDescSize)) +
                                                   V(double(AeroTableSet::kRateHatMax))));
  const V two_vd = V(2.0) * Max(e.airspeed_mps, V(s.v_min_damping_mps));
  V p_hat_raw, q_hat_raw, r_hat_raw;
  if (s.axis_lengths) {
    p_hat_raw = w_rel_B.x * (body.ref_lengths_B.x / two_vd);
    q_hat_raw = w_rel_B.y * (body.ref_lengths_B.y / two_vd);
    r_hat_raw = w_rel_B.z * (body.ref_lengths_B.z / two_vd);
  } else {
    const V scale = L / two_vd;
    p_hat_raw = w_rel_B.x * scale;
    q_hat_raw = w_rel_B.y * scale;
    r_hat_raw = w_rel_B.z * scale;
  }
  const V p_hat = Clamp(p_hat_raw, -rate_max, rate_max);
  const V q_hat = Clamp(q_hat_raw, -rate_max, rate_max);
  const V r_hat = Clamp(r_hat_raw, -rate_max, rate_max);
  e.rate_clamped = moving && ((p_hat != p_hat_raw) || (q_hat != q_hat_raw) || (r_hat != r_hat_raw));
  const V Cl = c.c[kCl] + c.c[kDampingOffset + kClp] * p_hat + c.c[kDampingOffset + kClr] * r_hat;
  const V Cm = c.c[kCm] + c.c[kDampingOffset + kCmq] * q_hat;
  const V Cn = c.c[kCn] + c.c[kDampingOffset + kCnr] * r_hat + c.c[kDampingOffset + kCnp] * p_hat;

  // loads about the reference point, then transferred to the CM (PHYSICS.md §2.4)
  const V qS = Select(moving, e.qbar_Pa * body.ref_area_m2, V(0.0));
  Vec3<V> F_B{qS * c.c[kCX], qS * c.c[kCY], qS * c.c[kCZ]};
  if (s.drag_along_wind) {
    const AeroCoefs<V> c0 = LookupAero(tables, body.aero_id, V(0.0), V(0.0), e.mach);
    const V cd = Select(body.cd_3dof == body.cd_3dof, body.cd_3dof, -c0.c[kCX]);
    // qS is 0 where not moving, and the speed is then at most v_zero: no 0/0
    F_B = (-qS * cd / Max(e.airspeed_mps, V(s.v_zero_mps))) * v_rel_B;
  }
  Vec3<V> M_ref_B;
  if (s.axis_lengths) {
    M_ref_B = {(qS * body.ref_lengths_B.x) * Cl, (qS * body.ref_lengths_B.y) * Cm, (qS * body.ref_lengths_B.z) * Cn};
  } else {
    const V qSL = qS * L;
    M_ref_B = {qSL * Cl, qSL * Cm, qSL * Cn};
  }
  e.F_B = F_B;
  e.M_B = M_ref_B + Cross(body.p_BcmRef_B, F_B);
  return e;
}

// Drag of the 3-DOF point-mass mode, in W: F = -qbar S CD v_rel/|v_rel|, with
// CD the body's cd_3dof or, where that is NaN, -CX(0, 0, M) of its table.
template <class V>
DTRAJ_HD Vec3<V> PointMassDrag(const AeroTableSet& tables, const AeroSettings& s, const BodyParams<V>& body,
                               const Vec3<V>& v_rel_W, const AirState<V>& air, AeroEval<V>* e) {
  const V speed = Norm(v_rel_W);
  const V mach = speed / air.a;
  const AeroCoefs<V> c = LookupAero(tables, body.aero_id, V(0.0), V(0.0), mach);
  const MaskOf<V> moving = speed >= V(s.v_zero_mps);
  const V cd = Select(body.cd_3dof == body.cd_3dof, body.cd_3dof, -c.c[kCX]);
  const V k = Select(moving, V(-0.5) * air.rho * speed * body.ref_area_m2 * cd, V(0.0));
  e->airspeed_mps = speed;
  e->alpha_rad = V(0.0);
  e->beta_rad = V(0.0);
  e->mach = mach;
  e->qbar_Pa = V(0.5) * air.rho * speed * speed;
  e->out_of_table = c.out_of_table && moving;
  e->rate_clamped = NoLanes<V>();
  e->M_B = {V(0.0), V(0.0), V(0.0)};
  const Vec3<V> F_W = k * v_rel_W;
  e->F_B = F_W;  // reported in W for the point mass (no body axes)
  return F_W;
}

}  // namespace dtraj
