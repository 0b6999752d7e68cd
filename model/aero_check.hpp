// Whether an aero database held in memory (loaded, or built in code) is one
// the engine can interpolate: the shape checks the database reader makes on
// a file (docs/aero_format.md), on the object.
#pragma once

#include <string>

#include "kernel/aero_database.hpp"

namespace dtraj {

// Empty if `db` is usable, else what is wrong: every ordinate non-empty,
// finite and strictly increasing (alpha within [-180, 180] deg, beta within
// [-90, 90] deg, Mach >= 0), all six static coefficients present, every
// table with one finite value per grid node, rate_hat_max > 0.
std::string CheckAeroDatabase(const AeroDatabase& db);

}  // namespace dtraj
