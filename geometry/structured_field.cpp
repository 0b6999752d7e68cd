// Structured (curvilinear multi-block) fields: the scalar lookups once, the
// batch path once per SIMD target, chosen at run time (kernel/dispatch.hpp).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "geometry/structured_field.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "kernel/simd_lanes-inl.hpp"

#ifndef DTRAJ_GEOMETRY_STRUCTURED_FIELD_SHARED_
#define DTRAJ_GEOMETRY_STRUCTURED_FIELD_SHARED_

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "geometry/structured_field.hpp"
#include "geometry/trilinear.hpp"
#include "kernel/dispatch.hpp"

namespace dtraj {

namespace {

// Local coordinates within this of [0, 1] count as inside (round-off at faces).
constexpr double kXiTol = 1e-9;
constexpr int kMaxWalkSteps = 200;

bool Inside01(double s) { return s >= -kXiTol && s <= 1.0 + kXiTol; }

// A cell's box widened by 1e-6 of its extent on every side (the overlap
// decisions' margin; the tree pads its boxes by 1e-9 of their diagonal).
Box3 Widened(Box3 box) {
  const Vec3d pad = 1e-6 * (box.hi - box.lo);
  box.lo = box.lo - pad, box.hi = box.hi + pad;
  return box;
}

// Cells to move in one direction of the stencil walk: the Newton estimate of
// the local coordinate says how far outside the cell the point is.
int WalkStep(double s, bool trusted) {
  if (Inside01(s)) return 0;
  if (!trusted || !std::isfinite(s)) return s < 0 ? -1 : 1;
  const double f = std::floor(s);
  return static_cast<int>(std::clamp(f, -8.0, 8.0));
}

}  // namespace

StructuredField::StructuredField(std::vector<StructuredBlock> blocks, GasSnapshots gas)
    : blocks_(std::move(blocks)), gas_(std::move(gas)) {
  if (blocks_.empty()) throw std::invalid_argument("structured field without blocks");
  node_offset_.push_back(0);
  cell_offset_.push_back(0);
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    StructuredBlock& B = blocks_[b];
    const std::string name = "block " + std::to_string(b + 1);
    if (B.nk == 1) B.planar = true;
    if (B.ni < 2 || B.nj < 2 || B.nk < 1)
      throw std::invalid_argument(name + " has no cells (" + std::to_string(B.ni) + "x" + std::to_string(B.nj) + "x" +
                                  std::to_string(B.nk) + " nodes)");
    if (B.p_W.size() != B.num_nodes()) throw std::invalid_argument(name + ": node count differs from its dimensions");
    if (!B.iblank.empty() && B.iblank.size() != B.num_nodes())
      throw std::invalid_argument(name + ": iblank count differs from its dimensions");
    BlockCells c;
    c.ci = B.ni - 1;
    c.cj = B.nj - 1;
    c.ck = B.planar ? 1 : B.nk - 1;
    c.flags.assign(static_cast<std::size_t>(c.ci) * c.cj * c.ck, 0);
    node_offset_.push_back(node_offset_.back() + static_cast<std::int64_t>(B.num_nodes()));
    cell_offset_.push_back(cell_offset_.back() + static_cast<std::int64_t>(c.flags.size()));
    cells_.push_back(std::move(c));
  }
  for (std::size_t s = 0; s < gas_.num_snapshots(); ++s)
    if (gas_.num_nodes() != static_cast<std::size_t>(node_offset_.back()))
      throw std::invalid_argument("gas state has " + std::to_string(gas_.num_nodes()) + " nodes, the grid " +
                                  std::to_string(node_offset_.back()));
  if (gas_.num_snapshots() == 0) throw std::invalid_argument("structured field without a solution");

