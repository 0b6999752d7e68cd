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
  // std::runtime_error when Embree fails. The clearance is the scene's own
  // (ClearanceOf), or min_clearance_m if larger (scenes that share one).
  explicit EmbreeScene(std::vector<TriangleMesh> surfaces, double min_clearance_m = 0.0);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // As SurfaceScene's (kernel/surface_scene.hpp). The range is kMaxRange_m
  // about the local origin.
  SceneRange Range() const { return {origin_W_, kMaxRange_m}; }
  bool FirstHit(const Vec3d& a_W, const Vec3d& b_W, SurfaceHit* hit) const;
  bool Nearest(const Vec3d& p_W, double radius_m, SurfaceHit* out) const;
  double Clearance() const { return clearance_m_; }
  // A few units of the float precision of the meshes' extent [m].
  static double ClearanceOf(const std::vector<TriangleMesh>& surfaces);

  // Embree's triangle test multiplies three float coordinates of the local
  // frame: within 1e12 m of the origin every product (<= 1e36) stays inside
  // the float range (3.4e38), and a ray is valid for Embree. A body that far
  // (7 AU) is out of any facility's reach.
  static constexpr double kMaxRange_m = 1e12;

  const std::vector<TriangleMesh>& surfaces() const { return surfaces_; }
  std::size_t num_triangles() const;

 private:
  struct Handles;
  bool InRange(const Vec3d& p_W) const;
  std::vector<TriangleMesh> surfaces_;
  Vec3d origin_W_{0, 0, 0};
  double clearance_m_ = 0;
  std::unique_ptr<Handles> h_;
};

}  // namespace dtraj
