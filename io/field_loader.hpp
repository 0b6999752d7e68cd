// Builds the CFD flow field a case names ([field], docs/case_format.md):
// reads the Plot3D grid and Q files (or a ParaView .p3d series), the Loci
// .vog and output/ directory, or a CGNS file, converts to the dimensional gas
// state, places the grid in the world frame and assembles the time snapshots.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/input_error.hpp"
#include "geometry/moving_field.hpp"
#include "io/plot3d_reader.hpp"
#include "kernel/flow_field.hpp"
#include "kernel/motion.hpp"

namespace dtraj {

enum class FieldFormat { kPlot3d, kLoci, kCgns };

struct FieldSpec {
  FieldFormat format = FieldFormat::kPlot3d;
  FileLoc where;                        // the [field] table, for messages
  std::string grid;                     // Plot3D grid file, Loci .vog or CGNS file (resolved paths)
  std::vector<std::string> solutions;   // Plot3D Q files, one per snapshot
  std::string meta;                     // ParaView .p3d meta file (instead of grid + solutions)
  std::vector<double> times_s;          // snapshot times; empty: from the files (or 0 for one snapshot)
  Plot3dHints hints;                    // Plot3D layout hints
  ReferenceState reference;             // Plot3D nondimensional -> dimensional (CGNS: when reference_given)
  bool reference_given = false;         // CGNS: the case gave [field.reference] (Plot3D always does)
  double length_unit_m = 1.0;           // grid length unit [m]
  Vec3d origin_W{0, 0, 0};              // where the grid's origin lies in W [m]
  std::string output_dir;               // Loci output/ directory
  std::string case_name;                // Loci case name (default: the .vog's stem)
  std::vector<std::string> iterations;  // Loci iterations; empty: all
  std::optional<double> pambient_Pa;    // Loci: replaces a missing Pambient_par
  int motion = -1;                      // >= 0: the grid moves with this motion (an index into the case's motions)
  std::vector<int> motion_blocks;       // Plot3D: only these blocks (0-based) move; empty: all
  GasVelocityFrame velocity_frame = GasVelocityFrame::kWorld;  // what the solution's velocities are (a moving grid)
};

struct LoadedField {
  std::shared_ptr<const FlowField> field;
  // The grid's motion (null: fixed): the case's, or the rigid motion fitted
  // to a grid that moves between snapshots. The field's grid surfaces move with it.
  std::shared_ptr<const Motion> motion;
  std::vector<std::string> warnings;    // for the user (free-stream checks, padding, unnamed surfaces)
  std::string summary;                  // one line: format, blocks/cells, snapshots, bounds
};

// `motions`: the case's, for spec.motion. A grid that moves between
// snapshots (a Loci grid_pos per iteration, a .p3d series of grid files) is
// accepted when the change is rigid (FitRigid's residual <= 1e-9 of the
// grid's extent): that motion, through the snapshots' times, moves the
// field. A CGNS file's structured zones become one structured field (zones
// in file order as blocks), its unstructured zones one unstructured field
// (their meshes side by side), both kinds a layered field with the
// structured zones first. Throws InputError naming the file and what was wrong.
LoadedField LoadField(const FieldSpec& spec, const std::vector<Motion>& motions = {});

}  // namespace dtraj