  // Cell boxes and iblank flags; a planar block's boxes span every z. With
  // several blocks also the cells' volumes, which the overlap policy compares
  // (the search's own CellVolume).
  std::vector<Box3> boxes(static_cast<std::size_t>(cell_offset_.back()));
  std::vector<double> volume(blocks_.size() > 1 ? boxes.size() : 0);
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    const StructuredBlock& B = blocks_[b];
    BlockCells& C = cells_[b];
    const int dk = B.planar ? 0 : 1;
    for (int k = 0; k < C.ck; ++k)
      for (int j = 0; j < C.cj; ++j)
        for (int i = 0; i < C.ci; ++i) {
          const std::int64_t cell = CellIndex(static_cast<int>(b), i, j, k);
          Box3& box = boxes[static_cast<std::size_t>(cell_offset_[b] + cell)];
          std::uint8_t f = 0;
          for (int c = 0; c < 8; ++c) {
            const std::size_t n = B.Index(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1) * dk);
            box.Grow(B.p_W[n]);
            if (!B.iblank.empty()) {
              if (B.iblank[n] == 0) f |= kHidden;
              if (B.iblank[n] < 0) f |= kFringe;
            }
          }
          if (B.planar) box.lo.z = -1e300, box.hi.z = 1e300;
          C.flags[static_cast<std::size_t>(cell)] = f;
          if (!volume.empty())
            volume[static_cast<std::size_t>(cell_offset_[b] + cell)] = CellVolume(static_cast<int>(b), i, j, k);
        }
  }
  tree_ = BoxTree(boxes);
  xyz4_.reserve(4 * static_cast<std::size_t>(node_offset_.back() + 1));
  for (const StructuredBlock& B : blocks_)
    for (const Vec3d& p : B.p_W) xyz4_.insert(xyz4_.end(), {p.x, p.y, p.z, 0.0});
  xyz4_.insert(xyz4_.end(), 4, 0.0);
  if (blocks_.size() > 1) {
    // Overlaps between blocks, and which shared cells win them. The volumes
    // are the search's (CellVolume), so a cell marked kPrevails is the one
    // the search would pick wherever it contains the point. Ties do not
    // prevail (the search's order decides them). The cell's box is widened a
    // little: a point the walk accepts may lie a round-off outside it. A
    // shared cell that does not prevail keeps the box around its rivals
    // (each widened likewise, beyond the tree's padding): a point outside it
    // is held by no rival, and the cell wins there too (Unrivalled).
    auto block_of = [&](std::int32_t id) {
      return static_cast<std::size_t>(std::upper_bound(cell_offset_.begin(), cell_offset_.end(), id) -
                                      cell_offset_.begin()) - 1;
    };
    for (std::size_t b = 0; b < blocks_.size(); ++b) {
      for (std::int64_t c = 0; c < cell_offset_[b + 1] - cell_offset_[b]; ++c) {
        const std::size_t id_c = static_cast<std::size_t>(cell_offset_[b] + c);
        std::uint8_t& flags = cells_[b].flags[static_cast<std::size_t>(c)];
        const bool fringe = (flags & kFringe) != 0;
        bool shared = false, prevails = (flags & kHidden) == 0;
        const Box3 box = Widened(boxes[id_c]);
        Box3 rivals;
        tree_.QueryBox(box, [&](std::int32_t id) {
          if (id >= cell_offset_[b] && id < cell_offset_[b + 1]) return;
          shared = true;
          const std::size_t ob = block_of(id);
          const std::uint8_t other = cells_[ob].flags[static_cast<std::size_t>(id - cell_offset_[ob])];
          if (other & kHidden) return;  // never a candidate
          const bool other_fringe = (other & kFringe) != 0;
          const bool loses = (other_fringe && !fringe) ||
                             (other_fringe == fringe && volume[static_cast<std::size_t>(id)] > volume[id_c]);
          if (loses) return;
          prevails = false;
          rivals.Grow(Widened(boxes[static_cast<std::size_t>(id)]));
        });
        if (shared) flags |= prevails ? (kShared | kPrevails) : kShared;
        if (shared && !prevails && !(flags & kHidden)) {
          std::vector<std::int32_t>& rival = cells_[b].rival;
          if (rival.empty()) rival.assign(cells_[b].flags.size(), -1);
          rival[static_cast<std::size_t>(c)] = static_cast<std::int32_t>(rivals_.size());
          rivals_.push_back(rivals);
        }
      }
    }
  }
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    const StructuredBlock& B = blocks_[b];
    BlockCells& C = cells_[b];
    C.any_policy = std::any_of(C.flags.begin(), C.flags.end(), [](std::uint8_t f) { return (f & (kShared | kHidden)) != 0; });
    const double nij = static_cast<double>(B.ni) * B.nj;
    block_lanes_.push_back({{static_cast<double>(node_offset_[b]), static_cast<double>(B.ni), nij, B.planar ? 0.0 : nij,
                             B.planar ? 1.0 : 0.0, static_cast<double>(C.ci - 1), static_cast<double>(C.cj - 1),
                             static_cast<double>(C.ck - 1), static_cast<double>(C.ci),
                             static_cast<double>(C.ci) * C.cj}});
  }
}

