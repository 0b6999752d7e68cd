// Plot3D grid, solution (Q, standard and OVERFLOW) and function files in every
// variant of docs/field_formats.md §1, with an auto-detection that must explain the whole
// file (§1.3) and reports ambiguity instead of guessing. User hints filter the
// candidates; they never skip validation. Errors throw InputError naming the
// file, the record or byte offset, and what was expected.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "geometry/gas_nodes.hpp"
#include "geometry/structured_grid.hpp"
#include "io/input_error.hpp"

namespace dtraj {

inline constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();

enum class Plot3dEncoding { kFortran, kC, kAscii };
enum class ByteOrder { kLittle, kBig };

// The layout of one file, as detected (or as forced by hints).
struct Plot3dLayout {
  Plot3dEncoding encoding = Plot3dEncoding::kFortran;
  ByteOrder byte_order = ByteOrder::kLittle;  // binary only
  int marker_bytes = 4;      // Fortran record markers: 4 or 8 (0 for C and ASCII)
  bool multi = true;         // starts with an ngrid record
  int ndim = 3;              // 3 or 2
  int real_bytes = 4;        // 4 or 8 (ASCII: 8)
  bool iblank = false;       // grid files only
  bool planes = false;       // PLANES records (one per k-plane), Fortran only
  bool subrecords = false;   // some record was split into Fortran sub-records

  std::string Describe() const;  // e.g. "Fortran unformatted, 4-byte markers, little-endian, multi-grid, 3D, float32, iblank"
};

// Any subset of the layout axes the user knows; unset ones are detected.
struct Plot3dHints {
  std::optional<Plot3dEncoding> encoding;
  std::optional<ByteOrder> byte_order;
  std::optional<int> marker_bytes;
  std::optional<bool> multi;
  std::optional<int> ndim;
  std::optional<int> real_bytes;
  std::optional<bool> iblank;
  std::optional<bool> planes;
};

struct Plot3dGrid {
  std::string path;
  Plot3dLayout layout;
  std::vector<StructuredBlock> blocks;  // coordinates as in the file (no length unit applied)
  std::vector<std::string> warnings;    // e.g. candidates dropped by the plausibility filter
};

struct Plot3dQBlock {
  int ni = 1, nj = 1, nk = 1;
  // Standard header (OVERFLOW: REFMACH, ALPHA, REY, TIME).
  double fsmach = 0, alpha_deg = 0, re = 0, time = 0;
  // OVERFLOW header only (NaN in standard files).
  double gaminf = kUnset, beta_deg = kUnset, tinf_R = kUnset, overflow_fsmach = kUnset;
  int nvar = 0;              // q1..q_nvar
  std::vector<double> q;     // variable-major: q[v * npts + idx], v = 0 .. nvar-1
  std::vector<std::int32_t> iblank;  // copied from the grid block; empty: every point valid
  // NaN or infinite values at blanked points (iblank 0, never served); at
  // any other point they are an error of the reader
  std::int64_t nonfinite_blanked = 0;

