#include "geometry/embree_scene.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "geometry/box_tree.hpp"

namespace dtraj {

struct EmbreeScene::Handles {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  ~Handles() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

namespace {

// Single precision resolves about 2^-23 of the largest coordinate.
constexpr double kFloatEps = 1.1920929e-7;
constexpr double kClearanceUlps = 16.0;
constexpr double kBandReach = 8.0;

void Check(RTCDevice d, const char* what) {
  const RTCError e = rtcGetDeviceError(d);
  if (e != RTC_ERROR_NONE) throw std::runtime_error(std::string("Embree: ") + what + " failed (error " + std::to_string(e) + ")");
}

// Closest point of triangle (a, b, c) to p (Ericson, Real-Time Collision Detection, 5.1.5).
Vec3d ClosestOnTriangle(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  const Vec3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = Dot(ab, ap), d2 = Dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3d bp = p - b;
  const double d3 = Dot(ab, bp), d4 = Dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Vec3d cp = p - c;
  const double d5 = Dot(ab, cp), d6 = Dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

struct NearestQuery {
  const EmbreeScene* scene;
  const std::vector<TriangleMesh>* surfaces;
  Vec3d p_W;
  Vec3d origin_W;
  bool found = false;
  SurfaceHit best;
};

bool NearestCallback(RTCPointQueryFunctionArguments* args) {
  auto* q = static_cast<NearestQuery*>(args->userPtr);
  const TriangleMesh& m = (*q->surfaces)[args->geomID];
  const auto& t = m.triangles[args->primID];
  const Vec3d &a = m.vertices[static_cast<std::size_t>(t[0])], &b = m.vertices[static_cast<std::size_t>(t[1])],
              &c = m.vertices[static_cast<std::size_t>(t[2])];
  const Vec3d x = ClosestOnTriangle(q->p_W, a, b, c);
  const double d = Norm(x - q->p_W);
  if (q->found && d >= q->best.distance_m) return false;
  q->found = true;
  q->best.p_W = x;
  q->best.distance_m = d;
  q->best.surface = static_cast<std::int32_t>(args->geomID);
  q->best.triangle = static_cast<std::int32_t>(args->primID);
  Vec3d n = Cross(b - a, c - a);
  const double len = Norm(n);
  n = len > 0 ? n * (1.0 / len) : Vec3d{0, 0, 1};
  q->best.n_W = Dot(n, q->p_W - a) >= 0 ? n : -n;
  args->query->radius = static_cast<float>(d * (1 + 4 * kFloatEps));  // shrink the search
  return true;
}

}  // namespace

double EmbreeScene::ClearanceOf(const std::vector<TriangleMesh>& surfaces) {
  Box3 bounds;
  for (const TriangleMesh& m : surfaces)
    for (const Vec3d& v : m.vertices) bounds.Grow(v);
  const Vec3d half = (bounds.hi - bounds.lo) * 0.5;
  const double extent = std::max({half.x, half.y, half.z, 1.0});
  return kClearanceUlps * kFloatEps * extent;
}

EmbreeScene::EmbreeScene(std::vector<TriangleMesh> surfaces, double min_clearance_m) : surfaces_(std::move(surfaces)), h_(new Handles) {
  if (surfaces_.empty()) throw std::invalid_argument("a scene needs at least one surface");
  Box3 bounds;
  for (const TriangleMesh& m : surfaces_) {
    if (m.triangles.empty()) throw std::invalid_argument("surface '" + m.name + "' has no triangles");
    for (const Vec3d& v : m.vertices) {
      if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
        throw std::invalid_argument("surface '" + m.name + "' has a non-finite vertex");
      bounds.Grow(v);
    }
    for (const auto& t : m.triangles)
      for (std::int32_t i : t)
        if (i < 0 || static_cast<std::size_t>(i) >= m.vertices.size())
          throw std::invalid_argument("surface '" + m.name + "' has a triangle with vertex index " + std::to_string(i) +
                                      " (" + std::to_string(m.vertices.size()) + " vertices)");
  }
  origin_W_ = (bounds.lo + bounds.hi) * 0.5;
  clearance_m_ = std::max(ClearanceOf(surfaces_), min_clearance_m);

  // Default device settings: queries run on the caller's threads, and the
  // (small) scene build uses oneTBB as the engine does. "threads=1" would make
  // Embree hold a oneTBB global_control capping the whole process at one
  // thread for the device's lifetime: every ensemble with surfaces ran serial.
  h_->device = rtcNewDevice(nullptr);
  if (!h_->device) throw std::runtime_error("Embree: cannot create a device");
  h_->scene = rtcNewScene(h_->device);
  // robust traversal: no hit is lost at shared edges for speed
  rtcSetSceneFlags(h_->scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(h_->scene, RTC_BUILD_QUALITY_HIGH);
  for (std::size_t s = 0; s < surfaces_.size(); ++s) {
    const TriangleMesh& m = surfaces_[s];
    RTCGeometry g = rtcNewGeometry(h_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), m.vertices.size()));
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(unsigned), m.triangles.size()));
    Check(h_->device, "allocating a geometry buffer");
    for (std::size_t i = 0; i < m.vertices.size(); ++i) {
      const Vec3d r = m.vertices[i] - origin_W_;
      v[3 * i] = static_cast<float>(r.x), v[3 * i + 1] = static_cast<float>(r.y), v[3 * i + 2] = static_cast<float>(r.z);
    }
    for (std::size_t i = 0; i < m.triangles.size(); ++i)
      for (int k = 0; k < 3; ++k) idx[3 * i + static_cast<std::size_t>(k)] = static_cast<unsigned>(m.triangles[i][static_cast<std::size_t>(k)]);
    rtcCommitGeometry(g);
    const unsigned id = rtcAttachGeometry(h_->scene, g);
    rtcReleaseGeometry(g);
    if (id != s) throw std::runtime_error("Embree: unexpected geometry id");
  }
  rtcCommitScene(h_->scene);
  Check(h_->device, "building the scene");
}

