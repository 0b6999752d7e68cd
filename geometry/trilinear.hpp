// The trilinear map of a hexahedral grid cell and its inversion by Newton's
// method, templated on the lane type: the scalar instantiation locates one
// body, the SIMD one a lane group, and both round identically (no fused
// operations, kernel/simd_lanes.hpp), so a batch lookup reproduces the
// scalar one bit for bit.
#pragma once

#include "kernel/vec3.hpp"

namespace dtraj {

// x(s) = e0 + s.x e1 + s.y e2 + s.z e3 + s.x s.y e12 + s.x s.z e13 + s.y s.z e23 + s.x s.y s.z e123,
// from the corners X[a + 2b + 4c] at (i+a, j+b, k+c).
template <class V>
struct TrilinearMap {
  Vec3<V> e0, e1, e2, e3, e12, e13, e23, e123;

  explicit TrilinearMap(const Vec3<V> X[8])
      : e0(X[0]), e1(X[1] - X[0]), e2(X[2] - X[0]), e3(X[4] - X[0]),
        e12(X[3] - X[1] - X[2] + X[0]), e13(X[5] - X[1] - X[4] + X[0]), e23(X[6] - X[2] - X[4] + X[0]),
        e123(X[7] - X[3] - X[5] - X[6] + X[1] + X[2] + X[4] - X[0]) {}

  // x(s) and the columns of the Jacobian d x / d (s.x, s.y, s.z), sharing products.
  void Evaluate(const Vec3<V>& s, Vec3<V>* x, Vec3<V> J[3]) const {
    const V xy = s.x * s.y, xz = s.x * s.z, yz = s.y * s.z;
    J[0] = e1 + e12 * s.y + e13 * s.z + e123 * yz;
    J[1] = e2 + e12 * s.x + e23 * s.z + e123 * xz;
    J[2] = e3 + e13 * s.x + e23 * s.y + e123 * xy;
    *x = e0 + e1 * s.x + e2 * s.y + e3 * s.z + e12 * xy + e13 * xz + e23 * yz + e123 * (xy * s.z);
  }
};

// Newton iterations for x(s) = target from the start value in *s. Returns
// the lanes that converged (a step below 1e-7: by quadratic convergence the
// error is then ~1e-14); their s and the Jacobian J of their last iterate are
// frozen from then on. Other lanes hold their last iterate (a singular map
// stops a lane where it is). Far outside the cell the bilinear terms can
// throw Newton off, so s is kept within [-20, 21]: the walk only needs a
// direction there.
template <class V>
MaskOf<V> InvertTrilinear(const TrilinearMap<V>& map, const Vec3<V>& target, Vec3<V>* s, Vec3<V> J[3]) {
  using M = MaskOf<V>;
  M done = NoLanes<V>(), stopped = NoLanes<V>();
  for (int it = 0; it < 12; ++it) {
    Vec3<V> x, Jn[3];
    map.Evaluate(*s, &x, Jn);
    const M active = !(done || stopped);
    for (int c = 0; c < 3; ++c) J[c] = Select(active, Jn[c], J[c]);
    const Vec3<V> r = x - target;
    const Vec3<V> c12 = Cross(Jn[1], Jn[2]), c20 = Cross(Jn[2], Jn[0]), c01 = Cross(Jn[0], Jn[1]);
    const V det = Dot(Jn[0], c12);
    const M regular = Abs(det) > V(0.0) && IsFinite(det);
    stopped = stopped || (active && !regular);
    const M step = active && regular;
    const V inv = V(1.0) / Select(regular, det, V(1.0));
    const Vec3<V> d{Dot(r, c12) * inv, Dot(r, c20) * inv, Dot(r, c01) * inv};
    const Vec3<V> next{Clamp(s->x - d.x, V(-20.0), V(21.0)), Clamp(s->y - d.y, V(-20.0), V(21.0)),
                       Clamp(s->z - d.z, V(-20.0), V(21.0))};
    *s = Select(step, next, *s);
    done = done || (step && Max(Max(Abs(d.x), Abs(d.y)), Abs(d.z)) < V(1e-7));
    if (AllOf(done || stopped)) break;
  }
  return done;
}

}  // namespace dtraj
