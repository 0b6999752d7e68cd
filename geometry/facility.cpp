#include "geometry/facility.hpp"

#include <algorithm>
#include <stdexcept>

namespace dtraj {

struct Facility::Group {
  std::shared_ptr<const Motion> motion;  // null: the fixed surfaces, in W
  std::vector<int> surface_of;           // the scene's geometry id -> the facility's surface index
  std::unique_ptr<EmbreeScene> scene;
};

Facility::Facility(std::vector<TriangleMesh> surfaces, std::vector<SurfaceBehaviour> behaviours,
                   std::vector<std::shared_ptr<const Motion>> motions)
    : surfaces_(std::move(surfaces)), behaviours_(std::move(behaviours)) {
  if (surfaces_.empty()) throw std::invalid_argument("a scene needs at least one surface");
  if (behaviours_.size() != surfaces_.size()) throw std::invalid_argument("a facility needs one behaviour per surface");
  if (!motions.empty() && motions.size() != surfaces_.size())
    throw std::invalid_argument("a facility needs one motion (or none) per surface");
  motions.resize(surfaces_.size());

  // the groups: the fixed surfaces first, then one per motion, in order of appearance
  std::vector<std::shared_ptr<const Motion>> keys;
  std::vector<std::vector<int>> members;
  fixed_ = std::any_of(motions.begin(), motions.end(), [](const auto& m) { return !m; });
  if (fixed_) keys.push_back(nullptr), members.emplace_back();
  group_of_.resize(surfaces_.size());
  for (std::size_t s = 0; s < surfaces_.size(); ++s) {
    const auto it = std::find(keys.begin(), keys.end(), motions[s]);
    const std::size_t g = static_cast<std::size_t>(it - keys.begin());
    if (it == keys.end()) keys.push_back(motions[s]), members.emplace_back();
    members[g].push_back(static_cast<int>(s));
    group_of_[s] = static_cast<int>(g);
  }
  // One clearance for all scenes, the largest of theirs: the kernel holds a
  // body that far in front of whichever surface it meets.
  std::vector<std::vector<TriangleMesh>> meshes(keys.size());
  for (std::size_t g = 0; g < keys.size(); ++g) {
    for (int s : members[g]) meshes[g].push_back(surfaces_[static_cast<std::size_t>(s)]);
    clearance_m_ = std::max(clearance_m_, EmbreeScene::ClearanceOf(meshes[g]));
  }
  for (std::size_t g = 0; g < keys.size(); ++g) {
    auto group = std::make_unique<Group>();
    group->motion = keys[g];
    group->surface_of = members[g];
    group->scene = std::make_unique<EmbreeScene>(std::move(meshes[g]), clearance_m_);
    scenes_.push_back(std::move(group));
  }
}

Facility::~Facility() = default;

SceneRange Facility::Range() const {
  // the fixed scene's float range in W; a facility that only moves is
  // bounded about W's origin (its frames stay near it)
  if (fixed_) return scenes_.front()->scene->Range();
  return {{0, 0, 0}, EmbreeScene::kMaxRange_m};
}

bool Facility::FirstHit(const Vec3d& a_W, double t_a_s, const Vec3d& b_W, double t_b_s, SurfaceHit* hit) const {
  bool found = false;
  for (const auto& g : scenes_) {
    SurfaceHit h;
    if (!g->motion) {
      if (!g->scene->FirstHit(a_W, b_W, &h)) continue;
      h.p_S = h.p_W, h.n_S = h.n_W;
    } else {
      // the body's positions in the surfaces' frame at the step's two times
      const FramePose P_a = g->motion->At(t_a_s);
      const FramePose P_b = t_b_s == t_a_s ? P_a : g->motion->At(t_b_s);
      if (!g->scene->FirstHit(P_a.PointF(a_W), P_b.PointF(b_W), &h)) continue;
      h.p_S = h.p_W, h.n_S = h.n_W;
      const FramePose P = g->motion->At(t_a_s + h.t * (t_b_s - t_a_s));
      h.p_W = P.PointW(h.p_S), h.n_W = P.VectorW(h.n_S);
    }
    if (found && !(h.t < hit->t)) continue;
    h.surface = g->surface_of[static_cast<std::size_t>(h.surface)];
    *hit = h;
    found = true;
  }
  return found;
}

bool Facility::Nearest(const Vec3d& p_W, double t_s, double radius_m, SurfaceHit* out) const {
  bool found = false;
  for (const auto& g : scenes_) {
    SurfaceHit h;
    if (!g->motion) {
      if (!g->scene->Nearest(p_W, radius_m, &h)) continue;
      h.p_S = h.p_W, h.n_S = h.n_W;
    } else {
      const FramePose P = g->motion->At(t_s);
      if (!g->scene->Nearest(P.PointF(p_W), radius_m, &h)) continue;
      h.p_S = h.p_W, h.n_S = h.n_W;
      h.p_W = P.PointW(h.p_S), h.n_W = P.VectorW(h.n_S);
    }
    if (found && !(h.distance_m < out->distance_m)) continue;
    h.surface = g->surface_of[static_cast<std::size_t>(h.surface)];
    *out = h;
    found = true;
  }
  return found;
}

const Motion* Facility::motion(int surface) const {
  return scenes_.at(static_cast<std::size_t>(group_of_.at(static_cast<std::size_t>(surface))))->motion.get();
}

bool Facility::SurfaceMoves(int surface) const {
  return surface >= 0 && static_cast<std::size_t>(surface) < group_of_.size() && motion(surface) != nullptr;
}

FramePose Facility::SurfaceFrame(int surface, double t_s) const {
  if (!SurfaceMoves(surface)) return {};
  return motion(surface)->At(t_s);
}

std::vector<TriangleMesh> Facility::SurfacesAt(double t_s) const {
  std::vector<TriangleMesh> out = surfaces_;
  for (std::size_t s = 0; s < out.size(); ++s) {
    if (!SurfaceMoves(static_cast<int>(s))) continue;
    const FramePose P = SurfaceFrame(static_cast<int>(s), t_s);
    for (Vec3d& v : out[s].vertices) v = P.PointW(v);
  }
  return out;
}

std::size_t Facility::num_triangles() const {
  std::size_t n = 0;
  for (const TriangleMesh& m : surfaces_) n += m.triangles.size();
  return n;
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
