#include "geometry/structured_field.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dtraj {

namespace {

// Local coordinates within this of [0, 1] count as inside (round-off at faces).
constexpr double kXiTol = 1e-9;
constexpr int kMaxWalkSteps = 200;

// The trilinear cell map in monomial form,
// x = e0 + xi e1 + eta e2 + zeta e3 + xi eta e12 + xi zeta e13 + eta zeta e23 + xi eta zeta e123,
// built from the corners X[a + 2b + 4c] at (i+a, j+b, k+c).
struct TrilinearMap {
  Vec3d e0, e1, e2, e3, e12, e13, e23, e123;

  explicit TrilinearMap(const Vec3d X[8])
      : e0(X[0]), e1(X[1] - X[0]), e2(X[2] - X[0]), e3(X[4] - X[0]),
        e12(X[3] - X[1] - X[2] + X[0]), e13(X[5] - X[1] - X[4] + X[0]), e23(X[6] - X[2] - X[4] + X[0]),
        e123(X[7] - X[3] - X[5] - X[6] + X[1] + X[2] + X[4] - X[0]) {}

  // x(s) and the columns of the Jacobian d x / d (xi, eta, zeta), sharing products.
  void Evaluate(const Vec3d& s, Vec3d* x, Vec3d J[3]) const {
    const double xy = s.x * s.y, xz = s.x * s.z, yz = s.y * s.z;
    J[0] = e1 + e12 * s.y + e13 * s.z + e123 * yz;
    J[1] = e2 + e12 * s.x + e23 * s.z + e123 * xz;
    J[2] = e3 + e13 * s.x + e23 * s.y + e123 * xy;
    *x = e0 + e1 * s.x + e2 * s.y + e3 * s.z + e12 * xy + e13 * xz + e23 * yz + e123 * (xy * s.z);
  }
  // Columns of the Jacobian d x / d (xi, eta, zeta).
  void Jacobian(const Vec3d& s, Vec3d J[3]) const {
    J[0] = e1 + e12 * s.y + e13 * s.z + e123 * (s.y * s.z);
    J[1] = e2 + e12 * s.x + e23 * s.z + e123 * (s.x * s.z);
    J[2] = e3 + e13 * s.x + e23 * s.y + e123 * (s.x * s.y);
  }
};

// Solves [J0 J1 J2] d = r by Cramer's rule; false for a singular map.
bool Solve3(const Vec3d J[3], const Vec3d& r, Vec3d* d) {
  const Vec3d c12 = Cross(J[1], J[2]), c20 = Cross(J[2], J[0]), c01 = Cross(J[0], J[1]);
  const double det = Dot(J[0], c12);
  if (!(std::abs(det) > 0.0) || !std::isfinite(det)) return false;
  *d = Vec3d{Dot(r, c12), Dot(r, c20), Dot(r, c01)} * (1.0 / det);
  return true;
}

bool Inside01(double s) { return s >= -kXiTol && s <= 1.0 + kXiTol; }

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

  // Cell boxes and iblank flags; a planar block's boxes span every z.
  std::vector<Box3> boxes(static_cast<std::size_t>(cell_offset_.back()));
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
        }
  }
  tree_ = BoxTree(boxes);
  if (blocks_.size() > 1) {
    for (std::size_t b = 0; b < blocks_.size(); ++b) {
      for (std::int64_t c = 0; c < cell_offset_[b + 1] - cell_offset_[b]; ++c) {
        bool shared = false;
        tree_.QueryBox(boxes[static_cast<std::size_t>(cell_offset_[b] + c)], [&](std::int32_t id) {
          if (id < cell_offset_[b] || id >= cell_offset_[b + 1]) shared = true;
        });
        if (shared) cells_[b].flags[static_cast<std::size_t>(c)] |= kShared;
      }
    }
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
  const TrilinearMap map(X);
  Vec3d s = loc->xi, J[3];
  *converged = false;
  for (int it = 0; it < 12; ++it) {
    Vec3d x;
    map.Evaluate(s, &x, J);
    Vec3d d;
    if (!Solve3(J, x - target, &d)) break;
    s = s - d;
    // Far outside, the bilinear terms can throw Newton off; the walk only
    // needs a direction there.
    s = {std::clamp(s.x, -20.0, 21.0), std::clamp(s.y, -20.0, 21.0), std::clamp(s.z, -20.0, 21.0)};
    // Quadratic convergence: after a step of 1e-7 the error is ~1e-14.
    if (std::max({std::abs(d.x), std::abs(d.y), std::abs(d.z)}) < 1e-7) {
      *converged = true;
      break;
    }
  }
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
  loc->cell_size_m = B.planar ? std::min(Norm(J[0]), Norm(J[1])) : std::min({Norm(J[0]), Norm(J[1]), Norm(J[2])});
  loc->flags = cells_[static_cast<std::size_t>(block)].flags[static_cast<std::size_t>(CellIndex(block, i, j, k))];
  return *converged && Inside01(s.x) && Inside01(s.y) && Inside01(s.z);
}

