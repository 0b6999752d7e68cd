// Rebound models (docs/physics.md §8): what a body's velocity and rates become when
// it strikes a rebound surface.
//
// Orientation is ignored, as in LODTA: at contact the body is a point mass, and
// the model maps the incoming velocity v_W to the outgoing one by
//   * the normal part:      v_n' = -e v_n, with e = e_n (generic) or Thornton's
//                           elastic-perfectly-plastic e(|v_n|) (docs/physics.md §8.3);
//   * the tangential part:  kept, scaled by a tangential restitution e_t, or
//                           reduced by Coulomb friction (never reversed);
//   * the body rates:       kept, zeroed or scaled by a factor.
// A bounce whose outgoing normal speed is below v_rest ends the body "at rest".
//
// RigidBodyImpulse (docs/physics.md §8.4) is the rigid-body alternative for later: an impulse at
// a contact point off the centre of mass, with stick/slide Coulomb friction.
//
// Set-up (MakeGenericRebound, MakeThorntonRebound, ThorntonYieldVelocity) checks
// its input and throws std::invalid_argument; the lane kernels (Rebound,
// ThorntonRestitutionT, RestitutionOf, RigidBodyImpulse) never throw and are
// templates on the lane type V (double: the scalar oracle; dtraj::SimdD and
// FixedLanes<N>: the batch path, equal to the scalar path bit for bit).
#pragma once

#include <cmath>

#include "kernel/lanes.hpp"
#include "kernel/vec3.hpp"

