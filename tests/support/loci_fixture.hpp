// Writers for Loci test fixtures (docs/field_formats.md §2.1, §2.2): .vog grids
// with the cluster encoder (the inverse of io/loci_vog.cpp's decoder), the
// files of an output/ directory (r t pg a v stores in float32 or float64,
// Pambient_par, grid_pos, grid_iblank, timestep_txt, topo_file), and small conforming
// meshes: a single tet, a hex box, and a mixed-shape block with every shape.
//
// Header-only; the including test binary must link HDF5::HDF5 (io_tests does)
// because io/hdf5_util.hpp includes <hdf5.h>.
#pragma once

#include <hdf5.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "geometry/gas_nodes.hpp"
#include "geometry/poly_mesh.hpp"
#include "io/hdf5_util.hpp"

namespace dtraj::test::loci {

// --- meshes -----------------------------------------------------------------------

// A cell as its faces, each listed with its right-hand normal pointing out of the cell.
using CellFaceList = std::vector<std::vector<std::int32_t>>;

// Outward faces of the standard shapes, node orders as in the Loci topo file (§2.3):
// tet (0,1,2) normal toward 3; pyramid base 0-3 normal toward apex 4; prism (0,1,2)
// normal toward (3,4,5), i+3 above i; hex 0-3 normal toward 4-7, i+4 above i.
inline CellFaceList TetFaces(std::array<std::int32_t, 4> n) {
  return {{n[0], n[2], n[1]}, {n[0], n[1], n[3]}, {n[1], n[2], n[3]}, {n[2], n[0], n[3]}};
}
inline CellFaceList PyramidFaces(std::array<std::int32_t, 5> n) {
  return {{n[0], n[3], n[2], n[1]}, {n[0], n[1], n[4]}, {n[1], n[2], n[4]}, {n[2], n[3], n[4]}, {n[3], n[0], n[4]}};
}
inline CellFaceList PrismFaces(std::array<std::int32_t, 6> n) {
  return {{n[0], n[2], n[1]},       {n[3], n[4], n[5]},       {n[0], n[1], n[4], n[3]},
          {n[1], n[2], n[5], n[4]}, {n[2], n[0], n[3], n[5]}};
}
inline CellFaceList HexFaces(std::array<std::int32_t, 8> n) {
  return {{n[0], n[3], n[2], n[1]}, {n[4], n[5], n[6], n[7]}, {n[0], n[1], n[5], n[4]},
          {n[1], n[2], n[6], n[5]}, {n[2], n[3], n[7], n[6]}, {n[3], n[0], n[4], n[7]}};
}

// Builds a PolyMesh from cells given by outward faces: a face met by two cells
// (same node set) is interior with cl = the first cell, stored in its order; a
// face met once is a boundary face with cr = -tag_of(face centroid) (tag >= 1).
inline PolyMesh BuildMesh(std::vector<Vec3d> nodes, const std::vector<CellFaceList>& cells,
                          const std::function<std::int32_t(const Vec3d&)>& tag_of) {
  PolyMesh m;
  m.p_W = std::move(nodes);
  m.num_cells = static_cast<std::int32_t>(cells.size());
  m.face_offsets.assign(1, 0);
  std::map<std::vector<std::int32_t>, std::size_t> seen;
  for (std::size_t c = 0; c < cells.size(); ++c) {
    for (const std::vector<std::int32_t>& face : cells[c]) {
      std::vector<std::int32_t> key = face;
      std::sort(key.begin(), key.end());
      const auto it = seen.find(key);
      if (it != seen.end()) {
        if (m.face_cr[it->second] != std::numeric_limits<std::int32_t>::min()) {
          throw std::logic_error("BuildMesh: a face shared by more than two cells");
        }
        m.face_cr[it->second] = static_cast<std::int32_t>(c);
        continue;
      }
      seen.emplace(std::move(key), m.face_cl.size());
      m.face_nodes.insert(m.face_nodes.end(), face.begin(), face.end());
      m.face_offsets.push_back(static_cast<std::int64_t>(m.face_nodes.size()));
      m.face_cl.push_back(static_cast<std::int32_t>(c));
      m.face_cr.push_back(std::numeric_limits<std::int32_t>::min());  // unmatched so far
    }
  }
  for (std::size_t f = 0; f < m.num_faces(); ++f) {
    if (m.face_cr[f] != std::numeric_limits<std::int32_t>::min()) continue;
    Vec3d c{0, 0, 0};
    const std::int64_t b = m.face_offsets[f], e = m.face_offsets[f + 1];
    for (std::int64_t k = b; k < e; ++k) c = c + m.p_W[static_cast<std::size_t>(m.face_nodes[k])];
    m.face_cr[f] = -tag_of(c * (1.0 / static_cast<double>(e - b)));
  }
  return m;
}

// Tags of an axis-aligned box [lo, hi]: x- 1, x+ 2, y- 3, y+ 4, z- 5, z+ 6.
inline std::function<std::int32_t(const Vec3d&)> BoxSideTags(Vec3d lo, Vec3d hi) {
  return [lo, hi](const Vec3d& c) -> std::int32_t {
    const double tol = 1e-9 * (1 + std::abs(hi.x - lo.x) + std::abs(hi.y - lo.y) + std::abs(hi.z - lo.z));
    if (std::abs(c.x - lo.x) < tol) return 1;
    if (std::abs(c.x - hi.x) < tol) return 2;
    if (std::abs(c.y - lo.y) < tol) return 3;
    if (std::abs(c.y - hi.y) < tol) return 4;
    if (std::abs(c.z - lo.z) < tol) return 5;
    if (std::abs(c.z - hi.z) < tol) return 6;
    throw std::logic_error("BoxSideTags: a boundary face not on the box");
  };
}

// One tet (0,0,0) (1,0,0) (0,1,0) (0,0,1); its four faces carry tags 1..4 in face order.
inline PolyMesh SingleTet() {
  int next = 0;
  return BuildMesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {TetFaces({0, 1, 2, 3})},
                   [&next](const Vec3d&) { return ++next; });
}

