// A tiny mesh of one cell of each node-based shape (hexahedron, pyramid on
// its +x face, prism on its top, tetrahedron on a side of the pyramid) in the
// CGNS SIDS node order, and two cubes as polyhedra with a shared face split
// in two triangles: the geometry and the CGNS reader tests build them.
#pragma once

#include <cstdint>
#include <vector>

#include "geometry/cell_faces.hpp"

namespace dtraj::test {

struct MixedCell {
  CellShape shape;
  std::vector<std::int64_t> nodes;  // 1-based, SIDS order
};

// 12 nodes; volumes 1 (hex) + 1/6 (pyramid) + 1/4 (prism) + 1/12 (tet) = 1.5.
// 17 faces: 3 interior, 14 on the boundary.
inline std::vector<Vec3d> MixedNodes() {
  return {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1},  {1, 1, 1},
          {0, 1, 1}, {1.5, 0.5, 0.5}, {0.5, 0, 1.5}, {0.5, 1, 1.5}, {1.5, -0.5, 0.5}};
}
inline std::vector<MixedCell> MixedCells() {
  return {{CellShape::kHexa, {1, 2, 3, 4, 5, 6, 7, 8}},
          {CellShape::kPyramid, {2, 3, 7, 6, 9}},
          {CellShape::kPrism, {5, 10, 6, 8, 11, 7}},
          {CellShape::kTetra, {6, 2, 9, 12}}};
}
constexpr double kMixedVolume = 1.5;
// Boundary faces (1-based nodes): the hex's floor, the tet's three outer faces;
// the prism's four outer faces have all their nodes in kMixedRoofNodes.
inline std::vector<std::int64_t> MixedFloor() { return {1, 4, 3, 2}; }
inline std::vector<std::vector<std::int64_t>> MixedTetFaces() { return {{6, 12, 2}, {2, 12, 9}, {9, 12, 6}}; }
inline std::vector<std::int64_t> MixedRoofNodes() { return {5, 6, 7, 8, 10, 11}; }

// Two unit cubes side by side along x as polyhedra: 12 nodes, 13 polygons
// (the shared x = 1 face as two triangles, normal +x), volume 2.
inline std::vector<Vec3d> TwoCubeNodes() {
  std::vector<Vec3d> p;
  for (int i = 0; i < 3; ++i)
    for (const auto& yz : {Vec3d{0, 0, 0}, Vec3d{0, 1, 0}, Vec3d{0, 1, 1}, Vec3d{0, 0, 1}})
      p.push_back({static_cast<double>(i), yz.y, yz.z});
  return p;
}
// Polygons, 1-based nodes; node 4 i + k + 1 is corner k of plane x = i.
inline std::vector<std::vector<std::int64_t>> TwoCubePolygons() {
  return {{1, 4, 3, 2},                                 // 1: x = 0, normal -x
          {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 4, 8, 7}, {4, 1, 5, 8},  // 2-5: cube A's sides, normals out of A
          {5, 6, 7}, {5, 7, 8},                         // 6-7: x = 1, normal +x
          {5, 6, 10, 9}, {6, 7, 11, 10}, {7, 8, 12, 11}, {8, 5, 9, 12},  // 8-11: out of B
          {9, 10, 11, 12}, {1, 2, 3, 4}};               // 12: x = 2, normal +x; 13: unused
}
// Cells as signed polygon numbers (+: the polygon's normal points out).
inline std::vector<std::vector<std::int64_t>> TwoCubeCells() {
  return {{1, 2, 3, 4, 5, 6, 7}, {-6, -7, 8, 9, 10, 11, 12}};
}

// The mixed mesh as BuildCellFaces input (0-based), element ids 1..4.
inline CellFaceInput MixedInput() {
  CellFaceInput in;
  in.p_W = MixedNodes();
  std::int64_t id = 1;
  for (const MixedCell& c : MixedCells()) {
    std::vector<std::int64_t> e;
    for (const std::int64_t v : c.nodes) e.push_back(v - 1);
    in.AddCell(c.shape, e, id++);
  }
  return in;
}

inline std::vector<std::int32_t> ZeroBased(const std::vector<std::int64_t>& v) {
  std::vector<std::int32_t> out;
  for (const std::int64_t x : v) out.push_back(static_cast<std::int32_t>(x - 1));
  return out;
}

// The two cubes as BuildCellFaces input, polygon ids 1..13, cell ids 14, 15.
inline CellFaceInput TwoCubeInput() {
  CellFaceInput in;
  in.p_W = TwoCubeNodes();
  std::int64_t id = 1;
  for (const auto& p : TwoCubePolygons()) in.polygons.Add(ZeroBased(p), id++);
  for (const auto& c : TwoCubeCells()) in.AddCell(CellShape::kPolyhedron, c, id++);
  return in;
}

}  // namespace dtraj::test
