// One facility surface as a model describes it ([[surfaces]],
// docs/case_format.md): where its triangles come from, how it is placed and
// what a body does on contact. io/facility_loader.hpp builds the facility
// (geometry/facility.hpp) from a list of these.
#pragma once

#include <memory>
#include <string>

#include "geometry/facility.hpp"
#include "io/input_error.hpp"

namespace dtraj {

enum class SurfaceSource { kMeshFile, kLociBoundary, kPlot3dWall };

struct SurfaceSpec {
  std::string name;
  FileLoc where;                          // the [[surfaces]] table, for messages
  SurfaceSource source = SurfaceSource::kMeshFile;
  std::string mesh;                       // kMeshFile: the STL/OBJ file (resolved), or a name for mesh_data
  std::shared_ptr<const TriangleMesh> mesh_data;  // kMeshFile: the mesh itself instead of the file (in mesh units)
  std::string boundary;                   // kLociBoundary: the boundary's name in the .vog
  int block = 0;                          // kPlot3dWall: 0-based block
  char axis = 'k';                        //   index direction of the plane
  int index = 0;                          //   0-based plane index (-1: the last)
  double scale = 1.0;                     // mesh units -> m (mesh files)
  Vec3d rotate_deg{0, 0, 0};              // yaw, pitch, roll (3-2-1), applied after scaling (mesh files)
  Vec3d translate_W{0, 0, 0};             // then this shift [m] (mesh files); W, or the motion's frame
  int motion = -1;                        // >= 0: an index into Scenario::motions; the mesh is placed in that
                                          // motion's frame and moves with it
  SurfaceBehaviour behaviour;
};

}  // namespace dtraj