// nx*ny*nz hexes filling [lo, hi]; node (i,j,k) = i + (nx+1)(j + (ny+1)k); tags BoxSideTags.
inline PolyMesh HexBox(int nx, int ny, int nz, Vec3d lo = {0, 0, 0}, Vec3d hi = {1, 1, 1}) {
  std::vector<Vec3d> nodes;
  for (int k = 0; k <= nz; ++k) {
    for (int j = 0; j <= ny; ++j) {
      for (int i = 0; i <= nx; ++i) {
        nodes.push_back({lo.x + (hi.x - lo.x) * i / nx, lo.y + (hi.y - lo.y) * j / ny, lo.z + (hi.z - lo.z) * k / nz});
      }
    }
  }
  auto id = [&](int i, int j, int k) { return static_cast<std::int32_t>(i + (nx + 1) * (j + (ny + 1) * k)); };
  std::vector<CellFaceList> cells;
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        cells.push_back(HexFaces({id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k),
                                  id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)}));
      }
    }
  }
  return BuildMesh(std::move(nodes), cells, BoxSideTags(lo, hi));
}

// A conforming block [0,2]x[0,2]x[0,1] (volume 4) with every cell shape:
//   [0,1]x[0,1]: 1 hex (cell 0);
//   [1,2]x[0,1]: 2 prisms split along the diagonal (1,0)-(2,1) (cells 1, 2);
//   [0,1]x[1,2]: 6 pyramids on the cube faces with apex at (0.5,1.5,0.5), the one on
//                y = 2 split into 2 tets along its base diagonal (5 pyramids, 2 tets: cells 3-9);
//   [1,2]x[1,2]: 1 general cell whose y = 2 and z = 1 faces are pentagons through an extra
//                node at (1.5,2,1) (cell 10).
// Tags BoxSideTags({0,0,0},{2,2,1}). Nodes 0-17: (i,j,k) = i + 3(j + 3k), i,j in 0..2,
// k in 0..1; 18 the apex; 19 the extra node.
inline PolyMesh MixedShapes() {
  std::vector<Vec3d> nodes;
  for (int k = 0; k <= 1; ++k) {
    for (int j = 0; j <= 2; ++j) {
      for (int i = 0; i <= 2; ++i) nodes.push_back({double(i), double(j), double(k)});
    }
  }
  nodes.push_back({0.5, 1.5, 0.5});  // 18
  nodes.push_back({1.5, 2.0, 1.0});  // 19
  auto n = [](int i, int j, int k) { return static_cast<std::int32_t>(i + 3 * (j + 3 * k)); };
  std::vector<CellFaceList> cells;
  cells.push_back(HexFaces({n(0, 0, 0), n(1, 0, 0), n(1, 1, 0), n(0, 1, 0), n(0, 0, 1), n(1, 0, 1), n(1, 1, 1),
                            n(0, 1, 1)}));
  cells.push_back(PrismFaces({n(1, 0, 0), n(2, 0, 0), n(2, 1, 0), n(1, 0, 1), n(2, 0, 1), n(2, 1, 1)}));
  cells.push_back(PrismFaces({n(1, 0, 0), n(2, 1, 0), n(1, 1, 0), n(1, 0, 1), n(2, 1, 1), n(1, 1, 1)}));
  // the cube [0,1]x[1,2]x[0,1]: corners c0..c7 as a hex, pyramids on its faces (base outward
  // normal = the cube face's outward normal reversed, i.e. toward the apex)
  const std::array<std::int32_t, 8> c = {n(0, 1, 0), n(1, 1, 0), n(1, 2, 0), n(0, 2, 0),
                                         n(0, 1, 1), n(1, 1, 1), n(1, 2, 1), n(0, 2, 1)};
  const std::int32_t apex = 18;
  for (const std::vector<std::int32_t>& f : HexFaces(c)) {
    // f is outward for the cube; the pyramid base (0,1,2,3) must point toward the apex
    const std::array<std::int32_t, 4> base = {f[0], f[3], f[2], f[1]};
    const bool top_y = f == std::vector<std::int32_t>{c[2], c[3], c[7], c[6]};  // the y = 2 face
    if (!top_y) {
      cells.push_back(PyramidFaces({base[0], base[1], base[2], base[3], apex}));
    } else {
      // split along base[0]-base[2]: tets (b0,b1,b2,apex) and (b0,b2,b3,apex)
      cells.push_back(TetFaces({base[0], base[1], base[2], apex}));
      cells.push_back(TetFaces({base[0], base[2], base[3], apex}));
    }
  }
  // general cell on [1,2]x[1,2]x[0,1]
  const std::int32_t a = n(1, 1, 0), b = n(2, 1, 0), cc = n(2, 2, 0), d = n(1, 2, 0);
  const std::int32_t e = n(1, 1, 1), f = n(2, 1, 1), g = n(2, 2, 1), h = n(1, 2, 1), mid = 19;
  cells.push_back({{a, d, cc, b},             // z = 0
                   {e, f, g, mid, h},         // z = 1 (pentagon)
                   {a, b, f, e},              // y = 1
                   {b, cc, g, f},             // x = 2
                   {cc, d, h, mid, g},        // y = 2 (pentagon)
                   {d, a, e, h}});            // x = 1
  return BuildMesh(std::move(nodes), cells, BoxSideTags({0, 0, 0}, {2, 2, 1}));
}

