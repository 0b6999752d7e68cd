// A curvilinear structured grid block (Plot3D): node positions in the world
// frame W and the optional iblank (docs/field_formats.md §1.4).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "kernel/quat.hpp"

namespace dtraj {

struct StructuredBlock {
  int ni = 1, nj = 1, nk = 1;  // nodes per index direction (a 2D block has nk = 1, z = 0)
  bool planar = false;         // a 2D grid: values do not depend on z
  std::vector<Vec3d> p_W;      // node positions [m], idx = i + ni*(j + nj*k)
  std::vector<std::int32_t> iblank;  // per node; empty: every node is a field point

  std::size_t num_nodes() const { return static_cast<std::size_t>(ni) * nj * nk; }
  std::size_t Index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) + static_cast<std::size_t>(ni) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(nj) * k);
  }
};

}  // namespace dtraj