std::int64_t StructuredField::CellIndex(int block, int i, int j, int k) const {
  const BlockCells& C = cells_[static_cast<std::size_t>(block)];
  return i + static_cast<std::int64_t>(C.ci) * (j + static_cast<std::int64_t>(C.cj) * k);
}

// Newton inversion of the cell map. `loc->xi` returns the local coordinates
// (also when outside: they steer the walk); `converged` says whether they can
// be trusted.
bool StructuredField::InCell(const Vec3d& p, int block, int i, int j, int k, StructuredLocation* loc,
                             bool* converged) const {
  const StructuredBlock& B = blocks_[static_cast<std::size_t>(block)];
  const int dk = B.planar ? 0 : 1;
  Vec3d X[8];
  for (int c = 0; c < 8; ++c) X[c] = B.p_W[B.Index(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1) * dk)];
  Vec3d target = p;
  if (B.planar) {
    // z plays no part: a unit extrusion of the planar cell.
    for (int c = 0; c < 8; ++c) X[c].z = (c >> 2) & 1;
    target.z = 0.5;
  }
  const TrilinearMap<double> map(X);
  Vec3d s = loc->xi, J[3] = {};
  *converged = InvertTrilinear(map, target, &s, J);
  if (!*converged) {
    // Accept the last iterate if it lands inside with a small residual.
    Vec3d x;
    map.Evaluate(s, &x, J);
    const double scale = std::max({Norm(J[0]), Norm(J[1]), Norm(J[2])});
    *converged = Norm(x - target) <= 1e-10 * scale;
  }
  loc->block = block;
  loc->i = i;
  loc->j = j;
  loc->k = k;
  loc->xi = s;
  loc->cell_size_m = SmallestEdge(J, B.planar);
  loc->flags = cells_[static_cast<std::size_t>(block)].flags[static_cast<std::size_t>(CellIndex(block, i, j, k))];
  return *converged && Inside01(s.x) && Inside01(s.y) && Inside01(s.z);
}

// Newton starts from the centre of every cell it tries, so that the result
// depends on the cell alone, not on where the walk came from.
bool StructuredField::Walk(const Vec3d& p, int block, std::int64_t cell, const std::int32_t ijk[3],
                           StructuredLocation* loc) const {
  const BlockCells& C = cells_[static_cast<std::size_t>(block)];
  int i = ijk[0], j = ijk[1], k = ijk[2];
  if (i < 0) {
    i = static_cast<int>(cell % C.ci), j = static_cast<int>((cell / C.ci) % C.cj),
    k = static_cast<int>(cell / (static_cast<std::int64_t>(C.ci) * C.cj));
  }
  for (int step = 0; step < kMaxWalkSteps; ++step) {
    bool trusted = false;
    loc->xi = {0.5, 0.5, 0.5};
    if (InCell(p, block, i, j, k, loc, &trusted)) return true;
    const int di = WalkStep(loc->xi.x, trusted), dj = WalkStep(loc->xi.y, trusted), dk = WalkStep(loc->xi.z, trusted);
    const int ni = std::clamp(i + di, 0, C.ci - 1), nj = std::clamp(j + dj, 0, C.cj - 1), nk = std::clamp(k + dk, 0, C.ck - 1);
    if (ni == i && nj == j && nk == k) return false;  // pushing against the block's boundary
    i = ni, j = nj, k = nk;
  }
  return false;
}

// Cell volume (area for planar blocks) from the Jacobian at the centre.
double StructuredField::CellVolume(int block, int i, int j, int k) const {
  const StructuredBlock& B = blocks_[static_cast<std::size_t>(block)];
  Vec3d X[8];
  const int dk = B.planar ? 0 : 1;
  for (int q = 0; q < 8; ++q) X[q] = B.p_W[B.Index(i + (q & 1), j + ((q >> 1) & 1), k + ((q >> 2) & 1) * dk)];
  if (B.planar)
    for (int q = 0; q < 8; ++q) X[q].z = (q >> 2) & 1;
  Vec3d J[3], x;
  TrilinearMap<double>(X).Evaluate({0.5, 0.5, 0.5}, &x, J);
  return std::abs(Dot(J[0], Cross(J[1], J[2])));
}

