// Checks of an inertia tensor given for a body.
#pragma once

#include <string>

#include "kernel/quat.hpp"

namespace dtraj {

// Empty if I is a physical inertia tensor (symmetric within a relative 1e-9,
// positive definite, principal moments satisfying the triangle inequality
// within 1e-6: a flat plate meets it with equality), else what is wrong with
// it; values in the message are I / shown_unit (the unit the user gave them
// in). Symmetrises I in place.
std::string CheckInertia(Mat3d* I, double shown_unit = 1.0);

bool IsDiagonal(const Mat3d& I);

}  // namespace dtraj
