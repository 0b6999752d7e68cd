// The optional Earth model (docs/physics.md §1, §4.2; issue 7): a WGS-84 ellipsoid
// or a round Earth, rotating or not, with inverse-square or J2 gravitation,
// and the world frame W anchored on it. The default is the flat Earth of
// kernel/environment.hpp, which this model leaves bitwise unchanged.
//
// Frames (monogram notation: p_AB_C is the position of B from A, in C):
//   E   Earth-centred, Earth-fixed (ECEF): z_E the polar axis (north), x_E
//       through latitude 0, longitude 0.
//   I   inertial (ECI): coincides with E at t = 0, E turns about z_I at omega.
//   W   the world frame, Earth-fixed, anchored at a geodetic point A (lat,
//       lon, height) with an azimuth alpha. Its origin Wo is A, and
//         z_W = local geodetic up at A (the ellipsoid normal),
//         x_W = horizontal at A, at azimuth alpha (clockwise from north,
//               towards east): x_W = cos(alpha) north + sin(alpha) east,
//         y_W = z_W x x_W = sin(alpha) north - cos(alpha) east.
//       alpha = 90 deg gives W = east-north-up at A; alpha = 0 gives x_W
//       north, y_W west. The yaw (3-2-1, relative to local NED at A) of a
//       body whose x axis is x_W is alpha. z_W is up as docs/conventions.md §2 fixes.
//   N   local geodetic north-east-down at a point (the level frame L of
//       docs/conventions.md §2 when the Earth model is on).
// A point on the normal through A at distance h above A has geodetic
// latitude and longitude those of A and height h_A + h exactly.
//
// Lane kernels here use only exactly rounded operations (+ - * / sqrt) and
// the kernel/lanes.hpp vocabulary, so their SIMD instantiations equal the
// scalar ones bit for bit. The scalar set-up and output helpers at the end
// (geodetic <-> ECEF, frames as quaternions, ECI states) are not lane kernels:
// they evaluate in long double and round once.
#pragma once

#include <cmath>

#include "kernel/quat.hpp"

