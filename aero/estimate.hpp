// Coefficient estimation from trajectories (`dtraj aero estimate`, LODTA's
// parameter-estimation verification): from the 6-DOF history of a body of
// revolution (axis = body x), the aerodynamic force and moment are recovered
// from the motion alone, by differentiating the recorded velocity and body
// rates, and compared with the database at the same (alpha, beta, Mach).
//
// Method, per history row i with two rows on each side:
//   a_W   = dv_W/dt       5-point finite difference on the (possibly
//   wdot_B = dw_B/dt      non-uniform) times t_{i-2} .. t_{i+2}: the
//                         derivative at t_i of the quartic through the five
//                         rows (Fornberg's weights). Error O(h^4) for a smooth
//                         motion, h^4/30 |f^(5)| on a uniform grid; where the
//                         acceleration has a kink (the table's trilinear
//                         interpolant crossing a node), at most (h/6) |jump of
//                         da/dt| on a uniform grid.
//   F_B   = m R_WB^T (a_W - g_W)                 (gravity removed in W)
//   M_B   = I_B wdot_B + w_B x (I_B w_B)         (Euler's equations, about the CM)
//   C_F   = F_B / (qbar S),  C_M = M_B / (qbar S L)
// with qbar, alpha, beta and Mach the history's own columns. The aero force
// and moment columns of the history (Fx_N ... Mz_Nm) are NOT used.
// Axisymmetric reduction in the plane of alpha_t (docs/physics.md §10.2), phi_a =
// atan2(sin beta, sin alpha cos beta):
//   CA = -CX,  CN = -(CY sin phi_a + CZ cos phi_a),  Cm = Cm_B cos phi_a - Cn_B sin phi_a
// and the out-of-plane residues CN_out = CY cos phi_a - CZ sin phi_a,
// Cm_out = Cm_B sin phi_a + Cn_B cos phi_a (zero for an axisymmetric body
// without damping).
// The table side is the engine's own load model (kernel/aero_loads.hpp) at
// the row's alpha, beta, Mach, qbar, airspeed and rates: the trilinear lookup,
// damping at the recorded rates (with the low-speed guard and the rate_hat_max
// clamp), and the transfer to the CM, reduced the same way.
#pragma once

#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "kernel/aero_database.hpp"
#include "kernel/quat.hpp"

