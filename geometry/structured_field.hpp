// A gas-state field on curvilinear structured blocks (Plot3D), with iblank
// and overlapping (overset) blocks, at one or more snapshot times.
//
// Point location: a stencil walk from the body's last cell, inverting the
// trilinear cell map by Newton's method (the map's inverse gives the
// interpolation weights, so a field linear in x is reproduced exactly); when
// the walk leaves the block or does not settle, a global search through a
// box tree over all cells. Among the cells of all blocks that contain a
// point the policy of docs/field_formats.md §1.4 picks one: hidden cells (a corner with
// iblank 0) are never served, cells without fringe corners are preferred,
// then the smallest cell. Cells that overlap no other block's cells are
// served straight from the walk, and so are shared cells that the policy
// prefers to every other block's cell they overlap (decided at load time):
// the global search is left for the cells where blocks really compete.
#pragma once

#include <cstdint>
#include <vector>

#include "geometry/box_tree.hpp"
#include "geometry/gas_snapshots.hpp"
#include "geometry/structured_grid.hpp"
#include "kernel/flow_field.hpp"

namespace dtraj {

// Where a point lies in a block: cell (i, j, k) and local coordinates in [0, 1]^3.
struct StructuredLocation {
  int block = -1;
  int i = 0, j = 0, k = 0;
  Vec3d xi{0.5, 0.5, 0.5};
  double cell_size_m = 0;  // smallest edge length of the cell map at xi
  double volume_m3 = 0;    // |det J| at the cell centre
  std::uint8_t flags = 0;
};

template <class Tag>
struct StructuredFieldLanes;

class StructuredField final : public FlowField {
 public:
  // Cell flags.
  static constexpr std::uint8_t kHidden = 1;  // a corner is blanked (iblank 0)
  static constexpr std::uint8_t kFringe = 2;  // a corner is a fringe point (iblank < 0)
  static constexpr std::uint8_t kShared = 4;  // overlaps a cell of another block
  // shared, but preferred by the policy to every other block's cell it overlaps
  // (not fringe where they are, or smaller): wherever the walk finds a point in
  // it, the search would pick it too
  static constexpr std::uint8_t kPrevails = 8;

  // `gas` holds the snapshots with the nodes of all blocks concatenated in
  // block order. Throws std::invalid_argument when sizes disagree.
  StructuredField(std::vector<StructuredBlock> blocks, GasSnapshots gas);

  bool Sample(const Vec3d& p_W, double t_s, FieldHint* hint, GasSample* out) const override;
  void SampleLanes(int n, const double* x_W, const double* y_W, const double* z_W, const double* t_s,
                   FieldHint* hints, const GasLanes& out) const override;

  // Point location alone (tests, diagnostics): false outside every block or
  // in a hole.
  bool Locate(const Vec3d& p_W, FieldHint* hint, StructuredLocation* loc) const;

  const std::vector<StructuredBlock>& blocks() const { return blocks_; }
  const Box3& bounds() const { return tree_.bounds(); }
  std::int64_t num_cells() const { return cell_offset_.back(); }

 private:
  struct BlockCells {
    int ci = 0, cj = 0, ck = 0;  // cells per direction (2D: ck = 1)
    std::vector<std::uint8_t> flags;
    bool any_policy = false;  // some cell is shared or hidden (the batch path then reads the flags)
    // per cell, the index of its rivals' box in rivals_ (shared cells that do
    // not prevail), else -1; empty for a block without such cells
    std::vector<std::int32_t> rival;
  };
  // What the batch path needs of a lane's block, as exact integers in
  // doubles: first global node, node strides in j and k (k: 0 for a planar
  // block), nodes per k-plane, planar (1/0), last cell indices, cell strides.
  struct BlockLanes {
    enum : int { kNodeOffset, kDj, kNij, kDk, kPlanar, kIMax, kJMax, kKMax, kCellJ, kCellK, kCount };
    double v[kCount];
  };
  bool Walk(const Vec3d& p, int block, std::int64_t cell, const std::int32_t ijk[3], StructuredLocation* loc) const;
  bool InCell(const Vec3d& p, int block, int i, int j, int k, StructuredLocation* loc, bool* converged) const;
  bool Search(const Vec3d& p, StructuredLocation* loc) const;
  double CellVolume(int block, int i, int j, int k) const;  // |det J| at the centre (area when planar)
  // The walk's cell needs the search (the overlap policy) or is a hole.
  static bool NeedsPolicy(std::uint8_t flags) {
    return (flags & kHidden) || ((flags & kShared) && !(flags & kPrevails));
  }
  // A shared cell that holds p and does not prevail still wins where no
  // rival (another block's cell the policy prefers) can hold p: outside the
  // box around its rivals. False for every other cell.
  bool Unrivalled(int block, std::int64_t cell, const Vec3d& p) const {
    const BlockCells& C = cells_[static_cast<std::size_t>(block)];
    if (C.rival.empty()) return false;
    const std::int32_t r = C.rival[static_cast<std::size_t>(cell)];
    return r >= 0 && !rivals_[static_cast<std::size_t>(r)].Contains(p);
  }
  std::int64_t CellIndex(int block, int i, int j, int k) const;
  void CornerNodes(const StructuredLocation& loc, std::int64_t nodes[8], double w[8], int* count) const;
  void Serve(const StructuredLocation& loc, double t_s, GasSample* out) const;  // interpolate at a location
  // The batch path, compiled once per SIMD target (structured_field.cpp).
  template <class Tag>
  friend struct StructuredFieldLanes;

  std::vector<StructuredBlock> blocks_;
  std::vector<BlockCells> cells_;
  std::vector<BlockLanes> block_lanes_;
  std::vector<std::int64_t> node_offset_;  // first global node of each block
  std::vector<std::int64_t> cell_offset_;  // first global cell of each block (+ total)
  std::vector<double> xyz4_;               // node positions, 4 doubles per node (x, y, z, 0) + one spare node:
                                           // one 8-double row holds the corners i and i+1 (the batch path)
  BoxTree tree_;                           // over all cells, id = global cell
  std::vector<Box3> rivals_;               // boxes around the rivals of shared cells (Unrivalled)
  GasSnapshots gas_;
};

}  // namespace dtraj
