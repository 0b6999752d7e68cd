// Interface to the facility surfaces (deck, tower, vehicle) the kernel tests
// each accepted step against, and to what a surface does to a body that
// reaches it. The implementation (geometry/facility.hpp, on Embree) lives in
// geometry/; a GPU backend can replace it. Thread-safe: everything is const.
#pragma once

#include <cstdint>

#include "kernel/motion.hpp"
#include "kernel/quat.hpp"

namespace dtraj {

struct SurfaceHit {
  double t = 1.0;             // fraction of the segment at the crossing, in [0, 1]
  Vec3d p_W{0, 0, 0};         // where the segment's line meets the surface's plane [m]
  Vec3d n_W{0, 0, 1};         // unit normal of the crossed triangle, on the side the segment came from
  // The same point and normal in the surface's own frame S (kernel/motion.hpp:
  // a moving surface's mesh is fixed in S); S = W for a fixed surface.
  Vec3d p_S{0, 0, 0};
  Vec3d n_S{0, 0, 1};
  std::int32_t surface = -1;  // index of the surface (mesh) in the scene
  std::int32_t triangle = -1; // triangle within that surface
  double distance_m = 0.0;    // Nearest: distance from the query point [m]
};

// What a contact did; the event kinds of the events table.
enum class ContactKind : std::int32_t {
  kRebound = 0,  // the body bounced and flies on
  kPass = 1,     // a target surface recorded the body, which flies on through it
  kImpact = 2,   // an absorbing surface: the flight ends here
  kTarget = 3,   // a target surface that ends the flight
  kAtRest = 4,   // the bounce was too weak to leave the surface: the body stays
};

inline const char* ContactKindName(ContactKind k) {
  switch (k) {
    case ContactKind::kRebound: return "rebound";
    case ContactKind::kPass: return "target_pass";
    case ContactKind::kImpact: return "impact";
    case ContactKind::kTarget: return "target";
    case ContactKind::kAtRest: return "at_rest";
  }
  return "unknown";
}

// One contact of one body, as the events table records it. Speeds, angle
// and energy are relative to the surface at the contact point (its velocity,
// rotation included, subtracted): on a fixed surface they are the body's own.
struct ContactEvent {
  double t_s = 0;                 // time of the contact [s]
  std::int32_t surface = -1;      // index of the surface
  ContactKind kind = ContactKind::kImpact;
  Vec3d p_W{0, 0, 0};             // contact point [m]
  Vec3d n_W{0, 0, 1};             // surface normal on the body's side
  Vec3d v_in_W{0, 0, 0};          // velocity before [m/s]
  Vec3d v_out_W{0, 0, 0};         // velocity after (= before unless it rebounded) [m/s]
  double normal_speed_mps = 0;    // approach speed along the normal [m/s]
  double incidence_deg = 0;       // angle between the approach velocity and the normal (0: head-on) [deg]
  double kinetic_energy_J = 0;    // translational kinetic energy before the contact, in the surface's frame [J]
  double tangential_speed_mps = 0;  // speed along the surface before the contact [m/s]
  Vec3d p_S{0, 0, 0};             // contact point in the surface's own frame S (= p_W on a fixed surface) [m]
};

// Receives the contacts of the lanes of one driver call (lane index, event).
class ContactSink {
 public:
  virtual ~ContactSink() = default;
  virtual void Record(int lane, const ContactEvent& e) = 0;
};

// The box about a scene's local origin inside which its queries can run at
// all (kernel/stepper.hpp ends a lane whose step leaves it, `out_of_range`).
struct SceneRange {
  Vec3d origin_W{0, 0, 0};  // centre [m]
  double half_width_m = 0;  // half the box's side [m]
};

class SurfaceScene {
 public:
  virtual ~SurfaceScene() = default;

  // Where segments and query points may lie: a point outside this box (or not
  // finite) is out of range, and the queries below answer "nothing there".
  virtual SceneRange Range() const = 0;

  // The first surface crossed by a body that moves from a_W at time t_a to
  // b_W at t_b; false if none. A fixed surface is tested against the straight
  // segment a -> b; a moving one in its own frame S, against the straight
  // segment between the body's positions in S at the two times (the relative
  // motion over the step), so that no relative speed lets a body pass through
  // it. The hit's p_W, n_W are the plane at the crossing's time.
  virtual bool FirstHit(const Vec3d& a_W, double t_a_s, const Vec3d& b_W, double t_b_s, SurfaceHit* hit) const = 0;
  // A scene at rest (or at time 0).
  bool FirstHit(const Vec3d& a_W, const Vec3d& b_W, SurfaceHit* hit) const { return FirstHit(a_W, 0.0, b_W, 0.0, hit); }

  // The batch interface: n segments at once, one virtual call per lane group.
  virtual void FirstHits(int n, const Vec3d* a_W, const double* t_a_s, const Vec3d* b_W, const double* t_b_s,
                         bool* crossed, SurfaceHit* hits) const {
    for (int i = 0; i < n; ++i) crossed[i] = FirstHit(a_W[i], t_a_s[i], b_W[i], t_b_s[i], &hits[i]);
  }

  // The nearest surface point within radius_m of p at time t (wall distance
  // and normal, pointing toward p); false if none is that close.
  virtual bool Nearest(const Vec3d& p_W, double t_s, double radius_m, SurfaceHit* out) const = 0;

  // Whether any surface moves (prescribed motions, kernel/motion.hpp), whether
  // surface s does, and the pose of its frame S in W at time t: the identity
  // at rest for a fixed surface.
  virtual bool Moving() const { return false; }
  virtual bool SurfaceMoves(int surface) const {
    (void)surface;
    return false;
  }
  virtual FramePose SurfaceFrame(int surface, double t_s) const {
    (void)surface, (void)t_s;
    return {};
  }

  // How far off a surface a rebounding body is placed, so that the next
  // segment does not start on it: a few units of the scene's precision [m].
  virtual double Clearance() const = 0;

  // The response of surface hit.surface to a body of mass_kg arriving with
  // velocity v_W and rates w_B, both relative to the surface (hit.n_W the
  // normal at the contact's time): a rebound updates them; the kind says
  // whether the flight goes on.
  virtual ContactKind Respond(const SurfaceHit& hit, double mass_kg, Vec3d* v_W, Vec3d* w_B) const = 0;
};

}  // namespace dtraj
