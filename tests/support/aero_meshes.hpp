// Closed, outward-oriented meshes for the aero tool tests, triangulated so
// that each is mirror-symmetric under x -> -x, y -> -y and z -> -z (every
// quad is split into four triangles about its centre, caps are fans about
// their centre): a diagonal split would break the mirror symmetry that the
// octant expansion relies on (docs/physics.md §10.1: errors of 0.12 otherwise).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "geometry/triangle_mesh.hpp"
#include "kernel/config.hpp"
#include "kernel/quat.hpp"

namespace dtraj::test {

class MeshBuilder {
 public:
  explicit MeshBuilder(std::string name) { m_.name = std::move(name); }
  int Vertex(const Vec3d& p) {
    m_.vertices.push_back(p);
    return static_cast<int>(m_.vertices.size()) - 1;
  }
  void Tri(int a, int b, int c) { m_.triangles.push_back({a, b, c}); }
  // quad a b c d counter-clockwise from outside: four triangles about its centre
  void Quad(int a, int b, int c, int d) {
    const auto& v = m_.vertices;
    const Vec3d pa = v[a], pb = v[b], pc = v[c], pd = v[d];
    const int o = Vertex({(pa.x + pb.x + pc.x + pd.x) / 4, (pa.y + pb.y + pc.y + pd.y) / 4,
                          (pa.z + pb.z + pc.z + pd.z) / 4});
    Tri(a, b, o);
    Tri(b, c, o);
    Tri(c, d, o);
    Tri(d, a, o);
  }
  TriangleMesh Take() { return std::move(m_); }

 private:
  TriangleMesh m_;
};

// Box of size lx x ly x lz centred on the origin.
inline TriangleMesh SymmetricBox(double lx, double ly, double lz, const char* name = "box") {
  MeshBuilder b(name);
  int v[8];
  for (int k = 0; k < 8; ++k) {
    v[k] = b.Vertex({(k & 1 ? 0.5 : -0.5) * lx, (k & 2 ? 0.5 : -0.5) * ly, (k & 4 ? 0.5 : -0.5) * lz});
  }
  const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : q) b.Quad(v[f[0]], v[f[1]], v[f[2]], v[f[3]]);
  return b.Take();
}

// Cylinder of radius r and length l about the x axis, centred on the origin,
// n facets around (n divisible by 4 keeps the y and z mirrors).
inline TriangleMesh SymmetricCylinder(double r, double l, int n, const char* name = "cylinder") {
  MeshBuilder b(name);
  std::vector<int> front, back;
  for (int k = 0; k < n; ++k) {
    const double phi = 2.0 * kPi * k / n;
    // cos/sin of multiples of 90 deg exactly, so the ring is mirror-exact
    double c = std::cos(phi), s = std::sin(phi);
    if (4 * k % n == 0) {
      const int q = 4 * k / n;
      c = q == 0 ? 1 : q == 2 ? -1 : 0;
      s = q == 1 ? 1 : q == 3 ? -1 : 0;
    }
    back.push_back(b.Vertex({-0.5 * l, r * c, r * s}));
    front.push_back(b.Vertex({0.5 * l, r * c, r * s}));
  }
  const int cf = b.Vertex({0.5 * l, 0, 0}), cb = b.Vertex({-0.5 * l, 0, 0});
  for (int k = 0; k < n; ++k) {
    const int k1 = (k + 1) % n;
    b.Quad(back[k], back[k1], front[k1], front[k]);  // outward: (phi, x) order
    b.Tri(cf, front[k], front[k1]);
    b.Tri(cb, back[k1], back[k]);
  }
  return b.Take();
}

// Icosphere of radius r: icosahedron subdivided `levels` times (20 * 4^levels facets).
inline TriangleMesh Icosphere(double r, int levels) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                          {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<std::int32_t, 3>> f = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11},
                                               {1, 5, 9}, {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                               {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8}, {3, 8, 9},
                                               {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  auto unit = [&](Vec3d p) {
    const double n = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    return Vec3d{p.x / n, p.y / n, p.z / n};
  };
  for (Vec3d& p : v) p = unit(p);
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto m = [&](int a, int b) {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back(unit({(v[a].x + v[b].x) / 2, (v[a].y + v[b].y) / 2, (v[a].z + v[b].z) / 2}));
      return mid[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<std::array<std::int32_t, 3>> g;
    for (const auto& tri : f) {
      const int a = m(tri[0], tri[1]), b = m(tri[1], tri[2]), c = m(tri[2], tri[0]);
      g.push_back({tri[0], a, c});
      g.push_back({tri[1], b, a});
      g.push_back({tri[2], c, b});
      g.push_back({a, b, c});
    }
    f = std::move(g);
  }
  TriangleMesh mesh;
  mesh.name = "sphere";
  for (const Vec3d& p : v) mesh.vertices.push_back({r * p.x, r * p.y, r * p.z});
  mesh.triangles = f;
  return mesh;
}

// Analytic modified Newtonian loads of a right circular cylinder (radius r, length l,
// axis x, centred on the origin) in the flow direction u: the windward end cap takes
// Cp u_x^2 pi r^2 along its normal at its centre; the lateral surface takes
// Cp (4/3) r l |u_perp| u_perp against the crossflow u_perp = (0, u_y, u_z), at the centre
// (the integral of cos^3 over the windward half). Moments about (x_ref, 0, 0).
inline std::array<double, 6> CylinderCoefs(const Vec3d& u, double cp, double r, double l, double x_ref, double S, double L) {
  Vec3d F{0, 0, 0}, M{0, 0, 0};
  const double cap = kPi * r * r;
  if (u.x != 0.0) {
    const double side = u.x > 0 ? 1.0 : -1.0;
    const Vec3d f{-cp * u.x * u.x * cap * side, 0, 0};
    F = F + f;
    M = M + Cross(Vec3d{side * 0.5 * l - x_ref, 0, 0}, f);
  }
  const double m = std::hypot(u.y, u.z);
  const Vec3d f{0, -cp * 4.0 / 3.0 * r * l * m * u.y, -cp * 4.0 / 3.0 * r * l * m * u.z};
  F = F + f;
  M = M + Cross(Vec3d{-x_ref, 0, 0}, f);
  return {F.x / S, F.y / S, F.z / S, M.x / (S * L), M.y / (S * L), M.z / (S * L)};
}

}  // namespace dtraj::test
