// A gas-state field on an unstructured polyhedral mesh (Loci), node values at
// one or more snapshot times.
//
// Every cell is split into tetrahedra (apex = mean of the cell's nodes, base =
// a fan triangle of a face about the mean of the face's nodes), and values
// are interpolated linearly inside the tetrahedron that holds the point. The
// split works for every cell shape, is continuous across faces (a face's fan
// depends on the face alone), and reproduces a field linear in x exactly
// (the mean of linear values is the value at the mean point).
//
// Point location: a walk from the body's last cell across the face whose
// plane the point violates most (docs/field_formats.md §2.1); when the walk reaches the
// boundary or does not settle, a box-tree search over all cells. The test
// against a cell is cheap where it can be: each face has a mean plane and a
// warp (how far its nodes stray from that plane), and a point farther than
// the warp from every plane is decided by the planes alone; only points in
// a warped face's slab are decided by the exact tetrahedra.
//
// The batch interface (SampleLanes) runs that test, the walk's moves and the
// interpolation weights for a lane group in SIMD, on a packed copy of the
// cells of at most kLaneFaces faces (every Loci element shape), with the
// scalar path's arithmetic (the same templates), so every lane gets the bits
// Sample gives it; lanes that reach a warped face's slab, the boundary or a
// larger cell finish on the scalar path.
//
// Overset (Loci grid_iblank): a blanked cell is never served. A walk may
// cross blanked cells, but a point it finds inside one is outside the field
// (the search skips them too, so a point on the face shared with a live
// cell is served by that cell). Blanked cells are not batch cells: lanes
// that reach one finish on the scalar path, which decides as Sample does.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "geometry/box_tree.hpp"
#include "geometry/gas_snapshots.hpp"
#include "geometry/poly_mesh.hpp"
#include "kernel/flow_field.hpp"

namespace dtraj {

template <class Tag>
struct UnstructuredFieldLanes;

class UnstructuredField final : public FlowField {
 public:
  static constexpr int kMaxCellNodes = 64;

  // `node_iblank`: Loci's nodal iblank (empty: nothing blanked); a cell whose
  // nodes are all >= kLociBlankedIblank is blanked (poly_mesh.hpp's BlankedCells).
  // Throws std::invalid_argument for an inconsistent mesh, gas state or iblank.
  UnstructuredField(PolyMesh mesh, GasSnapshots gas, const std::vector<std::uint8_t>& node_iblank = {});

  bool Sample(const Vec3d& p_W, double t_s, FieldHint* hint, GasSample* out) const override;
  void SampleLanes(int n, const double* x_W, const double* y_W, const double* z_W, const double* t_s,
                   FieldHint* hints, const GasLanes& out) const override;

  // The cell holding p (-1 outside the mesh), updating the hint; with
  // `nodes`/`w` (kMaxCellNodes each) the interpolation weights as well.
  std::int64_t Locate(const Vec3d& p_W, FieldHint* hint, std::int64_t* nodes = nullptr, double* w = nullptr,
                      int* count = nullptr) const;

  const PolyMesh& mesh() const { return mesh_; }
  std::int64_t num_blanked_cells() const { return num_blanked_cells_; }
  const Box3& bounds() const { return tree_.bounds(); }
  // Heap bytes the field holds: the mesh, the lookup's tables, the box tree
  // and the gas state (README, Performance: bytes per cell).
  std::size_t MemoryBytes() const;