// --- cluster encoder (inverse of §2.1) ----------------------------------------------

inline void PutUnsigned(std::vector<std::uint8_t>* out, std::uint64_t v) {
  do {
    std::uint8_t b = static_cast<std::uint8_t>(v & 0x7Fu);
    v >>= 7;
    if (v) b |= 0x80u;
    out->push_back(b);
  } while (v);
}
inline void PutSigned(std::vector<std::uint8_t>* out, std::int64_t v) {
  std::uint64_t mag = v < 0 ? 0 - static_cast<std::uint64_t>(v) : static_cast<std::uint64_t>(v);
  std::uint8_t b = static_cast<std::uint8_t>(mag & 0x3Fu);
  if (v < 0) b |= 0x40u;
  mag >>= 6;
  if (mag) b |= 0x80u;
  out->push_back(b);
  if (mag) PutUnsigned(out, mag);
}
// n:u8 (256 -> 0), first:svarint, deltas:uvarint; `t` ascending
inline void PutTable(std::vector<std::uint8_t>* out, const std::vector<std::int64_t>& t) {
  out->push_back(static_cast<std::uint8_t>(t.size() & 0xFFu));
  PutSigned(out, t[0]);
  for (std::size_t i = 1; i < t.size(); ++i) PutUnsigned(out, static_cast<std::uint64_t>(t[i] - t[i - 1]));
}

