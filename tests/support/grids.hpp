// Grids built in memory for the field tests: distorted curvilinear blocks,
// unstructured meshes of every cell shape assembled from element node lists
// (faces matched and oriented as in a .vog, docs/field_formats.md §2.1), and analytic
// gas states sampled at their nodes.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <vector>

#include "geometry/gas_nodes.hpp"
#include "geometry/poly_mesh.hpp"
#include "geometry/structured_grid.hpp"

namespace dtraj::test {

// A smooth, non-affine distortion of the unit lattice (cell faces are
// curved and quads non-planar), so that no test passes by being affine.
inline Vec3d Distort(double x, double y, double z) {
  return {x + 0.08 * std::sin(2.1 * y + 0.7 * z), y + 0.07 * std::sin(1.7 * x + 1.3 * z) + 0.05 * x * z,
          z + 0.06 * std::sin(1.9 * x + 1.1 * y)};
}

// The distortion applied to a lattice of size ~2 scale.
inline Vec3d Distort(const Vec3d& x, double scale) { return Distort(x.x / scale, x.y / scale, x.z / scale) * scale; }

// Nodes ni x nj x nk with spacing h from `origin`, distorted at `scale`.
inline StructuredBlock DistortedBlock(int ni, int nj, int nk, double h, Vec3d origin = {0, 0, 0}, double scale = 1) {
  StructuredBlock b;
  b.ni = ni, b.nj = nj, b.nk = nk;
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        b.p_W.push_back(origin + Distort(Vec3d{i * h, j * h, k * h}, scale));
      }
  return b;
}

// An affine gas state: every variable linear in x, so interpolation must
// reproduce it exactly.
struct LinearGas {
  Vec3d v0{10, -3, 2};
  std::array<Vec3d, 3> grad_v{{{1.5, -0.5, 0.25}, {0.3, 2.0, -1.0}, {-0.7, 0.4, 0.9}}};  // rows: d v_i / d x
  double rho0 = 1.2, p0 = 101325, T0 = 288, a0 = 340;
  Vec3d grad_rho{0.01, -0.02, 0.03}, grad_p{120, -80, 45}, grad_T{1.5, 0.5, -2.0}, grad_a{0.2, -0.1, 0.3};

  Vec3d V(const Vec3d& x) const {
    return {v0.x + Dot(grad_v[0], x), v0.y + Dot(grad_v[1], x), v0.z + Dot(grad_v[2], x)};
  }
  double Rho(const Vec3d& x) const { return rho0 + Dot(grad_rho, x); }
  double P(const Vec3d& x) const { return p0 + Dot(grad_p, x); }
  double T(const Vec3d& x) const { return T0 + Dot(grad_T, x); }
  double A(const Vec3d& x) const { return a0 + Dot(grad_a, x); }

  // Largest deviation of an interpolated sample at x (pressure relative to p0).
  template <class Sample>
  double Error(const Sample& g, const Vec3d& x) const {
    const Vec3d v = V(x);
    return std::max({std::abs(g.v_air_W.x - v.x), std::abs(g.v_air_W.y - v.y), std::abs(g.v_air_W.z - v.z),
                     std::abs(g.rho_kgpm3 - Rho(x)), std::abs(g.p_Pa - P(x)) / p0, std::abs(g.T_K - T(x)),
                     std::abs(g.a_mps - A(x))});
  }

  NodalGas At(const std::vector<Vec3d>& nodes) const {
    NodalGas g;
    g.Resize(nodes.size());
    for (std::size_t n = 0; n < nodes.size(); ++n) {
      const Vec3d v = V(nodes[n]);
      g.rho_kgpm3[n] = Rho(nodes[n]);
      g.p_Pa[n] = P(nodes[n]);
      g.T_K[n] = T(nodes[n]);
      g.a_mps[n] = A(nodes[n]);
      g.vx_mps[n] = v.x, g.vy_mps[n] = v.y, g.vz_mps[n] = v.z;
    }
    return g;
  }
};

// A uniform gas state.
inline NodalGas UniformGas(std::size_t n, double rho, double p, double T, double a, Vec3d v) {
  NodalGas g;
  g.Resize(n);
  std::fill(g.rho_kgpm3.begin(), g.rho_kgpm3.end(), rho);
  std::fill(g.p_Pa.begin(), g.p_Pa.end(), p);
  std::fill(g.T_K.begin(), g.T_K.end(), T);
  std::fill(g.a_mps.begin(), g.a_mps.end(), a);
  std::fill(g.vx_mps.begin(), g.vx_mps.end(), v.x);
  std::fill(g.vy_mps.begin(), g.vy_mps.end(), v.y);
  std::fill(g.vz_mps.begin(), g.vz_mps.end(), v.z);
  return g;
}

// --- unstructured meshes from elements -----------------------------------

enum class Shape { kTet, kPyramid, kPrism, kHex };

struct Element {
  Shape shape;
  std::vector<int> nodes;  // Loci/VTK order (docs/field_formats.md §2.3): tet (0,1,2) toward 3, pyramid base toward apex,
                           // prism (0,1,2) toward (3,4,5), hex 0-3 toward 4-7
};

