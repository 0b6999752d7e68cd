// Cells given by their nodes (the CGNS SIDS tetrahedron, pyramid, prism and
// hexahedron with their corner order) or by their faces (polyhedra: signed
// polygon numbers, as CGNS NFACE_n over NGON_n) as the face-based PolyMesh of
// geometry/poly_mesh.hpp: every face once, its right-hand normal out of
// face_cl, interior faces shared by exactly two cells, boundary faces tagged
// by the patch whose face list (or vertex set) holds them.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "geometry/poly_mesh.hpp"

namespace dtraj {

enum class CellShape : std::uint8_t { kTetra, kPyramid, kPrism, kHexa, kPolyhedron };

// Corner count of a node-based shape (0 for kPolyhedron) and its name for messages.
int CellCorners(CellShape shape);
const char* CellShapeName(CellShape shape);

// Polygons by their nodes, each with the element id that names it in messages.
struct FaceList {
  std::vector<std::int64_t> offsets{0};  // face f: nodes[offsets[f] .. offsets[f+1])
  std::vector<std::int32_t> nodes;       // 0-based node ids
  std::vector<std::int64_t> id;          // element id (messages)

  std::size_t size() const { return id.size(); }
  void Add(std::span<const std::int32_t> face_nodes, std::int64_t element_id);
};

struct CellFaceInput {
  std::vector<Vec3d> p_W;  // node positions, moved into the mesh
  // Cells, in the mesh's cell order. A node-based cell's entries are its
  // CellCorners(shape) corners (0-based node ids, SIDS order); a polyhedron's
  // are its faces as +-(p + 1), p a polygon of `polygons`: + when the
  // polygon's right-hand normal points out of the cell, - when into it.
  std::vector<CellShape> cell_shape;
  std::vector<std::int64_t> cell_offsets{0};  // cell c: cell_entries[cell_offsets[c] .. cell_offsets[c+1])
  std::vector<std::int64_t> cell_entries;
  std::vector<std::int64_t> cell_id;          // element id (messages)
  FaceList polygons;
  // Boundary patches: patch k has tag k + 1. Its faces are matched to the
  // boundary faces by node set (a face of a patch that is no boundary face
  // is an error); then, for the faces still untagged, each vertex patch in
  // order tags the boundary faces whose nodes are all in its set.
  std::vector<std::string> patch_names;
  FaceList patch_faces;
  std::vector<std::int32_t> patch_face_tag;
  struct VertexPatch {
    std::int32_t tag = 0;
    std::vector<std::int32_t> nodes;  // 0-based
  };
  std::vector<VertexPatch> vertex_patches;

  void AddCell(CellShape shape, std::span<const std::int64_t> entries, std::int64_t element_id);
};

struct CellFaceMesh {
  PolyMesh mesh;                              // face_cr = -tag on the boundary
  std::vector<std::int64_t> patch_faces;      // boundary faces of each patch
  std::int32_t untagged_tag = 0;              // patches + 1 when some boundary face is in none, else 0
  std::int64_t untagged_faces = 0;
};

// Throws std::invalid_argument naming the element: a node or polygon out of
// range, a face of more than two cells, two cells whose shared face has
// other nodes or points the same way, a patch face that is no boundary face
// or is in two patches, a cell that is not closed or has no positive volume.
CellFaceMesh BuildCellFaces(CellFaceInput in);

}  // namespace dtraj