// Encodes the faces in mesh order. A cluster takes consecutive faces while their node
// counts do not decrease (so the Loci writer's sort by node count keeps the order), it
// references <= 256 nodes and <= 256 cells, and it stays under 65535 bytes; runs of one
// node count hold <= 255 faces. Decoding gives back the mesh's faces in order.
inline std::vector<std::vector<std::uint8_t>> EncodeClusters(const PolyMesh& m) {
  std::vector<std::vector<std::uint8_t>> clusters;
  const std::size_t nf = m.num_faces();
  constexpr std::size_t kFaceBytes = 65535 - 2 * (1 + 10 + 255 * 10) - 1;
  std::size_t f = 0;
  while (f < nf) {
    std::vector<std::int64_t> nodes, cells;
    auto add = [](std::vector<std::int64_t>& set, std::int64_t v) {
      const auto it = std::lower_bound(set.begin(), set.end(), v);
      if (it == set.end() || *it != v) set.insert(it, v);
    };
    std::size_t end = f, face_bytes = 0;
    for (; end < nf; ++end) {
      const std::int64_t b = m.face_offsets[end], e = m.face_offsets[end + 1];
      const std::size_t sz = static_cast<std::size_t>(e - b);
      if (sz > 255) throw std::logic_error("EncodeClusters: a face with more than 255 nodes");
      if (end > f && sz < static_cast<std::size_t>(m.face_offsets[end] - m.face_offsets[end - 1])) break;
      std::vector<std::int64_t> n2 = nodes, c2 = cells;
      for (std::int64_t k = b; k < e; ++k) add(n2, m.face_nodes[static_cast<std::size_t>(k)]);
      add(c2, m.face_cl[end]);
      add(c2, m.face_cr[end]);
      if (end > f && (n2.size() > 256 || c2.size() > 256 || face_bytes + sz + 2 + 2 > kFaceBytes)) break;
      nodes = std::move(n2);
      cells = std::move(c2);
      face_bytes += sz + 2 + 2;  // a face plus, at worst, a run header
    }
    auto local = [](const std::vector<std::int64_t>& set, std::int64_t v) {
      return static_cast<std::uint8_t>(std::lower_bound(set.begin(), set.end(), v) - set.begin());
    };
    std::vector<std::uint8_t> out;
    std::size_t i = f;
    while (i < end) {
      const std::size_t sz = static_cast<std::size_t>(m.face_offsets[i + 1] - m.face_offsets[i]);
      std::size_t j = i;
      while (j < end && j - i < 255 && static_cast<std::size_t>(m.face_offsets[j + 1] - m.face_offsets[j]) == sz) ++j;
      out.push_back(static_cast<std::uint8_t>(sz));
      out.push_back(static_cast<std::uint8_t>(j - i));
      for (std::size_t k = i; k < j; ++k) {
        for (std::int64_t q = m.face_offsets[k]; q < m.face_offsets[k + 1]; ++q) {
          out.push_back(local(nodes, m.face_nodes[static_cast<std::size_t>(q)]));
        }
        out.push_back(local(cells, m.face_cl[k]));
        out.push_back(local(cells, m.face_cr[k]));
      }
      i = j;
    }
    out.push_back(0);
    PutTable(&out, nodes);
    PutTable(&out, cells);
    if (out.size() > 65535) throw std::logic_error("EncodeClusters: a cluster over 65535 bytes");
    clusters.push_back(std::move(out));
    f = end;
  }
  return clusters;
}

// --- .vog writer ------------------------------------------------------------------

struct VolumeTagSpec {
  std::string name;
  std::int32_t ident = 0;
  std::vector<std::pair<std::int32_t, std::int32_t>> intervals;  // inclusive 0-based cell ids
};

// Everything a .vog holds, so tests can corrupt one piece before writing.
struct VogContents {
  std::vector<Vec3d> positions;
  std::int64_t num_nodes = 0, num_faces = 0, num_cells = 0;
  std::vector<std::vector<std::uint8_t>> clusters;
  std::vector<std::pair<std::int32_t, std::string>> surfaces;  // (@Ident, group name) of surface_info
  std::vector<VolumeTagSpec> volume_tags;                      // cell_info (none: not written)
  bool positions_float32 = false;    // members as float32 instead of float64
  bool positions_zyx_order = false;  // compound members stored in the order z, y, x
};

inline VogContents MakeVogContents(const PolyMesh& m,
                                   const std::vector<std::pair<std::int32_t, std::string>>& surfaces = {},
                                   const std::vector<VolumeTagSpec>& volume_tags = {}) {
  VogContents v;
  v.positions = m.p_W;
  v.num_nodes = static_cast<std::int64_t>(m.num_nodes());
  v.num_faces = static_cast<std::int64_t>(m.num_faces());
  v.num_cells = m.num_cells;
  v.clusters = EncodeClusters(m);
  v.surfaces = surfaces;
  v.volume_tags = volume_tags;
  return v;
}

