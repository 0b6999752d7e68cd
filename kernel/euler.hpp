// Frames and Euler angles for input and output (docs/conventions.md §4). Not lane
// kernels: attitudes are converted at the I/O boundary only.
#pragma once

#include "kernel/quat.hpp"

namespace dtraj {

// 3-2-1 Euler angles of B relative to the level frame L [rad].
struct Euler321 {
  double psi;    // yaw
  double theta;  // pitch, > 0 nose up
  double phi;    // roll
};

// q_LB = q(z, psi) (x) q(y, theta) (x) q(x, phi).
Quatd QuatFromEuler321(const Euler321& e);
// Inverse of QuatFromEuler321; at gimbal lock phi = 0 and psi carries the rotation.
Euler321 Euler321FromQuat(const Quatd& q_LB);

// Level frame L of a world frame W with gravity g_W: z_L along gravity,
// x_L the horizontal projection of x_W (or of y_W if x_W is vertical),
// y_L = z_L x x_L. Returns q_WL. Without gravity (g_W = 0), z_L = -z_W.
Quatd LevelFrameFromGravity(const Vec3d& g_W);

// Euler angle rates (phi_dot, theta_dot, psi_dot) from body rates (p, q, r) of
// B relative to L, in B [rad/s].
Vec3d EulerRates321(const Euler321& e, const Vec3d& w_LB_B);

}  // namespace dtraj