  std::size_t num_points() const { return static_cast<std::size_t>(ni) * nj * nk; }
};

struct Plot3dSolution {
  std::string path;
  Plot3dLayout layout;       // real_bytes re-derived for this file
  bool overflow = false;     // OVERFLOW Q variant (§1.2)
  int nq = 0, nqc = 0;       // OVERFLOW only: NQ and NQC from the dimensions record
  int ndim = 3;
  std::vector<Plot3dQBlock> blocks;
  std::vector<std::string> warnings;  // e.g. trailing padding bytes
};

struct Plot3dFunctionBlock {
  int ni = 1, nj = 1, nk = 1;
  int nvar = 0;
  std::vector<double> f;     // variable-major, as Plot3dQBlock::q
  std::int64_t nonfinite_blanked = 0;  // as Plot3dQBlock's
};

struct Plot3dFunction {
  std::string path;
  Plot3dLayout layout;
  std::vector<Plot3dFunctionBlock> blocks;
  std::vector<std::string> warnings;
};

Plot3dGrid ReadPlot3dGrid(const std::string& path, const Plot3dHints& hints = {});
// Q and function files inherit byte order, markers, multi and ndim from the
// grid (not the real width) and must match its blocks and dimensions.
// A NaN or infinite value at a point the grid does not blank is an error
// naming the file, the block, the count per variable and the first point.
Plot3dSolution ReadPlot3dSolution(const std::string& path, const Plot3dGrid& grid);
Plot3dFunction ReadPlot3dFunction(const std::string& path, const Plot3dGrid& grid);

// How nondimensional Q relates to the dimensional state (docs/field_formats.md §1.5).
enum class QScaling { kSpeedOfSound, kFreeStreamVelocity };

// Where the user knows the flow is undisturbed, for the free-stream check
// (§1.5): an axis-aligned box in the grid's own coordinates and units, as the
// grid file holds them (before a case's length_unit and origin place the grid
// in W). On a launch pad the outer faces hold the plume exit and the ground,
// so their medians are no free stream.
struct FreeStreamBox {
  Vec3d lo_grid{0, 0, 0}, hi_grid{0, 0, 0};  // corners, lo <= hi on every axis (z unused by 2D grids)
  FileLoc where;                             // where the user gave it: the error of an empty box points there
  std::string name = "free-stream box";      // how messages name it, e.g. "field.reference.freestream_box"
};

struct ReferenceState {
  double gamma = 1.4;
  double R_JpkgK = 287.05;
  // Two of these four (normally p and T); NaN = not given.
  double p_inf_Pa = kUnset, T_inf_K = kUnset, rho_inf_kgpm3 = kUnset, a_inf_mps = kUnset;
  double mach_inf = kUnset;         // needed for U-infinity scaling and the sanity check; NaN = not given
  double length_unit_m = 1;  // grid length unit
  QScaling scaling = QScaling::kSpeedOfSound;
  bool allow_unnormalised = false;  // convert even where q1 <= 0 or p* <= 0 (counted in warnings)
  // The free-stream check's medians: over the valid grid points in this box
  // (all blocks pooled); unset: over the outer faces of each block.
  std::optional<FreeStreamBox> freestream_box;
};

// Dimensional node state of one block. Throws InputError (naming the file and
// block) when the reference state is incomplete or the Q file is not
// normalised. The free-stream medians of the block's outer faces are appended
// to `warnings`, unless ref.freestream_box is set: that check pools the grid
// points of every block, so it is CheckFreeStreamBox's.
NodalGas ConvertQ(const Plot3dSolution& q, int block, const ReferenceState& ref,
                  std::vector<std::string>* warnings);

// The free-stream sanity check of §1.5 over all blocks: the user's M-infinity
// against the header's, the normalisation of every block, and the medians of
// ref.freestream_box (CheckFreeStreamBox) or, without a box, of the outer
// faces of each block. One warning per finding.
std::vector<std::string> CheckFreeStream(const Plot3dGrid& grid, const Plot3dSolution& q, const ReferenceState& ref);

// The medians of §1.5 over the valid (iblank != 0) grid points inside
// ref.freestream_box, all blocks pooled: one warning per median away from the
// free stream. Throws InputError at the box's `where` (the Q file when that is
// empty) when the box holds no valid grid point: a box in the wrong units or
// frame is an error, not a check that silently looks at nothing. Throws
// std::invalid_argument without a box.
std::vector<std::string> CheckFreeStreamBox(const Plot3dGrid& grid, const Plot3dSolution& q, const ReferenceState& ref);

// A ParaView .p3d meta file (JSON): the layout keys and the time series.
struct Plot3dSeriesEntry {
  double time = 0;
  std::string xyz, q, function;  // resolved against the meta file's folder; empty if absent
};
struct Plot3dMeta {
  Plot3dHints hints;
  std::optional<double> gamma, R;
  std::vector<Plot3dSeriesEntry> files;
};
Plot3dMeta ReadPlot3dMeta(const std::string& path);
// True when the file's first byte is '{' (a .p3d meta file, not a grid).
bool IsPlot3dMetaFile(const std::string& path);

// The Mach number a Q block header states: OVERFLOW FSMACH if non-zero, else
// REFMACH / fsmach (§1.2).
double HeaderMach(const Plot3dQBlock& b);

// The text of `dtraj field info` for a grid and its solution/function files:
// layout, blocks, dimensions, domain bounds and the range of every variable
// (blanked points excluded).
std::string DescribePlot3d(const Plot3dGrid& grid, const std::vector<Plot3dSolution>& solutions,
                           const std::vector<Plot3dFunction>& functions);

}  // namespace dtraj
