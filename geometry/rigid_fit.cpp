#include "geometry/rigid_fit.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dtraj {

namespace {

Vec3d Centroid(const std::vector<Vec3d>& p) {
  Vec3d c{0, 0, 0};
  for (const Vec3d& x : p) c = c + x;
  return c * (1.0 / static_cast<double>(p.size()));
}

// The orthonormal frame (columns) of the directions a and b: e1 along a,
// e2 in the plane of a and b, e3 = e1 x e2.
Mat3d Frame(const Vec3d& a, const Vec3d& b) {
  const Vec3d e1 = a * (1.0 / Norm(a));
  Vec3d e2 = b - Dot(b, e1) * e1;
  e2 = e2 * (1.0 / Norm(e2));
  const Vec3d e3 = Cross(e1, e2);
  return {{e1.x, e2.x, e3.x, e1.y, e2.y, e3.y, e1.z, e2.z, e3.z}};
}

}  // namespace

RigidFit FitRigid(const std::vector<Vec3d>& from, const std::vector<Vec3d>& to) {
  if (from.size() != to.size()) throw std::invalid_argument("the two grids have different node counts");
  if (from.size() < 3) throw std::invalid_argument("a rigid fit needs at least three nodes");
  const Vec3d c0 = Centroid(from), c1 = Centroid(to);
  // the node farthest from the centroid, then the one farthest from that line
  std::size_t ia = 0, ib = 0;
  double best = -1;
  for (std::size_t i = 0; i < from.size(); ++i) {
    const double d = Norm(from[i] - c0);
    if (d > best) best = d, ia = i;
  }
  RigidFit fit;
  fit.extent_m = best;
  const Vec3d a0 = from[ia] - c0;
  best = -1;
  for (std::size_t i = 0; i < from.size(); ++i) {
    const double d = Norm(Cross(from[i] - c0, a0));
    if (d > best) best = d, ib = i;
  }
  if (!(best > 1e-6 * fit.extent_m * fit.extent_m)) throw std::invalid_argument("the grid's nodes lie on one line");
  const Mat3d F0 = Frame(a0, from[ib] - c0), F1 = Frame(to[ia] - c1, to[ib] - c1);
  // R = F1 F0^T
  Mat3d R;
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col) {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += F1.m[3 * r + k] * F0.m[3 * col + k];
      R.m[3 * r + col] = s;
    }
  fit.q = Normalized(QuatFromMatrix(R));
  const Mat3d Rq = ToMatrix(fit.q);
  fit.c = c1 - Rq * c0;
  for (std::size_t i = 0; i < from.size(); ++i)
    fit.residual_m = std::max(fit.residual_m, Norm(Rq * from[i] + fit.c - to[i]));
  return fit;
}

}  // namespace dtraj
