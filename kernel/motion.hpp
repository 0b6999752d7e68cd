// Prescribed rigid motions (lift-off: a rising vehicle, the plume field that
// moves with it): the pose of a frame F in the world frame W as a function of
// absolute time, with its velocity and angular velocity from the same
// interpolant, so that they are the exact derivatives of the pose given.
//
// Two kinds (docs/physics.md, "Prescribed motions"):
//  - a time table of poses: position by piecewise cubic Hermite
//    interpolation (C1), with the velocities given or, where not, estimated
//    at each time by the three-point formula that is exact for quadratics;
//    attitude by spherical linear interpolation between the table's
//    quaternions (constant angular velocity within each interval, along the
//    shorter arc). Before the first time the frame rests at the first pose;
//    after the last it moves on with the last velocity and angular velocity.
//  - a lift-off law: at rest at p0, q0 until the hold-down release time t0,
//    then a constant acceleration a along a direction (plus an optional
//    horizontal drift acceleration) and a constant roll rate about F's axis.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "kernel/quat.hpp"
#include "kernel/vec3.hpp"

namespace dtraj {

// The pose of F in W at one time, and its rates.
struct FramePose {
  Vec3d p_W{0, 0, 0};           // origin of F [m]
  Quatd q_WF{1, 0, 0, 0};       // attitude: v_W = R(q_WF) v_F
  Vec3d v_W{0, 0, 0};           // velocity of F's origin [m/s]
  Vec3d w_W{0, 0, 0};           // angular velocity of F, world axes [rad/s]

  // A point fixed in F, in W, and its velocity in W.
  Vec3d PointW(const Vec3d& r_F) const { return p_W + Rotate(ToMatrix(q_WF), r_F); }
  Vec3d PointVelocityW(const Vec3d& r_W) const { return v_W + Cross(w_W, r_W - p_W); }
  // A point of W in F's coordinates, and F's axes: vectors between the two.
  Vec3d PointF(const Vec3d& r_W) const { return RotateInv(ToMatrix(q_WF), r_W - p_W); }
  Vec3d VectorW(const Vec3d& v_F) const { return Rotate(ToMatrix(q_WF), v_F); }
  Vec3d VectorF(const Vec3d& u_W) const { return RotateInv(ToMatrix(q_WF), u_W); }
};

// The lift-off law's parameters.
struct LiftoffLaw {
  double release_time_s = 0.0;       // t0: hold-down release [s]
  double acceleration_mps2 = 0.0;    // along `direction_W` after t0 [m/s^2]
  Vec3d direction_W{0, 0, 1};        // unit (normalised on construction)
  Vec3d drift_mps2_W{0, 0, 0};       // added acceleration (e.g. a horizontal drift) [m/s^2]
  double roll_rate_radps = 0.0;      // about F's `roll_axis_F` after t0 [rad/s]
  Vec3d roll_axis_F{0, 0, 1};        // unit, in F (normalised on construction)
};

class Motion {
 public:
  // A frame at rest at one pose.
  static Motion Fixed(std::string name, const Vec3d& p_W, const Quatd& q_WF);
  // A time table: times strictly increasing (one entry: a fixed pose); one
  // position and one attitude per time; velocities one per time or none.
  // Throws std::invalid_argument naming the entry for anything else (times
  // not increasing or not finite, a zero quaternion, sizes that differ, an
  // estimated velocity or an angular velocity beyond the range of doubles:
  // times too close for the distance or angle between them).
  static Motion Table(std::string name, std::vector<double> t_s, std::vector<Vec3d> p_W, std::vector<Quatd> q_WF,
                      std::vector<Vec3d> v_W = {});
  // The lift-off law from the pose p0, q0 (throws for a zero direction or axis).
  static Motion Liftoff(std::string name, const Vec3d& p0_W, const Quatd& q0_WF, const LiftoffLaw& law);

  const std::string& name() const { return name_; }
  FramePose At(double t_s) const;

  // The table's velocities as used (given or estimated); empty for a law.
  const std::vector<Vec3d>& velocities() const { return v_; }

 private:
  enum class Kind { kTable, kLiftoff };
  Kind kind_ = Kind::kTable;
  std::string name_;
  std::vector<double> t_;
  std::vector<Vec3d> p_, v_;
  std::vector<Quatd> q_;     // unit, each on the same hemisphere as the one before
  std::vector<Vec3d> w_F_;   // per interval: the constant angular velocity of its slerp, F axes [rad/s]
  LiftoffLaw law_;
};

}  // namespace dtraj
