// The facility: its surfaces (Embree scene) and what each does to debris
// (rebound with its model, absorb, or record as a target), behind the
// kernel's SurfaceScene interface.
#pragma once

#include <string>
#include <vector>

#include "geometry/embree_scene.hpp"
#include "geometry/rebound.hpp"
#include "kernel/surface_scene.hpp"

namespace dtraj {

enum class SurfaceRole {
  kRebound,  // the body bounces off (ReboundModel)
  kAbsorb,   // the flight ends as an impact
  kTarget,   // the hit is recorded; the flight ends or goes on through it
};

struct SurfaceBehaviour {
  SurfaceRole role = SurfaceRole::kRebound;
  ReboundModel rebound = MakeGenericRebound(0.5);
  bool target_ends = true;  // target: the flight ends at the hit (else it goes on)
};

class Facility final : public SurfaceScene {
 public:
  // One behaviour per surface. Throws as EmbreeScene does, and
  // std::invalid_argument when the counts differ.
  Facility(std::vector<TriangleMesh> surfaces, std::vector<SurfaceBehaviour> behaviours);

  SceneRange Range() const override { return scene_.Range(); }
  bool FirstHit(const Vec3d& a_W, const Vec3d& b_W, SurfaceHit* hit) const override {
    return scene_.FirstHit(a_W, b_W, hit);
  }
  bool Nearest(const Vec3d& p_W, double radius_m, SurfaceHit* out) const override {
    return scene_.Nearest(p_W, radius_m, out);
  }
  double Clearance() const override { return scene_.Clearance(); }
  ContactKind Respond(const SurfaceHit& hit, double mass_kg, Vec3d* v_W, Vec3d* w_B) const override;

  const EmbreeScene& scene() const { return scene_; }
  const std::vector<SurfaceBehaviour>& behaviours() const { return behaviours_; }

 private:
  EmbreeScene scene_;
  std::vector<SurfaceBehaviour> behaviours_;
};

}  // namespace dtraj
