// Coefficient samples as they come from CFD runs or a panel code, before
// they become a database: one row per (alpha, beta, Mach) with the six
// static coefficients about the symmetry centre and optional damping
// derivatives, each row remembering its line in the source file.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "kernel/aero_database.hpp"

namespace dtraj::aero {

struct CoefficientRow {
  double alpha_deg = 0.0, beta_deg = 0.0, mach = 0.0;
  std::array<double, kNumStaticCoefs> c{};    // CX CY CZ Cl Cm Cn, body axes, about the body origin [1]
  std::array<double, kNumDampingCoefs> d{};   // Clp Cmq Cnr Clr Cnp (0 where absent) [1]
  int line = 0;                               // line in the source file (0: not from a file)
};

struct CoefficientRows {
  std::string source;                                  // file name for messages
  std::array<bool, kNumDampingCoefs> damping_present{};  // which damping columns were given
  std::vector<CoefficientRow> rows;
};

}  // namespace dtraj::aero
