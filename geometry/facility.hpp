// The facility: its surfaces and what each does to debris (rebound with its
// model, absorb, or record as a target), behind the kernel's SurfaceScene
// interface. Fixed surfaces share one Embree scene in W; the surfaces that
// move with one prescribed motion (kernel/motion.hpp: a rising vehicle) share
// one scene in that motion's frame, and a body's step is tested against it
// on the relative motion (kernel/surface_scene.hpp).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "geometry/embree_scene.hpp"
#include "geometry/rebound.hpp"
#include "kernel/motion.hpp"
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
  // One behaviour per surface, and optionally one motion per surface (null:
  // the surface is fixed, its mesh in W; else its mesh is in the motion's
  // frame, and surfaces that share a motion object move together). Throws as
  // EmbreeScene does, and std::invalid_argument when the counts differ.
  Facility(std::vector<TriangleMesh> surfaces, std::vector<SurfaceBehaviour> behaviours,
           std::vector<std::shared_ptr<const Motion>> motions = {});
  ~Facility() override;

  SceneRange Range() const override;
  bool FirstHit(const Vec3d& a_W, double t_a_s, const Vec3d& b_W, double t_b_s, SurfaceHit* hit) const override;
  using SurfaceScene::FirstHit;
  bool Nearest(const Vec3d& p_W, double t_s, double radius_m, SurfaceHit* out) const override;
  double Clearance() const override { return clearance_m_; }
  bool Moving() const override { return scenes_.size() > (fixed_ ? 1u : 0u); }
  bool SurfaceMoves(int surface) const override;
  FramePose SurfaceFrame(int surface, double t_s) const override;
  ContactKind Respond(const SurfaceHit& hit, double mass_kg, Vec3d* v_W, Vec3d* w_B) const override;

  // The surfaces as given (a moving one in its motion's frame), by index.
  const std::vector<TriangleMesh>& surfaces() const { return surfaces_; }
  // The surfaces in W at time t (a moving one placed by its motion).
  std::vector<TriangleMesh> SurfacesAt(double t_s) const;
  // Surface s's motion; null for a fixed surface.
  const Motion* motion(int surface) const;
  std::size_t num_triangles() const;
  const std::vector<SurfaceBehaviour>& behaviours() const { return behaviours_; }

 private:
  struct Group;  // one Embree scene: the fixed surfaces, or those of one motion
  std::vector<TriangleMesh> surfaces_;
  std::vector<SurfaceBehaviour> behaviours_;
  std::vector<std::unique_ptr<Group>> scenes_;
  std::vector<int> group_of_;    // per surface: its group
  bool fixed_ = false;           // scenes_[0] holds the fixed surfaces
  double clearance_m_ = 0;
};

}  // namespace dtraj
