// Builds the facility a case names ([[surfaces]], docs/case_format.md): each
// surface's triangles (an STL/OBJ file, a boundary of the case's Loci grid,
// or a wall plane of its Plot3D grid), placed in W, with its role and
// rebound model, as one Embree scene.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "geometry/facility.hpp"
#include "io/field_loader.hpp"
#include "io/input_error.hpp"

namespace dtraj {

enum class SurfaceSource { kMeshFile, kLociBoundary, kPlot3dWall };

struct SurfaceSpec {
  std::string name;
  FileLoc where;                          // the [[surfaces]] table, for messages
  SurfaceSource source = SurfaceSource::kMeshFile;
  std::string mesh;                       // kMeshFile: the STL/OBJ file (resolved)
  std::string boundary;                   // kLociBoundary: the boundary's name in the .vog
  int block = 0;                          // kPlot3dWall: 0-based block
  char axis = 'k';                        //   index direction of the plane
  int index = 0;                          //   0-based plane index (-1: the last)
  double scale = 1.0;                     // mesh units -> m (mesh files)
  Vec3d rotate_deg{0, 0, 0};              // yaw, pitch, roll (3-2-1), applied after scaling (mesh files)
  Vec3d translate_W{0, 0, 0};             // then this shift [m] (mesh files)
  SurfaceBehaviour behaviour;
};

struct LoadedFacility {
  std::shared_ptr<const Facility> facility;
  std::vector<std::string> warnings;
  std::string summary;                    // one line: surfaces and triangles
};

// Grid surfaces need the case's field (its grid, placed as the field is).
// Throws InputError naming the file or the [[surfaces]] entry.
LoadedFacility LoadFacility(const std::vector<SurfaceSpec>& specs, const FieldSpec* field);

}  // namespace dtraj
