// Run outputs: one history CSV per trajectory (columns in docs/case_format.md,
// "Outputs"), written atomically like every output (io/atomic_file.hpp, which
// this header brings in for the writers that include it). The run summary is
// written by io/ensemble_writers.hpp.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/column_table.hpp"
#include "io/units.hpp"
#include "kernel/trajectory.hpp"

namespace dtraj {

// Shortest decimal text that reads back to exactly x (std::to_chars).
std::string FormatNumber(double x);

// History columns, in order: t_s, position x_m y_m z_m and velocity
// vx_mps vy_mps vz_mps in W, attitude q0..q3 (q_WB, scalar first), Euler
// angles psi_deg theta_deg phi_deg (3-2-1, B relative to the level frame L),
// body rates p_degps q_degps r_degps (w_B, deg/s like the input), alpha_deg,
// beta_deg, mach, qbar_Pa, aero force Fx_N Fy_N Fz_N (body axes; world axes
// in 3-DOF mode) and moment about the CM Mx_Nm My_Nm Mz_Nm (body axes), and
// altitude_m above the datum, wall_distance_m to the nearest facility surface
// (NaN beyond kWallQueryRadius_m or without [[surfaces]]). These are the SI
// columns of the flat Earth.
const std::vector<std::string>& HistoryColumns();
// The columns for `env` in `units`: the same in those units (x_ft,
// vx_ftps, qbar_psf, Fx_lbf, Mx_ftlbf, altitude_ft, ... with units = "US"),
// and with the Earth model (env.earth.on) Euler angles relative to local NED
// and, after wall_distance, lat_deg lon_deg (geodetic), vn ve vd (velocity
// relative to the Earth in local NED), eci_x eci_y eci_z eci_vx eci_vy eci_vz
// (inertial position and velocity; ECI = ECEF at t = 0), gn ge gd g (the
// gravitation in local NED and its magnitude), tas (true airspeed), density,
// pressure, temperature, sound_speed (ambient atmosphere), each name ending
// in its unit (docs/case_format.md). With `coefficients` ([output]
// history_coefficients), the aero coefficients as applied follow at the end:
// CX CY CZ Cl Cm Cn (body axes, moments about the aero reference point) and
// CD CYw CL (wind axes), see AeroCoefficients.
std::vector<std::string> HistoryColumns(const Environment& env, UnitSystem units = UnitSystem::kSI,
                                        bool coefficients = false);

void WriteHistoryCsv(std::ostream& os, const Environment& env, const std::vector<HistoryRow>& rows,
                     UnitSystem units = UnitSystem::kSI, bool coefficients = false);
// The same values as a table (numbers only): what an embedding reads.
ColumnTable HistoryTable(const Environment& env, const std::vector<HistoryRow>& rows, UnitSystem units = UnitSystem::kSI,
                         bool coefficients = false);
void WriteHistoryFile(const std::string& path, const Environment& env, const std::vector<HistoryRow>& rows,
                      UnitSystem units = UnitSystem::kSI, bool coefficients = false);

}  // namespace dtraj