namespace dtraj {

// --- set-up data (plain doubles, shared read-only by all lanes) -----------------

enum class ReboundKind {
  kGeneric,   // constant normal restitution e_n
  kThornton,  // e(V) of Thornton (1997) from the materials' yield velocity
};

enum class TangentialRule {
  kKeep,         // v_t' = v_t
  kRestitution,  // v_t' = e_t v_t
  kCoulomb,      // point-mass Coulomb impulse: |v_t| reduced by mu (1 + e) |v_n|, not reversed
};

struct TangentialModel {
  TangentialRule rule = TangentialRule::kKeep;
  double e_t = 1.0;  // tangential restitution, in [0, 1] (kRestitution)
  double mu = 0.0;   // Coulomb friction coefficient, >= 0 (kCoulomb)
};

enum class RateRule {
  kKeep,   // w_B' = w_B
  kZero,   // w_B' = 0
  kScale,  // w_B' = factor w_B
};

struct RateModel {
  RateRule rule = RateRule::kKeep;
  double factor = 1.0;  // kScale only; finite
};

// What the two kinds share.
struct ReboundOptions {
  TangentialModel tangential;
  double v_rest_m_s = 0.05;  // outgoing normal speed below this ends the body at rest [m/s], >= 0
  RateModel rates;
};

// Materials of a Thornton contact: the body (a sphere, for the derivation) on a
// massive flat surface, so rho* = rho_body (docs/physics.md §8.3). p_y, the mean
// contact pressure at first yield, is 1.6 Y by default (von Mises, nu ~ 0.3);
// p_y is the calibration parameter (docs/physics.md §8.3: fit p_y, not Y, to rebound data, and
// expect p_y = 1.6 Y_static to under-predict e for mild steel at m/s speeds).
struct ThorntonMaterials {
  double E_body_Pa = 0.0;        // Young's modulus of the body [Pa], > 0
  double nu_body = 0.0;          // Poisson's ratio of the body, in (-1, 0.5]
  double rho_body_kg_m3 = 0.0;   // density of the body [kg/m^3], > 0
  double E_surface_Pa = 0.0;     // Young's modulus of the surface [Pa], > 0
  double nu_surface = 0.0;       // Poisson's ratio of the surface, in (-1, 0.5]
  double yield_stress_Pa = 0.0;  // Y of the softer material [Pa]; used when p_y_Pa is 0
  double p_y_Pa = 0.0;           // yield pressure [Pa]; > 0 overrides 1.6 Y
};

// One surface's rebound model. Build it with MakeGenericRebound or
// MakeThorntonRebound (they check it); the kernels trust it.
struct ReboundModel {
  ReboundKind kind = ReboundKind::kGeneric;
  double e_n = 1.0;               // generic: normal restitution, in [0, 1]
  ThorntonMaterials thornton;     // Thornton: the materials as given
  double p_y_Pa = 0.0;            // Thornton: the yield pressure used (p_y or 1.6 Y) [Pa]
  double v_yield_m_s = 0.0;       // Thornton: V_y of docs/physics.md §8.3 [m/s], > 0
  TangentialModel tangential;
  double v_rest_m_s = 0.05;       // [m/s]
  RateModel rates;
};

// Generic model: v_n' = -e_n v_n. @throws std::invalid_argument if e_n, e_t,
// mu, v_rest or the rate factor is out of range or not finite.
ReboundModel MakeGenericRebound(double e_n, const ReboundOptions& options = {});

// Thornton model: V_y from the materials (rho* = rho_body), e(V) of Thornton (docs/physics.md §8.3).
// @throws std::invalid_argument on a non-positive or non-finite modulus,
// density or yield pressure (neither Y nor p_y given), a Poisson's ratio
// outside (-1, 0.5], or the options as for MakeGenericRebound.
ReboundModel MakeThorntonRebound(const ThorntonMaterials& materials, const ReboundOptions& options = {});

// Yield velocity of docs/physics.md §8.3 [m/s]:
//   1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2,
//   V_y = sqrt(pi^4/40) sqrt(p_y^5 / (E*^4 rho*)),
// evaluated as (pi^2/sqrt(40)) (p_y/E*)^2 sqrt(p_y/rho*). V_y is a relative
// normal approach speed; rho* = rho for a sphere on a massive flat, 4 rho for
// two identical spheres. @throws std::invalid_argument on invalid input.
double ThorntonYieldVelocity(double E1_Pa, double nu1, double E2_Pa, double nu2, double rho_star_kg_m3,
                             double p_y_Pa);

// --- lane kernels ---------------------------------------------------------------

// Thornton's coefficient of restitution at normal approach speed `speed` [m/s]
// for yield velocity V_y > 0 (docs/physics.md §8.3), r = V_y / V:
//   e = 1                                                       (V <= V_y)
//   e = sqrt(6 sqrt3 / 5) sqrt(1 - r^2/6) [r / (r + 2 sqrt(6/5 - r^2/5))]^(1/4)
// written with s = 6 - r^2 (so 1 - r^2/6 = s/6, 6/5 - r^2/5 = s/5) and the
// quarter power as two square roots (correctly rounded in every lane type).
// V = +inf gives 0; a NaN speed gives 1. Lane kernel; never throws.
template <class V>
DTRAJ_HD V ThorntonRestitutionT(const V& speed, double V_y) {
  const V vy(V_y);
  const MaskOf<V> plastic = speed > vy;
  // r in [0, 1); elastic lanes evaluate r = 1 (finite, then discarded)
  const V r = vy / Select(plastic, speed, vy);
  const V s = V(6.0) - r * r;
  const V q = r / (r + V(2.0) * Sqrt(s / V(5.0)));
  const V c(std::sqrt(6.0 * std::sqrt(3.0) / 5.0));
  const V e = c * Sqrt(s / V(6.0)) * Sqrt(Sqrt(q));
  return Select(plastic, e, V(1.0));
}

// Scalar Thornton e(V) (for set-up code and reports): the lane kernel at double.
inline double ThorntonRestitution(double speed, double V_y) { return ThorntonRestitutionT<double>(speed, V_y); }

// The model's normal restitution at normal approach speed `speed` [m/s].
template <class V>
DTRAJ_HD V RestitutionOf(const ReboundModel& m, const V& speed) {
  if (m.kind == ReboundKind::kThornton) return ThorntonRestitutionT(speed, m.v_yield_m_s);
  return V(m.e_n);
}

template <class V>
struct ReboundResult {
  Vec3<V> v_W;         // outgoing velocity [m/s] (input velocity where no bounce)
  Vec3<V> w_B;         // outgoing body rates [rad/s] (input rates where no bounce)
  MaskOf<V> at_rest;   // a bounce whose outgoing normal speed is below v_rest
  V e;                 // normal restitution used (RestitutionOf the normal speed)
  V normal_speed;      // normal approach speed -v.n [m/s]; 0 where no bounce
  MaskOf<V> hit;       // the lane bounced (v.n < 0); same as normal_speed > 0
};

// Point-mass rebound of docs/physics.md §8 at a surface with unit normal n_W pointing
// toward the side the body comes from. Lanes with v_W . n_W >= 0 (leaving or
// grazing the surface; also NaN lanes) are returned unchanged. On the others,
// with v_n = v.n < 0, v_t = v - v_n n and e = e(|v_n|):
//   v' = v_t' + e |v_n| n,   v_t' = v_t | e_t v_t | v_t max(0, 1 - mu (1+e)|v_n| / |v_t|)
// (Coulomb: the point-mass impulse J_n = (1+e)|v_n| m bounds the tangential
// impulse by mu J_n, which stops the slide but does not reverse it), and the
// body rates follow the rate rule. The mass cancels in this model; it is an
// argument for the interface's sake (the rigid mode needs it). Orientation is
// ignored. Lane kernel; never throws.
template <class V>
DTRAJ_HD ReboundResult<V> Rebound(const ReboundModel& m, const Vec3<V>& v_W, const Vec3<V>& w_B, const Vec3<V>& n_W,
                                  const V& mass_kg) {
  (void)mass_kg;
  // normal and tangential parts of the incoming velocity
  const V v_n = Dot(v_W, n_W);
  const MaskOf<V> hit = v_n < V(0.0);
  const V speed = Select(hit, V(0.0) - v_n, V(0.0));
  const V e = RestitutionOf(m, speed);
  const Vec3<V> v_t_W = v_W - v_n * n_W;

  // tangential rule
  Vec3<V> v_t_out_W = v_t_W;
  if (m.tangential.rule == TangentialRule::kRestitution) {
    v_t_out_W = V(m.tangential.e_t) * v_t_W;
  } else if (m.tangential.rule == TangentialRule::kCoulomb) {
    const V v_t = Norm(v_t_W);
    const V dv_t = V(m.tangential.mu) * (V(1.0) + e) * speed;  // mu J_n / m
    // |v_t| <= dv_t: the slide stops (also |v_t| = 0, where no division is made)
    const V f = Select(v_t > dv_t, V(1.0) - dv_t / v_t, V(0.0));
    v_t_out_W = f * v_t_W;
  }
  const V v_n_out = e * speed;
  const Vec3<V> v_out_W = v_t_out_W + v_n_out * n_W;

  // rate rule
  Vec3<V> w_out_B = w_B;
  if (m.rates.rule == RateRule::kZero) {
    w_out_B = {V(0.0), V(0.0), V(0.0)};
  } else if (m.rates.rule == RateRule::kScale) {
    w_out_B = V(m.rates.factor) * w_B;
  }

  ReboundResult<V> out;
  out.v_W = Select(hit, v_out_W, v_W);
  out.w_B = Select(hit, w_out_B, w_B);
  out.at_rest = hit && v_n_out < V(m.v_rest_m_s);
  out.e = e;
  out.normal_speed = speed;
  out.hit = hit;
  return out;
}

// --- rigid-body impulse (docs/physics.md §8.4) ---------------------------------------

template <class V>
struct RigidImpulseResult {
  Vec3<V> v_W;         // outgoing velocity of the centre of mass [m/s]
  Vec3<V> w_W;         // outgoing angular velocity, expressed in W [rad/s]
  Vec3<V> J_W;         // impulse applied at the contact point [N s]; 0 where no impulse
  MaskOf<V> hit;       // contact velocity . n < 0: an impulse was applied
  MaskOf<V> sliding;   // the slide branch was taken (the stick trial failed)
  MaskOf<V> jammed;    // the stick trial failed but n.K d <= 0: stuck instead (see RigidBodyImpulse)
  V normal_speed;      // contact normal approach speed -v_c.n [m/s]; 0 where no impulse
};

namespace rebound_detail {
// K a = a/m - r x (I^-1 (r x a)): the contact point's velocity change per unit
// impulse, K = (1/m) 1 - [r]x I^-1 [r]x.
template <class V>
DTRAJ_HD Vec3<V> ApplyK(const V& inv_m, const Mat3<V>& I_inv_W, const Vec3<V>& r_W, const Vec3<V>& a) {
  return inv_m * a - Cross(r_W, I_inv_W * Cross(r_W, a));
}
}  // namespace rebound_detail

// Rigid-body impulse with Coulomb friction at a contact point r_W (from the
// centre of mass, in W) against a surface with unit normal n_W pointing out of
// the surface into the body, docs/physics.md §8.4:
//   v_c = v + w x r, v_n = v_c.n; no impulse where v_n >= 0;
//   1. stick trial J = K^-1 (-v_c - e v_n n), accepted if |J_t| <= mu J_n;
//   2. else slide along t = v_t/|v_t|: d = n - mu t, J = -(1+e) v_n / (n.K d) d
//      (|v_t| ~ 0 or mu = 0: d = n);
//   3. where n.K d <= 0 (an eccentric contact with large mu: sliding would need
//      a negative normal impulse, the impulsive Painlevé case) the stick
//      impulse of 1. is applied instead and the lane is marked `jammed`; this
//      fallback is dtraj's own (docs/physics.md §8.4) and exceeds the friction cone;
//   v' = v + J/m,  w' = w + I_W^-1 (r x J).
// Both branches leave the contact with v_c'.n = -e v_n. e is the normal
// restitution for this lane (e.g. RestitutionOf(model, -v_n)); w_W is the
// angular velocity expressed in W (w_W = R_WB w_B); I_inv_W = R_WB I_B^-1 R_WB^T.
// K^-1 by Cramer's rule (K is SPD for m > 0 and SPD I). With friction and an
// eccentric contact Newton restitution can gain energy (Stronge 2000); no
// check is made here. Lane kernel; never throws.
template <class V>
DTRAJ_HD RigidImpulseResult<V> RigidBodyImpulse(const Vec3<V>& v_W, const Vec3<V>& w_W, const Vec3<V>& r_W,
                                                const Vec3<V>& n_W, const V& mass_kg, const Mat3<V>& I_inv_W,
                                                const V& e, double mu) {
  using rebound_detail::ApplyK;
  const V zero(0.0), one(1.0);
  const V inv_m = one / mass_kg;
  // contact velocity, its normal and tangential parts
  const Vec3<V> v_c_W = v_W + Cross(w_W, r_W);
  const V v_n = Dot(v_c_W, n_W);
  const MaskOf<V> hit = v_n < zero;
  const Vec3<V> v_t_W = v_c_W - v_n * n_W;

  // stick trial: K J = -v_c - e v_n n, by Cramer's rule on K's columns
  const Vec3<V> k0 = ApplyK(inv_m, I_inv_W, r_W, Vec3<V>{one, zero, zero});
  const Vec3<V> k1 = ApplyK(inv_m, I_inv_W, r_W, Vec3<V>{zero, one, zero});
  const Vec3<V> k2 = ApplyK(inv_m, I_inv_W, r_W, Vec3<V>{zero, zero, one});
  const Vec3<V> c12 = Cross(k1, k2), c20 = Cross(k2, k0), c01 = Cross(k0, k1);
  const V inv_det = one / Dot(k0, c12);
  const Vec3<V> b_W = (zero - e * v_n) * n_W - v_c_W;
  const Vec3<V> J_stick_W = inv_det * Vec3<V>{Dot(c12, b_W), Dot(c20, b_W), Dot(c01, b_W)};
  const V J_stick_n = Dot(J_stick_W, n_W);
  const Vec3<V> J_stick_t_W = J_stick_W - J_stick_n * n_W;
  const MaskOf<V> stick = Norm(J_stick_t_W) <= V(mu) * J_stick_n;

  // slide: impulse along d = n - mu t
  const V v_t = Norm(v_t_W);
  const Vec3<V> t_W = (one / Max(v_t, V(0x1p-1022))) * v_t_W;  // 0 where |v_t| = 0
  const Vec3<V> d_W = n_W - V(mu) * t_W;
  const V n_K_d = Dot(n_W, ApplyK(inv_m, I_inv_W, r_W, d_W));
  const MaskOf<V> jam = !stick && !(n_K_d > zero);
  const V J_slide_n = (zero - (one + e) * v_n) / n_K_d;
  const Vec3<V> J_slide_W = J_slide_n * d_W;

  // apply where the contact approaches the surface
  const Vec3<V> J_W = Select(hit, Select(stick || jam, J_stick_W, J_slide_W), Vec3<V>{zero, zero, zero});
  RigidImpulseResult<V> out;
  out.v_W = Select(hit, v_W + inv_m * J_W, v_W);
  out.w_W = Select(hit, w_W + I_inv_W * Cross(r_W, J_W), w_W);
  out.J_W = J_W;
  out.hit = hit;
  out.sliding = hit && !stick && !jam;
  out.jammed = hit && jam;
  out.normal_speed = Select(hit, zero - v_n, zero);
  return out;
}

// The rigid impulse with a surface's rebound model: e = RestitutionOf(m, -v_n)
// and mu = m.tangential.mu for the Coulomb rule, else frictionless (the rigid
// mode has no tangential restitution, and its rates follow from the impulse:
// the rate rule does not apply). Lane kernel; never throws.
template <class V>
DTRAJ_HD RigidImpulseResult<V> RigidBodyImpulse(const ReboundModel& m, const Vec3<V>& v_W, const Vec3<V>& w_W,
                                                const Vec3<V>& r_W, const Vec3<V>& n_W, const V& mass_kg,
                                                const Mat3<V>& I_inv_W) {
  const V v_n = Dot(v_W + Cross(w_W, r_W), n_W);
  const V speed = Select(v_n < V(0.0), V(0.0) - v_n, V(0.0));
  const double mu = m.tangential.rule == TangentialRule::kCoulomb ? m.tangential.mu : 0.0;
  return RigidBodyImpulse(v_W, w_W, r_W, n_W, mass_kg, I_inv_W, RestitutionOf(m, speed), mu);
}

}  // namespace dtraj
