// Lane-generic unit quaternion, scalar first, Hamilton product (docs/conventions.md §3).
// q_WB maps body vectors to world vectors: v_W = q (x) (0, v_B) (x) q*.
#pragma once

#include "kernel/vec3.hpp"

namespace dtraj {

template <class V>
struct Quat {
  V w, x, y, z;
};

template <class V>
DTRAJ_HD Quat<V> operator*(const Quat<V>& a, const Quat<V>& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
          a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
          a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
template <class V>
DTRAJ_HD Quat<V> Conj(const Quat<V>& q) { return {q.w, -q.x, -q.y, -q.z}; }
template <class V>
DTRAJ_HD V NormSq(const Quat<V>& q) { return q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z; }
template <class V>
DTRAJ_HD Quat<V> Normalized(const Quat<V>& q) {
  const V inv = V(1.0) / Sqrt(NormSq(q));
  return {q.w * inv, q.x * inv, q.y * inv, q.z * inv};
}

// Rotation matrix R(q) of docs/conventions.md §3 (exact for unit q).
template <class V>
DTRAJ_HD Mat3<V> ToMatrix(const Quat<V>& q) {
  const V two(2.0), one(1.0);
  return {{one - two * (q.y * q.y + q.z * q.z), two * (q.x * q.y - q.w * q.z), two * (q.x * q.z + q.w * q.y),
           two * (q.x * q.y + q.w * q.z), one - two * (q.x * q.x + q.z * q.z), two * (q.y * q.z - q.w * q.x),
           two * (q.x * q.z - q.w * q.y), two * (q.y * q.z + q.w * q.x), one - two * (q.x * q.x + q.y * q.y)}};
}
template <class V>
DTRAJ_HD Vec3<V> Rotate(const Mat3<V>& R, const Vec3<V>& v) { return R * v; }
// R^T v without forming the transpose.
template <class V>
DTRAJ_HD Vec3<V> RotateInv(const Mat3<V>& R, const Vec3<V>& v) {
  return {R.m[0] * v.x + R.m[3] * v.y + R.m[6] * v.z,
          R.m[1] * v.x + R.m[4] * v.y + R.m[7] * v.z,
          R.m[2] * v.x + R.m[5] * v.y + R.m[8] * v.z};
}

// q_dot = 1/2 q (x) (0, w_B).
template <class V>
DTRAJ_HD Quat<V> QuatRate(const Quat<V>& q, const Vec3<V>& w_B) {
  const V h(0.5);
  return {h * (-q.x * w_B.x - q.y * w_B.y - q.z * w_B.z),
          h * (q.w * w_B.x + q.y * w_B.z - q.z * w_B.y),
          h * (q.w * w_B.y - q.x * w_B.z + q.z * w_B.x),
          h * (q.w * w_B.z + q.x * w_B.y - q.y * w_B.x)};
}

// --- scalar helpers for set-up, I/O and oracles (not lane kernels) -------------
using Vec3d = Vec3<double>;
using Quatd = Quat<double>;
using Mat3d = Mat3<double>;

// q(n, theta) = (cos theta/2, n sin theta/2), n a unit axis.
inline Quatd AxisAngle(const Vec3d& n, double theta) {
  const double s = std::sin(0.5 * theta);
  return {std::cos(0.5 * theta), n.x * s, n.y * s, n.z * s};
}
// Attitude difference between two quaternions, insensitive to the sign of q:
// err = 2 asin(min(1, |vec(a* (x) b)|)).
inline double AttitudeError(const Quatd& a, const Quatd& b) {
  const Quatd d = Conj(a) * b;
  const double s = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
  return 2.0 * std::asin(s < 1.0 ? s : 1.0);
}
// Quaternion of a proper rotation matrix (Shepperd's method, stable for all angles).
Quatd QuatFromMatrix(const Mat3d& R);

}  // namespace dtraj
