#include "geometry/facility.hpp"

#include <stdexcept>

namespace dtraj {

Facility::Facility(std::vector<TriangleMesh> surfaces, std::vector<SurfaceBehaviour> behaviours)
    : scene_(std::move(surfaces)), behaviours_(std::move(behaviours)) {
  if (behaviours_.size() != scene_.surfaces().size())
    throw std::invalid_argument("a facility needs one behaviour per surface");
}

ContactKind Facility::Respond(const SurfaceHit& hit, double mass_kg, Vec3d* v_W, Vec3d* w_B) const {
  const SurfaceBehaviour& b = behaviours_.at(static_cast<std::size_t>(hit.surface));
  switch (b.role) {
    case SurfaceRole::kAbsorb: return ContactKind::kImpact;
    case SurfaceRole::kTarget: return b.target_ends ? ContactKind::kTarget : ContactKind::kPass;
    case SurfaceRole::kRebound: break;
  }
  const ReboundResult<double> r = Rebound(b.rebound, *v_W, *w_B, hit.n_W, mass_kg);
  *v_W = r.v_W;
  *w_B = r.w_B;
  return r.at_rest ? ContactKind::kAtRest : ContactKind::kRebound;
}

}  // namespace dtraj
