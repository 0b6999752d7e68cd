// The facility surfaces as one Embree 3 scene. Embree works in single
// precision, so the vertices are stored relative to a local origin (the
// centre of the scene's bounds) and every hit Embree reports is re-solved in
// double precision against its triangle's plane: the crossing point is exact
// to round-off, and a segment that ends within the scene's float precision of
// a surface is still caught (the query reaches a clearance past the segment's
// end, and the exact plane test decides).
#pragma once

#include <memory>
#include <vector>

#include "geometry/triangle_mesh.hpp"
#include "kernel/surface_scene.hpp"

namespace dtraj {

class EmbreeScene {
 public:
  // Surfaces in W; the index in `surfaces` is SurfaceHit::surface. Throws
  // std::invalid_argument for an empty or non-finite mesh or a bad index,
  // std::runtime_error when Embree fails.
  explicit EmbreeScene(std::vector<TriangleMesh> surfaces);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // As SurfaceScene's (kernel/surface_scene.hpp).
  bool FirstHit(const Vec3d& a_W, const Vec3d& b_W, SurfaceHit* hit) const;
  bool Nearest(const Vec3d& p_W, double radius_m, SurfaceHit* out) const;
  double Clearance() const { return clearance_m_; }

  const std::vector<TriangleMesh>& surfaces() const { return surfaces_; }
  std::size_t num_triangles() const;

 private:
  struct Handles;
  std::vector<TriangleMesh> surfaces_;
  Vec3d origin_W_{0, 0, 0};
  double clearance_m_ = 0;
  std::unique_ptr<Handles> h_;
};

}  // namespace dtraj