 private:
  // Result of testing p against one cell.
  struct Probe {
    bool inside = false;
    std::int64_t exit_face = -1;  // outside: the face to walk across
  };
  // Mean plane of a face: unit normal (right-hand, out of cl), offset, warp;
  // and the mean of its nodes (the fan centre). One cache line, which the
  // batch path loads as a row of 8 doubles.
  struct alignas(64) FacePlane {
    Vec3d n;
    double offset = 0, warp = 0;
    Vec3d mid;
  };
  // The batch path's cells: at most kLaneFaces faces of 3 or 4 distinct
  // nodes, at most kLaneNodes nodes.
  static constexpr int kLaneFaces = 6, kLaneNodes = 8;
  static constexpr int kLaneRows = 3;  // CacheRows per cell in lane_cells_
  // The barycentric coordinates (apex, face centre, A, B) of p in the best
  // tetrahedron of the given face (or of every face with face = -1); returns
  // the smallest of the four.
  double BestTet(const Vec3d& p, std::size_t cell, std::int64_t face, double lambda[4], std::size_t* best_face,
                 std::int32_t* na, std::int32_t* nb) const;
  Probe Test(const Vec3d& p, std::int64_t cell) const;
  // Calls fn(face, node_a, node_b, F, A, B) for every outward fan triangle
  // (face centre F, edge A -> B) of a cell.
  // (Only the faces of code `only` when it is >= 0.)
  template <class Fn>
  void ForEachFan(std::size_t cell, Fn&& fn, std::int64_t only = -1) const {
    for (std::int64_t q = cell_face_offsets_[cell]; q < cell_face_offsets_[cell + 1]; ++q) {
      const std::int64_t code = cell_faces_[static_cast<std::size_t>(q)];
      const std::size_t f = static_cast<std::size_t>(code >> 1);
      if (only >= 0 && static_cast<std::size_t>(only) != f) continue;
      const bool reversed = (code & 1) != 0;
      const std::int64_t b = mesh_.face_offsets[f], e = mesh_.face_offsets[f + 1];
      for (std::int64_t k = b; k < e; ++k) {
        std::int32_t na = mesh_.face_nodes[static_cast<std::size_t>(k)];
        std::int32_t nb = mesh_.face_nodes[static_cast<std::size_t>(k + 1 < e ? k + 1 : b)];
        if (reversed) std::swap(na, nb);
        fn(f, na, nb, face_plane_[f].mid, mesh_.p_W[static_cast<std::size_t>(na)], mesh_.p_W[static_cast<std::size_t>(nb)]);
      }
    }
  }
  void Weights(const Vec3d& p, std::int64_t cell, std::int64_t* nodes, double* w, int* count) const;
  // The walk from `cell`, at most `steps` cells; -1 where it leaves the mesh, does not settle
  // or ends in a blanked cell.
  std::int64_t Walk(const Vec3d& p, std::int64_t cell, int steps) const;
  std::int64_t Search(const Vec3d& p) const;
  // Locate's end: the walk's cell, or the search's where the walk failed.
  std::int64_t Settle(const Vec3d& p, std::int64_t cell, FieldHint* hint, std::int64_t* nodes, double* w,
                      int* count) const;
  // Sample from the walk's result `cell` (-1: it failed).
  bool SampleFrom(const Vec3d& p, double t_s, std::int64_t cell, FieldHint* hint, GasSample* out) const;
  // SampleFrom into lane `lane` of a batch.
  void SampleFrom(const Vec3d& p, double t_s, std::int64_t cell, FieldHint* hint, const GasLanes& out, int lane) const;
  // The batch path, compiled once per SIMD target (unstructured_field.cpp).
  template <class Tag>
  friend struct UnstructuredFieldLanes;

  PolyMesh mesh_;
  std::vector<std::int64_t> cell_face_offsets_;
  std::vector<std::int64_t> cell_faces_;  // (face << 1) | 1 where the cell is the face's cr (face reversed)
  std::vector<std::int64_t> cell_node_offsets_;
  std::vector<std::int32_t> cell_nodes_;
  std::vector<Vec3d> apex_W_;     // mean of each cell's nodes
  std::vector<FacePlane> face_plane_;
  std::vector<double> cell_size_m_;
  std::vector<std::uint8_t> cell_blanked_;  // 1: never served (overset iblank)
  std::int64_t num_blanked_cells_ = 0;
  // The batch path's packed cells, kLaneRows rows each: (apex x, y, z, test
  // tolerance, faces (0: not a batch cell: too large, or blanked), nodes, -, -), (face codes of
  // cell_faces_ as doubles, in its order), (node ids of cell_nodes_ as doubles).
  std::vector<CacheRow> lane_cells_;
  std::vector<double> face_quad_;  // per face: its 3 or 4 node ids (-1 after a triangle's), as doubles
  std::vector<double> node_xyz4_;  // node positions, 4 doubles per node (x, y, z, 0), for row loads
  BoxTree tree_;
  GasSnapshots gas_;
};

}  // namespace dtraj
