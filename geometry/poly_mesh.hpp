// An unstructured polyhedral mesh as faces with owner/neighbour cells (Loci
// .vog, docs/field_formats.md §2.1): the right-hand normal of a face's node order points
// out of cell cl and into cell cr; boundary faces have cr = -tag.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "kernel/quat.hpp"

namespace dtraj {

struct PolyMesh {
  std::vector<Vec3d> p_W;                  // node positions [m]
  std::vector<std::int64_t> face_offsets;  // face f's nodes: face_nodes[face_offsets[f] .. face_offsets[f+1])
  std::vector<std::int32_t> face_nodes;    // 0-based node ids
  std::vector<std::int32_t> face_cl;       // owner cell (0-based)
  std::vector<std::int32_t> face_cr;       // neighbour cell (0-based), or -tag on a boundary
  std::int32_t num_cells = 0;

  std::size_t num_faces() const { return face_cl.size(); }
  std::size_t num_nodes() const { return p_W.size(); }
};

}  // namespace dtraj

namespace dtraj {

// Area vector of face f (right-hand normal of its node order, magnitude =
// area), by a triangle fan about the face's node centroid, so non-planar
// quads are handled (docs/field_formats.md §2.1). Also returns that centroid.
Vec3d FaceAreaVector(const PolyMesh& m, std::size_t f, Vec3d* centroid_W = nullptr);

// Closure and volume of every cell: V_c = sum_f (x_f . A_f)/3 over outward
// faces, closure_c = |sum outward A| / sum |A|.
struct CellMetrics {
  std::vector<double> volume_m3;
  std::vector<double> closure;
};
CellMetrics ComputeCellMetrics(const PolyMesh& m);

// Loci's overset blanking (docs/field_formats.md §2.2; not Plot3D's convention):
// a cell is blanked when every one of its nodes has iblank >= this.
constexpr std::uint8_t kLociBlankedIblank = 2;

// One flag per cell (1: blanked) from Loci's nodal iblank (grid_iblank, one
// value per node in .vog order); an empty `node_iblank` blanks nothing.
// Throws std::invalid_argument when its size is not the node count.
std::vector<std::uint8_t> BlankedCells(const PolyMesh& m, const std::vector<std::uint8_t>& node_iblank);

}  // namespace dtraj
