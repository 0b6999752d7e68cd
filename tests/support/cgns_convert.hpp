// The project's Plot3D and Loci inputs rewritten as CGNS with the mid-level
// library (tests/support/cgns_write.hpp), so that a test or benchmark can fly
// the same field read both ways: structured blocks as structured zones,
// a Loci face mesh as one NGON_n/NFACE_n zone, the dimensional gas state as
// a vertex FlowSolution per snapshot (SIDS names, SI units), time series by
// BaseIterativeData/ZoneIterativeData, iblank as an Iblank field and
// boundary patches as ZoneBC. Values are written as RealDouble, so a reader
// that keeps them gives back exactly the doubles it was given.
//
// Header-only; the including binary links the CGNS library (dtraj::io
// carries it) and, for the Loci helpers, HDF5 (io/loci_reader.hpp does not
// need it, the fixture writers of loci_fixture.hpp do).
#pragma once

#include <cgnslib.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/gas_nodes.hpp"
#include "geometry/poly_mesh.hpp"
#include "geometry/structured_grid.hpp"
#include "io/loci_reader.hpp"
#include "io/plot3d_reader.hpp"
#include "support/cgns_write.hpp"

namespace dtraj::test::cgns {

// One ZoneBC patch of a structured zone: 0-based inclusive node ranges (one
// axis with lo == hi: a face of the block), written as a PointRange.
struct StructuredPatch {
  int zone = 0;                      // 0-based block
  std::string name;
  std::array<int, 3> lo{0, 0, 0}, hi{0, 0, 0};
  std::string family;                // written as FamilyName (and a Family_t in the base) when not empty
  CGNS_ENUMT(BCType_t) type = CGNS_ENUMV(BCWall);
};

// One ZoneBC patch of an unstructured zone: the boundary faces with
// face_cr == -tag, written as a PointList of their NGON element ids at FaceCenter.
struct PolyPatch {
  std::int32_t tag = 0;
  std::string name;
  std::string family;
  CGNS_ENUMT(BCType_t) type = CGNS_ENUMV(BCTypeUserDefined);
};

// What every writer shares: the snapshots' times (empty with one snapshot:
// no iterative data) and the storage.
struct WriteOptions {
  std::vector<double> times_s;       // one per snapshot; required (increasing) with more than one
  int file_type = CG_FILE_HDF5;      // or CG_FILE_ADF
  std::string base = "Base";
};

namespace detail {

inline std::string SolutionName(std::size_t s) { return "FlowSolution" + std::to_string(s + 1); }

// The base, its SI units at the top (every node below inherits them), the
// families the patches name and, with several snapshots, BaseIterativeData.
inline int WriteBase(int fn, const WriteOptions& o, std::size_t snapshots, const std::vector<std::string>& families) {
  int B = 0;
  CgOk(cg_base_write(fn, o.base.c_str(), 3, 3, &B));
  CgOk(cg_goto(fn, B, "end"));
  CgOk(cg_dataclass_write(CGNS_ENUMV(Dimensional)));
  CgOk(cg_units_write(CGNS_ENUMV(Kilogram), CGNS_ENUMV(Meter), CGNS_ENUMV(Second), CGNS_ENUMV(Kelvin),
                      CGNS_ENUMV(Degree)));
  std::vector<std::string> done;
  for (const std::string& f : families) {
    if (f.empty() || std::find(done.begin(), done.end(), f) != done.end()) continue;
    int F = 0;
    CgOk(cg_family_write(fn, B, f.c_str(), &F));
    done.push_back(f);
  }
  if (snapshots > 1) {
    if (o.times_s.size() != snapshots) throw std::invalid_argument("cgns convert: one time per snapshot is needed");
    CgOk(cg_simulation_type_write(fn, B, CGNS_ENUMV(TimeAccurate)));
    CgOk(cg_biter_write(fn, B, "BaseIterativeData", static_cast<int>(snapshots)));
    CgOk(cg_goto(fn, B, "BaseIterativeData_t", 1, "end"));
    const cgsize_t n = static_cast<cgsize_t>(snapshots);
    CgOk(cg_array_write("TimeValues", CGNS_ENUMV(RealDouble), 1, &n, o.times_s.data()));
  }
  return B;
}

// ZoneIterativeData FlowSolutionPointers: snapshot s is FlowSolution<s+1>.
inline void WriteZoneIterative(int fn, int B, int Z, std::size_t snapshots) {
  if (snapshots <= 1) return;
  CgOk(cg_ziter_write(fn, B, Z, "ZoneIterativeData"));
  CgOk(cg_goto(fn, B, "Zone_t", Z, "ZoneIterativeData_t", 1, "end"));
  std::vector<char> names(32 * snapshots, ' ');
  for (std::size_t s = 0; s < snapshots; ++s) {
    const std::string n = SolutionName(s);
    std::memcpy(&names[32 * s], n.data(), n.size());
  }
  const cgsize_t dims[2] = {32, static_cast<cgsize_t>(snapshots)};
  CgOk(cg_array_write("FlowSolutionPointers", CGNS_ENUMV(Character), 2, dims, names.data()));
}

inline void WriteCoordinates(int fn, int B, int Z, const std::vector<Vec3d>& p) {
  std::vector<double> c(p.size());
  const char* names[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
  for (int a = 0; a < 3; ++a) {
    for (std::size_t i = 0; i < p.size(); ++i) c[i] = a == 0 ? p[i].x : a == 1 ? p[i].y : p[i].z;
    int C = 0;
    CgOk(cg_coord_write(fn, B, Z, CGNS_ENUMV(RealDouble), names[a], c.data(), &C));
  }
}

// FlowSolution<s+1> at the vertices: the seven gas quantities by their SIDS
// names, and the iblank when given (Plot3D's convention: 0 = hole).
inline void WriteSolution(int fn, int B, int Z, std::size_t s, const NodalGas& g, std::size_t num_nodes,
                          const std::vector<std::int32_t>& iblank) {
  if (g.size() != num_nodes) throw std::invalid_argument("cgns convert: the gas state does not match the zone's nodes");
  int S = 0;
  CgOk(cg_sol_write(fn, B, Z, SolutionName(s).c_str(), CGNS_ENUMV(Vertex), &S));
  CgOk(cg_goto(fn, B, "Zone_t", Z, "FlowSolution_t", S, "end"));
  CgOk(cg_dataclass_write(CGNS_ENUMV(Dimensional)));
  const std::pair<const char*, const std::vector<double>*> fields[] = {
      {"Density", &g.rho_kgpm3}, {"VelocityX", &g.vx_mps}, {"VelocityY", &g.vy_mps},    {"VelocityZ", &g.vz_mps},
      {"Pressure", &g.p_Pa},     {"Temperature", &g.T_K},  {"SpeedOfSound", &g.a_mps}};
  for (const auto& [name, values] : fields) {
    int F = 0;
    CgOk(cg_field_write(fn, B, Z, S, CGNS_ENUMV(RealDouble), name, values->data(), &F));
  }
  if (!iblank.empty()) {
    if (iblank.size() != num_nodes) throw std::invalid_argument("cgns convert: iblank does not match the zone's nodes");
    int F = 0;
    CgOk(cg_field_write(fn, B, Z, S, CGNS_ENUMV(Integer), "Iblank", iblank.data(), &F));
  }
}

inline void WriteFamilyName(int fn, int B, int Z, int BC, const std::string& family) {
  if (family.empty()) return;
  CgOk(cg_goto(fn, B, "Zone_t", Z, "ZoneBC_t", 1, "BC_t", BC, "end"));
  CgOk(cg_famname_write(family.c_str()));
}

inline CGNS_ENUMT(BCType_t) PatchType(const std::string& family, CGNS_ENUMT(BCType_t) type) {
  return family.empty() ? type : CGNS_ENUMV(FamilySpecified);
}

}  // namespace detail

namespace detail {

inline void StructuredZones(int fn, int B, const std::vector<StructuredBlock>& blocks,
                            const std::vector<std::vector<NodalGas>>& snapshots,
                            const std::vector<StructuredPatch>& patches) {
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const StructuredBlock& blk = blocks[b];
    if (blk.planar || blk.nk < 2) throw std::invalid_argument("cgns convert: a 2D block is not written");
    const cgsize_t size[9] = {blk.ni, blk.nj, blk.nk, blk.ni - 1, blk.nj - 1, blk.nk - 1, 0, 0, 0};
    int Z = 0;
    CgOk(cg_zone_write(fn, B, ("Zone" + std::to_string(b + 1)).c_str(), size, CGNS_ENUMV(Structured), &Z));
    WriteCoordinates(fn, B, Z, blk.p_W);
    for (std::size_t s = 0; s < snapshots.size(); ++s)
      WriteSolution(fn, B, Z, s, snapshots[s].at(b), blk.num_nodes(), blk.iblank);
    WriteZoneIterative(fn, B, Z, snapshots.size());
    for (const StructuredPatch& p : patches) {
      if (p.zone != static_cast<int>(b)) continue;
      const cgsize_t range[6] = {p.lo[0] + 1, p.lo[1] + 1, p.lo[2] + 1, p.hi[0] + 1, p.hi[1] + 1, p.hi[2] + 1};
      int BC = 0;
      CgOk(cg_boco_write(fn, B, Z, p.name.c_str(), PatchType(p.family, p.type), CGNS_ENUMV(PointRange), 2, range,
                         &BC));
      WriteFamilyName(fn, B, Z, BC, p.family);
    }
  }
}

inline void PolyZone(int fn, int B, const std::string& name, const PolyMesh& m, const std::vector<NodalGas>& snapshots,
                     const std::vector<PolyPatch>& patches, const std::vector<std::int32_t>& iblank) {
  const cgsize_t nf = static_cast<cgsize_t>(m.num_faces()), nc = m.num_cells;
  const cgsize_t size[3] = {static_cast<cgsize_t>(m.num_nodes()), nc, 0};
  int Z = 0;
  CgOk(cg_zone_write(fn, B, name.c_str(), size, CGNS_ENUMV(Unstructured), &Z));
  WriteCoordinates(fn, B, Z, m.p_W);
  std::vector<cgsize_t> ngon, ngon_offsets;
  for (std::int64_t o : m.face_offsets) ngon_offsets.push_back(static_cast<cgsize_t>(o));
  for (std::int32_t n : m.face_nodes) ngon.push_back(n + 1);
  int S = 0;
  CgOk(cg_poly_section_write(fn, B, Z, "NGON", CGNS_ENUMV(NGON_n), 1, nf, 0, ngon.data(), ngon_offsets.data(), &S));
  std::vector<std::vector<cgsize_t>> cell_faces(static_cast<std::size_t>(nc));
  for (std::size_t f = 0; f < m.num_faces(); ++f) {
    const cgsize_t id = static_cast<cgsize_t>(f) + 1;
    cell_faces[static_cast<std::size_t>(m.face_cl[f])].push_back(id);
    if (m.face_cr[f] >= 0) cell_faces[static_cast<std::size_t>(m.face_cr[f])].push_back(-id);
  }
  std::vector<cgsize_t> nface, nface_offsets{0};
  for (const std::vector<cgsize_t>& c : cell_faces) {
    nface.insert(nface.end(), c.begin(), c.end());
    nface_offsets.push_back(static_cast<cgsize_t>(nface.size()));
  }
  CgOk(cg_poly_section_write(fn, B, Z, "NFACE", CGNS_ENUMV(NFACE_n), nf + 1, nf + nc, 0, nface.data(),
                             nface_offsets.data(), &S));
  for (std::size_t s = 0; s < snapshots.size(); ++s) WriteSolution(fn, B, Z, s, snapshots[s], m.num_nodes(), iblank);
  WriteZoneIterative(fn, B, Z, snapshots.size());
  for (const PolyPatch& p : patches) {
    std::vector<cgsize_t> ids;
    for (std::size_t f = 0; f < m.num_faces(); ++f)
      if (m.face_cr[f] == -p.tag) ids.push_back(static_cast<cgsize_t>(f) + 1);
    if (ids.empty()) continue;  // CGNS has no empty point set
    int BC = 0;
    CgOk(cg_boco_write(fn, B, Z, p.name.c_str(), PatchType(p.family, p.type), CGNS_ENUMV(PointList),
                       static_cast<cgsize_t>(ids.size()), ids.data(), &BC));
    CgOk(cg_boco_gridlocation_write(fn, B, Z, BC, CGNS_ENUMV(FaceCenter)));
    WriteFamilyName(fn, B, Z, BC, p.family);
  }
}

}  // namespace detail

// One unstructured zone: a face mesh (PolyMesh: right-hand normals out of
// face_cl, boundary faces with face_cr = -tag), its gas state per snapshot,
// its patches and its overset blanking (Iblank, 0 = hole; empty: none).
struct PolyZone {
  std::string name = "Zone1";
  PolyMesh mesh;
  std::vector<NodalGas> snapshots;
  std::vector<PolyPatch> patches;
  std::vector<std::int32_t> iblank;
};

// Structured zones "Zone<b+1>" (3D blocks, node positions as the grid file
// holds them; snapshots[s][b] is block b at snapshot s; a block with iblank
// gets an Iblank field in every solution; patches as PointRange), then the
// unstructured zones: NGON_n with the faces in mesh order (element ids
// 1 .. F), NFACE_n with every cell's faces (ids F+1 .. F+C; +f where the cell
// is face_cl, -f where it is face_cr), both with ElementStartOffset, patches
// as FaceCenter PointLists.
inline void WriteZones(const std::string& path, const std::vector<StructuredBlock>& blocks,
                       const std::vector<std::vector<NodalGas>>& block_snapshots,
                       const std::vector<PolyZone>& poly, const WriteOptions& o = {},
                       const std::vector<StructuredPatch>& patches = {}) {
  std::vector<std::string> families;
  for (const StructuredPatch& p : patches) families.push_back(p.family);
  for (const PolyZone& z : poly)
    for (const PolyPatch& p : z.patches) families.push_back(p.family);
  const std::size_t snapshots = blocks.empty() ? (poly.empty() ? 0 : poly.front().snapshots.size()) : block_snapshots.size();
  CgnsWriter w(path, o.file_type);
  const int B = detail::WriteBase(w.fn(), o, snapshots, families);
  detail::StructuredZones(w.fn(), B, blocks, block_snapshots, patches);
  for (const PolyZone& z : poly) detail::PolyZone(w.fn(), B, z.name, z.mesh, z.snapshots, z.patches, z.iblank);
  w.Close();
}

// (a) Structured blocks only.
inline void WriteStructured(const std::string& path, const std::vector<StructuredBlock>& blocks,
                            const std::vector<std::vector<NodalGas>>& snapshots, const WriteOptions& o = {},
                            const std::vector<StructuredPatch>& patches = {}) {
  WriteZones(path, blocks, snapshots, {}, o, patches);
}

// (b) One face mesh as the unstructured zone "Zone1".
inline void WritePoly(const std::string& path, const PolyMesh& m, const std::vector<NodalGas>& snapshots,
                      const WriteOptions& o = {}, const std::vector<PolyPatch>& patches = {},
                      const std::vector<std::int32_t>& iblank = {}) {
  WriteZones(path, {}, {}, {{"Zone1", m, snapshots, patches, iblank}}, o);
}

// A Plot3D grid and its Q files (one per snapshot), converted to the
// dimensional gas state as the field loader does (ConvertQ with `ref`), as
// CGNS; returns that gas, snapshots[s][b].
inline std::vector<std::vector<NodalGas>> Plot3dToCgns(const std::string& path, const std::string& grid_path,
                                                       const std::vector<std::string>& q_paths,
                                                       const ReferenceState& ref, const WriteOptions& o = {},
                                                       const std::vector<StructuredPatch>& patches = {}) {
  const Plot3dGrid grid = ReadPlot3dGrid(grid_path);
  std::vector<std::vector<NodalGas>> snapshots;
  for (const std::string& q : q_paths) {
    const Plot3dSolution sol = ReadPlot3dSolution(q, grid);
    std::vector<std::string> ignored;
    snapshots.emplace_back();
    for (std::size_t b = 0; b < grid.blocks.size(); ++b)
      snapshots.back().push_back(ConvertQ(sol, static_cast<int>(b), ref, &ignored));
  }
  WriteStructured(path, grid.blocks, snapshots, o, patches);
  return snapshots;
}

// A Loci .vog and the solutions read from its output/ directory as CGNS:
// the .vog's boundaries become patches of the same names; Loci's nodal
// iblank (>= 2: blanked) becomes Iblank 0 there, 1 elsewhere.
inline void LociToCgns(const std::string& path, const VogGrid& grid, const std::vector<LociSolution>& sols,
                       const WriteOptions& o = {}) {
  std::vector<PolyPatch> patches;
  for (const VogBoundary& b : grid.boundaries) patches.push_back({b.tag, b.name, "", CGNS_ENUMV(BCTypeUserDefined)});
  std::vector<NodalGas> gas;
  for (const LociSolution& s : sols) gas.push_back(s.gas);
  std::vector<std::int32_t> iblank;
  if (!sols.empty() && !sols.front().iblank.empty())
    for (std::uint8_t v : sols.front().iblank) iblank.push_back(v >= kLociBlankedIblank ? 0 : 1);
  PolyMesh mesh = grid.mesh;
  if (!sols.empty() && !sols.front().p_W.empty()) mesh.p_W = sols.front().p_W;
  WritePoly(path, mesh, gas, o, patches, iblank);
}

}  // namespace dtraj::test::cgns
