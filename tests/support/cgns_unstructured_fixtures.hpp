// Unstructured CGNS fixtures (tests/support/mixed_cells.hpp's meshes) written
// with the CGNS library, and the CGNS 3 storage layout made from a CGNS 4
// file by rewriting its nodes with the library's node I/O (cgns_io.h).
#pragma once

#include <cgns_io.h>
#include <cgnslib.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/cgns_write.hpp"
#include "support/mixed_cells.hpp"

namespace dtraj::test {

inline CGNS_ENUMT(ElementType_t) CgnsType(CellShape s) {
  switch (s) {
    case CellShape::kTetra: return CGNS_ENUMV(TETRA_4);
    case CellShape::kPyramid: return CGNS_ENUMV(PYRA_5);
    case CellShape::kPrism: return CGNS_ENUMV(PENTA_6);
    default: return CGNS_ENUMV(HEXA_8);
  }
}

inline std::vector<cgsize_t> Cg(const std::vector<std::int64_t>& v) { return {v.begin(), v.end()}; }

// Base "Base" (3, 3) with one unstructured zone `zone` of these nodes.
inline int WriteUnstructuredZone(const CgnsWriter& w, const char* zone, const std::vector<Vec3d>& p,
                                 std::int64_t cells) {
  int B = 0, Z = 0, C = 0;
  CgOk(cg_base_write(w.fn(), "Base", 3, 3, &B));
  cgsize_t size[3] = {static_cast<cgsize_t>(p.size()), static_cast<cgsize_t>(cells), 0};
  CgOk(cg_zone_write(w.fn(), B, zone, size, CGNS_ENUMV(Unstructured), &Z));
  std::vector<double> xyz[3];
  for (const Vec3d& q : p) xyz[0].push_back(q.x), xyz[1].push_back(q.y), xyz[2].push_back(q.z);
  const char* names[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
  for (int k = 0; k < 3; ++k) CgOk(cg_coord_write(w.fn(), B, Z, CGNS_ENUMV(RealDouble), names[k], xyz[k].data(), &C));
  return Z;
}

// A section in the CGNS 4 layout: MIXED (type, nodes...), NGON_n or NFACE_n.
inline void WritePolySection(const CgnsWriter& w, int Z, const char* name, CGNS_ENUMT(ElementType_t) type,
                             std::int64_t first, const std::vector<std::vector<std::int64_t>>& elements) {
  std::vector<cgsize_t> conn, off{0};
  for (const auto& e : elements) {
    conn.insert(conn.end(), e.begin(), e.end());
    off.push_back(static_cast<cgsize_t>(conn.size()));
  }
  int S = 0;
  CgOk(cg_poly_section_write(w.fn(), 1, Z, name, type, static_cast<cgsize_t>(first),
                             static_cast<cgsize_t>(first + static_cast<std::int64_t>(elements.size()) - 1), 0,
                             conn.data(), off.data(), &S));
}

inline void WriteSection(const CgnsWriter& w, int Z, const char* name, CGNS_ENUMT(ElementType_t) type,
                         std::int64_t first, std::int64_t last, const std::vector<std::int64_t>& conn) {
  int S = 0;
  const std::vector<cgsize_t> c = Cg(conn);
  CgOk(cg_section_write(w.fn(), 1, Z, name, type, static_cast<cgsize_t>(first), static_cast<cgsize_t>(last), 0,
                        c.data(), &S));
}

inline int WriteBoco(const CgnsWriter& w, int Z, const char* name, CGNS_ENUMT(BCType_t) type,
                     CGNS_ENUMT(PointSetType_t) ptset, const std::vector<std::int64_t>& points,
                     CGNS_ENUMT(GridLocation_t) location, const char* family = nullptr) {
  int BC = 0;
  const std::vector<cgsize_t> p = Cg(points);
  CgOk(cg_boco_write(w.fn(), 1, Z, name, type, ptset, static_cast<cgsize_t>(p.size()), p.data(), &BC));
  if (ptset == CGNS_ENUMV(PointRange) || ptset == CGNS_ENUMV(PointList))
    CgOk(cg_boco_gridlocation_write(w.fn(), 1, Z, BC, location));
  if (family) {
    CgOk(cg_goto(w.fn(), 1, "Zone_t", Z, "ZoneBC_t", 1, "BC_t", BC, "end"));
    CgOk(cg_famname_write(family));
  }
  return BC;
}

// The mixed mesh (1 tet, 1 pyramid, 1 prism, 1 hex; volume 1.5) in zone
// "mixed": its cells as four sections (elements 1..4) or one MIXED section;
// its floor (element 5) and the tet's outer faces (6..8) as QUAD_4 and TRI_3
// sections, or one MIXED section of faces. Patches: "floor" (BCWall, family
// "deck", by element range), "tet" (BCWallInviscid, by element list), "roof"
// (BCFarfield, by vertex list: the prism's 4 outer faces); 6 faces in none.
inline void WriteMixedMesh(const std::string& path, bool one_mixed_section, int file_type = CG_FILE_HDF5) {
  CgnsWriter w(path, file_type);
  const int Z = WriteUnstructuredZone(w, "mixed", MixedNodes(), 4);
  const std::vector<MixedCell> cells = MixedCells();
  if (one_mixed_section) {
    std::vector<std::vector<std::int64_t>> elements;
    for (const MixedCell& c : cells) {
      elements.push_back({CgnsType(c.shape)});
      elements.back().insert(elements.back().end(), c.nodes.begin(), c.nodes.end());
    }
    WritePolySection(w, Z, "Cells", CGNS_ENUMV(MIXED), 1, elements);
    std::vector<std::vector<std::int64_t>> faces{{CGNS_ENUMV(QUAD_4)}};
    for (const std::int64_t v : MixedFloor()) faces.back().push_back(v);
    for (const auto& f : MixedTetFaces()) faces.push_back({CGNS_ENUMV(TRI_3), f[0], f[1], f[2]});
    WritePolySection(w, Z, "Faces", CGNS_ENUMV(MIXED), 5, faces);
  } else {
    const char* names[4] = {"Hexa", "Pyra", "Penta", "Tetra"};
    for (std::size_t k = 0; k < cells.size(); ++k) {
      const auto id = static_cast<std::int64_t>(k + 1);
      WriteSection(w, Z, names[k], CgnsType(cells[k].shape), id, id, cells[k].nodes);
    }
    WriteSection(w, Z, "Floor", CGNS_ENUMV(QUAD_4), 5, 5, MixedFloor());
    std::vector<std::int64_t> tris;
    for (const auto& f : MixedTetFaces()) tris.insert(tris.end(), f.begin(), f.end());
    WriteSection(w, Z, "TetFaces", CGNS_ENUMV(TRI_3), 6, 8, tris);
  }
  WriteBoco(w, Z, "floor", CGNS_ENUMV(BCWall), CGNS_ENUMV(ElementRange), {5, 5}, CGNS_ENUMV(FaceCenter), "deck");
  WriteBoco(w, Z, "tet", CGNS_ENUMV(BCWallInviscid), CGNS_ENUMV(ElementList), {6, 7, 8}, CGNS_ENUMV(FaceCenter));
  WriteBoco(w, Z, "roof", CGNS_ENUMV(BCFarfield), CGNS_ENUMV(PointList), MixedRoofNodes(), CGNS_ENUMV(Vertex));
}

// The two cubes as NGON_n faces (elements 1..13) and NFACE_n cells (14, 15)
// in zone "poly"; patches "inlet" (x = 0, face 1, by point range) and
// "outlet" (x = 2, face 12, by point list), FaceCenter; 8 faces in none.
inline void WriteNgonMesh(const std::string& path, int file_type = CG_FILE_HDF5) {
  CgnsWriter w(path, file_type);
  const int Z = WriteUnstructuredZone(w, "poly", TwoCubeNodes(), 2);
  WritePolySection(w, Z, "Faces", CGNS_ENUMV(NGON_n), 1, TwoCubePolygons());
  WritePolySection(w, Z, "Cells", CGNS_ENUMV(NFACE_n), 14, TwoCubeCells());
  WriteBoco(w, Z, "inlet", CGNS_ENUMV(BCInflow), CGNS_ENUMV(PointRange), {1, 1}, CGNS_ENUMV(FaceCenter));
  WriteBoco(w, Z, "outlet", CGNS_ENUMV(BCOutflow), CGNS_ENUMV(PointList), {12}, CGNS_ENUMV(FaceCenter));
}

// One unit cube as a HEXA_27 (corners, edge, face and centre nodes in the
// SIDS order) and its floor as a QUAD_9, patch "floor"; zone "quadratic".
inline void WriteHexa27Mesh(const std::string& path, int file_type = CG_FILE_HDF5) {
  const std::vector<Vec3d> corner = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                     {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  const int edge[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {0, 4}, {1, 5},
                           {2, 6}, {3, 7}, {4, 5}, {5, 6}, {6, 7}, {7, 4}};
  const int face[6][4] = {{0, 1, 2, 3}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {0, 4, 7, 3}, {4, 5, 6, 7}};
  std::vector<Vec3d> p = corner;
  for (const auto& e : edge) p.push_back((corner[e[0]] + corner[e[1]]) * 0.5);
  for (const auto& f : face) p.push_back((corner[f[0]] + corner[f[1]] + corner[f[2]] + corner[f[3]]) * 0.25);
  p.push_back({0.5, 0.5, 0.5});
  CgnsWriter w(path, file_type);
  const int Z = WriteUnstructuredZone(w, "quadratic", p, 1);
  std::vector<std::int64_t> hex;
  for (std::int64_t k = 1; k <= 27; ++k) hex.push_back(k);
  WriteSection(w, Z, "Cell", CGNS_ENUMV(HEXA_27), 1, 1, hex);
  // the floor seen from outside: corners 1 4 3 2, edges 12 11 10 9, centre 21
  WriteSection(w, Z, "Floor", CGNS_ENUMV(QUAD_9), 2, 2, {1, 4, 3, 2, 12, 11, 10, 9, 21});
  WriteBoco(w, Z, "floor", CGNS_ENUMV(BCWall), CGNS_ENUMV(PointRange), {2, 2}, CGNS_ENUMV(FaceCenter));
}

// --- the library's node I/O, for the old layout and for damaged files ---

inline void CgioOk(int ier, const std::string& what) {
  if (ier == 0) return;
  char msg[CGIO_MAX_ERROR_LENGTH + 1] = {};
  cgio_error_message(msg);
  throw std::runtime_error("cgio: " + what + ": " + msg);
}

// A CGNS file open for node edits, closed at scope exit.
class CgioFile {
 public:
  explicit CgioFile(const std::string& path) {
    CgioOk(cgio_open_file(path.c_str(), CGIO_MODE_MODIFY, CGIO_FILE_NONE, &cgio_), "open " + path);
    CgioOk(cgio_get_root_id(cgio_, &root_), "root");
  }
  ~CgioFile() { cgio_close_file(cgio_); }
  CgioFile(const CgioFile&) = delete;
  CgioFile& operator=(const CgioFile&) = delete;
  int num() const { return cgio_; }
  double Node(const std::string& path) const {
    double id = 0;
    CgioOk(cgio_get_node_id(cgio_, root_, path.c_str(), &id), path);
    return id;
  }
  std::vector<int> ReadInts(double id) const {
    int ndims = 0;
    cgsize_t dims[CGIO_MAX_DIMENSIONS] = {};
    CgioOk(cgio_get_dimensions(cgio_, id, &ndims, dims), "dimensions");
    std::size_t n = 1;
    for (int k = 0; k < ndims; ++k) n *= static_cast<std::size_t>(dims[k]);
    char type[CGIO_MAX_DATATYPE_LENGTH + 1] = {};
    CgioOk(cgio_get_data_type(cgio_, id, type), "data type");
    if (std::string(type) != "I4") throw std::runtime_error(std::string("cgio: ") + type + " data, expected I4");
    std::vector<int> v(n);
    CgioOk(cgio_read_all_data(cgio_, id, v.data()), "read");
    return v;
  }
  // Replaces the data of node `id` by `v` (any length), as I4.
  void WriteInts(double id, const std::vector<int>& v) const {
    const cgsize_t n = static_cast<cgsize_t>(v.size());
    CgioOk(cgio_set_dimensions(cgio_, id, "I4", 1, &n), "dimensions");
    CgioOk(cgio_write_all_data(cgio_, id, v.data()), "write");
  }
  // Node `path`'s integers changed by `edit` (a damaged file, for tests of refusals).
  template <class Edit>
  void EditInts(const std::string& path, Edit edit) const {
    const double id = Node(path);
    std::vector<int> v = ReadInts(id);
    edit(v);
    WriteInts(id, v);
  }
  void Delete(const std::string& parent, const std::string& child) const {
    const double p = Node(parent);
    CgioOk(cgio_delete_node(cgio_, p, Node(parent + "/" + child)), "delete " + child);
  }
  void SetVersion(float version) const {
    CgioOk(cgio_write_all_data(cgio_, Node("/CGNSLibraryVersion"), &version), "version");
  }

 private:
  int cgio_ = -1;
  double root_ = 0;
};

// Rewrites section `section` (MIXED, NGON_n or NFACE_n, CGNS 4 layout) of
// /Base/`zone` in the CGNS 3 layout: the count (NGON_n, NFACE_n) before each
// element's entries, no ElementStartOffset.
inline void ToOldLayout(const CgioFile& f, const std::string& zone, const std::string& section) {
  const std::string sec = "/Base/" + zone + "/" + section;
  const int type = f.ReadInts(f.Node(sec))[0];
  const std::vector<int> off = f.ReadInts(f.Node(sec + "/ElementStartOffset"));
  const std::vector<int> conn = f.ReadInts(f.Node(sec + "/ElementConnectivity"));
  std::vector<int> old;
  for (std::size_t e = 0; e + 1 < off.size(); ++e) {
    if (type != CGNS_ENUMV(MIXED)) old.push_back(off[e + 1] - off[e]);
    old.insert(old.end(), conn.begin() + off[e], conn.begin() + off[e + 1]);
  }
  f.WriteInts(f.Node(sec + "/ElementConnectivity"), old);
  f.Delete(sec, "ElementStartOffset");
}

// The file at `path` in the CGNS 3 layout (every named section), labelled
// `version` (0: left as written, 3.4).
inline void ToOldLayout(const std::string& path, const std::string& zone, const std::vector<std::string>& sections,
                        float version) {
  CgioFile f(path);
  for (const std::string& s : sections) ToOldLayout(f, zone, s);
  if (version > 0) f.SetVersion(version);
}

}  // namespace dtraj::test