inline void WriteVogContents(const std::string& path, const VogContents& v) {
  namespace w = h5::write;
  const h5::Id file = w::CreateFile(path);
  {
    const h5::Id g = w::CreateGroup(file.get(), "file_info");
    w::Attribute(g.get(), "numNodes", H5T_STD_I64BE, H5T_NATIVE_INT64, 1, &v.num_nodes);
    w::Attribute(g.get(), "numFaces", H5T_STD_I64BE, H5T_NATIVE_INT64, 1, &v.num_faces);
    w::Attribute(g.get(), "numCells", H5T_STD_I64BE, H5T_NATIVE_INT64, 1, &v.num_cells);
  }
  {
    const h5::Id g = w::CreateGroup(file.get(), "node_info");
    const hid_t real = v.positions_float32 ? H5T_IEEE_F32LE : H5T_IEEE_F64LE;
    if (!v.positions_zyx_order) {
      w::XyzDataset(g.get(), "positions", real, v.positions);
    } else {
      const std::size_t s = H5Tget_size(real);
      const h5::Id ft(H5Tcreate(H5T_COMPOUND, 3 * s), H5Tclose);
      H5Tinsert(ft.get(), "z", 0, real);
      H5Tinsert(ft.get(), "y", s, real);
      H5Tinsert(ft.get(), "x", 2 * s, real);
      const h5::Id mt(H5Tcreate(H5T_COMPOUND, sizeof(Vec3d)), H5Tclose);
      H5Tinsert(mt.get(), "x", offsetof(Vec3d, x), H5T_NATIVE_DOUBLE);
      H5Tinsert(mt.get(), "y", offsetof(Vec3d, y), H5T_NATIVE_DOUBLE);
      H5Tinsert(mt.get(), "z", offsetof(Vec3d, z), H5T_NATIVE_DOUBLE);
      w::Dataset(g.get(), "positions", ft.get(), mt.get(), v.positions.size(), v.positions.data());
    }
  }
  {
    const h5::Id g = w::CreateGroup(file.get(), "face_info");
    std::vector<std::uint16_t> sizes;
    std::vector<std::uint8_t> bytes;
    for (const auto& c : v.clusters) {
      sizes.push_back(static_cast<std::uint16_t>(c.size()));
      bytes.insert(bytes.end(), c.begin(), c.end());
    }
    w::Dataset(g.get(), "cluster_sizes", H5T_STD_U16LE, H5T_NATIVE_UINT16, sizes.size(), sizes.data());
    w::Dataset(g.get(), "cluster_info", H5T_STD_U8LE, H5T_NATIVE_UINT8, bytes.size(), bytes.data());
  }
  if (!v.surfaces.empty()) {
    const h5::Id g = w::CreateGroup(file.get(), "surface_info");
    for (const auto& [ident, name] : v.surfaces) {
      const h5::Id s = w::CreateGroup(g.get(), name);
      w::Attribute(s.get(), "Ident", H5T_STD_I32LE, H5T_NATIVE_INT32, 1, &ident);
    }
  }
  if (!v.volume_tags.empty()) {
    const h5::Id g = w::CreateGroup(file.get(), "cell_info");
    for (const VolumeTagSpec& t : v.volume_tags) {
      const h5::Id s = w::CreateGroup(g.get(), t.name);
      w::Attribute(s.get(), "Ident", H5T_STD_I32LE, H5T_NATIVE_INT32, 1, &t.ident);
      std::vector<std::int32_t> iv;
      for (const auto& [a, b] : t.intervals) {
        iv.push_back(a);
        iv.push_back(b);
      }
      w::Dataset(s.get(), "Interval Set", H5T_STD_I32LE, H5T_NATIVE_INT32, iv.size(), iv.data());
    }
  }
}

// Writes `m` as a .vog with surface_info names (@Ident, name) and optional cell_info.
inline void WriteVog(const std::string& path, const PolyMesh& m,
                     const std::vector<std::pair<std::int32_t, std::string>>& surfaces = {},
                     const std::vector<VolumeTagSpec>& volume_tags = {}) {
  WriteVogContents(path, MakeVogContents(m, surfaces, volume_tags));
}

// Ways a .vog gets damaged, for the tests of its error paths.
enum class VogDamage {
  kMissingGroup,       // no /face_info
  kPositionsWrongType, // /node_info/positions a flat float64 array, not {x,y,z}
  kCut,                // the last 100 bytes cut off
  kUndecodableType,    // the positions' datatype message says member y has 17 dimensions
};
inline const VogDamage kVogDamages[] = {VogDamage::kMissingGroup, VogDamage::kPositionsWrongType, VogDamage::kCut,
                                        VogDamage::kUndecodableType};
inline const char* Name(VogDamage d) {
  switch (d) {
    case VogDamage::kMissingGroup: return "a missing group";
    case VogDamage::kPositionsWrongType: return "positions of the wrong type";
    case VogDamage::kCut: return "a cut file";
    case VogDamage::kUndecodableType: return "a datatype message HDF5 cannot decode";
  }
  return "";
}