// Every cell whose box contains p, by the preference of docs/field_formats.md §1.4.
bool StructuredField::Search(const Vec3d& p, StructuredLocation* loc) const {
  bool found = false;
  bool best_fringe = true;
  double best_volume = 0;
  tree_.Query(p, [&](std::int32_t id) {
    const int b = static_cast<int>(std::upper_bound(cell_offset_.begin(), cell_offset_.end(), id) - cell_offset_.begin()) - 1;
    const BlockCells& C = cells_[static_cast<std::size_t>(b)];
    const std::int64_t c = id - cell_offset_[static_cast<std::size_t>(b)];
    const std::uint8_t flags = C.flags[static_cast<std::size_t>(c)];
    if (flags & kHidden) return false;
    StructuredLocation l;  // Newton from the cell centre
    bool trusted;
    if (!InCell(p, b, static_cast<int>(c % C.ci), static_cast<int>((c / C.ci) % C.cj),
                static_cast<int>(c / (static_cast<std::int64_t>(C.ci) * C.cj)), &l, &trusted))
      return false;
    l.volume_m3 = CellVolume(b, l.i, l.j, l.k);
    const bool fringe = (flags & kFringe) != 0;
    if (!found || (!fringe && best_fringe) || (fringe == best_fringe && l.volume_m3 < best_volume)) {
      *loc = l;
      found = true;
      best_fringe = fringe;
      best_volume = l.volume_m3;
    }
    // Alone where no other block overlaps, or preferred to all that do: nothing can beat it.
    return !NeedsPolicy(flags) || Unrivalled(b, c, p);
  });
  return found;
}

bool StructuredField::Locate(const Vec3d& p_W, FieldHint* hint, StructuredLocation* loc) const {
  bool found = false;
  if (hint->block >= 0 && hint->block < static_cast<std::int64_t>(blocks_.size()) && hint->cell >= 0 &&
      Walk(p_W, static_cast<int>(hint->block), hint->cell, hint->ijk, loc)) {
    if (!NeedsPolicy(loc->flags) || Unrivalled(loc->block, CellIndex(loc->block, loc->i, loc->j, loc->k), p_W)) {
      found = true;
    } else if ((loc->flags & kHidden) && !(loc->flags & kShared)) {
      return false;  // a hole no other block covers
    }
  }
  if (!found) found = Search(p_W, loc);
  if (!found) return false;
  hint->block = loc->block;
  hint->cell = CellIndex(loc->block, loc->i, loc->j, loc->k);
  hint->ijk[0] = loc->i, hint->ijk[1] = loc->j, hint->ijk[2] = loc->k;
  return true;
}

void StructuredField::CornerNodes(const StructuredLocation& loc, std::int64_t nodes[8], double w[8], int* count) const {
  const StructuredBlock& B = blocks_[static_cast<std::size_t>(loc.block)];
  const std::int64_t base = node_offset_[static_cast<std::size_t>(loc.block)];
  const Vec3d& s = loc.xi;
  const int corners = B.planar ? 4 : 8;
  for (int c = 0; c < corners; ++c) {
    const int a = c & 1, b = (c >> 1) & 1, d = (c >> 2) & 1;
    nodes[c] = base + static_cast<std::int64_t>(B.Index(loc.i + a, loc.j + b, loc.k + d));
    w[c] = (a ? s.x : 1.0 - s.x) * (b ? s.y : 1.0 - s.y) * (B.planar ? 1.0 : (d ? s.z : 1.0 - s.z));
  }
  *count = corners;
}

void StructuredField::Serve(const StructuredLocation& loc, double t_s, GasSample* out) const {
  std::int64_t nodes[8];
  double w[8];
  int count = 0;
  CornerNodes(loc, nodes, w, &count);
  gas_.Blend(t_s, nodes, w, count, out);
  out->cell_size_m = loc.cell_size_m;
}

bool StructuredField::Sample(const Vec3d& p_W, double t_s, FieldHint* hint, GasSample* out) const {
  StructuredLocation loc;
  if (!Locate(p_W, hint, &loc)) return false;
  Serve(loc, t_s, out);
  return true;
}

}  // namespace dtraj
#endif  // DTRAJ_GEOMETRY_STRUCTURED_FIELD_SHARED_

