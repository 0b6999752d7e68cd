#include "io/facility_loader.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "geometry/surface_from_grid.hpp"
#include "io/cgns_reader.hpp"
#include "io/loci_reader.hpp"
#include "io/mesh_reader.hpp"
#include "io/plot3d_reader.hpp"
#include "kernel/euler.hpp"

namespace dtraj {

namespace {

// A structured ZoneBC patch (a face of its block: one axis with lo == hi) as
// Plot3dWall's triangles of a sub-block holding the patch's range and the
// plane inside it, so that the normals face out of the block as a grid_wall's do.
TriangleMesh StructuredPatchWall(const StructuredBlock& b, const CgnsBoundary& patch, const std::string& name) {
  const int n[3] = {b.ni, b.nj, b.nk};
  int axis = -1, flat = 0;
  for (int a = 0; a < 3; ++a) {
    if (patch.lo[a] < 0 || patch.hi[a] < patch.lo[a] || patch.hi[a] >= n[a])
      throw std::invalid_argument("patch '" + patch.name + "' has a range outside its zone");
    if (patch.lo[a] == patch.hi[a]) axis = a, ++flat;
  }
  if (flat != 1) throw std::invalid_argument("patch '" + patch.name + "' is not a face of its zone (it spans " +
                                             std::to_string(3 - flat) + " index directions, not 2)");
  int lo[3] = {patch.lo[0], patch.lo[1], patch.lo[2]}, hi[3] = {patch.hi[0], patch.hi[1], patch.hi[2]};
  // the plane and its neighbour inside the block: index 0 faces down, any other up
  const int plane = lo[axis] == 0 ? 0 : 1;
  if (plane == 0) hi[axis] = std::min(1, n[axis] - 1);
  else lo[axis] = hi[axis] - 1;
  StructuredBlock sub;
  sub.ni = hi[0] - lo[0] + 1, sub.nj = hi[1] - lo[1] + 1, sub.nk = hi[2] - lo[2] + 1;
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i) sub.p_W.push_back(b.p_W[b.Index(i, j, k)]);
  return Plot3dWall(sub, "ijk"[axis], plane, name);
}

void AppendTriangles(const TriangleMesh& m, TriangleMesh* into) {
  const auto base = static_cast<std::int32_t>(into->vertices.size());
  into->vertices.insert(into->vertices.end(), m.vertices.begin(), m.vertices.end());
  for (const auto& t : m.triangles) into->triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

// grid_boundary of a CGNS field: every ZoneBC patch, in every zone, whose
// name or FamilyName is the boundary's, as one mesh (in the file's units).
TriangleMesh CgnsBoundarySurface(const SurfaceSpec& s, const CgnsField& cg) {
  TriangleMesh out;
  out.name = s.name;
  std::string names;
  for (const CgnsZone& z : cg.zones)
    for (const CgnsBoundary& b : z.boundaries) {
      const std::string shown = b.family.empty() ? b.name : b.name + " (family " + b.family + ")";
      if (names.find(shown) == std::string::npos) names += (names.empty() ? "" : ", ") + shown;
      if (b.name != s.boundary && (b.family.empty() || b.family != s.boundary)) continue;
      if (z.kind == CgnsZoneKind::kUnstructured && b.num_faces == 0) continue;
      AppendTriangles(z.kind == CgnsZoneKind::kStructured ? StructuredPatchWall(z.block, b, s.name)
                                                          : PolyMeshBoundary(z.mesh, b.tag, s.name),
                      &out);
    }
  if (out.triangles.empty())
    throw InputError(s.where, "surface '" + s.name + "': no ZoneBC patch or family '" + s.boundary + "' with faces in " +
                                  cg.path + " (patches: " + (names.empty() ? "none" : names) + ")");
  return out;
}

CgnsField ReadCgnsOf(const FieldSpec& field) {
  CgnsOptions options;
  options.reference = field.reference;
  options.reference_given = field.reference_given;
  return ReadCgns(field.grid, options);
}

// The grid surfaces of one spec, in W.
TriangleMesh GridSurface(const SurfaceSpec& s, const FieldSpec* field) {
  if (!field) throw InputError(s.where, "surface '" + s.name + "' names a grid surface, but the case has no [field]");
  auto place = [&](TriangleMesh m) {
    for (Vec3d& v : m.vertices) v = field->origin_W + v * field->length_unit_m;
    return m;
  };
  try {
    if (s.source == SurfaceSource::kLociBoundary && field->format == FieldFormat::kCgns)
      return place(CgnsBoundarySurface(s, ReadCgnsOf(*field)));
    if (s.source == SurfaceSource::kLociBoundary) {
      if (field->format != FieldFormat::kLoci)
        throw InputError(s.where, "surface '" + s.name + "': grid_boundary needs a Loci or CGNS [field]");
      const VogGrid grid = ReadVog(field->grid);
      for (const VogBoundary& b : grid.boundaries)
        if (b.name == s.boundary) {
          if (b.num_faces == 0) throw InputError(s.where, "surface '" + s.name + "': boundary '" + s.boundary + "' has no faces");
          return place(PolyMeshBoundary(grid.mesh, b.tag, s.name));
        }
      std::string names;
      for (const VogBoundary& b : grid.boundaries) names += (names.empty() ? "" : ", ") + b.name;
      throw InputError(s.where, "surface '" + s.name + "': no boundary '" + s.boundary + "' in " + field->grid +
                                    " (boundaries: " + names + ")");
    }
    if (field->format == FieldFormat::kLoci || field->grid.empty())
      throw InputError(s.where, "surface '" + s.name + "': grid_wall needs a Plot3D [field] with a grid file, or a CGNS one");
    // a CGNS file's structured zones, in file order, are its blocks
    std::vector<StructuredBlock> blocks;
    if (field->format == FieldFormat::kCgns) {
      for (CgnsZone& z : ReadCgnsOf(*field).zones)
        if (z.kind == CgnsZoneKind::kStructured) blocks.push_back(std::move(z.block));
    } else {
      blocks = ReadPlot3dGrid(field->grid, field->hints).blocks;
    }
    if (s.block < 0 || s.block >= static_cast<int>(blocks.size()))
      throw InputError(s.where, "surface '" + s.name + "': block " + std::to_string(s.block + 1) + " of " +
                                    std::to_string(blocks.size()) +
                                    (field->format == FieldFormat::kCgns ? " (structured zones)" : ""));
    const StructuredBlock& b = blocks[static_cast<std::size_t>(s.block)];
    const int n = s.axis == 'i' ? b.ni : s.axis == 'j' ? b.nj : b.nk;
    return place(Plot3dWall(b, s.axis, s.index < 0 ? n - 1 : s.index, s.name));
  } catch (const std::invalid_argument& e) {
    throw InputError(s.where, "surface '" + s.name + "': " + e.what());
  }
}

TriangleMesh MeshSurface(const SurfaceSpec& s, std::vector<std::string>* warnings) {
  TriangleMesh m = s.mesh_data ? *s.mesh_data : ReadMesh(s.mesh, warnings);
  m.name = s.name;
  const Quatd q = QuatFromEuler321({s.rotate_deg.x * kDegToRad, s.rotate_deg.y * kDegToRad, s.rotate_deg.z * kDegToRad});
  const Mat3d R = ToMatrix(q);
  for (Vec3d& v : m.vertices) v = s.translate_W + R * (v * s.scale);
  return m;
}

}  // namespace

LoadedFacility LoadFacility(const std::vector<SurfaceSpec>& specs, const FieldSpec* field,
                            const std::vector<Motion>& motions, std::shared_ptr<const Motion> field_motion) {
  LoadedFacility out;
  std::vector<TriangleMesh> meshes;
  std::vector<SurfaceBehaviour> behaviours;
  // one shared motion object per motion named: its surfaces move as one scene
  std::vector<std::shared_ptr<const Motion>> shared(motions.size()), moving;
  std::size_t triangles = 0;
  for (const SurfaceSpec& s : specs) {
    meshes.push_back(s.source == SurfaceSource::kMeshFile ? MeshSurface(s, &out.warnings) : GridSurface(s, field));
    behaviours.push_back(s.behaviour);
    triangles += meshes.back().triangles.size();
    if (s.motion >= 0 && static_cast<std::size_t>(s.motion) >= motions.size())
      throw InputError(s.where, "surface '" + s.name + "': motion " + std::to_string(s.motion) + " of " +
                                    std::to_string(motions.size()));
    if (s.motion < 0) {
      // a grid surface moves with its field (with field.motion_blocks, a wall of a moving block)
      const bool grid_moves =
          s.source == SurfaceSource::kLociBoundary ||
          (s.source == SurfaceSource::kPlot3dWall &&
           (field->motion_blocks.empty() ||
            std::find(field->motion_blocks.begin(), field->motion_blocks.end(), s.block) != field->motion_blocks.end()));
      moving.push_back(grid_moves ? field_motion : nullptr);
      continue;
    }
    std::shared_ptr<const Motion>& m = shared[static_cast<std::size_t>(s.motion)];
    if (!m) m = std::make_shared<const Motion>(motions[static_cast<std::size_t>(s.motion)]);
    moving.push_back(m);
  }
  try {
    out.facility = std::make_shared<Facility>(std::move(meshes), std::move(behaviours), std::move(moving));
  } catch (const std::invalid_argument& e) {
    throw InputError(specs.front().where, std::string("[[surfaces]]: ") + e.what());
  }
  std::ostringstream sum;
  sum << specs.size() << " surface(s), " << triangles << " triangles";
  out.summary = sum.str();
  return out;
}

}  // namespace dtraj