// Writes `m` as a .vog (float64 positions), then damages it as `d` says.
inline void WriteDamagedVog(const std::string& path, const PolyMesh& m, VogDamage d) {
  WriteVog(path, m);
  namespace w = h5::write;
  switch (d) {
    case VogDamage::kMissingGroup: {
      const h5::Id file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
      if (H5Ldelete(file.get(), "/face_info", H5P_DEFAULT) < 0) throw std::runtime_error("cannot delete /face_info");
      break;
    }
    case VogDamage::kPositionsWrongType: {
      const h5::Id file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
      if (H5Ldelete(file.get(), "/node_info/positions", H5P_DEFAULT) < 0) throw std::runtime_error("cannot delete positions");
      const std::vector<double> flat(3 * m.num_nodes(), 0.5);
      w::Dataset(file.get(), "/node_info/positions", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, flat.size(), flat.data());
      break;
    }
    case VogDamage::kCut:
      std::filesystem::resize_file(path, std::filesystem::file_size(path) - 100);
      break;
    case VogDamage::kUndecodableType: {
      // the byte after member y's name (padded to 8) and byte offset 8 in the
      // version-1 compound datatype message: its dimensionality, 0 -> 17. HDF5
      // 1.10 keeps internal objects alive after failing to decode it.
      std::string bytes;
      {
        std::ifstream in(path, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
      }
      const std::string member("y\0\0\0\0\0\0\0\x08\0\0\0", 12);
      const std::size_t at = bytes.find(member);
      if (at == std::string::npos || bytes.find(member, at + 1) != std::string::npos) {
        throw std::runtime_error("WriteDamagedVog: member y of the positions' type not found once");
      }
      bytes[at + member.size()] = 17;
      std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
      break;
    }
  }
}

// --- output/ writer (§2.2) -------------------------------------------------------

struct LociOutputOptions {
  bool float64 = false;            // scalars and v as float64 (quickTest) instead of float32 (flowPsi)
  std::int32_t interval_first = 0;  // first entity number of the Interval Set (need not be 0)
  bool write_pambient = true;
  bool write_timestep = true;
  long ncycle = 0;                 // first number of timestep_txt
  std::vector<Vec3d> grid_pos;     // written as grid_pos.<it>_<case> when not empty
  std::vector<std::uint8_t> iblank;  // written as grid_iblank.<it>_<case> (uchar) when not empty
  std::vector<std::string> extra_scalars;  // more <var>_sca files (values 0)
  const PolyMesh* topo = nullptr;  // when set, also <case>.topo (WriteLociTopo, names BC_<t>)
};

inline std::string LociOutputPath(const std::string& dir, const std::string& stem, const std::string& iteration,
                                  const std::string& case_name) {
  return (std::filesystem::path(dir) / (stem + "." + iteration + "_" + case_name)).string();
}

// A store file: /<var> with "Interval Set" (first, first+n-1), is_stat 0, vec_size 1, data.
// Writes the store's group with its Interval Set, is_stat and vec_size, then
// hands the group to `data` for the "data" dataset.
template <class WriteData>
inline void WriteStore(const std::string& path, const std::string& var, std::size_t n, std::int32_t first,
                       WriteData&& data) {
  namespace w = h5::write;
  const h5::Id file = w::CreateFile(path);
  const h5::Id g = w::CreateGroup(file.get(), var);
  const std::int32_t iv[2] = {first, first + static_cast<std::int32_t>(n) - 1}, zero = 0, one = 1;
  w::Dataset(g.get(), "Interval Set", H5T_STD_I32LE, H5T_NATIVE_INT32, 2, iv);
  w::Dataset(g.get(), "is_stat", H5T_STD_I32LE, H5T_NATIVE_INT32, 1, &zero);
  w::Dataset(g.get(), "vec_size", H5T_STD_I32LE, H5T_NATIVE_INT32, 1, &one);
  data(g.get());
}
inline void WriteScalarStore(const std::string& path, const std::string& var, const std::vector<double>& values,
                             bool float64, std::int32_t first = 0) {
  WriteStore(path, var, values.size(), first, [&](hid_t g) {
    h5::write::Dataset(g, "data", float64 ? H5T_IEEE_F64LE : H5T_IEEE_F32LE, H5T_NATIVE_DOUBLE, values.size(),
                       values.data());
  });
}
inline void WriteVectorStore(const std::string& path, const std::string& var, const std::vector<Vec3d>& values,
                             bool float64, std::int32_t first = 0) {
  WriteStore(path, var, values.size(), first, [&](hid_t g) {
    h5::write::XyzDataset(g, "data", float64 ? H5T_IEEE_F64LE : H5T_IEEE_F32LE, values);
  });
}
inline void WriteByteStore(const std::string& path, const std::string& var, const std::vector<std::uint8_t>& values,
                           std::int32_t first = 0) {
  WriteStore(path, var, values.size(), first, [&](hid_t g) {
    h5::write::Dataset(g, "data", H5T_NATIVE_UCHAR, H5T_NATIVE_UINT8, values.size(), values.data());
  });
}
inline void WritePambient(const std::string& path, double pambient_Pa) {
  namespace w = h5::write;
  const h5::Id file = w::CreateFile(path);
  const h5::Id g = w::CreateGroup(file.get(), "Pambient");
  const std::int32_t zero = 0, one = 1;
  w::Dataset(g.get(), "is_stat", H5T_STD_I32LE, H5T_NATIVE_INT32, 1, &zero);
  w::Dataset(g.get(), "vec_size", H5T_STD_I32LE, H5T_NATIVE_INT32, 1, &one);
  w::Dataset(g.get(), "data", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 1, &pambient_Pa);
}

// A topology file (§2.3) for `m`, written simply: every cell as a GeneralCell (its faces
// outward; Loci would write the standard shapes in /elements/tetrahedra etc.), and the
// boundary faces per boundary name as triangles / quads / nside with their face ids + 1.
// Node indices and cell ids are 1-based. `names(tag)` gives the boundary name (§2.1).
inline void WriteLociTopo(const std::string& path, const PolyMesh& m,
                          const std::function<std::string(std::int32_t)>& names) {
  namespace w = h5::write;
  const h5::Id file = w::CreateFile(path);
  {
    const h5::Id el = w::CreateGroup(file.get(), "elements");
    std::vector<std::vector<std::size_t>> cell_faces(static_cast<std::size_t>(m.num_cells));
    for (std::size_t f = 0; f < m.num_faces(); ++f) {
      cell_faces[static_cast<std::size_t>(m.face_cl[f])].push_back(f);
      if (m.face_cr[f] >= 0) cell_faces[static_cast<std::size_t>(m.face_cr[f])].push_back(f);
    }
    std::vector<std::int32_t> nfaces, nsides, nodes, ids;
    for (std::size_t c = 0; c < cell_faces.size(); ++c) {
      nfaces.push_back(static_cast<std::int32_t>(cell_faces[c].size()));
      ids.push_back(static_cast<std::int32_t>(c + 1));
      for (std::size_t f : cell_faces[c]) {
        const std::int64_t b = m.face_offsets[f], e = m.face_offsets[f + 1];
        nsides.push_back(static_cast<std::int32_t>(e - b));
        std::vector<std::int32_t> fn(m.face_nodes.begin() + b, m.face_nodes.begin() + e);
        if (m.face_cl[f] != static_cast<std::int32_t>(c)) std::reverse(fn.begin(), fn.end());  // outward
        for (std::int32_t q : fn) nodes.push_back(q + 1);
      }
    }
    w::Dataset(el.get(), "GeneralCellNfaces", H5T_STD_I32LE, H5T_NATIVE_INT32, nfaces.size(), nfaces.data());
    w::Dataset(el.get(), "GeneralCellNsides", H5T_STD_I32LE, H5T_NATIVE_INT32, nsides.size(), nsides.data());
    w::Dataset(el.get(), "GeneralCellNodes", H5T_STD_I32LE, H5T_NATIVE_INT32, nodes.size(), nodes.data());
    w::Dataset(el.get(), "GeneralCell_ids", H5T_STD_I32LE, H5T_NATIVE_INT32, ids.size(), ids.data());
  }
  const h5::Id bnds = w::CreateGroup(file.get(), "boundaries");
  std::map<std::string, std::vector<std::size_t>> faces_of;
  for (std::size_t f = 0; f < m.num_faces(); ++f) {
    if (m.face_cr[f] < 0) faces_of[names(-m.face_cr[f])].push_back(f);
  }
  for (const auto& [name, faces] : faces_of) {
    const h5::Id g = w::CreateGroup(bnds.get(), name);
    std::vector<std::int32_t> tri, tri_id, quad, quad_id, ns_sizes, ns_nodes, ns_id;
    for (std::size_t f : faces) {
      const std::int64_t b = m.face_offsets[f], e = m.face_offsets[f + 1];
      auto& dst = e - b == 3 ? tri : e - b == 4 ? quad : ns_nodes;
      for (std::int64_t k = b; k < e; ++k) dst.push_back(m.face_nodes[static_cast<std::size_t>(k)] + 1);
      (e - b == 3 ? tri_id : e - b == 4 ? quad_id : ns_id).push_back(static_cast<std::int32_t>(f + 1));
      if (e - b > 4) ns_sizes.push_back(static_cast<std::int32_t>(e - b));
    }
    // an empty array is not written (§2.3)
    auto arrays = [&](const char* set, const char* id_set, const std::vector<std::int32_t>& v,
                      const std::vector<std::int32_t>& id, hsize_t width) {
      if (id.empty()) return;
      const h5::Id ft(H5Tarray_create2(H5T_STD_I32LE, 1, &width), H5Tclose);
      const h5::Id mt(H5Tarray_create2(H5T_NATIVE_INT32, 1, &width), H5Tclose);
      w::Dataset(g.get(), set, ft.get(), mt.get(), id.size(), v.data());
      w::Dataset(g.get(), id_set, H5T_STD_I32LE, H5T_NATIVE_INT32, id.size(), id.data());
    };
    arrays("triangles", "triangles_id", tri, tri_id, 3);
    arrays("quads", "quads_id", quad, quad_id, 4);
    if (!ns_id.empty()) {
      w::Dataset(g.get(), "nside_sizes", H5T_STD_I32LE, H5T_NATIVE_INT32, ns_sizes.size(), ns_sizes.data());
      w::Dataset(g.get(), "nside_nodes", H5T_STD_I32LE, H5T_NATIVE_INT32, ns_nodes.size(), ns_nodes.data());
      w::Dataset(g.get(), "nside_id", H5T_STD_I32LE, H5T_NATIVE_INT32, ns_id.size(), ns_id.data());
    }
  }
}

// Writes one iteration of an output/ directory (created if needed) from the absolute
// state `gas`: r, t, a, v as given, pg = p - pambient, Pambient_par, timestep_txt
// "ncycle time", and optionally grid_pos, grid_iblank and extra scalars. With float32 the reader
// returns double(float(x)) of each value (pg: double(float(p - pambient)) + pambient).
inline void WriteLociOutput(const std::string& dir, const std::string& case_name, const std::string& iteration,
                            const NodalGas& gas, double pambient_Pa, double time_s,
                            const LociOutputOptions& o = {}) {
  std::filesystem::create_directories(dir);
  auto path = [&](const std::string& stem) { return LociOutputPath(dir, stem, iteration, case_name); };
  std::vector<double> pg(gas.size());
  for (std::size_t i = 0; i < pg.size(); ++i) pg[i] = gas.p_Pa[i] - pambient_Pa;
  WriteScalarStore(path("r_sca"), "r", gas.rho_kgpm3, o.float64, o.interval_first);
  WriteScalarStore(path("t_sca"), "t", gas.T_K, o.float64, o.interval_first);
  WriteScalarStore(path("pg_sca"), "pg", pg, o.float64, o.interval_first);
  WriteScalarStore(path("a_sca"), "a", gas.a_mps, o.float64, o.interval_first);
  std::vector<Vec3d> v(gas.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = {gas.vx_mps[i], gas.vy_mps[i], gas.vz_mps[i]};
  WriteVectorStore(path("v_vec"), "v", v, o.float64, o.interval_first);
  if (o.write_pambient) WritePambient(path("Pambient_par"), pambient_Pa);
  if (o.write_timestep) {
    std::ofstream(path("timestep_txt")) << o.ncycle << " " << std::setprecision(17) << time_s << "\n";
  }
  if (!o.grid_pos.empty()) WriteVectorStore(path("grid_pos"), "pos", o.grid_pos, true, o.interval_first);
  if (!o.iblank.empty()) WriteByteStore(path("grid_iblank"), "iblank", o.iblank, o.interval_first);
  for (const std::string& var : o.extra_scalars) {
    WriteScalarStore(path(var + "_sca"), var, std::vector<double>(gas.size(), 0.0), o.float64, o.interval_first);
  }
  std::ofstream(path("topo_file")) << case_name << ".topo\n";
  if (o.topo) {
    WriteLociTopo((std::filesystem::path(dir) / (case_name + ".topo")).string(), *o.topo,
                  [](std::int32_t t) { return "BC_" + std::to_string(t); });
  }
}

// A smooth made-up state on the nodes of `m`: rho, T, a, p affine in x; v = v0 + G x.
inline NodalGas LinearGas(const PolyMesh& m, double pambient_Pa = 101325.0) {
  NodalGas g;
  g.Resize(m.num_nodes());
  for (std::size_t i = 0; i < m.num_nodes(); ++i) {
    const Vec3d& x = m.p_W[i];
    g.rho_kgpm3[i] = 1.2 + 0.01 * x.x - 0.02 * x.y + 0.03 * x.z;
    g.T_K[i] = 300 + 5 * x.x + 2 * x.y - x.z;
    g.a_mps[i] = 340 + x.x - x.y + 0.5 * x.z;
    g.p_Pa[i] = pambient_Pa + 1000 * x.x - 250 * x.y + 125 * x.z;
    g.vx_mps[i] = 10 + 2 * x.x + 0.5 * x.y - x.z;
    g.vy_mps[i] = -5 + x.x - 3 * x.y + 0.25 * x.z;
    g.vz_mps[i] = 1 + 0.1 * x.x + 0.2 * x.y + 4 * x.z;
  }
  return g;
}

}  // namespace dtraj::test::loci
