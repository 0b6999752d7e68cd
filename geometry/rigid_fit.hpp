// The rigid motion between two placements of one grid's nodes (a Loci
// grid_pos per iteration, a Plot3D grid series): x_k = R x_0 + c, found from
// a frame of three well-spread nodes and checked on every node, so that a
// grid moving rigidly between snapshots becomes the field's motion and any
// other change is refused.
#pragma once

#include <vector>

#include "kernel/quat.hpp"

namespace dtraj {

struct RigidFit {
  Quatd q{1, 0, 0, 0};   // R = R(q)
  Vec3d c{0, 0, 0};      // [m]
  double residual_m = 0; // the largest |R x_0 + c - x_k| over the nodes [m]
  double extent_m = 0;   // the largest distance of a node of x_0 from their centroid [m]
};

// from and to: the same nodes, in the same order. Throws
// std::invalid_argument for sizes that differ, fewer than three nodes or
// nodes that all lie on one line.
RigidFit FitRigid(const std::vector<Vec3d>& from, const std::vector<Vec3d>& to);

}  // namespace dtraj
