// Facility surfaces taken from CFD grids: a Plot3D block's index plane, or the
// boundary faces of an unstructured (Loci) mesh with one tag, as triangle
// meshes in the grid's frame W.
#pragma once

#include <cstdint>
#include <string>

#include "geometry/poly_mesh.hpp"
#include "geometry/structured_grid.hpp"
#include "geometry/triangle_mesh.hpp"

namespace dtraj {

// The nodes of plane `index` (0-based) normal to `axis` ('i', 'j' or 'k', any
// case) of a 3D block, each quad split along its (p00, p11) diagonal into two
// triangles: 2 (n1 - 1)(n2 - 1) triangles over (n1 x n2) vertices. Orientation:
// at index 0 the normals point toward decreasing index, elsewhere toward
// increasing index, so both end planes face out of the block whatever the
// block's handedness. Throws std::invalid_argument for a bad axis or index, a
// planar (2D) block (its walls are lines) or a plane without quads.
TriangleMesh Plot3dWall(const StructuredBlock& b, char axis, int index, std::string name);

// How PolyMeshBoundary splits faces with four nodes (triangles are kept and
// faces with five or more nodes are always fanned about their node centroid).
enum class QuadSplit {
  kDiagonal,     // along the diagonal whose two triangles' normals agree best: every vertex is a grid node
  kCentroidFan,  // four triangles about the node centroid: the faces of FaceAreaVector and ComputeCellMetrics
};

// The boundary faces of `m` with face_cr == -tag, oriented as in the mesh
// (right-hand normal out of the domain). Vertices are the used nodes in
// increasing node id, then the centroids added by fans. Throws
// std::invalid_argument for tag <= 0, a node id out of range, or a tag
// without faces.
TriangleMesh PolyMeshBoundary(const PolyMesh& m, std::int32_t tag, std::string name,
                              QuadSplit quads = QuadSplit::kDiagonal);

}  // namespace dtraj
