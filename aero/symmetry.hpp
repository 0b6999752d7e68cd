// Symmetry expansion of coefficient data to the full (alpha, beta) sphere
// (docs/physics.md §10.1 octant expansion, docs/physics.md §10.2 axisymmetric alpha sweep), with the
// consistency checks that refuse data contradicting the declared symmetry.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "aero/coefficient_rows.hpp"
#include "kernel/aero_database.hpp"

namespace dtraj::aero {

enum class Symmetry {
  kOctant,      // three mirror planes (box, plate, brick): data alpha, beta in [0, 90] deg
  kRevolution,  // body of revolution about x: data a beta = 0 sweep, alpha_t in [0, 180] deg
};
// "octant" or "revolution"; std::invalid_argument otherwise.
Symmetry ParseSymmetry(std::string_view text);
const char* SymmetryName(Symmetry s);

// Signs of one mirror (docs/physics.md §10.1 table): s for CX CY CZ Cl Cm Cn, sr
// for the rates p q r. A damping derivative dC_j/dk^ mirrors with s_j sr_k.
struct MirrorSigns {
  std::array<double, kNumStaticCoefs> s;
  std::array<double, 3> sr;
};
inline constexpr MirrorSigns kMirrorY{{1, -1, 1, -1, 1, -1}, {-1, 1, -1}};   // xz plane: (alpha, -beta)
inline constexpr MirrorSigns kMirrorZ{{1, 1, -1, -1, -1, 1}, {-1, -1, 1}};   // xy plane: (-alpha, beta)
inline constexpr MirrorSigns kMirrorX{{-1, 1, 1, 1, -1, -1}, {1, -1, -1}};   // yz plane: (180 - alpha, beta)

// Sign of damping derivative `d` (kClp ... kCnp) under the combined mirror
// with static signs s and rate signs sr: s_C * s_k for dC/dk^.
double DampingSign(const std::array<double, kNumStaticCoefs>& s, const std::array<double, 3>& sr, int d);

// Which coefficient and which rate each damping derivative pairs:
// Clp = dCl/dp^, Cmq = dCm/dq^, Cnr = dCn/dr^, Clr = dCl/dr^, Cnp = dCn/dp^.
inline constexpr std::array<int, kNumDampingCoefs> kDampingCoef = {kCl, kCm, kCn, kCl, kCn};
inline constexpr std::array<int, kNumDampingCoefs> kDampingRate = {0, 1, 2, 2, 0};

struct ExpandOptions {
  Symmetry symmetry = Symmetry::kOctant;
  // Largest |value| accepted where the symmetry requires 0, and largest
  // alpha-dependence accepted at beta = 90 deg [1]. Values within it are set
  // to exactly 0 there, so that mirror copies meet without a jump.
  double tolerance = 1e-6;
  // Revolution only: the output grid, steps dividing 90 deg.
  double alpha_step_deg = 5.0, beta_step_deg = 5.0;
  std::string shape, provenance;
  double ref_area_m2 = 0.0, ref_length_m = 0.0;  // > 0
};

// Data problems against the declared symmetry, one "FILE:LINE: message" per
// offending row and coefficient (empty: consistent). Also reports rows
// outside the symmetry's data range, duplicated nodes and missing grid nodes.
std::vector<std::string> CheckSymmetry(const CoefficientRows& rows, const ExpandOptions& opt);

// The full database (alpha -180 ... 180, beta -90 ... 90 deg) from octant data
// on a complete grid alpha x beta x Mach within [0, 90] x [0, 90] deg that
// includes 0 and 90 deg on both axes. Output alpha nodes are a, -a, 180 - a
// and a - 180 for the data nodes a, beta nodes b and -b; each output node is
// the sign-mirrored copy of its data node (exact, no interpolation). Damping
// derivatives given in the data are expanded with s_C sr_k.
// Throws InputError (first offending row, and how many there are) when
// CheckSymmetry finds anything.
AeroDatabase ExpandOctant(const CoefficientRows& rows, const ExpandOptions& opt);

// The full database from a beta = 0 sweep over alpha_t = alpha in [0, 180]
// deg (including 0 and 180) per Mach, moments about a point on the x axis,
// by docs/physics.md §10.2: at each output node alpha_t = angle between x and the
// flow, phi_a = atan2(sin b, sin a cos b); CX = -CA(alpha_t), CY = -CN sin phi,
// CZ = -CN cos phi, Cl = Cl(alpha_t), Cm = Cm_t cos phi, Cn = -Cm_t sin phi,
// with CA = -CX, CN = -CZ, Cm_t = Cm of the sweep, interpolated linearly in
// alpha_t (exact where alpha_t is a sweep node). Damping: Clp(alpha_t), and
// Cmq(alpha_t) applied isotropically (Cnr = Cmq, no cross terms); Cnr, Clr
// and Cnp columns are refused. Throws InputError as ExpandOctant.
AeroDatabase ExpandRevolution(const CoefficientRows& rows, const ExpandOptions& opt);

// alpha_t [deg] of the flow direction at (alpha, beta) [deg], as the
// revolution expansion computes it (atan2 form, accurate near 0 and 180).
double TotalAngleOfAttackDeg(double alpha_deg, double beta_deg);

}  // namespace dtraj::aero
