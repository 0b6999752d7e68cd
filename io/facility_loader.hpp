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
#include "kernel/motion.hpp"
#include "model/surface_spec.hpp"

namespace dtraj {

struct LoadedFacility {
  std::shared_ptr<const Facility> facility;
  std::vector<std::string> warnings;
  std::string summary;                    // one line: surfaces and triangles
};

// Grid surfaces need the case's field (its grid, placed as the field is,
// and moving with field_motion if it moves); a moving mesh surface names one
// of `motions`. Throws InputError naming the file or the [[surfaces]] entry.
LoadedFacility LoadFacility(const std::vector<SurfaceSpec>& specs, const FieldSpec* field,
                            const std::vector<Motion>& motions = {},
                            std::shared_ptr<const Motion> field_motion = nullptr);

}  // namespace dtraj
