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

  // Bounds on the map's terms of second and third order. x is trilinear, so
  // x(s + d) = x(s) + J(s) d + e12 d.x d.y + e13 d.x d.z + e23 d.y d.z
  //          + e123 (d.x d.y (s.z + d.z) + d.x d.z s.y + d.y d.z s.x),
  // and in every component that remainder is at most
  // |d|^2 (bend + twist (|s.x| + |s.y| + |s.z| + |d|)), |d| the largest of |d.x|, |d.y|, |d.z|.
  V Bend() const {
    const auto sum = [](const V& a, const V& b, const V& c) { return Abs(a) + Abs(b) + Abs(c); };
    return Max(Max(sum(e12.x, e13.x, e23.x), sum(e12.y, e13.y, e23.y)), sum(e12.z, e13.z, e23.z));
  }
  V Twist() const { return Max(Max(Abs(e123.x), Abs(e123.y)), Abs(e123.z)); }
};

// The cell size at s: the smallest edge length of the map, |J[0]|, |J[1]| or
// (unless planar) |J[2]|, by std::min's order. One square root: the square
// root is monotonic and correctly rounded, so the root of the smallest square
// is the smallest root.
template <class V>
V SmallestEdge(const Vec3<V> J[3], const MaskOf<V>& planar) {
  const V q0 = Dot(J[0], J[0]), q1 = Dot(J[1], J[1]), q2 = Dot(J[2], J[2]);
  const V min01 = Select(q1 < q0, q1, q0);
  return Sqrt(Select(planar, min01, Select(q2 < min01, q2, min01)));
}

// Newton iterations for x(s) = target from the start value in *s. Returns
// the lanes that converged; their s and the Jacobian J of their last iterate
// are frozen from then on. Other lanes hold their last iterate (a singular
// map stops a lane where it is). `iterations`, where given, returns the
// iterations run (a lane group's: those of its slowest lane).
//
// A lane has converged when its next step is bounded below 1e-12. After a
// Newton step d the residual is exactly the map's remainder of second and
// third order (TrilinearMap::Bend), so the next step is at most
// |J^-1| |d|^2 (bend + twist (|s|_1 + |d|)) to first order: a parallelepiped
// (bend and twist 0) converges in one iteration, a smoothly curved cell from
// its centre in two, where a test of the step itself (below 1e-7) would take
// a third to confirm it. 1e-12 is below the round-off of x(s) in a large
// domain (1e-16 of 1 km over a 5 cm cell: 2e-12). A step below 1e-7 also
// converges (the next is then ~1e-14). Far outside the cell the bilinear
// terms can throw Newton off, so s is kept within [-20, 21] (the walk only
// needs a direction there); a clamped step proves nothing.
template <class V>
MaskOf<V> InvertTrilinear(const TrilinearMap<V>& map, const Vec3<V>& target, Vec3<V>* s, Vec3<V> J[3],
                          int* iterations = nullptr) {
  using M = MaskOf<V>;
  const V bend = map.Bend(), twist = map.Twist();
  M done = NoLanes<V>(), stopped = NoLanes<V>();
  int it = 0;
  while (it < 12) {
    ++it;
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
    const Vec3<V> raw = *s - d;
    const Vec3<V> next{Clamp(raw.x, V(-20.0), V(21.0)), Clamp(raw.y, V(-20.0), V(21.0)), Clamp(raw.z, V(-20.0), V(21.0))};
    // the bound on the next step (the rows of J^-1 are c12, c20, c01 over det)
    const V size = Max(Max(Abs(d.x), Abs(d.y)), Abs(d.z));
    const auto l1 = [](const Vec3<V>& a) { return Abs(a.x) + Abs(a.y) + Abs(a.z); };
    const V inv_norm = Max(Max(l1(c12), l1(c20)), l1(c01)) * Abs(inv);
    const V next_step = inv_norm * (size * size) * (bend + twist * (l1(*s) + size));
    const M unclamped = raw.x == next.x && raw.y == next.y && raw.z == next.z;
    *s = Select(step, next, *s);
    done = done || (step && (size < V(1e-7) || (unclamped && next_step < V(1e-12))));
    if (AllOf(done || stopped)) break;
  }
  if (iterations) *iterations = it;
  return done;
}

}  // namespace dtraj
