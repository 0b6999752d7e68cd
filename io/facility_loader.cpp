#include "io/facility_loader.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "geometry/surface_from_grid.hpp"
#include "io/loci_reader.hpp"
#include "io/mesh_reader.hpp"
#include "io/plot3d_reader.hpp"
#include "kernel/euler.hpp"

namespace dtraj {

namespace {

// The grid surfaces of one spec, in W.
TriangleMesh GridSurface(const SurfaceSpec& s, const FieldSpec* field) {
  if (!field) throw InputError(s.where, "surface '" + s.name + "' names a grid surface, but the case has no [field]");
  auto place = [&](TriangleMesh m) {
    for (Vec3d& v : m.vertices) v = field->origin_W + v * field->length_unit_m;
    return m;
  };
  try {
    if (s.source == SurfaceSource::kLociBoundary) {
      if (field->format != FieldFormat::kLoci)
        throw InputError(s.where, "surface '" + s.name + "': grid_boundary needs a Loci [field]");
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
    if (field->format != FieldFormat::kPlot3d || field->grid.empty())
      throw InputError(s.where, "surface '" + s.name + "': grid_wall needs a Plot3D [field] with a grid file");
    const Plot3dGrid grid = ReadPlot3dGrid(field->grid, field->hints);
    if (s.block < 0 || s.block >= static_cast<int>(grid.blocks.size()))
      throw InputError(s.where, "surface '" + s.name + "': block " + std::to_string(s.block + 1) + " of " +
                                    std::to_string(grid.blocks.size()));
    const StructuredBlock& b = grid.blocks[static_cast<std::size_t>(s.block)];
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