EmbreeScene::~EmbreeScene() = default;

std::size_t EmbreeScene::num_triangles() const {
  std::size_t n = 0;
  for (const TriangleMesh& m : surfaces_) n += m.triangles.size();
  return n;
}

bool EmbreeScene::InRange(const Vec3d& p_W) const {
  const Vec3d r = p_W - origin_W_;
  // false for NaN too
  return std::abs(r.x) <= kMaxRange_m && std::abs(r.y) <= kMaxRange_m && std::abs(r.z) <= kMaxRange_m;
}

bool EmbreeScene::FirstHit(const Vec3d& a_W, const Vec3d& b_W, SurfaceHit* hit) const {
  // nothing that Embree could not represent reaches it (its ray check aborts)
  if (!InRange(a_W) || !InRange(b_W)) return false;
  const Vec3d d = b_W - a_W;
  const double len = Norm(d);
  if (!(len > 0) || !std::isfinite(len)) return false;
  const Vec3d o = a_W - origin_W_;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  rh.ray.org_x = static_cast<float>(o.x), rh.ray.org_y = static_cast<float>(o.y), rh.ray.org_z = static_cast<float>(o.z);
  rh.ray.dir_x = static_cast<float>(d.x), rh.ray.dir_y = static_cast<float>(d.y), rh.ray.dir_z = static_cast<float>(d.z);
  rh.ray.tnear = 0.0f;
  // past the end: a surface whose plane the end point is within a clearance
  // of (the band in front of a surface where a body is held) is found here,
  // and the exact test below decides. The reach is kBandReach clearances
  // along the ray, so that the band's full depth is reached by rays up to
  // acos(1 / kBandReach) (83 deg) from the normal: a body entering the band
  // on an oblique path within one step is caught then, not one step late
  // from inside the band.
  rh.ray.tfar = static_cast<float>(1.0 + kBandReach * clearance_m_ / len);
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.flags = 0;
  rh.ray.time = 0.0f;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(h_->scene, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;

  // the exact crossing of the segment with the triangle's plane
  const TriangleMesh& m = surfaces_[rh.hit.geomID];
  const auto& t = m.triangles[rh.hit.primID];
  const Vec3d &A = m.vertices[static_cast<std::size_t>(t[0])], &B = m.vertices[static_cast<std::size_t>(t[1])],
              &C = m.vertices[static_cast<std::size_t>(t[2])];
  Vec3d n = Cross(B - A, C - A);
  const double nlen = Norm(n);
  if (!(nlen > 0)) return false;  // a degenerate triangle crosses nothing
  n = n * (1.0 / nlen);
  const double da = Dot(n, a_W - A), db = Dot(n, b_W - A);
  // the end point still in front of the plane: the next segment crosses it
  if ((da > 0 && db > 0) || (da < 0 && db < 0)) {
    if (std::abs(db) > clearance_m_ || std::abs(da) < std::abs(db)) return false;
  }
  const double denom = da - db;
  const double along = denom != 0 ? da / denom : 0.0;
  hit->t = std::clamp(along, 0.0, 1.0);
  // on the plane (where the segment's line meets it), even when the crossing
  // is taken at an end point within the clearance
  hit->p_W = a_W + d * along;
  hit->n_W = da >= 0 ? n : -n;
  hit->surface = static_cast<std::int32_t>(rh.hit.geomID);
  hit->triangle = static_cast<std::int32_t>(rh.hit.primID);
  hit->distance_m = 0;
  return true;
}

bool EmbreeScene::Nearest(const Vec3d& p_W, double radius_m, SurfaceHit* out) const {
  if (!InRange(p_W) || !(radius_m >= 0)) return false;
  const Vec3d r = p_W - origin_W_;
  RTCPointQuery q;
  q.x = static_cast<float>(r.x), q.y = static_cast<float>(r.y), q.z = static_cast<float>(r.z);
  q.time = 0.0f;
  // the whole range is a few kMaxRange_m across: a larger radius finds no more
  const double reach_m = std::min(radius_m, 4 * kMaxRange_m);
  q.radius = static_cast<float>(reach_m * (1 + 4 * kFloatEps) + clearance_m_);
  RTCPointQueryContext ctx;
  rtcInitPointQueryContext(&ctx);
  NearestQuery nq{this, &surfaces_, p_W, origin_W_, false, {}};
  rtcPointQuery(h_->scene, &q, &ctx, NearestCallback, &nq);
  if (!nq.found || nq.best.distance_m > radius_m) return false;
  *out = nq.best;
  return true;
}

}  // namespace dtraj
