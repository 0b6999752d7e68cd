// Loci / Loci-CHEM inputs (docs/field_formats.md §2): .vog grids (HDF5) with every cell
// shape through its faces and boundary names by Ident, and the CHEM output/
// directory (nodal r, t, pg, a, v plus Pambient; grid_pos; topo). Errors throw
// InputError naming the file, the dataset or cluster, and what was wrong.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "geometry/gas_nodes.hpp"
#include "geometry/poly_mesh.hpp"
#include "io/input_error.hpp"

namespace dtraj {

struct VogBoundary {
  std::int32_t tag = 0;       // t = -cr of its faces
  std::string name;           // surface_info name with @Ident == tag, else "BC_<tag>"
  std::int64_t num_faces = 0;
};

struct VogVolumeTag {
  std::string name;           // cell_info group name ("Main" when absent)
  std::int32_t ident = 0;
  std::vector<std::pair<std::int64_t, std::int64_t>> intervals;  // inclusive 0-based cell ids
};

struct VogGrid {
  std::string path;
  PolyMesh mesh;
  std::vector<VogBoundary> boundaries;   // sorted by tag; named surfaces without faces are kept with 0 faces
  std::vector<VogVolumeTag> volume_tags;
  std::int64_t num_tri_faces = 0, num_quad_faces = 0, num_poly_faces = 0;
  std::int64_t num_tet = 0, num_pyramid = 0, num_prism = 0, num_hex = 0, num_general = 0;
  std::int64_t num_clusters = 0;
  std::int64_t num_cluster_bytes = 0;    // size of /face_info/cluster_info
  Vec3d bbox_min_W{0, 0, 0}, bbox_max_W{0, 0, 0};  // bounds of the nodes [m]
  double total_volume_m3 = 0;
  std::vector<std::string> warnings;     // e.g. a named surface with no faces, tag gaps/overlaps
};

// Reads and validates a .vog (cluster codec checks, closure and positive
// volumes, §2.1). Throws InputError "PATH: ..." naming the dataset, or the
// cluster and byte, or the cell; HDF5's own error printing is suppressed and a
// file HDF5 refuses (e.g. an unfinished write) is reported with the reason.
VogGrid ReadVog(const std::string& path);

// One solution of a Loci output/ directory.
struct LociSolution {
  std::string iteration;     // the opaque <it> string
  double time_s = std::numeric_limits<double>::quiet_NaN();           // from timestep_txt (NaN when absent)
  NodalGas gas;              // P = pg + Pambient; in .vog node order
  double pambient_Pa = 0;    // from Pambient_par, or the value given when it is absent
  // node positions from grid_pos.<it>_<case>, else grid_pos.<case> (a missing or
  // 0-byte file skipped); empty when neither exists: use the .vog positions
  std::vector<Vec3d> p_W;
  std::string grid_pos_file;  // the file p_W came from ("" when empty)
  // Loci's nodal overset iblank from grid_iblank.<it>_<case> (a cell whose nodes
  // are all >= 2 is blanked: BlankedCells); empty when the file is absent: nothing blanked
  std::vector<std::uint8_t> iblank;
  std::string iblank_file;    // the file iblank came from ("" when absent)
  std::vector<std::string> extra_variables;  // other _sca/_vec files present (not read)
};

// The iterations present in `output_dir` for case `case_name` (from r_sca.<it>_<case>;
// an <it> with '_' or '.' is taken as another case's), in a stable order: by time when
// every iteration has a timestep_txt file, else numerically when all are integers,
// else by name. Empty when there are none; throws InputError when the folder is missing.
std::vector<std::string> ListLociIterations(const std::string& output_dir, const std::string& case_name);

// Reads r, t, pg, a, v and Pambient of one iteration, and grid_pos and
// grid_iblank where present; `num_nodes` must match.
// `pambient_Pa` replaces a missing Pambient_par (an error otherwise).
LociSolution ReadLociSolution(const std::string& output_dir, const std::string& case_name,
                              const std::string& iteration, std::size_t num_nodes,
                              std::optional<double> pambient_Pa = std::nullopt);

// The text of `dtraj field info` for a .vog (and optionally its solutions):
// counts, cell shapes, boundaries, volume tags, bounds, variable ranges,
// blanked nodes and cells.
std::string DescribeVog(const VogGrid& grid, const std::vector<LociSolution>& solutions);

}  // namespace dtraj
