// Unstructured (polyhedral) fields: the scalar lookups once, the batch path
// once per SIMD target, chosen at run time (kernel/dispatch.hpp).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "geometry/unstructured_field.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "kernel/simd_lanes-inl.hpp"

#ifndef DTRAJ_GEOMETRY_UNSTRUCTURED_FIELD_SHARED_
#define DTRAJ_GEOMETRY_UNSTRUCTURED_FIELD_SHARED_

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

#include "geometry/heap_bytes.hpp"
#include "geometry/unstructured_field.hpp"
#include "kernel/dispatch.hpp"

namespace dtraj {

namespace {

// A point this far (relative to the cell size) outside a fan plane still
// counts as inside: round-off at shared faces.
constexpr double kRelTol = 1e-9;
constexpr int kMaxWalkSteps = 1000;

// The arithmetic the scalar and the batch paths share (V = double or SimdD),
// written once so that both round alike.

// How far p lies outside a face's mean plane, seen from a cell (rev: the
// cell is the face's cr, the normal points into it).
template <class V>
V PlaneDistance(const Vec3<V>& n, const V& offset, const MaskOf<V>& rev, const Vec3<V>& p) {
  const V d = Dot(n, p) - offset;
  return Select(rev, -d, d);
}

// Whether the ray parameter num / den comes before num_min / den_min (both
// denominators positive): compared cross-multiplied, so no division.
template <class V>
MaskOf<V> RayMeetsEarlier(const V& num, const V& den, const V& num_min, const V& den_min) {
  return num * den_min < num_min * den;
}

// Barycentric coordinates (apex, face centre, A, B) of p in a fan
// tetrahedron, all relative to the apex (p_ = p - X, f_ = F - X, ...); `ok`
// is false where the tetrahedron is flat or inverted. Returns the smallest
// coordinate (the first of equals, as std::min does).
// FanLambdas from the tetrahedron's six-fold volume vol = f_ . (a_ x b_) and
// the numerators p_ . (a_ x b_), p_ . (b_ x f_), p_ . (f_ x a_); the batch
// path forms those from products the fans of a face share.
template <class V>
V FanLambdasOf(const V& vol, const V& n1, const V& n2, const V& n3, V l[4], MaskOf<V>* ok) {
  *ok = vol > V(0.0);
  const V inv = V(1.0) / Select(*ok, vol, V(1.0));
  l[1] = n1 * inv, l[2] = n2 * inv, l[3] = n3 * inv;
  l[0] = V(1.0) - l[1] - l[2] - l[3];
  V m = l[0];
  for (int k = 1; k < 4; ++k) m = Select(l[k] < m, l[k], m);
  return m;
}
template <class V>
V FanLambdas(const Vec3<V>& p_, const Vec3<V>& f_, const Vec3<V>& a_, const Vec3<V>& b_, V l[4], MaskOf<V>* ok) {
  const Vec3<V> ab = Cross(a_, b_);
  return FanLambdasOf(Dot(f_, ab), Dot(p_, ab), Dot(p_, Cross(b_, f_)), Dot(p_, Cross(f_, a_)), l, ok);
}


}  // namespace

UnstructuredField::UnstructuredField(PolyMesh mesh, GasSnapshots gas, const std::vector<std::uint8_t>& node_iblank)
    : mesh_(std::move(mesh)), gas_(std::move(gas)) {
  const std::size_t nc = static_cast<std::size_t>(mesh_.num_cells), nf = mesh_.num_faces();
  if (nc == 0) throw std::invalid_argument("unstructured field without cells");
  if (gas_.num_snapshots() == 0) throw std::invalid_argument("unstructured field without a solution");
  if (gas_.num_nodes() != mesh_.num_nodes())
    throw std::invalid_argument("gas state has " + std::to_string(gas_.num_nodes()) + " nodes, the mesh " +
                                std::to_string(mesh_.num_nodes()));
  // Readers and generators grow the mesh by push_back: hold what it needs, no more.
  mesh_.p_W.shrink_to_fit(), mesh_.face_offsets.shrink_to_fit(), mesh_.face_nodes.shrink_to_fit();
  mesh_.face_cl.shrink_to_fit(), mesh_.face_cr.shrink_to_fit();
  cell_blanked_ = BlankedCells(mesh_, node_iblank);
  num_blanked_cells_ = std::count(cell_blanked_.begin(), cell_blanked_.end(), std::uint8_t{1});
  // cell -> faces (CSR)
  std::vector<std::int64_t> count(nc + 1, 0);
  for (std::size_t f = 0; f < nf; ++f) {
    ++count[static_cast<std::size_t>(mesh_.face_cl[f]) + 1];
    if (mesh_.face_cr[f] >= 0) ++count[static_cast<std::size_t>(mesh_.face_cr[f]) + 1];
  }
  for (std::size_t c = 0; c < nc; ++c) count[c + 1] += count[c];
  cell_face_offsets_ = count;
  cell_faces_.resize(static_cast<std::size_t>(count[nc]));
  for (std::size_t f = 0; f < nf; ++f) {
    const auto id = static_cast<std::int64_t>(f);
    cell_faces_[static_cast<std::size_t>(count[static_cast<std::size_t>(mesh_.face_cl[f])]++)] = id << 1;
    if (mesh_.face_cr[f] >= 0)
      cell_faces_[static_cast<std::size_t>(count[static_cast<std::size_t>(mesh_.face_cr[f])]++)] = (id << 1) | 1;
  }
  // face centres, cell nodes, apexes, boxes, sizes
  face_plane_.resize(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    FacePlane& fp = face_plane_[f];
    Vec3d c{0, 0, 0};
    const std::int64_t b = mesh_.face_offsets[f], e = mesh_.face_offsets[f + 1];
    for (std::int64_t k = b; k < e; ++k) c = c + mesh_.p_W[static_cast<std::size_t>(mesh_.face_nodes[static_cast<std::size_t>(k)])];
    fp.mid = c * (1.0 / static_cast<double>(e - b));
    const Vec3d A = FaceAreaVector(mesh_, f);
    const double area = Norm(A);
    fp.n = area > 0 ? A * (1.0 / area) : Vec3d{0, 0, 0};
    fp.offset = Dot(fp.n, fp.mid);
    for (std::int64_t k = mesh_.face_offsets[f]; k < mesh_.face_offsets[f + 1]; ++k)
      fp.warp = std::max(fp.warp, std::abs(Dot(fp.n, mesh_.p_W[static_cast<std::size_t>(mesh_.face_nodes[static_cast<std::size_t>(k)])]) - fp.offset));
  }
  const CellMetrics metrics = ComputeCellMetrics(mesh_);
  cell_node_offsets_.push_back(0);
  apex_W_.resize(nc);
  cell_size_m_.resize(nc);
  std::vector<Box3> boxes(nc);
  std::vector<std::int32_t> nodes;
  for (std::size_t c = 0; c < nc; ++c) {
    nodes.clear();
    for (std::int64_t q = cell_face_offsets_[c]; q < cell_face_offsets_[c + 1]; ++q) {
      const std::size_t f = static_cast<std::size_t>(cell_faces_[static_cast<std::size_t>(q)] >> 1);
      for (std::int64_t k = mesh_.face_offsets[f]; k < mesh_.face_offsets[f + 1]; ++k)
        nodes.push_back(mesh_.face_nodes[static_cast<std::size_t>(k)]);
    }
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
    if (nodes.size() > static_cast<std::size_t>(kMaxCellNodes))
      throw std::invalid_argument("cell " + std::to_string(c) + " has " + std::to_string(nodes.size()) +
                                  " nodes; at most " + std::to_string(kMaxCellNodes) + " are supported");
    Vec3d apex{0, 0, 0};
    for (std::int32_t n : nodes) {
      apex = apex + mesh_.p_W[static_cast<std::size_t>(n)];
      boxes[c].Grow(mesh_.p_W[static_cast<std::size_t>(n)]);
    }
    apex_W_[c] = apex * (1.0 / static_cast<double>(nodes.size()));
    cell_nodes_.insert(cell_nodes_.end(), nodes.begin(), nodes.end());
    cell_node_offsets_.push_back(static_cast<std::int64_t>(cell_nodes_.size()));
    cell_size_m_[c] = std::cbrt(std::max(metrics.volume_m3[c], 0.0));
  }
  cell_node_offsets_.shrink_to_fit(), cell_nodes_.shrink_to_fit();
  tree_ = BoxTree(std::move(boxes));

  // The batch path's packed copy of the cells it handles (see the header).
  face_quad_.assign(4 * nf + 4, -1.0);  // + a spare face: a row of 8 read at the last one
  for (std::size_t f = 0; f < nf; ++f) {
    const std::int64_t b = mesh_.face_offsets[f], e = mesh_.face_offsets[f + 1];
    for (std::int64_t k = b; k < e && k < b + 4; ++k)
      face_quad_[4 * f + static_cast<std::size_t>(k - b)] = mesh_.face_nodes[static_cast<std::size_t>(k)];
  }
  node_xyz4_.reserve(4 * mesh_.p_W.size() + 4);
  for (const Vec3d& P : mesh_.p_W) node_xyz4_.insert(node_xyz4_.end(), {P.x, P.y, P.z, 0.0});
  node_xyz4_.insert(node_xyz4_.end(), 4, 0.0);  // a spare node, likewise
  lane_cells_.assign(kLaneRows * nc, CacheRow{});
  for (std::size_t c = 0; c < nc; ++c) {
    const std::int64_t fb = cell_face_offsets_[c], fe = cell_face_offsets_[c + 1];
    const std::int64_t nb = cell_node_offsets_[c], ne = cell_node_offsets_[c + 1];
    // a blanked cell is left to the scalar path, which refuses it
    bool lane = cell_blanked_[c] == 0 && fe - fb <= kLaneFaces && ne - nb <= kLaneNodes;
    for (std::int64_t q = fb; q < fe && lane; ++q) {
      const std::size_t f = static_cast<std::size_t>(cell_faces_[static_cast<std::size_t>(q)] >> 1);
      const std::int64_t b = mesh_.face_offsets[f], e = mesh_.face_offsets[f + 1];
      lane = e - b == 3 || e - b == 4;
      for (std::int64_t i = b; i < e && lane; ++i)
        for (std::int64_t j = b; j < i; ++j)
          lane = lane && mesh_.face_nodes[static_cast<std::size_t>(i)] != mesh_.face_nodes[static_cast<std::size_t>(j)];
    }
    double* row = lane_cells_[kLaneRows * c].v;
    row[0] = apex_W_[c].x, row[1] = apex_W_[c].y, row[2] = apex_W_[c].z;
    row[3] = kRelTol * cell_size_m_[c];  // Test's tolerance
    row[4] = lane ? static_cast<double>(fe - fb) : 0.0;
    row[5] = static_cast<double>(ne - nb);
    if (!lane) continue;
    for (std::int64_t q = fb; q < fe; ++q) row[8 + (q - fb)] = static_cast<double>(cell_faces_[static_cast<std::size_t>(q)]);
    for (std::int64_t k = nb; k < ne; ++k) row[16 + (k - nb)] = cell_nodes_[static_cast<std::size_t>(k)];
  }
}

std::size_t UnstructuredField::MemoryBytes() const {
  return HeapBytes(mesh_.p_W, mesh_.face_offsets, mesh_.face_nodes, mesh_.face_cl, mesh_.face_cr) +
         HeapBytes(cell_face_offsets_, cell_faces_, cell_node_offsets_, cell_nodes_, apex_W_, face_plane_,
                   cell_size_m_, cell_blanked_, lane_cells_, face_quad_, node_xyz4_) +
         tree_.MemoryBytes() + gas_.MemoryBytes();
}

double UnstructuredField::BestTet(const Vec3d& p, std::size_t cell, std::int64_t face, double lambda[4],
                                  std::size_t* best_face, std::int32_t* best_a, std::int32_t* best_b) const {
  const Vec3d& X = apex_W_[cell];
  const Vec3d p_ = p - X;
  double best = -1e300;
  ForEachFan(
      cell,
      [&](std::size_t f, std::int32_t na, std::int32_t nb, const Vec3d& F, const Vec3d& A, const Vec3d& B) {
        if (best >= 0) return;  // p is inside a tetrahedron already: they do not overlap
        double l[4];
        bool ok = false;
        const double m = FanLambdas(p_, F - X, A - X, B - X, l, &ok);
        if (ok && m > best) {
          best = m;
          lambda[0] = l[0], lambda[1] = l[1], lambda[2] = l[2], lambda[3] = l[3];
          *best_face = f, *best_a = na, *best_b = nb;
        }
      },
      face);
  return best;
}

UnstructuredField::Probe UnstructuredField::Test(const Vec3d& p, std::int64_t cell) const {
  const std::size_t c = static_cast<std::size_t>(cell);
  const double tol = kRelTol * cell_size_m_[c];
  Probe out;
  double worst = -1e300, worst_warp = 0;
  bool clear = true;  // farther than its warp inside every face plane
  for (std::int64_t q = cell_face_offsets_[c]; q < cell_face_offsets_[c + 1]; ++q) {
    const std::int64_t code = cell_faces_[static_cast<std::size_t>(q)];
    const FacePlane& fp = face_plane_[static_cast<std::size_t>(code >> 1)];
    const double d = PlaneDistance(fp.n, fp.offset, (code & 1) != 0, p);
    if (d > worst) worst = d, worst_warp = fp.warp, out.exit_face = code >> 1;
    clear = clear && d < -fp.warp - tol;
  }
  if (clear) {
    out.inside = true;
    return out;
  }
  if (worst > worst_warp + tol) return out;  // plainly outside that face
  // Near a warped face: the tetrahedra decide.
  double lambda[4];
  std::size_t f = 0;
  std::int32_t na = 0, nb = 0;
  out.inside = BestTet(p, c, -1, lambda, &f, &na, &nb) >= -kRelTol;
  return out;
}

void UnstructuredField::Weights(const Vec3d& p, std::int64_t cell, std::int64_t* nodes, double* w, int* count) const {
  const std::size_t c = static_cast<std::size_t>(cell);
  const Vec3d& X = apex_W_[c];
  // The ray from the apex through p leaves the cell through the face whose
  // plane it meets first; p lies in one of that face's tetrahedra.
  // The ray meets a plane at t = -dX / (dp - dX); the fractions are compared
  // cross-multiplied (positive denominators), which saves a division per face.
  std::int64_t exit_face = -1;
  double t_num = 1e300, t_den = 1.0;
  for (std::int64_t q = cell_face_offsets_[c]; q < cell_face_offsets_[c + 1]; ++q) {
    const std::int64_t code = cell_faces_[static_cast<std::size_t>(q)];
    const FacePlane& fp = face_plane_[static_cast<std::size_t>(code >> 1)];
    const bool rev = (code & 1) != 0;
    const double dX = PlaneDistance(fp.n, fp.offset, rev, X), dp = PlaneDistance(fp.n, fp.offset, rev, p);
    if (dp > dX && RayMeetsEarlier(-dX, dp - dX, t_num, t_den)) t_num = -dX, t_den = dp - dX, exit_face = code >> 1;
  }
  double bl[4] = {1, 0, 0, 0};
  std::size_t best_face = 0;
  std::int32_t best_a = 0, best_b = 0;
  if (exit_face < 0 || BestTet(p, c, exit_face, bl, &best_face, &best_a, &best_b) < -kRelTol)
    BestTet(p, c, -1, bl, &best_face, &best_a, &best_b);
  // Spread the apex and face-centre weights over the nodes they average.
  const std::int64_t nb0 = cell_node_offsets_[c], nn = cell_node_offsets_[c + 1] - nb0;
  for (std::int64_t k = 0; k < nn; ++k) {
    nodes[k] = cell_nodes_[static_cast<std::size_t>(nb0 + k)];
    w[k] = bl[0] / static_cast<double>(nn);
  }
  auto add = [&](std::int32_t node, double wt) {
    for (std::int64_t k = 0; k < nn; ++k)
      if (nodes[k] == node) {
        w[k] += wt;
        return;
      }
  };
  const std::int64_t fb = mesh_.face_offsets[best_face], fe = mesh_.face_offsets[best_face + 1];
  for (std::int64_t k = fb; k < fe; ++k) add(mesh_.face_nodes[static_cast<std::size_t>(k)], bl[1] / static_cast<double>(fe - fb));
  add(best_a, bl[2]);
  add(best_b, bl[3]);
  *count = static_cast<int>(nn);
}

std::int64_t UnstructuredField::Walk(const Vec3d& p, std::int64_t cell, int steps) const {
  for (int step = 0; step < steps; ++step) {
    const Probe pr = Test(p, cell);
    if (pr.inside) return cell_blanked_[static_cast<std::size_t>(cell)] ? -1 : cell;  // the search decides
    if (pr.exit_face < 0) return -1;
    const std::size_t f = static_cast<std::size_t>(pr.exit_face);
    const std::int64_t next = mesh_.face_cl[f] == cell ? mesh_.face_cr[f] : mesh_.face_cl[f];
    if (next < 0) return -1;  // at the boundary: outside, or a non-convex domain (the search decides)
    cell = next;
  }
  return -1;
}

std::int64_t UnstructuredField::Search(const Vec3d& p) const {
  std::int64_t found = -1;
  tree_.Query(p, [&](std::int32_t id) {
    if (cell_blanked_[static_cast<std::size_t>(id)] || !Test(p, id).inside) return false;
    found = id;
    return true;
  });
  return found;
}

std::int64_t UnstructuredField::Locate(const Vec3d& p_W, FieldHint* hint, std::int64_t* nodes, double* w,
                                       int* count) const {
  std::int64_t cell = -1;
  if (hint->cell >= 0 && hint->cell < mesh_.num_cells) cell = Walk(p_W, hint->cell, kMaxWalkSteps);
  return Settle(p_W, cell, hint, nodes, w, count);
}

std::int64_t UnstructuredField::Settle(const Vec3d& p_W, std::int64_t cell, FieldHint* hint, std::int64_t* nodes,
                                       double* w, int* count) const {
  if (cell < 0) cell = Search(p_W);
  if (cell < 0) return -1;
  hint->block = 0;
  hint->cell = cell;
  if (nodes) Weights(p_W, cell, nodes, w, count);
  return cell;
}

bool UnstructuredField::Sample(const Vec3d& p_W, double t_s, FieldHint* hint, GasSample* out) const {
  std::int64_t cell = -1;
  if (hint->cell >= 0 && hint->cell < mesh_.num_cells) cell = Walk(p_W, hint->cell, kMaxWalkSteps);
  return SampleFrom(p_W, t_s, cell, hint, out);
}

bool UnstructuredField::SampleFrom(const Vec3d& p_W, double t_s, std::int64_t walked, FieldHint* hint,
                                   GasSample* out) const {
  std::int64_t nodes[kMaxCellNodes];
  double w[kMaxCellNodes];
  int count = 0;
  const std::int64_t cell = Settle(p_W, walked, hint, nodes, w, &count);
  if (cell < 0) return false;
  gas_.Blend(t_s, nodes, w, count, out);
  out->cell_size_m = cell_size_m_[static_cast<std::size_t>(cell)];
  return true;
}

void UnstructuredField::SampleFrom(const Vec3d& p, double t_s, std::int64_t cell, FieldHint* hint,
                                   const GasLanes& out, int lane) const {
  GasSample g;
  const bool in = SampleFrom(p, t_s, cell, hint, &g);
  out.Set(lane, in, g);
}

}  // namespace dtraj
#endif  // DTRAJ_GEOMETRY_UNSTRUCTURED_FIELD_SHARED_

