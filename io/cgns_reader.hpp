// CGNS flow fields (docs/field_formats.md §3): the first base of a CGNS file
// (HDF5 or ADF storage, read through the CGNS mid-level library) as the
// structured blocks and unstructured face meshes the Plot3D and Loci readers
// produce, with the dimensional gas state of every snapshot at the nodes, the
// overset blanking and the ZoneBC patches that can become facility surfaces.
// Errors throw InputError "FILE: base/zone/node: what was expected"; every
// handle is closed on every path.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "geometry/gas_nodes.hpp"
#include "geometry/poly_mesh.hpp"
#include "geometry/structured_grid.hpp"
#include "io/input_error.hpp"
#include "io/plot3d_reader.hpp"

namespace dtraj {

enum class CgnsZoneKind { kStructured, kUnstructured };

// One ZoneBC patch (BC_t).
struct CgnsBoundary {
  std::string name;          // the BC_t node's name
  std::string family;        // its FamilyName ("" when none)
  std::string type;          // its BCType as CGNS names it ("BCWall", "FamilySpecified", ...)
  std::int64_t num_faces = 0;
  // Unstructured zones: the faces with face_cr == -tag in the zone's mesh.
  std::int32_t tag = 0;
  // Structured zones: the patch as 0-based inclusive node ranges; on a face of
  // the block one axis has lo == hi (0 or n - 1).
  std::array<int, 3> lo{0, 0, 0}, hi{0, 0, 0};
};

// One element section (Elements_t), for `dtraj field info`.
struct CgnsSection {
  std::string name;
  std::string type;          // "HEXA_8", "MIXED", "NGON_n", ...
  std::int64_t first = 0, last = 0;  // 1-based element range
  bool boundary = false;     // faces (2D elements in a 3D zone), not cells
  bool offsets = false;      // stored with ElementStartOffset (the CGNS 4 layout); MIXED/NGON/NFACE only
};

struct CgnsZone {
  std::string name;
  CgnsZoneKind kind = CgnsZoneKind::kStructured;
  std::size_t num_nodes = 0;   // the zone's vertices (rind excluded)
  std::int64_t num_cells = 0;
  // Structured: the block (node positions in the file's units; iblank from an
  // Iblank solution field or OversetHoles, Plot3D's convention: 0 = hole).
  StructuredBlock block;
  // Unstructured: the face mesh (node positions in the file's units, boundary
  // faces tagged by boundaries[].tag, faces in no patch by untagged_tag).
  PolyMesh mesh;
  std::int32_t untagged_tag = 0;       // 0: every boundary face is in a patch
  std::int64_t untagged_faces = 0;
  // Unstructured overset blanking as Loci's nodal iblank (kLociBlankedIblank
  // at a node CGNS blanks, Iblank == 0); empty: nothing blanked.
  std::vector<std::uint8_t> node_iblank;
  std::vector<CgnsSection> sections;
  std::int64_t num_tet = 0, num_pyramid = 0, num_prism = 0, num_hex = 0, num_polyhedra = 0;
  std::vector<CgnsBoundary> boundaries;
  // One dimensional gas state per snapshot, node order of the zone.
  std::vector<NodalGas> gas;
  std::vector<std::string> solution_names;  // the FlowSolution_t node of each snapshot
  // The zone's node positions at each snapshot when GridCoordinates change
  // between them (ZoneIterativeData GridCoordinatesPointers); empty: fixed.
  std::vector<std::vector<Vec3d>> p_snapshots;
};

struct CgnsField {
  std::string path;
  std::string storage;             // "HDF5" or "ADF"
  float version = 0;               // CGNSLibraryVersion
  std::string base;                // the base read (the first)
  int cell_dim = 3, phys_dim = 3;
  int num_bases = 1;
  std::vector<CgnsZone> zones;
  std::vector<double> times_s;     // BaseIterativeData TimeValues; empty: none (one snapshot)
  bool nondimensional = false;     // converted with a reference state
  double gamma = 1.4, R_JpkgK = 287.05;  // of the conversion (FlowEquationSet, else the case's)
  std::vector<std::string> variables;    // the solution fields the gas state came from
  std::vector<std::string> warnings;     // free-stream findings, ignored fields, ...
};

// How to read: the case's reference state converts nondimensional solutions
// that carry no ReferenceState of their own (as for Plot3D), and gives gamma
// and R when the file has no GasModel.
struct CgnsOptions {
  ReferenceState reference;
  bool reference_given = false;    // the case gave a [field.reference] table
};

// Reads the first base. Throws InputError naming the file and the node.
CgnsField ReadCgns(const std::string& path, const CgnsOptions& options = {});

// True when `path` looks like a CGNS file: ADF storage, or HDF5 with a
// CGNSLibraryVersion node at its root (so a Loci .vog is not). Reads the
// first bytes (and the HDF5 root), not the file's contents.
bool IsCgnsFile(const std::string& path);

// The text of `dtraj field info FILE.cgns`: storage and version, bases,
// zones with their sizes and element sections, solutions and the range of
// every gas variable, boundary patches, blanking, bounds.
std::string DescribeCgns(const CgnsField& field);

}  // namespace dtraj
