// Aero database of a sphere from a drag curve CD(M), and the closed-form
// sphere drag correlation of docs/physics.md §10.4.
#pragma once

#include <string>
#include <vector>

#include "kernel/aero_database.hpp"

namespace dtraj {

// A sphere feels drag along the air-relative velocity whatever its attitude:
// C = -CD(M) x_w with x_w = (cos a cos b, sin b, sin a cos b)
// (docs/conventions.md §7), so CX = -CD cos a cos b, CY = -CD sin b, CZ = -CD sin a cos b, the
// moments are 0 and there is no damping.
//
// alpha runs over [-180, 180] deg and beta over [-90, 90] deg in the given
// steps, which must divide 90 deg exactly (both, so that 0, +-90 and +-180
// deg are nodes, where sin and cos are then exactly 0 or +-1). A constant CD
// is the single-Mach case: mach = {0}, cd = {CD}. Throws std::invalid_argument
// for mach not strictly increasing, sizes that differ, cd not finite >= 0,
// reference values not finite > 0, or steps that do not divide 90 deg.
AeroDatabase MakeSphereDatabase(const std::vector<double>& mach, const std::vector<double>& cd,
                                double ref_area_m2, double ref_length_m, double alpha_step_deg,
                                double beta_step_deg, std::string provenance);

// Sphere CD(M) on the reference area pi R^2, the closed-form correlation of
// docs/physics.md §10.4 (attribution unverified; tests/kernel/aero_sphere_test.cpp pins its values):
// 0.45 M^2 + 0.424 for M <= 0.722, else
// 2.1 exp(-1.2 (M + 0.35)) - 8.9 exp(-2.2 (M + 0.35)) + 0.92.
double SphereCdCorrelation(double mach);

}  // namespace dtraj