HWY_BEFORE_NAMESPACE();
namespace dtraj {

// This target's batch path (a friend of the field: it reads its tables).
template <>
struct StructuredFieldLanes<hwy::HWY_NAMESPACE::ScalableTag<double>> {
  using SimdD = HWY_NAMESPACE::SimdD;
  using BlockLanes = StructuredField::BlockLanes;
  using BlockCells = StructuredField::BlockCells;
  static constexpr std::uint8_t kHidden = StructuredField::kHidden, kShared = StructuredField::kShared;

// The interpolation of a lane group at its locations (lanes `served`:
// local coordinates s, first corner node n0, the node strides dj and dk of
// their blocks): the corner weights of CornerNodes computed in SIMD, in its
// order of products, then blended lane by lane (GasSnapshots::BlendLanes: a
// node's values are one vector, so per-lane sums beat transposing the rows).
static void ServeLanes(const StructuredField& f, const MaskOf<SimdD>& served, const Vec3<SimdD>& s,
                       const SimdD& n0, const SimdD& dj, const SimdD& dk, const MaskOf<SimdD>& planar,
                       const SimdD& cell_size, const double* t_s, const GasLanes& out, int first) {
  using V = SimdD;
  constexpr int W = LaneTraits<V>::kWidth;
  double nodes[8 * W], w[8 * W], count_d[W];
  for (int c = 0; c < 8; ++c) {
    const int ia = c & 1, ib = (c >> 1) & 1, id = (c >> 2) & 1;
    const V wx = ia ? s.x : V(1.0) - s.x, wy = ib ? s.y : V(1.0) - s.y, wz = id ? s.z : V(1.0) - s.z;
    V node = n0 + V(static_cast<double>(ia));
    if (ib) node = node + dj;
    if (id) node = node + dk;
    StoreLanes((wx * wy) * Select(planar, V(1.0), wz), w + c * W);  // a planar cell blends corners 0-3 alone
    StoreLanes(node, nodes + c * W);
  }
  // unserved lanes blend nothing (and get zeros)
  StoreLanes(Select(served, Select(planar, V(4.0), V(8.0)), V(0.0)), count_d);
  int count[W];
  for (int l = 0; l < W; ++l) count[l] = static_cast<int>(count_d[l]);
  f.gas_.BlendLanes(W, t_s, count, nodes, w, out, first);
  StoreLanes(Select(served, cell_size, V(0.0)), out.row(GasLanes::kCellSize) + first);
  for (int l = 0; l < W; ++l) out.inside[first + l] = count[l] > 0;
}

// The batch path. A lane group walks together: each round gathers the
// corners of every lane's current cell and inverts them in one SIMD Newton
// solve; a lane whose point lies in its cell is served, one whose point
// lies in a neighbour moves there for the next round, exactly as the scalar
// walk would. Lanes that leave the block, do not converge, or land in a cell
// that needs the overlap policy or is hidden take the scalar path. Both run
// the same template, so every lane gets the bits the scalar path gives it.
// The walk's index arithmetic (node and cell indices, WalkStep, the clamps
// to the block) runs in SIMD too, on exact integers held in doubles; only
// the hints, the blocks' strides and the overlap flags are read per lane.
DTRAJ_TARGET_FLATTEN static void SampleLanes(const StructuredField& f, int n, const double* x_W, const double* y_W,
                                              const double* z_W, const double* t_s, FieldHint* hints,
                                              const GasLanes& out) {
  using V = SimdD;
  using M = MaskOf<V>;
  constexpr int W = LaneTraits<V>::kWidth;
  constexpr int kRounds = 3;
  const std::int64_t nblocks = static_cast<std::int64_t>(f.blocks_.size());
  const bool single = nblocks == 1;
  const std::int64_t single_cells = f.cell_offset_[1];
  int first = 0;
  for (; W > 1 && first + W <= n; first += W) {
    // Per lane: the hinted cell, and its block's constants (broadcast when
    // the lanes share a block, as they usually do)
    int blk[W];
    bool scalar[W];
    double hinted_d[W], i_d[W], j_d[W], k_d[W];
    bool one_block = true;
    for (int l = 0; l < W; ++l) {
      const FieldHint& h = hints[first + l];
      // (a field of one block, the usual one, needs no per-lane block)
      const bool hinted = single ? h.block == 0 && h.cell >= 0 && h.cell < single_cells
                                 : h.block >= 0 && h.block < nblocks && h.cell >= 0 &&
                                       h.cell < f.cell_offset_[static_cast<std::size_t>(h.block) + 1] -
                                                    f.cell_offset_[static_cast<std::size_t>(h.block)];
      scalar[l] = !hinted;
      hinted_d[l] = hinted ? 1.0 : 0.0;
      blk[l] = hinted && !single ? static_cast<int>(h.block) : 0;
      one_block = one_block && blk[l] == blk[0];
      if (hinted && h.ijk[0] >= 0) {
        i_d[l] = h.ijk[0], j_d[l] = h.ijk[1], k_d[l] = h.ijk[2];
      } else {
        const BlockCells& C = f.cells_[static_cast<std::size_t>(blk[l])];
        const std::int64_t cell = hinted ? h.cell : 0;
        i_d[l] = static_cast<double>(cell % C.ci), j_d[l] = static_cast<double>((cell / C.ci) % C.cj),
        k_d[l] = static_cast<double>(cell / (static_cast<std::int64_t>(C.ci) * C.cj));
      }
    }
    V bc[BlockLanes::kCount];
    if (one_block) {
      for (int q = 0; q < BlockLanes::kCount; ++q) bc[q] = V(f.block_lanes_[static_cast<std::size_t>(blk[0])].v[q]);
    } else {
      double t[W];
      for (int q = 0; q < BlockLanes::kCount; ++q) {
        for (int l = 0; l < W; ++l) t[l] = f.block_lanes_[static_cast<std::size_t>(blk[l])].v[q];
        bc[q] = LoadLanes<V>(t);
      }
    }
    // the overlap policy's flags need reading only where a lane's block has such cells
    bool policy = f.cells_[static_cast<std::size_t>(blk[0])].any_policy;
    if (!one_block)
      for (int l = 1; l < W; ++l) policy = policy || f.cells_[static_cast<std::size_t>(blk[l])].any_policy;
    V ci = LoadLanes<V>(i_d), cj = LoadLanes<V>(j_d), ck = LoadLanes<V>(k_d);
    const V noff = bc[BlockLanes::kNodeOffset], dj = bc[BlockLanes::kDj], nij = bc[BlockLanes::kNij];
    const V dk = bc[BlockLanes::kDk];
    const V imax = bc[BlockLanes::kIMax], jmax = bc[BlockLanes::kJMax], kmax = bc[BlockLanes::kKMax];
    const V cell_j = bc[BlockLanes::kCellJ], cell_k = bc[BlockLanes::kCellK];
    const M planar = bc[BlockLanes::kPlanar] > V(0.0);
    M active = LoadLanes<V>(hinted_d) > V(0.0), served = NoLanes<V>();
    // a planar cell is a unit extrusion in z
    const Vec3<V> target{LoadLanes<V>(x_W + first), LoadLanes<V>(y_W + first),
                         Select(planar, V(0.5), LoadLanes<V>(z_W + first))};
    const V lo(-kXiTol), hi(1.0 + kXiTol);
    // the served lanes' local coordinates, first corner node and cell size
    Vec3<V> s_served{V(0.5), V(0.5), V(0.5)};
    V n0_served(0.0), size_served(0.0);
    for (int round = 0; round < kRounds && AnyOf(active); ++round) {
      // Corner pairs (i, i+1) of each lane's cell: one transposed 8-double row each.
      const V n0 = noff + (ci + dj * cj + nij * ck);
      Vec3<V> corners[8];
      for (int q = 0; q < 4; ++q) {
        V r[8];
        V node = n0;
        if (q & 1) node = node + dj;
        if (q & 2) node = node + dk;
        LoadRows8(f.xyz4_.data(), ToIndex(V(4.0) * node), r);
        const V z0 = Select(planar, V(static_cast<double>(q >> 1)), r[2]), z1 = Select(planar, V(static_cast<double>(q >> 1)), r[6]);
        corners[2 * q] = {r[0], r[1], z0};
        corners[2 * q + 1] = {r[4], r[5], z1};
      }
      const TrilinearMap<V> map(corners);
      Vec3<V> s{V(0.5), V(0.5), V(0.5)}, J[3];  // from the cell centre, as the scalar walk
      for (Vec3<V>& Jc : J) Jc = {V(0.0), V(0.0), V(0.0)};
      const M done = InvertTrilinear(map, target, &s, J);
      const M in = s.x >= lo && s.x <= hi && s.y >= lo && s.y <= hi && s.z >= lo && s.z <= hi;
      // the scalar walk's next cell (WalkStep of a converged lane, clamped to the block)
      auto next = [&](const V& si, const V& c, const V& c_max) {
        const V step = Select(si >= lo && si <= hi, V(0.0), Clamp(Floor(si), V(-8.0), V(8.0)));
        return Clamp(c + step, V(0.0), c_max);
      };
      const V ni = next(s.x, ci, imax), nj = next(s.y, cj, jmax), nk = next(s.z, ck, kmax);
      const M at_cell = active && done && in;
      const M moves = active && done && !in && !(ni == ci && nj == cj && nk == ck) &&
                      (round + 1 < kRounds ? !NoLanes<V>() : NoLanes<V>());
      const M give_up = active && !at_cell && !moves;
      M now = NoLanes<V>();
      if (AnyOf(at_cell)) {
        if (round == 0 && !policy) {
          now = at_cell;  // the hinted cells, which the hints already name
        } else {
          // the overlap policy's flags decide, per lane
          double at_d[W], cell_d[W], now_d[W];
          StoreLanes(Select(at_cell, V(1.0), V(0.0)), at_d);
          StoreLanes(ci + cell_j * cj + cell_k * ck, cell_d);
          double ci_d[W], cj_l[W], ck_d[W];
          StoreLanes(ci, ci_d);
          StoreLanes(cj, cj_l);
          StoreLanes(ck, ck_d);
          for (int l = 0; l < W; ++l) {
            now_d[l] = 0.0;
            if (at_d[l] == 0.0) continue;
            const std::int64_t cell = static_cast<std::int64_t>(cell_d[l]);
            const int g = first + l;
            if (policy &&
                StructuredField::NeedsPolicy(f.cells_[static_cast<std::size_t>(blk[l])].flags[static_cast<std::size_t>(cell)]) &&
                !f.Unrivalled(blk[l], cell, {x_W[g], y_W[g], z_W[g]})) {
              scalar[l] = true;
              continue;
            }
            FieldHint& h = hints[first + l];
            h.cell = cell;
            h.ijk[0] = static_cast<std::int32_t>(ci_d[l]), h.ijk[1] = static_cast<std::int32_t>(cj_l[l]),
            h.ijk[2] = static_cast<std::int32_t>(ck_d[l]);
            now_d[l] = 1.0;
          }
          now = LoadLanes<V>(now_d) > V(0.0);
        }
        const V size = SmallestEdge(J, planar);  // InCell's cell size
        s_served = Select(now, s, s_served);
        n0_served = Select(now, n0, n0_served);
        size_served = Select(now, size, size_served);
        served = served || now;
      }
      if (AnyOf(give_up)) {
        double up_d[W];
        StoreLanes(Select(give_up, V(1.0), V(0.0)), up_d);
        for (int l = 0; l < W; ++l) scalar[l] = scalar[l] || up_d[l] != 0.0;
      }
      ci = Select(moves, ni, ci), cj = Select(moves, nj, cj), ck = Select(moves, nk, ck);
      active = moves;
    }
    ServeLanes(f, served, s_served, n0_served, dj, dk, planar, size_served, t_s + first, out, first);
    for (int l = 0; l < W; ++l) {
      const int g = first + l;
      if (scalar[l]) f.SampleInto({x_W[g], y_W[g], z_W[g]}, t_s[g], &hints[g], out, g);
    }
  }
  for (int g = first; g < n; ++g) f.SampleInto({x_W[g], y_W[g], z_W[g]}, t_s[g], &hints[g], out, g);
}
};

namespace HWY_NAMESPACE {
void StructuredSampleLanes(const StructuredField& f, int n, const double* x_W, const double* y_W, const double* z_W,
                           const double* t_s, FieldHint* hints, const GasLanes& out) {
  StructuredFieldLanes<hwy::HWY_NAMESPACE::ScalableTag<double>>::SampleLanes(f, n, x_W, y_W, z_W, t_s, hints, out);
}
}  // namespace HWY_NAMESPACE

}  // namespace dtraj
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace dtraj {

HWY_EXPORT(StructuredSampleLanes);

void StructuredField::SampleLanes(int n, const double* x_W, const double* y_W, const double* z_W, const double* t_s,
                                  FieldHint* hints, const GasLanes& out) const {
  HWY_DYNAMIC_DISPATCH(StructuredSampleLanes)(*this, n, x_W, y_W, z_W, t_s, hints, out);
}

}  // namespace dtraj
#endif  // HWY_ONCE
