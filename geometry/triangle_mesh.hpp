// A triangle mesh of a facility surface (deck, tower, vehicle), as read from
// STL or OBJ or extracted from a CFD grid's walls, in the file's frame.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "kernel/quat.hpp"

namespace dtraj {

struct TriangleMesh {
  std::string name;                                  // solid / object name, or the source's name
  std::vector<Vec3d> vertices;                       // [m] (or the file's unit)
  std::vector<std::array<std::int32_t, 3>> triangles;  // 0-based vertex ids, counter-clockwise seen from the front
};

}  // namespace dtraj
