// Modified Newtonian panel method (docs/physics.md §10.3): approximate force,
// moment and damping coefficients of a closed triangle mesh, and a whole
// database on an (alpha, beta, Mach) grid, flagged approximate.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "geometry/triangle_mesh.hpp"
#include "kernel/aero_database.hpp"
#include "kernel/vec3.hpp"

namespace dtraj::aero {

// Stagnation pressure coefficient of modified Newtonian theory at Mach M:
// Rayleigh pitot for M > 1, isentropic for M <= 1 (1 + M^2/4 below M = 1e-8,
// its limit), continuous at M = 1. Throws std::invalid_argument for M < 0 or
// not finite, or gamma <= 1.
double CpMaxModifiedNewtonian(double mach, double gamma = 1.4);

// A closed mesh as panels: outward unit normal, area, centroid.
struct Panel {
  Vec3d n_B;   // outward unit normal [1]
  double area_m2;
  Vec3d p_C_B_m;  // centroid [m]
};
struct NewtonianBody {
  std::string name;
  std::vector<Panel> panels;   // zero-area triangles left out
  double surface_area_m2 = 0.0;
  double volume_m3 = 0.0;
  Vec3d lo_m{0, 0, 0}, hi_m{0, 0, 0};  // bounding box
};

// Panels of a closed, outward-oriented triangle mesh in body axes (x forward,
// y right, z down). Throws InputError naming `source` and the first edge
// that is open (used once), shared by more than two triangles or by two
// triangles of the same orientation, or a mesh of volume <= 0 (inward
// normals).
NewtonianBody MakeNewtonianBody(const TriangleMesh& mesh, const std::string& source);

struct NewtonianCoefficients {
  std::array<double, kNumStaticCoefs> c{};    // CX CY CZ Cl Cm Cn
  std::array<double, kNumDampingCoefs> d{};   // Clp Cmq Cnr Clr Cnp
};

// Coefficients of the body in the flow direction u_hat (unit (u, v, w)/V)
// for stagnation coefficient cp_max, reference area S, length L and moment
// point p_Ref: Cp = cp_max sin^2(theta) on panels with sin(theta) = u_hat.n
// > 0, F = -sum Cp A n / S, M = sum (c - p_Ref) x F_i / (S L). Damping: the
// quasi-steady rate derivatives of docs/physics.md §10.3 (panel velocity u_hat + (2/L) w^ x
// (c - p_Ref), rotation about p_Ref), taken analytically at zero rate, which
// is the limit of the central difference.
NewtonianCoefficients EvaluateNewtonian(const NewtonianBody& body, const Vec3d& u_hat, double cp_max, double S_m2,
                                        double L_m, const Vec3d& p_Ref_B_m);

struct NewtonianOptions {
  double alpha_step_deg = 10.0, beta_step_deg = 10.0;  // divide 90 deg
  std::vector<double> mach;                            // strictly increasing, >= 0
  std::optional<double> cp_max;                        // replaces Cp_max(M) (classical Newtonian: 2)
  double ref_area_m2 = 0.0;    // 0: surface area / 4 (mean projected area of a convex body)
  double ref_length_m = 0.0;   // 0: largest bounding-box extent
  Vec3d p_Ref_B_m{0, 0, 0};    // moment reference point
  bool damping = true;         // also Clp Cmq Cnr Clr Cnp
  std::string shape, provenance;
};

// The database over alpha -180..180, beta -90..90 deg and the Mach list,
// every node evaluated directly (no symmetry assumed), approximate = true.
// Throws std::invalid_argument for bad options.
AeroDatabase MakeNewtonianDatabase(const NewtonianBody& body, const NewtonianOptions& opt);

}  // namespace dtraj::aero