namespace dtraj {

// --- constants (issue 7; NIMA TR8350.2 for WGS-84) -----------------------------
inline constexpr double kWgs84A_m = 6378137.0;                 // semi-major axis a [m]
inline constexpr double kWgs84InvF = 298.257223563;            // 1/f
inline constexpr double kWgs84Omega_radps = 7.292115e-5;       // Earth rate [rad/s]
inline constexpr double kWgs84Gm_m3ps2 = 3.986004418e14;       // GM [m^3/s^2]
inline constexpr double kWgs84J2 = 1.08262982e-3;              // J2 (issue 7; TR8350.2: 1.08262982131e-3)
inline constexpr double kRoundEarthRadius_m = 6371007.1809;    // round-Earth radius of the check cases [m]
// Somigliana normal gravity of WGS-84 (docs/physics.md §4.2), for reference values.
inline constexpr double kWgs84GammaE_mps2 = 9.7803253359;      // at the equator [m/s^2]
inline constexpr double kWgs84SomiglianaK = 0.00193185265241;  // k = b gamma_p / (a gamma_e) - 1
inline constexpr double kWgs84M = 0.00344978650684;            // m = omega^2 a^2 b / GM

enum class EarthShape { kFlat, kWgs84, kRound };
enum class EarthGravity { kInverseSquare, kJ2 };

// Geodetic (ellipsoidal) coordinates; on a round Earth, geocentric ones.
struct Geodetic {
  double lat_rad = 0.0;  // geodetic latitude, [-pi/2, pi/2]
  double lon_rad = 0.0;  // longitude, (-pi, pi]; 0 on the polar axis
  double h_m = 0.0;      // height above the ellipsoid along its normal [m]
};

// What a case states about the Earth (SI; angles in radians).
struct EarthSpec {
  EarthShape shape = EarthShape::kFlat;  // kFlat: no Earth model (the rest is ignored)
  bool rotating = true;                  // Coriolis, centrifugal and frame-rotation terms
  EarthGravity gravity = EarthGravity::kJ2;
  Geodetic anchor;                       // geodetic position of the W origin
  double azimuth_rad = 0.0;              // azimuth of x_W at the anchor, clockwise from north
  double a_m = kWgs84A_m;                // kWgs84: semi-major axis [m]
  double inv_f = kWgs84InvF;             // kWgs84: inverse flattening (0 or inf: a sphere of radius a)
  double round_radius_m = kRoundEarthRadius_m;  // kRound: the sphere's radius [m]
  double omega_radps = kWgs84Omega_radps;       // Earth rate about the polar axis [rad/s]
  double gm_m3ps2 = kWgs84Gm_m3ps2;             // GM [m^3/s^2]
  double j2 = kWgs84J2;                         // J2 (used with EarthGravity::kJ2)
};

// The Earth model as the kernels use it: the spec plus derived constants.
// Build it with MakeEarthModel (the derived members are not to be set by
// hand); a default-constructed model is the flat Earth. Immutable while
// bodies fly; shared read-only by all threads.
struct EarthModel {
  EarthSpec spec;
  bool on = false;        // an ellipsoid or sphere is modelled (spec.shape != kFlat)
  bool rotating = false;  // on, spec.rotating and omega != 0: W is a rotating frame
  // The ellipsoid is the one of the two doubles a_m and b_m exactly; e2 and
  // ep2 are derived from them (so that every conversion uses one ellipsoid).
  double a_m = 0.0;       // semi-major axis (the radius on a round Earth) [m]
  double b_m = 0.0;       // semi-minor axis, a (1 - f) rounded [m]
  double e2 = 0.0;        // first eccentricity squared, 1 - (b/a)^2
  double ep2 = 0.0;       // second eccentricity squared, (a/b)^2 - 1
  double gm_m3ps2 = 0.0;  // GM [m^3/s^2]
  double j2 = 0.0;        // J2; 0 for inverse-square gravitation
  double omega_radps = 0.0;  // Earth rate; 0 when not rotating [rad/s]
  Mat3d R_EW{{1, 0, 0, 0, 1, 0, 0, 0, 1}};  // W -> E: columns are x_W, y_W, z_W in E
  Vec3d p_EoWo_E{0, 0, 0};  // the anchor Wo from the Earth's centre Eo, in E [m]
  Vec3d p_EoWo_W{0, 0, 0};  // the same, in W [m]
  Vec3d k_W{0, 0, 1};       // the polar axis z_E, in W
  Vec3d w_IE_W{0, 0, 0};    // Earth rate (E relative to I), in W; 0 when not rotating [rad/s]
  Vec3d a_cf0_W{0, 0, 0};   // centrifugal acceleration at Wo, -w x (w x p_EoWo_W) [m/s^2]
};

// The model of `spec`: derived constants and the anchor frame.
// @throws std::invalid_argument for a non-finite or out-of-range value
//   (radius or a <= 0, f outside [0, 1), |lat| > pi/2, GM < 0, omega or J2
//   not finite).
EarthModel MakeEarthModel(const EarthSpec& spec);

// --- lane kernels --------------------------------------------------------------

// Position from the Earth's centre, in E, of the point p_W [m].
template <class V>
DTRAJ_HD Vec3<V> EcefFromWorld(const EarthModel& e, const Vec3<V>& p_W) {
  return Splat<V>(e.p_EoWo_E) + Mat3<V>{{V(e.R_EW.m[0]), V(e.R_EW.m[1]), V(e.R_EW.m[2]), V(e.R_EW.m[3]),
                                         V(e.R_EW.m[4]), V(e.R_EW.m[5]), V(e.R_EW.m[6]), V(e.R_EW.m[7]),
                                         V(e.R_EW.m[8])}} * p_W;
}

// A vector expressed in W, from its E components.
template <class V>
DTRAJ_HD Vec3<V> WorldFromEcefVector(const EarthModel& e, const Vec3<V>& v_E) {
  const double* m = e.R_EW.m;
  return {V(m[0]) * v_E.x + V(m[3]) * v_E.y + V(m[6]) * v_E.z, V(m[1]) * v_E.x + V(m[4]) * v_E.y + V(m[7]) * v_E.z,
          V(m[2]) * v_E.x + V(m[5]) * v_E.y + V(m[8]) * v_E.z};
}

// The geodetic solution of a point: height and the directions of the
// latitude and longitude (their angles, where needed, are atan2 of these).
template <class V>
struct GeodeticPoint {
  V h_m;                // height above the ellipsoid [m]
  V cos_lat, sin_lat;   // of the geodetic latitude
  V cos_lon, sin_lon;   // of the longitude; (1, 0) on the polar axis
  V tan_num, tan_den;   // tan(lat) = tan_num / tan_den (unnormalised, for an accurate atan2)
};

// ECEF -> geodetic: Bowring's (1976) iteration on the parametric latitude
// beta of the foot point, tan(beta) = a z / (b p) to start, then
//   tan(phi) = (z + e'^2 b sin^3 beta) / (p - e^2 a cos^3 beta),  tan(beta) = (b/a) tan(phi),
// with a fixed count of two iterations (converged to 2e-14 m in latitude for
// h in [-1e4, 1e6] m, every latitude: checked against 40-digit arithmetic).
// The height is measured along the normal from the foot point (a cos beta,
// b sin beta): h = (p - a cos beta) cos phi + (z - b sin beta) sin phi. The
// point is r_hi + r_lo (a double-double, so that W -> ECEF loses nothing), the
// difference p - a cos beta is formed with p's own rounding error and
// z - b sin beta in double-double, and the foot point is corrected
// for the rounding of |(cos beta, sin beta)| = 1: h carries no error of the
// size of ulp(a) = 9e-10 m from the large terms (measured: within 5e-10 m of
// the long double solution of the same rounded point, tested).
// @pre |r_E| > 100 km (the iteration is not meant for the Earth's core).
template <class V>
DTRAJ_HD GeodeticPoint<V> GeodeticPointFromEcef(const EarthModel& e, const Vec3<V>& r_hi, const Vec3<V>& r_lo) {
  namespace d = lane_math_detail;
  const V a(e.a_m), b(e.b_m);
  // p^2 = x^2 + y^2 in double-double
  const d::DD<V> xx = d::TwoProd(r_hi.x, r_hi.x), yy = d::TwoProd(r_hi.y, r_hi.y);
  const d::DD<V> p2s = d::TwoSum(xx.hi, yy.hi);
  const d::DD<V> p2 = d::FastTwoSum(p2s.hi, p2s.lo + (xx.lo + yy.lo) + V(2.0) * (r_hi.x * r_lo.x + r_hi.y * r_lo.y));
  const V p = Sqrt(p2.hi);
  const V z = r_hi.z;
  // longitude direction (1, 0) on the axis
  const MaskOf<V> on_axis = p2.hi == V(0.0);
  const V inv_p = V(1.0) / Select(on_axis, V(1.0), p);
  GeodeticPoint<V> g;
  g.cos_lon = Select(on_axis, V(1.0), r_hi.x * inv_p);
  g.sin_lon = Select(on_axis, V(0.0), r_hi.y * inv_p);
  // Bowring's iteration on (C, S), proportional to (cos beta, sin beta): with n = |(C, S)|,
  //   tan(phi) = (z + e'^2 b (S/n)^3) / (p - e^2 a (C/n)^3) = (z n^3 + e'^2 b S^3) / (p n^3 - e^2 a C^3)
  // and the next (C, S) is along (a den, b num). Multiplying through by n^3
  // leaves one square root and no division per iteration on the chain that
  // every later value waits on (the height, then the air, the wind and the
  // loads). An iteration multiplies the size of (C, S) by about its cube
  // times r/a, so the start is brought to size [1, 2) by a power of two
  // sigma ~ a/r and the first iteration's result scaled by sigma again
  // (folded into its constants, off that chain): exact, so every result but
  // that size is the same bits, and no far point (r up to 1e150 m) overflows.
  auto unit = [](V* c, V* s) {
    const V inv = V(1.0) / Sqrt(*c * *c + *s * *s);
    *c = *c * inv;
    *s = *s * inv;
  };
  const double inv_a = 1.0 / e.a_m, b_a2 = e.b_m * inv_a * inv_a;
  const V ep2_b(e.ep2 * e.b_m), e2_a(e.e2 * e.a_m);
  // the first iteration from the start (C, S) = sigma (b p, a z) / a^2, its
  // size taken from p^2 so that its square root runs beside p's:
  //   p n^3 - e^2 a C^3 = p (n^3 - e^2 a (b/a^2)^3 sigma^3 p^2)
  const V s0 = V(inv_a) * z;
  const V n2_0 = V(b_a2 * b_a2) * p2.hi + s0 * s0;  // n^2 / sigma^2
  const V k0 = Floor(V(0.5) * ExponentOf(n2_0));     // sigma = 2^-k0: sigma^2 n2_0 in [1, 4)
  const V sigma = Ldexp2k(V(1.0), V(-1.0) * k0), sigma2 = sigma * sigma;
  const V n3_0 = (sigma2 * n2_0) * (sigma * Sqrt(n2_0));  // sqrt(sigma^2 x) = sigma sqrt(x) exactly
  const V ss0 = sigma * s0;
  // along (a den, b num), times sigma: of size [1/2, 16)
  V cb = (sigma * V(inv_a)) * (p * (n3_0 - V(e.e2 * e.a_m * b_a2 * b_a2 * b_a2) * ((sigma2 * sigma) * p2.hi)));
  V sb = (sigma * V(b_a2)) * (z * n3_0 + ep2_b * (ss0 * ss0 * ss0));
  {  // the second
    const V n2 = cb * cb + sb * sb;
    const V n3 = n2 * Sqrt(n2);
    const V num = z * n3 + ep2_b * (sb * sb * sb);
    const V den = p * n3 - e2_a * (cb * cb * cb);
    cb = V(inv_a) * den;
    sb = V(b_a2) * num;
  }
  // geodetic latitude: the normal at the foot point is along (b cos beta, a sin beta);
  // the foot point's and the normal's directions normalised side by side
  g.tan_num = a * sb;
  g.tan_den = b * cb;
  V cphi = g.tan_den, sphi = g.tan_num;
  unit(&cphi, &sphi);
  unit(&cb, &sb);
  g.cos_lat = cphi;
  g.sin_lat = sphi;
  // height along the normal from the foot point; |(cb, sb)| = 1 + eps/2
  // leaves the foot point off the ellipse by about a eps/2: corrected
  const d::DD<V> fp = d::TwoProd(a, cb);
  const d::DD<V> fz = d::TwoProd(b, sb);
  const d::DD<V> c2 = d::TwoProd(cb, cb);
  const d::DD<V> s2 = d::TwoProd(sb, sb);
  const d::DD<V> n2 = d::TwoSum(c2.hi, s2.hi);  // n2.hi is within an ulp of 1: n2.hi - 1 is exact
  const V eps = (n2.hi - V(1.0)) + ((n2.lo + c2.lo) + s2.lo);  // |(cb, sb)|^2 - 1
  // p - a cb with p = sqrt(p^2) as p + p_lo: p's rounding error from the
  // exact residual p^2 - p p (no division on the chain: 1/p is at hand), and
  // p - a cb is exact (Sterbenz: the two are within a factor 2 of each other)
  const d::DD<V> pp = d::TwoProd(p, p);
  const V p_lo = (((p2.hi - pp.hi) - pp.lo) + p2.lo) * (V(0.5) * inv_p);
  const V dp = (p - fp.hi) + (p_lo - fp.lo);
  const V dz = ((z - fz.hi) + r_lo.z) - fz.lo;
  g.h_m = (dp * cphi + dz * sphi) + V(0.5) * eps * (fp.hi * cphi + fz.hi * sphi);
  return g;
}

template <class V>
DTRAJ_HD GeodeticPoint<V> GeodeticPointFromEcef(const EarthModel& e, const Vec3<V>& r_E) {
  const V zero(0.0);
  return GeodeticPointFromEcef(e, r_E, Vec3<V>{zero, zero, zero});
}

// The geodetic solution of the point p_W (its ECEF position formed as a
// double-double: the anchor's 6.4e6 m plus the offset, without rounding).
template <class V>
DTRAJ_HD GeodeticPoint<V> GeodeticPointFromWorld(const EarthModel& e, const Vec3<V>& p_W) {
  namespace d = lane_math_detail;
  const double* m = e.R_EW.m;
  const Vec3<V> d_E{V(m[0]) * p_W.x + V(m[1]) * p_W.y + V(m[2]) * p_W.z,
                    V(m[3]) * p_W.x + V(m[4]) * p_W.y + V(m[5]) * p_W.z,
                    V(m[6]) * p_W.x + V(m[7]) * p_W.y + V(m[8]) * p_W.z};
  const d::DD<V> x = d::TwoSum(V(e.p_EoWo_E.x), d_E.x), y = d::TwoSum(V(e.p_EoWo_E.y), d_E.y),
                 z = d::TwoSum(V(e.p_EoWo_E.z), d_E.z);
  return GeodeticPointFromEcef(e, Vec3<V>{x.hi, y.hi, z.hi}, Vec3<V>{x.lo, y.lo, z.lo});
}

// R_WN: the local north-east-down axes of a geodetic point, as columns in W.
template <class V>
DTRAJ_HD Mat3<V> NedAxesW(const EarthModel& e, const GeodeticPoint<V>& g) {
  const V zero(0.0), m1(-1.0);
  const Vec3<V> n_E{m1 * g.sin_lat * g.cos_lon, m1 * g.sin_lat * g.sin_lon, g.cos_lat};
  const Vec3<V> e_E{m1 * g.sin_lon, g.cos_lon, zero};
  const Vec3<V> d_E{m1 * g.cos_lat * g.cos_lon, m1 * g.cos_lat * g.sin_lon, m1 * g.sin_lat};
  const Vec3<V> n = WorldFromEcefVector(e, n_E), ea = WorldFromEcefVector(e, e_E), d = WorldFromEcefVector(e, d_E);
  return {{n.x, ea.x, d.x, n.y, ea.y, d.y, n.z, ea.z, d.z}};
}

// Gravitation (no centrifugal term) at p_W, in W: inverse-square, or with J2
// (docs/physics.md §4.2), evaluated in W with z = r . k the polar component:
//   g = -GM/r^3 [ (1 + 1.5 J2 (a/r)^2 (1 - 5 z^2/r^2)) r + 3 J2 (a/r)^2 z k ].
template <class V>
DTRAJ_HD Vec3<V> EarthGravitationW(const EarthModel& e, const Vec3<V>& p_W) {
  const Vec3<V> r = Splat<V>(e.p_EoWo_W) + p_W;
  const V r2 = Dot(r, r);
  // one division for 1/r^3 and 1/r^2 (= r / r^3)
  const V rr = Sqrt(r2);
  const V inv_r3 = V(1.0) / (r2 * rr);
  const V inv_r2 = rr * inv_r3;
  const V gm_r3 = V(e.gm_m3ps2) * inv_r3;
  if (e.j2 == 0.0) return (V(-1.0) * gm_r3) * r;
  const Vec3<V> k = Splat<V>(e.k_W);
  const V z = Dot(r, k);
  const V j = V(1.5 * e.j2 * e.a_m * e.a_m) * inv_r2;  // 1.5 J2 (a/r)^2
  const V radial = V(1.0) + j * (V(1.0) - V(5.0) * z * z * inv_r2);
  const V polar = V(2.0) * j * z;
  return (V(-1.0) * gm_r3) * (radial * r + polar * k);
}

// The rotating-frame terms of the translational equation in W:
// -2 w x v_W - w x (w x r), r = p_EoWo_W + p_W from the Earth's centre
// (the centrifugal part at Wo is precomputed). Zero when not rotating.
template <class V>
DTRAJ_HD Vec3<V> FrameAccelerationW(const EarthModel& e, const Vec3<V>& p_W, const Vec3<V>& v_W) {
  const Vec3<V> w = Splat<V>(e.w_IE_W);
  const Vec3<V> coriolis = V(-2.0) * Cross(w, v_W);
  const Vec3<V> centrifugal = Splat<V>(e.a_cf0_W) - Cross(w, Cross(w, p_W));
  return coriolis + centrifugal;
}

// --- scalar helpers for set-up, I/O and oracles (not lane kernels) -------------

// Geodetic -> ECEF (docs/physics.md §4.2), evaluated in long double, rounded once [m].
Vec3d EcefFromGeodetic(const EarthModel& e, const Geodetic& g);
// ECEF -> geodetic, evaluated in long double (Bowring, converged), rounded
// once: the angles are within an ulp of the exact ones.
Geodetic GeodeticFromEcef(const EarthModel& e, const Vec3d& r_E);
// Geodetic coordinates of a point of W, and back.
Geodetic GeodeticFromWorld(const EarthModel& e, const Vec3d& p_W);
Vec3d WorldFromGeodetic(const EarthModel& e, const Geodetic& g);
// q_WN: the local geodetic NED frame at p_W (the level frame L of
// docs/conventions.md §2 with the Earth model). Euler angles relative to NED: q_NB = q_WN* q_WB.
Quatd NedFrameAt(const EarthModel& e, const Vec3d& p_W);
// The Earth rate (E relative to inertial space) in W; 0 when not rotating [rad/s].
inline Vec3d EarthRateW(const EarthModel& e) { return e.w_IE_W; }
// Gravitation plus the centrifugal term (what a plumb line feels) at p_W, in W [m/s^2].
Vec3d ApparentGravityW(const EarthModel& e, const Vec3d& p_W);

// Inertial (ECI) position and velocity of a point of W moving at v_W
// relative to W, at time t (ECI = ECEF at t = 0):
//   p_I = Rz(omega t) r_E,   v_I = Rz(omega t) (v_E + omega z_E x r_E).
struct InertialState {
  Vec3d p_I;  // [m]
  Vec3d v_I;  // [m/s]
};
InertialState InertialFromWorld(const EarthModel& e, double t_s, const Vec3d& p_W, const Vec3d& v_W);

// Somigliana's normal gravity of WGS-84 at geodetic latitude lat and height
// h (docs/physics.md §4.2, with the second-order height correction) [m/s^2].
double SomiglianaGravity(double lat_rad, double h_m);

}  // namespace dtraj
