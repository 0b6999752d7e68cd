// Inertia checks (model/inertia.hpp).
#include "model/inertia.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "kernel/config.hpp"
#include "model/checks.hpp"

namespace dtraj {

namespace {

// Relative slack for symmetry of a given 3x3 tensor and for the triangle
// inequality of the principal moments. A flat plate satisfies the latter
// with equality, and inputs rounded to a few digits can miss it by
// round-off, so the slack is far above 1 ulp but far below any real error.
constexpr double kSymmetrySlack = 1e-9;
constexpr double kTriangleSlack = 1e-6;

double At(const Mat3d& A, int i, int j) { return A.m[3 * i + j]; }

// Eigenvalues of a symmetric 3x3 matrix, ascending (closed form, Smith 1961).
std::array<double, 3> SymmetricEigenvalues(const Mat3d& A) {
  const double p1 = At(A, 0, 1) * At(A, 0, 1) + At(A, 0, 2) * At(A, 0, 2) + At(A, 1, 2) * At(A, 1, 2);
  std::array<double, 3> e{};
  if (p1 == 0.0) {
    e = {At(A, 0, 0), At(A, 1, 1), At(A, 2, 2)};
  } else {
    const double q = (At(A, 0, 0) + At(A, 1, 1) + At(A, 2, 2)) / 3.0;
    const double d0 = At(A, 0, 0) - q, d1 = At(A, 1, 1) - q, d2 = At(A, 2, 2) - q;
    const double p = std::sqrt((d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * p1) / 6.0);
    // B = (A - q I) / p; r = det(B) / 2
    const double b00 = d0 / p, b11 = d1 / p, b22 = d2 / p;
    const double b01 = At(A, 0, 1) / p, b02 = At(A, 0, 2) / p, b12 = At(A, 1, 2) / p;
    const double det = b00 * (b11 * b22 - b12 * b12) - b01 * (b01 * b22 - b12 * b02) + b02 * (b01 * b12 - b11 * b02);
    const double r = std::clamp(det / 2.0, -1.0, 1.0);
    const double phi = std::acos(r) / 3.0;
    const double big = q + 2.0 * p * std::cos(phi);
    const double small = q + 2.0 * p * std::cos(phi + 2.0 * kPi / 3.0);
    e = {small, 3.0 * q - big - small, big};
  }
  std::sort(e.begin(), e.end());
  return e;
}

}  // namespace

std::string CheckInertia(Mat3d* I, double shown_unit) {
  double scale = 0.0;
  for (double v : I->m) scale = std::max(scale, std::fabs(v));
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) {
      const double a = At(*I, i, j), b = At(*I, j, i);
      if (std::fabs(a - b) > kSymmetrySlack * scale) {
        return "the inertia tensor is not symmetric (I[" + std::to_string(i + 1) + "][" + std::to_string(j + 1) +
               "] = " + ShortestNum(a / shown_unit) + " but I[" + std::to_string(j + 1) + "][" + std::to_string(i + 1) + "] = " + ShortestNum(b / shown_unit) +
               ")";
      }
      const double mean = 0.5 * (a + b);
      I->m[3 * i + j] = I->m[3 * j + i] = mean;
    }
  }
  const std::array<double, 3> e = SymmetricEigenvalues(*I);
  const std::string moments = "principal moments " + ShortestNum(e[0] / shown_unit) + ", " + ShortestNum(e[1] / shown_unit) + ", " + ShortestNum(e[2] / shown_unit) + " kg m^2";
  if (!(e[0] > 0.0)) return "the inertia tensor is not positive definite (" + moments + ")";
  if (e[2] > (e[0] + e[1]) * (1.0 + kTriangleSlack)) {
    return "the inertia tensor violates the triangle inequality (" + moments +
           ": the largest exceeds the sum of the other two, which no rigid body can have)";
  }
  return "";
}

bool IsDiagonal(const Mat3d& I) {
  return I.m[1] == 0.0 && I.m[2] == 0.0 && I.m[3] == 0.0 && I.m[5] == 0.0 && I.m[6] == 0.0 && I.m[7] == 0.0;
}

}  // namespace dtraj