namespace dtraj::aero {

// The columns of a dtraj history (docs/case_format.md, "trajectories/<id>.csv")
// that the estimator reads, converted to SI and radians.
struct HistorySamples {
  std::string source;            // file name for messages
  std::vector<int> line;         // line of each row in the file
  std::vector<double> t_s;       // time [s], strictly increasing
  std::vector<Vec3d> v_W_mps;    // CM velocity in W [m/s]
  std::vector<Quatd> q_WB;       // attitude (normalised on reading)
  std::vector<Vec3d> w_B_radps;  // body rates, B relative to inertial space, in B [rad/s]
  std::vector<double> alpha_rad, beta_rad, mach, qbar_Pa;
  std::size_t size() const { return t_s.size(); }
};

// Reads a history CSV (SI or US columns: vx_mps or vx_ftps, qbar_Pa or
// qbar_psf). Throws InputError naming the file and line: a missing column
// (listing what is needed), a field that is not a finite number (naming the
// column), fewer than 5 rows, time not strictly increasing, a zero
// quaternion, a history of the Earth model (column lat_deg: the rotating
// frame is not modelled), qbar < 0 or mach < 0.
HistorySamples ReadHistoryCsv(const std::string& path);
HistorySamples ParseHistoryCsv(std::string_view text, const std::string& name_for_messages);

struct EstimateOptions {
  double mass_kg = 0.0;                       // > 0
  Mat3d I_B{{0, 0, 0, 0, 0, 0, 0, 0, 0}};     // inertia tensor about the CM, in B [kg m^2]
  double ref_area_m2 = 0.0;                   // 0: the database's
  double ref_length_m = 0.0;                  // 0: the database's
  Vec3d cm_offset_B_m{0, 0, 0};               // CM relative to the aero reference point (the case's cm_offset), on the axis
  Vec3d g_W_mps2{0, 0, -9.80665};             // gravity in W
  Vec3d wind_W_mps{0, 0, 0};                  // uniform wind: airspeed V = |v_W - wind| (for the damping terms)
  double min_qbar_Pa = 0.0;                   // rows with qbar <= this are skipped (too little signal)
  double axisymmetry_tolerance = 1e-3;        // largest accepted deviation from rotational symmetry [1]
  double v_min_damping_mps = 0.0;             // the engine's optional damping guard V_min (0: none, the default)
};

// One estimated row: the axisymmetric coefficients from the motion (est)
// and from the database (tab), about the CM.
struct EstimateRow {
  int line = 0;
  double t_s = 0.0;
  double alpha_t_deg = 0.0, phi_a_deg = 0.0, mach = 0.0, qbar_Pa = 0.0;
  double CA_est = 0, CN_est = 0, Cm_est = 0;  // estimated from the motion
  double CA_tab = 0, CN_tab = 0, Cm_tab = 0;  // the table (Cm with the damping at the row's rates)
  double Cm_damp_tab = 0;                     // the table's damping part of Cm_tab
  double CN_out_est = 0, Cm_out_est = 0;      // out-of-plane residues of the estimate
  double CN_out_tab = 0, Cm_out_tab = 0;      // the same of the table (damping makes Cm_out nonzero)
  bool out_of_table = false;                  // the lookup was clamped at the table edge
};

struct ErrorStats {
  double rms = 0.0, max = 0.0;  // of |est - tab|
  int max_line = 0;             // history line of the largest
};

struct EstimateResult {
  std::vector<EstimateRow> rows;
  ErrorStats CA, CN, Cm, CN_out, Cm_out;  // CN_out/Cm_out: est - tab of the out-of-plane residues
  std::size_t skipped_ends = 0;      // the first and last two rows (no centred stencil)
  std::size_t skipped_low_qbar = 0;  // rows with qbar <= min_qbar_Pa or airspeed ~ 0
  std::size_t skipped_uneven = 0;    // stencils with a step < 1/4 of their longest (e.g. a last step cut short)
  std::size_t out_of_table = 0;      // rows whose lookup was clamped
  double max_flow_mismatch_deg = 0.0;  // largest angle between the history's (alpha, beta) and v_W - wind in B
  int max_flow_mismatch_line = 0;
  std::vector<std::string> warnings;
};

// Throws InputError naming the database file when the table is not a body of
// revolution about x within `tolerance` (aero check's revolution symmetry:
// every node whose alpha_t is a node of the beta = 0 row, docs/physics.md §10.2).
void CheckAxisymmetric(const AeroDatabase& db, double tolerance);

// The estimate of every row with a centred stencil and enough signal.
// Throws std::invalid_argument for bad options (mass, inertia, reference
// values, an off-axis CM) and InputError (from CheckAxisymmetric).
EstimateResult EstimateCoefficients(const HistorySamples& h, const AeroDatabase& db, const EstimateOptions& opt);

// The comparison table (every `every`-th row; 0: about 40 rows) and the
// summary statistics, as `dtraj aero estimate` prints them.
std::string FormatEstimateReport(const HistorySamples& h, const AeroDatabase& db, const EstimateResult& r,
                                 std::size_t every = 0);

// CSV of every estimated row: line, t_s, alpha_t_deg, phi_a_deg, mach,
// qbar_Pa, CA_est, CA_tab, dCA, CN_est, CN_tab, dCN, Cm_est, Cm_tab, dCm,
// Cm_damp_tab, CN_out_est, CN_out_tab, Cm_out_est, Cm_out_tab, out_of_table.
void WriteEstimateCsv(std::ostream& os, const EstimateResult& r);

// Weights w_k of the first derivative at x0 from the values at nodes x[k]
// (any distinct nodes; Fornberg 1988): f'(x0) ~ sum_k w_k f(x_k), exact for
// polynomials of degree < n.
std::vector<double> DerivativeWeights(const std::vector<double>& x, double x0);

}  // namespace dtraj::aero
