#include "geometry/poly_mesh.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace dtraj {

Vec3d FaceAreaVector(const PolyMesh& m, std::size_t f, Vec3d* centroid_W) {
  const std::int64_t b = m.face_offsets[f], e = m.face_offsets[f + 1];
  Vec3d c{0, 0, 0};
  for (std::int64_t k = b; k < e; ++k) c = c + m.p_W[m.face_nodes[k]];
  c = c * (1.0 / static_cast<double>(e - b));
  Vec3d A{0, 0, 0};
  for (std::int64_t k = b; k < e; ++k) {
    const Vec3d& p0 = m.p_W[m.face_nodes[k]];
    const Vec3d& p1 = m.p_W[m.face_nodes[k + 1 < e ? k + 1 : b]];
    A = A + Cross(p0 - c, p1 - c) * 0.5;
  }
  if (centroid_W) *centroid_W = c;
  return A;
}

CellMetrics ComputeCellMetrics(const PolyMesh& m) {
  const std::size_t nc = static_cast<std::size_t>(m.num_cells);
  std::vector<Vec3d> sum_A(nc, Vec3d{0, 0, 0});
  std::vector<double> sum_abs(nc, 0.0);
  CellMetrics out;
  out.volume_m3.assign(nc, 0.0);
  out.closure.assign(nc, 0.0);
  for (std::size_t f = 0; f < m.num_faces(); ++f) {
    Vec3d c;
    const Vec3d A = FaceAreaVector(m, f, &c);
    const double vol = Dot(c, A) / 3.0, area = Norm(A);
    const std::size_t l = static_cast<std::size_t>(m.face_cl[f]);
    sum_A[l] = sum_A[l] + A;
    sum_abs[l] += area;
    out.volume_m3[l] += vol;
    if (m.face_cr[f] >= 0) {
      const std::size_t r = static_cast<std::size_t>(m.face_cr[f]);
      sum_A[r] = sum_A[r] - A;
      sum_abs[r] += area;
      out.volume_m3[r] -= vol;
    }
  }
  for (std::size_t c = 0; c < nc; ++c) out.closure[c] = sum_abs[c] > 0 ? Norm(sum_A[c]) / sum_abs[c] : 0.0;
  return out;
}

std::vector<std::uint8_t> BlankedCells(const PolyMesh& m, const std::vector<std::uint8_t>& node_iblank) {
  const std::size_t nc = static_cast<std::size_t>(m.num_cells);
  if (node_iblank.empty()) return std::vector<std::uint8_t>(nc, 0);
  if (node_iblank.size() != m.num_nodes())
    throw std::invalid_argument("iblank has " + std::to_string(node_iblank.size()) + " values, the mesh " +
                                std::to_string(m.num_nodes()) + " nodes");
  // Every node of a cell is on one of its faces: a face with a live node
  // (iblank < 2) keeps both of its cells.
  std::vector<std::uint8_t> blanked(nc, 1);
  for (std::size_t f = 0; f < m.num_faces(); ++f) {
    bool live = false;
    for (std::int64_t k = m.face_offsets[f]; k < m.face_offsets[f + 1] && !live; ++k)
      live = node_iblank[static_cast<std::size_t>(m.face_nodes[static_cast<std::size_t>(k)])] < kLociBlankedIblank;
    if (!live) continue;
    blanked[static_cast<std::size_t>(m.face_cl[f])] = 0;
    if (m.face_cr[f] >= 0) blanked[static_cast<std::size_t>(m.face_cr[f])] = 0;
  }
  return blanked;
}

}  // namespace dtraj