// Newton starts from `loc->xi` (the body's last local coordinates); in the
// next cell of the walk, from the same point in that cell's coordinates.
bool StructuredField::Walk(const Vec3d& p, int block, std::int64_t cell, StructuredLocation* loc) const {
  const BlockCells& C = cells_[static_cast<std::size_t>(block)];
  int i = static_cast<int>(cell % C.ci), j = static_cast<int>((cell / C.ci) % C.cj),
      k = static_cast<int>(cell / (static_cast<std::int64_t>(C.ci) * C.cj));
  for (int step = 0; step < kMaxWalkSteps; ++step) {
    bool trusted = false;
    if (InCell(p, block, i, j, k, loc, &trusted)) return true;
    const int di = WalkStep(loc->xi.x, trusted), dj = WalkStep(loc->xi.y, trusted), dk = WalkStep(loc->xi.z, trusted);
    const int ni = std::clamp(i + di, 0, C.ci - 1), nj = std::clamp(j + dj, 0, C.cj - 1), nk = std::clamp(k + dk, 0, C.ck - 1);
    if (ni == i && nj == j && nk == k) return false;  // pushing against the block's boundary
    loc->xi = {std::clamp(loc->xi.x - (ni - i), 0.0, 1.0), std::clamp(loc->xi.y - (nj - j), 0.0, 1.0),
               std::clamp(loc->xi.z - (nk - k), 0.0, 1.0)};
    if (!trusted) loc->xi = {0.5, 0.5, 0.5};
    i = ni, j = nj, k = nk;
  }
  return false;
}

// Every cell whose box contains p, by the §1.6 preference.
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
    // Cell volume (area for planar blocks) from the Jacobian at the centre.
    {
      const StructuredBlock& B = blocks_[static_cast<std::size_t>(b)];
      Vec3d X[8];
      const int dk = B.planar ? 0 : 1;
      for (int q = 0; q < 8; ++q)
        X[q] = B.p_W[B.Index(l.i + (q & 1), l.j + ((q >> 1) & 1), l.k + ((q >> 2) & 1) * dk)];
      if (B.planar)
        for (int q = 0; q < 8; ++q) X[q].z = (q >> 2) & 1;
      Vec3d J[3];
      TrilinearMap(X).Jacobian({0.5, 0.5, 0.5}, J);
      l.volume_m3 = std::abs(Dot(J[0], Cross(J[1], J[2])));
    }
    const bool fringe = (flags & kFringe) != 0;
    if (!found || (!fringe && best_fringe) || (fringe == best_fringe && l.volume_m3 < best_volume)) {
      *loc = l;
      found = true;
      best_fringe = fringe;
      best_volume = l.volume_m3;
    }
    // Alone where no other block overlaps: nothing can beat it.
    return (flags & kShared) == 0;
  });
  return found;
}

bool StructuredField::Locate(const Vec3d& p_W, FieldHint* hint, StructuredLocation* loc) const {
  bool found = false;
  loc->xi = {hint->local[0], hint->local[1], hint->local[2]};
  if (hint->block >= 0 && hint->block < static_cast<std::int64_t>(blocks_.size()) && hint->cell >= 0 &&
      Walk(p_W, static_cast<int>(hint->block), hint->cell, loc)) {
    if (!(loc->flags & kShared)) {
      if (loc->flags & kHidden) return false;  // a hole no other block covers
      found = true;
    }
  }
  if (!found) found = Search(p_W, loc);
  if (!found) return false;
  hint->block = loc->block;
  hint->cell = CellIndex(loc->block, loc->i, loc->j, loc->k);
  hint->local[0] = loc->xi.x, hint->local[1] = loc->xi.y, hint->local[2] = loc->xi.z;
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

bool StructuredField::Sample(const Vec3d& p_W, double t_s, FieldHint* hint, GasSample* out) const {
  StructuredLocation loc;
  if (!Locate(p_W, hint, &loc)) return false;
  std::int64_t nodes[8];
  double w[8];
  int count = 0;
  CornerNodes(loc, nodes, w, &count);
  gas_.Blend(t_s, nodes, w, count, out);
  out->cell_size_m = loc.cell_size_m;
  return true;
}

void StructuredField::SampleLanes(int n, const double* x_W, const double* y_W, const double* z_W, const double* t_s,
                                  FieldHint* hints, GasSample* out, bool* inside) const {
  for (int i = 0; i < n; ++i) inside[i] = StructuredField::Sample({x_W[i], y_W[i], z_W[i]}, t_s[i], &hints[i], &out[i]);
}

}  // namespace dtraj
