// Interface to the facility surfaces (deck, tower, vehicle) the kernel tests
// each accepted step against. The Embree implementation lives in geometry/;
// a GPU backend can replace it. Thread-safe: queries are const.
#pragma once

#include <cstdint>

#include "kernel/quat.hpp"

namespace dtraj {

struct SurfaceHit {
  double t = 1.0;             // fraction of the segment at the crossing, in [0, 1]
  Vec3d p_W{0, 0, 0};         // the crossing point [m]
  Vec3d n_W{0, 0, 1};         // unit normal of the crossed triangle, on the side the segment came from
  std::int32_t surface = -1;  // index of the surface (mesh) in the scene
  std::int32_t triangle = -1; // triangle within that surface
  double distance_m = 0.0;    // Nearest: distance from the query point [m]
};

class SurfaceScene {
 public:
  virtual ~SurfaceScene() = default;

  // The first surface the straight segment a -> b crosses; false if none.
  virtual bool FirstHit(const Vec3d& a_W, const Vec3d& b_W, SurfaceHit* hit) const = 0;

  // The batch interface: n segments at once, one virtual call per lane group.
  virtual void FirstHits(int n, const Vec3d* a_W, const Vec3d* b_W, bool* crossed, SurfaceHit* hits) const {
    for (int i = 0; i < n; ++i) crossed[i] = FirstHit(a_W[i], b_W[i], &hits[i]);
  }

  // The nearest surface point within radius_m of p (wall distance and
  // normal, pointing toward p); false if none is that close.
  virtual bool Nearest(const Vec3d& p_W, double radius_m, SurfaceHit* out) const = 0;

  // How far off a surface a rebounding body is placed, so that the next
  // segment does not start on it: a few units of the scene's precision [m].
  virtual double Clearance() const = 0;
};

}  // namespace dtraj
