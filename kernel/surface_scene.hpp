// Interface to the facility surfaces (deck, tower, vehicle) the kernel tests
// each accepted step against, and to what a surface does to a body that
// reaches it. The implementation (geometry/facility.hpp, on Embree) lives in
// geometry/; a GPU backend can replace it. Thread-safe: everything is const.
#pragma once

#include <cstdint>

#include "kernel/quat.hpp"

namespace dtraj {

struct SurfaceHit {
  double t = 1.0;             // fraction of the segment at the crossing, in [0, 1]
  Vec3d p_W{0, 0, 0};         // where the segment's line meets the surface's plane [m]
  Vec3d n_W{0, 0, 1};         // unit normal of the crossed triangle, on the side the segment came from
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

// One contact of one body, as the events table records it.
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
  double kinetic_energy_J = 0;    // translational kinetic energy before the contact [J]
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

  // The response of surface hit.surface to a body of mass_kg arriving with
  // v_W and w_B: a rebound updates v_W and w_B; the kind says whether the
  // flight goes on.
  virtual ContactKind Respond(const SurfaceHit& hit, double mass_kg, Vec3d* v_W, Vec3d* w_B) const = 0;
};

}  // namespace dtraj
