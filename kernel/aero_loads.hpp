// Aerodynamic loads on one body from its air-relative motion (docs/physics.md §2).
#pragma once

#include <cmath>
#include <limits>

#include "kernel/aero_table.hpp"
#include "kernel/atmosphere_us76.hpp"
#include "kernel/body_state.hpp"

namespace dtraj {

enum class OutOfTablePolicy { kClamp, kStop };

// Per-case aerodynamic settings (uniform over lanes).
struct AeroSettings {
  double v_zero_mps = 1e-6;         // below this airspeed the aero loads are zero (V_0)
  // Optional low-speed guard of the damping (legacy): p^ = p L / (2 max(V, V_min)).
  // 0 (the default): the exact damping moment qbar S L C p L / (2V) = 1/4 rho V S L^2 C p,
  // which is regular as V -> 0 and needs no guard.
  double v_min_damping_mps = 0.0;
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

  // Damping in the form that is regular as V -> 0: with p^ = p L / (2 V_d),
  // qbar S L Clp p^ = D L (Clp p L), D = qbar S / (2 V_d) = 1/4 rho V S (V / V_d),
  // so no airspeed is divided by. V_d = V (the exact physics) unless the legacy
  // guard v_min_damping is set (V_d = max(V, V_min)). The database's rate_hat_max
  // bounds |p^|, i.e. |p L| <= 2 V_d rate_hat_max: a bound that shrinks with V,
  // so at low airspeed a clamped moment falls like V^2 instead of V (absent, the
  // default, there is no clamp and a linear damping model is exact at any speed).
  // With per-axis lengths (s.axis_lengths, uniform over lanes) roll, pitch and
  // yaw use their own L_x, L_y, L_z in p^, q^, r^ and in the moments.
  const V rate_max = c.rate_hat_max;
  V D = V(0.25) * air.rho * body.ref_area_m2 * e.airspeed_mps;  // qbar S / (2 V)
  V v_d = e.airspeed_mps;
  if (s.v_min_damping_mps > 0.0) {
    v_d = Max(e.airspeed_mps, V(s.v_min_damping_mps));
    D = D * (e.airspeed_mps / v_d);
  }
  const V L = body.ref_length_m;
  const Vec3<V> L_B = s.axis_lengths ? body.ref_lengths_B : Vec3<V>{L, L, L};
  // rates times their lengths (p L_x, q L_y, r L_z) [m/s], clamped to 2 V_d rate_hat_max
  const Vec3<V> wL_raw{w_rel_B.x * L_B.x, w_rel_B.y * L_B.y, w_rel_B.z * L_B.z};
  const V inf(std::numeric_limits<double>::infinity());
  const V wL_max = Select(rate_max < inf, V(2.0) * v_d * rate_max, inf);
  const Vec3<V> wL{Clamp(wL_raw.x, -wL_max, wL_max), Clamp(wL_raw.y, -wL_max, wL_max),
                   Clamp(wL_raw.z, -wL_max, wL_max)};
  e.rate_clamped = moving && ((wL.x != wL_raw.x) || (wL.y != wL_raw.y) || (wL.z != wL_raw.z));
  const V qS = Select(moving, e.qbar_Pa * body.ref_area_m2, V(0.0));
  D = Select(moving, D, V(0.0));
  // static coefficients (qbar S L_i C) plus damping (D L_i (C_rate wL)), about the reference point
  const Vec3<V> M_ref_B{
      L_B.x * (qS * c.c[kCl] + D * (c.c[kDampingOffset + kClp] * wL.x + c.c[kDampingOffset + kClr] * wL.z)),
      L_B.y * (qS * c.c[kCm] + D * (c.c[kDampingOffset + kCmq] * wL.y)),
      L_B.z * (qS * c.c[kCn] + D * (c.c[kDampingOffset + kCnr] * wL.z + c.c[kDampingOffset + kCnp] * wL.x))};

  // force at the reference point; the moment is transferred to the CM (docs/physics.md)
  Vec3<V> F_B{qS * c.c[kCX], qS * c.c[kCY], qS * c.c[kCZ]};
  if (s.drag_along_wind) {
    const AeroCoefs<V> c0 = LookupAero(tables, body.aero_id, V(0.0), V(0.0), e.mach);
    const V cd = Select(body.cd_3dof == body.cd_3dof, body.cd_3dof, -c0.c[kCX]);
    // qS is 0 where not moving, and the speed is then at most v_zero: no 0/0
    F_B = (-qS * cd / Max(e.airspeed_mps, V(s.v_zero_mps))) * v_rel_B;
  }
  e.F_B = F_B;
  e.M_B = M_ref_B + Cross(body.p_BcmRef_B, F_B);
  return e;
}

// The aerodynamic coefficients of an evaluated load, as applied (statics and
// damping together; for verifying a table against a trajectory): body-axis
// force CX CY CZ and moment Cl Cm Cn about the aero reference point, and the
// wind-axis drag CD (along -v_rel), side force CYw and lift CL (in the body
// x-z plane, normal to v_rel). NaN where qbar S is zero (no loads below v_zero).
struct AeroCoefficients {
  double CX, CY, CZ, Cl, Cm, Cn;
  double CD, CYw, CL;
};

// The coefficients of `e` for body `b` (6-DOF; with `axis_lengths` the moments
// use the per-axis lengths): the loads divided back by qbar S (L).
inline AeroCoefficients CoefficientsOf(const AeroEval<double>& e, const BodyParams<double>& b, bool axis_lengths) {
  const double qS = e.qbar_Pa * b.ref_area_m2;
  const double inv = qS != 0.0 && e.airspeed_mps > 0.0 ? 1.0 / qS : std::numeric_limits<double>::quiet_NaN();
  const Vec3d L = axis_lengths ? b.ref_lengths_B : Vec3d{b.ref_length_m, b.ref_length_m, b.ref_length_m};
  const Vec3d M_ref_B = e.M_B - Cross(b.p_BcmRef_B, e.F_B);
  AeroCoefficients c;
  c.CX = e.F_B.x * inv, c.CY = e.F_B.y * inv, c.CZ = e.F_B.z * inv;
  c.Cl = M_ref_B.x * inv / L.x, c.Cm = M_ref_B.y * inv / L.y, c.Cn = M_ref_B.z * inv / L.z;
  const double ca = std::cos(e.alpha_rad), sa = std::sin(e.alpha_rad);
  const double cb = std::cos(e.beta_rad), sb = std::sin(e.beta_rad);
  c.CD = -(c.CX * ca * cb + c.CY * sb + c.CZ * sa * cb);
  c.CYw = -c.CX * ca * sb + c.CY * cb - c.CZ * sa * sb;
  c.CL = c.CX * sa - c.CZ * ca;
  return c;
}

// The drag coefficient of a 3-DOF load (the force is along -v_rel, in W):
// |F| / (qbar S); every other coefficient NaN.
inline AeroCoefficients PointMassCoefficientsOf(const AeroEval<double>& e, const BodyParams<double>& b) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double qS = e.qbar_Pa * b.ref_area_m2;
  AeroCoefficients c{nan, nan, nan, nan, nan, nan, nan, nan, nan};
  if (qS != 0.0 && e.airspeed_mps > 0.0) c.CD = Norm(e.F_B) / qS;
  return c;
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
