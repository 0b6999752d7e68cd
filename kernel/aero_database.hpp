// Aerodynamic coefficient database of one debris shape, as loaded from a file
// (io/aero_db_io.hpp) or built by a tool (kernel/aero_sphere.hpp).
//
// Conventions (docs/conventions.md §7-8, docs/physics.md §2): body axes x forward, y right,
// z down; F_B = qbar S (CX, CY, CZ); M_B = qbar S L (Cl, Cm, Cn) about the
// reference point; damping Cl += Clp p^ + Clr r^, Cm += Cmq q^,
// Cn += Cnr r^ + Cnp p^ with p^ = p L / (2 V).
//
// Every coefficient lives on one grid of ordinates shared by all tables:
// angle of attack alpha, sideslip beta (both radians here, degrees in files)
// and Mach number, each strictly increasing. A coefficient is either a
// constant or a table with one value per grid node.
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "kernel/quat.hpp"

namespace dtraj {

enum StaticCoef : int { kCX = 0, kCY, kCZ, kCl, kCm, kCn, kNumStaticCoefs };
enum DampingCoef : int { kClp = 0, kCmq, kCnr, kClr, kCnp, kNumDampingCoefs };

inline constexpr std::array<const char*, kNumStaticCoefs> kStaticCoefNames = {"CX", "CY", "CZ",
                                                                              "Cl", "Cm", "Cn"};
inline constexpr std::array<const char*, kNumDampingCoefs> kDampingCoefNames = {"Clp", "Cmq", "Cnr",
                                                                                "Clr", "Cnp"};

// One coefficient: a constant, or a value at every node of the grid.
struct CoefficientData {
  bool present = false;       // given in the file (absent damping terms are zero)
  bool constant = true;       // if true, `value` holds everywhere
  double value = 0.0;         // the constant [1]
  std::vector<double> table;  // (n_mach x n_beta x n_alpha), alpha fastest [1]
};

struct AeroDatabase {
  std::string shape;       // shape name, e.g. "sphere"
  std::string provenance;  // where the numbers came from (free text, one line)
  bool approximate = false;  // true for engineering estimates (e.g. Newtonian)

  double ref_area_m2 = 0.0;    // reference area S [m^2]
  double ref_length_m = 0.0;   // reference length L [m]
  Vec3d p_Ref_B_m{0, 0, 0};    // moment reference point in the shape's body axes [m]

  std::vector<double> alpha_rad;  // angle-of-attack ordinates, strictly increasing [rad]
  std::vector<double> beta_rad;   // sideslip ordinates, strictly increasing [rad]
  std::vector<double> mach;       // Mach ordinates, strictly increasing [1]

  std::array<CoefficientData, kNumStaticCoefs> statics;    // all six required
  std::array<CoefficientData, kNumDampingCoefs> damping;   // optional, absent = 0

  // Largest |p^|, |q^|, |r^| the damping data are valid for; larger
  // non-dimensional rates are clamped to it and the clamp is counted.
  double rate_hat_max = std::numeric_limits<double>::infinity();

  std::string source;  // file it was read from, for messages ("" if built)

  std::size_t NumNodes() const { return alpha_rad.size() * beta_rad.size() * mach.size(); }
  // Storage index of node (ia, ib, im): alpha fastest, Mach slowest.
  std::size_t NodeIndex(std::size_t ia, std::size_t ib, std::size_t im) const {
    return (im * beta_rad.size() + ib) * alpha_rad.size() + ia;
  }
  static double At(const CoefficientData& c, std::size_t node) {
    return c.constant ? c.value : c.table[node];
  }
};

}  // namespace dtraj