HWY_BEFORE_NAMESPACE();
namespace dtraj {

// This target's batch path (a friend of the field: it reads its tables).
template <>
struct UnstructuredFieldLanes<hwy::HWY_NAMESPACE::ScalableTag<double>> {
  using SimdD = HWY_NAMESPACE::SimdD;
  static constexpr int kLaneFaces = UnstructuredField::kLaneFaces, kLaneNodes = UnstructuredField::kLaneNodes;
  static constexpr int kLaneRows = UnstructuredField::kLaneRows;
  using FacePlane = UnstructuredField::FacePlane;

  static void SampleInto(const UnstructuredField& self, const Vec3d& p_W, double t_s, FieldHint* hint,
                         const GasLanes& out, int lane) {
    self.SampleInto(p_W, t_s, hint, out, lane);
  }


// The batch path for one lane group. Each round tests every walking lane
// against its cell's face planes in SIMD (Test's arithmetic, face by face in
// the cell's order): a lane plainly inside is found, one plainly outside
// moves across the face it violates most, as Walk moves; for found lanes
// the same loop finds the face Weights' ray leaves by. The weights (the fan
// tetrahedra of that face, spread over the cell's nodes) and the blend run
// in SIMD too. Lanes that need more (a warped face's slab, the boundary, a
// larger cell, more rounds, the all-faces tetrahedron search) go on where
// they are on the scalar path, which continues exactly as Sample would.
DTRAJ_TARGET_FLATTEN static void SampleGroup(const UnstructuredField& self, const double* x_W, const double* y_W,
                                              const double* z_W, const double* t_s,
                                    FieldHint* hints, const GasLanes& out, int first) {
  using V = SimdD;
  using M = MaskOf<V>;
  constexpr int W = LaneTraits<V>::kWidth;
  constexpr int kRounds = 3;
  const double* cells = self.lane_cells_[0].v;
  const double* planes = &self.face_plane_[0].n.x;
  static_assert(sizeof(FacePlane) == 8 * sizeof(double) && offsetof(FacePlane, mid) == 5 * sizeof(double));
  static_assert(sizeof(Vec3d) == 3 * sizeof(double));
  constexpr double kRow = 8.0 * kLaneRows, kPlane = 8.0;

  // A lane's state: walking (in a batch cell), found, or handed to the scalar path
  // (`resume`: the walk's cell and steps left there; -1: the whole lookup).
  // The cell and the walking flag are kept as the doubles each round loads
  // (cell ids are exact in a double), not converted lane by lane every round.
  std::int64_t resume[W];
  int steps_left[W];
  bool found[W] = {};
  double cell_d[W], walk_d[W];
  bool any = false;
  const Vec3<V> p{LoadLanes<V>(x_W), LoadLanes<V>(y_W), LoadLanes<V>(z_W)};
  double finite_d[W];
  StoreLanes(Select(IsFinite(p.x) && IsFinite(p.y) && IsFinite(p.z), V(1.0), V(0.0)), finite_d);
  for (int l = 0; l < W; ++l) {
    const std::int64_t c = hints[l].cell;
    const bool hinted = c >= 0 && c < self.mesh_.num_cells;
    const bool walking = hinted && finite_d[l] != 0.0 && self.lane_cells_[kLaneRows * static_cast<std::size_t>(c)].v[4] > 0;
    cell_d[l] = walking ? static_cast<double>(c) : 0.0;
    walk_d[l] = walking ? 1.0 : 0.0;
    resume[l] = hinted ? c : -1;
    steps_left[l] = kMaxWalkSteps;
    any = any || walking;
  }
  // kept from the round a lane is found in: its cell, node count, apex, and Weights' exit face
  V cell_f(0.0), nn(1.0), ray_code(-1.0);
  Vec3<V> X_f{V(0.0), V(0.0), V(0.0)}, F_f{V(0.0), V(0.0), V(0.0)};
  M found_m = NoLanes<V>();
  for (int round = 0; round < kRounds && any; ++round) {
    const V cv = LoadLanes<V>(cell_d);
    const M active = LoadLanes<V>(walk_d) > V(0.0);
    V head[8], codes[8];
    LoadRows8(cells, ToIndex(cv * V(kRow)), head);
    LoadRows8(cells, ToIndex(cv * V(kRow) + V(8.0)), codes);
    const Vec3<V> X{head[0], head[1], head[2]};
    const V tol = head[3], nf = head[4];
    // Test, and Weights' ray from the apex through p
    V worst(-1e300), worst_warp(0.0), worst_code(0.0), t_num(1e300), t_den(1.0), exit_code(-1.0);
    Vec3<V> F{V(0.0), V(0.0), V(0.0)};
    M clear = active;
    for (int q = 0; q < kLaneFaces; ++q) {
      const M valid = active && V(static_cast<double>(q)) < nf;
      const V code = Select(valid, codes[q], V(0.0));
      const V face = Floor(code * V(0.5));
      const M rev = code - face - face > V(0.0);
      V fp[8];
      LoadRows8(planes, ToIndex(face * V(kPlane)), fp);
      const Vec3<V> n{fp[0], fp[1], fp[2]};
      const V d = PlaneDistance(n, fp[3], rev, p);
      const M worse = valid && d > worst;
      worst = Select(worse, d, worst), worst_warp = Select(worse, fp[4], worst_warp);
      worst_code = Select(worse, code, worst_code);
      clear = clear && (!valid || d < -fp[4] - tol);
      const V dX = PlaneDistance(n, fp[3], rev, X);
      const M ahead = valid && d > dX;
      const V num = -dX, den = Select(ahead, d - dX, V(1.0));
      const M earlier = ahead && RayMeetsEarlier(num, den, t_num, t_den);
      t_num = Select(earlier, num, t_num), t_den = Select(earlier, den, t_den);
      exit_code = Select(earlier, code, exit_code);
      F = Select(earlier, Vec3<V>{fp[5], fp[6], fp[7]}, F);
    }
    const M in = clear, out_plain = active && !clear && worst > worst_warp + tol;
    cell_f = Select(in, cv, cell_f), nn = Select(in, head[5], nn), ray_code = Select(in, exit_code, ray_code);
    X_f = Select(in, X, X_f), F_f = Select(in, F, F_f);
    found_m = found_m || in;
    if (AllOf(in || !active)) {
      // the usual round with coherent hints: every walking lane is found, none moves
      for (int l = 0; l < W; ++l) found[l] = found[l] || walk_d[l] != 0.0, walk_d[l] = 0.0;
      break;
    }
    double in_d[W], out_d[W], worst_d[W];
    StoreLanes(Select(in, V(1.0), V(0.0)), in_d);
    StoreLanes(Select(out_plain, V(1.0), V(0.0)), out_d);
    StoreLanes(worst_code, worst_d);
    any = false;
    for (int l = 0; l < W; ++l) {
      if (walk_d[l] == 0.0) continue;
      walk_d[l] = 0.0;
      if (in_d[l] != 0.0) {
        found[l] = true;
        continue;
      }
      const std::int64_t cell = static_cast<std::int64_t>(cell_d[l]);
      resume[l] = cell;  // a warped face's slab: Test's tetrahedra decide
      if (out_d[l] == 0.0) continue;
      // Walk's move
      const std::size_t f = static_cast<std::size_t>(static_cast<std::int64_t>(worst_d[l]) >> 1);
      const std::int64_t next = self.mesh_.face_cl[f] == cell ? self.mesh_.face_cr[f] : self.mesh_.face_cl[f];
      --steps_left[l];
      resume[l] = next;  // -1 at the boundary: the search decides
      if (next < 0) continue;
      cell_d[l] = static_cast<double>(next);
      const bool walking = round + 1 < kRounds && self.lane_cells_[kLaneRows * static_cast<std::size_t>(next)].v[4] > 0;
      walk_d[l] = walking ? 1.0 : 0.0;
      any = any || walking;
    }
  }

  // Weights for the found lanes: the fan tetrahedra of the exit face (BestTet
  // on one face), then the spread over the cell's nodes.
  M ok = found_m && ray_code >= V(0.0);  // else BestTet over every face: the scalar Weights
  const V exit_code = Select(ok, ray_code, V(0.0)), face = Floor(exit_code * V(0.5));
  const M rev = exit_code - face - face > V(0.0);
  // the face's node ids, then their positions: transposed rows, not gathers
  V quad[8];
  LoadRows8(self.face_quad_.data(), ToIndex(face * V(4.0)), quad);
  Vec3<V> rel[4];  // the face's nodes relative to the apex
  for (int j = 0; j < 4; ++j) {
    V P[8];
    LoadRows8(self.node_xyz4_.data(), ToIndex(Select(quad[j] >= V(0.0), quad[j], quad[0]) * V(4.0)), P);
    rel[j] = Vec3<V>{P[0], P[1], P[2]} - X_f;
  }
  const M quad4 = quad[3] >= V(0.0);
  const V nfn = Select(quad4, V(4.0), V(3.0));
  const Vec3<V> p_ = p - X_f, f_ = F_f - X_f;
  // FanLambdas' numerators with b x f = -(f x b) and, for a reversed face
  // (a and b swapped), b x a = -(a x b): exact negations, so p . (f x node j)
  // serves two fans and each fan forms a x b once. (A zero may change its
  // sign; no weight does: they are sums from the apex's, which is never -0.)
  V pf[4];
  for (int j = 0; j < 4; ++j) pf[j] = Dot(p_, Cross(f_, rel[j]));
  V best(-1e300), bl[4] = {V(1.0), V(0.0), V(0.0), V(0.0)}, best_a(-1.0), best_b(-1.0);
  for (int t = 0; t < 4; ++t) {
    // fan t: edge node t -> node t + 1 (cyclic) of the face, reversed for its cr
    const M fan = ok && (t < 3 ? !NoLanes<V>() : quad4);
    V na = quad[t], nb, pf_b;
    Vec3<V> B;
    if (t == 2) {
      nb = Select(quad4, quad[3], quad[0]), B = Select(quad4, rel[3], rel[0]), pf_b = Select(quad4, pf[3], pf[0]);
    } else {
      nb = quad[(t + 1) % 4], B = rel[(t + 1) % 4], pf_b = pf[(t + 1) % 4];
    }
    const V sa = na;
    na = Select(rev, nb, na), nb = Select(rev, sa, nb);
    const Vec3<V> ab = Cross(rel[t], B);
    const V vol = Dot(f_, ab), n1 = Dot(p_, ab);
    V l[4];
    M vol_ok = NoLanes<V>();
    const V m = FanLambdasOf(Select(rev, -vol, vol), Select(rev, -n1, n1), Select(rev, -pf[t], -pf_b),
                             Select(rev, pf_b, pf[t]), l, &vol_ok);
    const M better = fan && !(best >= V(0.0)) && vol_ok && m > best;
    best = Select(better, m, best);
    for (int k = 0; k < 4; ++k) bl[k] = Select(better, l[k], bl[k]);
    best_a = Select(better, na, best_a), best_b = Select(better, nb, best_b);
  }
  ok = ok && best >= V(-kRelTol);  // else BestTet over every face, as above
  V cell_nodes[8];
  LoadRows8(cells, ToIndex(cell_f * V(kRow) + V(16.0)), cell_nodes);
  const V w_apex = bl[0] / nn, w_mid = bl[1] / nfn;
  double nodes[kLaneNodes * W], w[kLaneNodes * W];
  for (int k = 0; k < kLaneNodes; ++k) {
    const V id = cell_nodes[k];
    const M on_face = id == quad[0] || id == quad[1] || id == quad[2] || id == quad[3];
    V wk = w_apex;
    wk = Select(on_face, wk + w_mid, wk);
    wk = Select(id == best_a, wk + bl[2], wk);
    wk = Select(id == best_b, wk + bl[3], wk);
    StoreLanes(Select(ok, id, V(0.0)), nodes + k * W);
    StoreLanes(Select(ok, wk, V(0.0)), w + k * W);
  }
  double ok_d[W], nn_d[W];
  StoreLanes(Select(ok, V(1.0), V(0.0)), ok_d);
  StoreLanes(nn, nn_d);
  int count[W];
  for (int l = 0; l < W; ++l) count[l] = ok_d[l] != 0.0 ? static_cast<int>(nn_d[l]) : 0;
  self.gas_.BlendLanes(W, t_s, count, nodes, w, out, first);
  for (int l = 0; l < W; ++l) {
    const Vec3d pl{x_W[l], y_W[l], z_W[l]};
    const std::int64_t cell = static_cast<std::int64_t>(cell_d[l]);
    if (count[l] > 0) {
      hints[l].block = 0;
      hints[l].cell = cell;
      out.at(GasLanes::kCellSize, first + l) = self.cell_size_m_[static_cast<std::size_t>(cell)];
      out.inside[first + l] = true;
    } else if (found[l]) {
      self.SampleFrom(pl, t_s[l], cell, &hints[l], out, first + l);
    } else if (resume[l] >= 0) {
      self.SampleFrom(pl, t_s[l], self.Walk(pl, resume[l], steps_left[l]), &hints[l], out, first + l);
    } else {
      self.SampleFrom(pl, t_s[l], -1, &hints[l], out, first + l);
    }
  }
}
};

namespace HWY_NAMESPACE {
void UnstructuredSampleLanes(const UnstructuredField& self, int n, const double* x_W, const double* y_W,
                             const double* z_W, const double* t_s, FieldHint* hints, const GasLanes& out) {
  using Lanes = UnstructuredFieldLanes<hwy::HWY_NAMESPACE::ScalableTag<double>>;
  constexpr int W = LaneTraits<SimdD>::kWidth;
  int first = 0;
  for (; W > 1 && first + W <= n; first += W)
    Lanes::SampleGroup(self, x_W + first, y_W + first, z_W + first, t_s + first, hints + first, out, first);
  for (int i = first; i < n; ++i) Lanes::SampleInto(self, {x_W[i], y_W[i], z_W[i]}, t_s[i], &hints[i], out, i);
}
}  // namespace HWY_NAMESPACE

}  // namespace dtraj
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace dtraj {

HWY_EXPORT(UnstructuredSampleLanes);

void UnstructuredField::SampleLanes(int n, const double* x_W, const double* y_W, const double* z_W, const double* t_s,
                                    FieldHint* hints, const GasLanes& out) const {
  HWY_DYNAMIC_DISPATCH(UnstructuredSampleLanes)(*this, n, x_W, y_W, z_W, t_s, hints, out);
}

}  // namespace dtraj
#endif  // HWY_ONCE
