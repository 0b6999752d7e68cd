#include "geometry/unstructured_field.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dtraj {

namespace {

// A point this far (relative to the cell size) outside a fan plane still
// counts as inside: round-off at shared faces.
constexpr double kRelTol = 1e-9;
constexpr int kMaxWalkSteps = 1000;


}  // namespace

UnstructuredField::UnstructuredField(PolyMesh mesh, GasSnapshots gas) : mesh_(std::move(mesh)), gas_(std::move(gas)) {
  const std::size_t nc = static_cast<std::size_t>(mesh_.num_cells), nf = mesh_.num_faces();
  if (nc == 0) throw std::invalid_argument("unstructured field without cells");
  if (gas_.num_snapshots() == 0) throw std::invalid_argument("unstructured field without a solution");
  if (gas_.num_nodes() != mesh_.num_nodes())
    throw std::invalid_argument("gas state has " + std::to_string(gas_.num_nodes()) + " nodes, the mesh " +
                                std::to_string(mesh_.num_nodes()));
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
  face_mid_W_.resize(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    Vec3d c{0, 0, 0};
    const std::int64_t b = mesh_.face_offsets[f], e = mesh_.face_offsets[f + 1];
    for (std::int64_t k = b; k < e; ++k) c = c + mesh_.p_W[static_cast<std::size_t>(mesh_.face_nodes[static_cast<std::size_t>(k)])];
    face_mid_W_[f] = c * (1.0 / static_cast<double>(e - b));
  }
  face_plane_.resize(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    const Vec3d A = FaceAreaVector(mesh_, f);
    const double area = Norm(A);
    FacePlane& fp = face_plane_[f];
    fp.n = area > 0 ? A * (1.0 / area) : Vec3d{0, 0, 0};
    fp.offset = Dot(fp.n, face_mid_W_[f]);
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
  tree_ = BoxTree(std::move(boxes));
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
        const Vec3d f_ = F - X, a_ = A - X, b_ = B - X;
        const Vec3d ab = Cross(a_, b_);
        const double V = Dot(f_, ab);
        if (!(V > 0)) return;
        const double inv = 1.0 / V;
        const double l1 = Dot(p_, ab) * inv, l2 = Dot(p_, Cross(b_, f_)) * inv, l3 = Dot(p_, Cross(f_, a_)) * inv;
        const double l0 = 1.0 - l1 - l2 - l3;
        const double m = std::min({l0, l1, l2, l3});
        if (m > best) {
          best = m;
          lambda[0] = l0, lambda[1] = l1, lambda[2] = l2, lambda[3] = l3;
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
    double d = Dot(fp.n, p) - fp.offset;
    if (code & 1) d = -d;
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
  std::int64_t exit_face = -1;
  double t_min = 1e300;
  for (std::int64_t q = cell_face_offsets_[c]; q < cell_face_offsets_[c + 1]; ++q) {
    const std::int64_t code = cell_faces_[static_cast<std::size_t>(q)];
    const FacePlane& fp = face_plane_[static_cast<std::size_t>(code >> 1)];
    const double sign = (code & 1) ? -1.0 : 1.0;
    const double dX = sign * (Dot(fp.n, X) - fp.offset), dp = sign * (Dot(fp.n, p) - fp.offset);
    if (dp > dX) {
      const double t = -dX / (dp - dX);
      if (t < t_min) t_min = t, exit_face = code >> 1;
    }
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

std::int64_t UnstructuredField::Walk(const Vec3d& p, std::int64_t cell) const {
  for (int step = 0; step < kMaxWalkSteps; ++step) {
    const Probe pr = Test(p, cell);
    if (pr.inside) return cell;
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
    if (!Test(p, id).inside) return false;
    found = id;
    return true;
  });
  return found;
}

std::int64_t UnstructuredField::Locate(const Vec3d& p_W, FieldHint* hint, std::int64_t* nodes, double* w,
                                       int* count) const {
  std::int64_t cell = -1;
  if (hint->cell >= 0 && hint->cell < mesh_.num_cells) cell = Walk(p_W, hint->cell);
  if (cell < 0) cell = Search(p_W);
  if (cell < 0) return -1;
  hint->block = 0;
  hint->cell = cell;
  if (nodes) Weights(p_W, cell, nodes, w, count);
  return cell;
}

bool UnstructuredField::Sample(const Vec3d& p_W, double t_s, FieldHint* hint, GasSample* out) const {
  std::int64_t nodes[kMaxCellNodes];
  double w[kMaxCellNodes];
  int count = 0;
  const std::int64_t cell = Locate(p_W, hint, nodes, w, &count);
  if (cell < 0) return false;
  gas_.Blend(t_s, nodes, w, count, out);
  out->cell_size_m = cell_size_m_[static_cast<std::size_t>(cell)];
  return true;
}

void UnstructuredField::SampleLanes(int n, const double* x_W, const double* y_W, const double* z_W, const double* t_s,
                                    FieldHint* hints, GasSample* out, bool* inside) const {
  for (int i = 0; i < n; ++i)
    inside[i] = UnstructuredField::Sample({x_W[i], y_W[i], z_W[i]}, t_s[i], &hints[i], &out[i]);
}

}  // namespace dtraj
