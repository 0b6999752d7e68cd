// Forces and moments of CFD runs to coefficients (docs/conventions.md §7): from the
// reference area and length, the dynamic pressure, the moment reference
// point and the axis convention of the data, and the reference-point
// transfer of docs/conventions.md §9. Also reads the CSV of `dtraj aero expand`.
#pragma once

#include <array>
#include <string>
#include <string_view>

#include "aero/coefficient_rows.hpp"
#include "kernel/aero_database.hpp"
#include "kernel/vec3.hpp"

namespace dtraj::aero {

// The data's axes relative to dtraj's body axes (x forward, y right, z down):
// file axis i points along sign[i] times body axis axis[i]. Forces are polar
// vectors, v_B = R v_file; moments and rates are axial, M_B = det(R) R M_file.
struct AxisConvention {
  std::array<int, 3> axis{0, 1, 2};
  std::array<double, 3> sign{1, 1, 1};

  double Det() const;
  bool Permutes() const { return axis[0] != 0 || axis[1] != 1 || axis[2] != 2; }
  Vec3d Polar(const Vec3d& v_file) const;  // to body axes
  Vec3d Axial(const Vec3d& v_file) const;  // to body axes, times det(R)
};

// "body" (+x,+y,+z: x forward, y right, z down), "cfd" (-x,+y,-z: x aft,
// y right, z up, the usual CFD grid of a nose-first body), or three signed
// body axes for the file's x, y and z, e.g. "-x,+y,-z" or "+x,-z,+y".
// Throws std::invalid_argument naming what was expected.
AxisConvention ParseAxes(std::string_view text);

struct ReferenceValues {
  double area_m2 = 0.0;    // reference area S [m^2]
  double length_m = 0.0;   // reference length L [m]
  double qbar_Pa = 0.0;    // dynamic pressure of every run; 0: from the CSV's qbar column [Pa]
  // Point the file's moments are taken about, from the symmetry centre (the
  // body origin), in the file's axes [m].
  Vec3d p_MomentRef_file_m{0, 0, 0};
  AxisConvention axes;
};

// Coefficients CX..Cn in body axes about the body origin from a force [N]
// and a moment [N m] about p_MomentRef in the file's axes, at dynamic
// pressure qbar [Pa]: C_F = R F / (qbar S), C_M = det(R) R M / (qbar S L),
// then transferred from the moment point to the origin (docs/conventions.md §9).
std::array<double, kNumStaticCoefs> ForcesToCoefficients(const Vec3d& F_file_N, const Vec3d& M_file_Nm, double qbar_Pa,
                                                         const ReferenceValues& ref);

// docs/conventions.md §9: static coefficients with moments about r_ref to moments about r_new,
// delta = r_ref - r_new in body axes [m], L the reference length [m]:
// Cl += (dy CZ - dz CY)/L, Cm += (dz CX - dx CZ)/L, Cn += (dx CY - dy CX)/L.
std::array<double, kNumStaticCoefs> TransferMomentReference(const std::array<double, kNumStaticCoefs>& c,
                                                            const Vec3d& delta_m, double length_m);

// Moves a database's moment reference point to p_NewRef_B (statics only:
// rate derivatives depend on the moment point and are left as they are).
void TransferDatabaseReference(AeroDatabase* db, const Vec3d& p_NewRef_B_m);

// Reads the CFD table of `dtraj aero expand`: columns alpha and mach (and
// beta, 0 when absent; angles in degrees), then either the loads Fx Fy Fz
// [N] Mx My Mz [N m] or the coefficients CX CY CZ Cl Cm Cn, optionally qbar
// [Pa] per row (else ref.qbar_Pa) and the damping derivatives Clp Cmq Cnr
// Clr Cnp (non-dimensional; not with an axis convention that swaps axes).
// Column names match without regard to case. Throws InputError naming the
// file, the line and what was expected.
CoefficientRows ReadCoefficientCsv(const std::string& path, const ReferenceValues& ref);

}  // namespace dtraj::aero