// Outward faces of each shape, as local node lists.
inline std::vector<std::vector<int>> OutwardFaces(Shape s) {
  switch (s) {
    case Shape::kTet: return {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
    case Shape::kPyramid: return {{0, 3, 2, 1}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
    case Shape::kPrism: return {{0, 2, 1}, {3, 4, 5}, {0, 1, 4, 3}, {1, 2, 5, 4}, {2, 0, 3, 5}};
    case Shape::kHex: return {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  }
  return {};
}

// Faces shared by two elements become interior faces oriented out of the
// first (cl) into the second (cr); the rest are boundary faces with tag
// boundary_tag(face centroid).
inline PolyMesh BuildPolyMesh(std::vector<Vec3d> nodes, const std::vector<Element>& elements,
                              const std::function<int(const Vec3d&)>& boundary_tag = [](const Vec3d&) { return 1; }) {
  PolyMesh m;
  m.p_W = std::move(nodes);
  m.num_cells = static_cast<std::int32_t>(elements.size());
  std::map<std::vector<int>, std::size_t> by_key;
  std::vector<std::vector<int>> faces;
  for (std::size_t e = 0; e < elements.size(); ++e) {
    for (const auto& local : OutwardFaces(elements[e].shape)) {
      std::vector<int> f;
      for (int l : local) f.push_back(elements[e].nodes[static_cast<std::size_t>(l)]);
      std::vector<int> key = f;
      std::sort(key.begin(), key.end());
      auto it = by_key.find(key);
      if (it != by_key.end()) {
        m.face_cr[it->second] = static_cast<std::int32_t>(e);
        by_key.erase(it);
        continue;
      }
      by_key[key] = faces.size();
      faces.push_back(f);
      m.face_cl.push_back(static_cast<std::int32_t>(e));
      m.face_cr.push_back(-1);
    }
  }
  m.face_offsets.push_back(0);
  for (std::size_t f = 0; f < faces.size(); ++f) {
    Vec3d c{0, 0, 0};
    for (int n : faces[f]) {
      m.face_nodes.push_back(n);
      c = c + m.p_W[static_cast<std::size_t>(n)];
    }
    m.face_offsets.push_back(static_cast<std::int64_t>(m.face_nodes.size()));
    if (m.face_cr[f] < 0) m.face_cr[f] = -boundary_tag(c * (1.0 / static_cast<double>(faces[f].size())));
  }
  return m;
}

// A distorted lattice of n^3 cubes of size h with every cell shape:
// columns with i + j even are split into two prisms each; the others hold
// hexahedra (k even) or six pyramids about a centre node (k odd), distorted
// at `scale`. With
// `tets`, every cube is instead split into six tetrahedra (Kuhn).
inline PolyMesh MixedMesh(int n, double h, bool tets = false, double scale = 1) {
  std::vector<Vec3d> nodes;
  auto id = [n](int i, int j, int k) { return i + (n + 1) * (j + (n + 1) * k); };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) nodes.push_back(Distort(Vec3d{i * h, j * h, k * h}, scale));
  std::vector<Element> elements;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int c[8] = {id(i, j, k),         id(i + 1, j, k),         id(i + 1, j + 1, k),     id(i, j + 1, k),
                          id(i, j, k + 1),     id(i + 1, j, k + 1),     id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)};
        if (tets) {
          // Paths 0 -> 6 along the three axes in each order; bits x=1, y=2, z=4.
          const int vtk_of_bits[8] = {0, 1, 3, 2, 4, 5, 7, 6};
          const int axes[6][3] = {{1, 2, 4}, {1, 4, 2}, {2, 1, 4}, {2, 4, 1}, {4, 1, 2}, {4, 2, 1}};
          for (const auto& a : axes) {
            std::vector<int> t = {c[0], c[vtk_of_bits[a[0]]], c[vtk_of_bits[a[0] | a[1]]], c[6]};
            const Vec3d& p0 = nodes[static_cast<std::size_t>(t[0])];
            const double vol = Dot(Cross(nodes[static_cast<std::size_t>(t[1])] - p0, nodes[static_cast<std::size_t>(t[2])] - p0),
                                   nodes[static_cast<std::size_t>(t[3])] - p0);
            if (vol < 0) std::swap(t[1], t[2]);
            elements.push_back({Shape::kTet, t});
          }
        } else if ((i + j) % 2 == 0) {
          elements.push_back({Shape::kPrism, {c[0], c[1], c[2], c[4], c[5], c[6]}});
          elements.push_back({Shape::kPrism, {c[0], c[2], c[3], c[4], c[6], c[7]}});
        } else if (k % 2 == 0) {
          elements.push_back({Shape::kHex, {c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]}});
        } else {
          Vec3d mid{0, 0, 0};
          for (int q : c) mid = mid + nodes[static_cast<std::size_t>(q)];
          nodes.push_back(mid * 0.125);
          const int apex = static_cast<int>(nodes.size()) - 1;
          for (const auto& f : OutwardFaces(Shape::kHex)) {
            // base toward the apex = the outward face reversed
            elements.push_back({Shape::kPyramid, {c[f[3]], c[f[2]], c[f[1]], c[f[0]], apex}});
          }
        }
      }
  return BuildPolyMesh(std::move(nodes), elements);
}

}  // namespace dtraj::test
