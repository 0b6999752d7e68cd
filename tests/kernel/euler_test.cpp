// Frames and Euler angles against the test vector of docs/verification.md §7.
#include <doctest/doctest.h>

#include "support/models.hpp"

namespace dtraj::test {

TEST_CASE("Euler 3-2-1 test vector (docs/verification.md §7)") {
  const Euler321 e{30 * kDegToRad, 20 * kDegToRad, 10 * kDegToRad};
  const Quatd q_LB = QuatFromEuler321(e);
  const double tol = 1e-12;  // the vector's printed digits
  CHECK(std::fabs(q_LB.w - 0.951548524644) <= tol);
  CHECK(std::fabs(q_LB.x - 0.038134576475) <= tol);
  CHECK(std::fabs(q_LB.y - 0.189307857412) <= tol);
  CHECK(std::fabs(q_LB.z - 0.239298337745) <= tol);

  const Vec3d g_W{0, 0, -kStandardGravity};
  const Quatd q_WL = LevelFrameFromGravity(g_W);
  CHECK(AttitudeError(q_WL, Quatd{0, 1, 0, 0}) <= 1e-15);
  const Quatd q_WB = q_WL * q_LB;
  CHECK(std::fabs(q_WB.w + 0.038134576475) <= tol);
  CHECK(std::fabs(q_WB.x - 0.951548524644) <= tol);
  CHECK(std::fabs(q_WB.y + 0.239298337745) <= tol);
  CHECK(std::fabs(q_WB.z - 0.189307857412) <= tol);

  const Vec3d x_L = Rotate(ToMatrix(q_LB), Vec3d{1, 0, 0});
  CHECK(Norm(x_L - Vec3d{0.813797681349, 0.469846310393, -0.342020143326}) <= tol);
  const Vec3d g_B = RotateInv(ToMatrix(q_WB), g_W);
  CHECK(Norm(g_B - Vec3d{-3.354071838545, 1.600209049241, 9.075236488550}) <= tol * 10);

  const Vec3d rates = EulerRates321(e, {0.1, -0.2, 0.3});
  CHECK(Norm(rates - Vec3d{0.194891659, -0.249056004, 0.277444650}) <= 1e-9);

  const Euler321 back = Euler321FromQuat(q_LB);
  CHECK(std::fabs(back.psi - e.psi) <= 1e-14);
  CHECK(std::fabs(back.theta - e.theta) <= 1e-14);
  CHECK(std::fabs(back.phi - e.phi) <= 1e-14);
}

TEST_CASE("Euler angles round-trip over the sphere and at gimbal lock") {
  for (double psi = -170; psi <= 170; psi += 34)
    for (double theta = -85; theta <= 85; theta += 17)
      for (double phi = -175; phi <= 175; phi += 35) {
        const Euler321 e{psi * kDegToRad, theta * kDegToRad, phi * kDegToRad};
        const Euler321 b = Euler321FromQuat(QuatFromEuler321(e));
        CHECK(AttitudeError(QuatFromEuler321(b), QuatFromEuler321(e)) <= 1e-12);
        CHECK(std::fabs(b.theta - e.theta) <= 1e-10);
      }
  // pitch 90: roll and yaw are one rotation; the attitude is kept
  const Euler321 lock{40 * kDegToRad, 90 * kDegToRad, 25 * kDegToRad};
  const Euler321 b = Euler321FromQuat(QuatFromEuler321(lock));
  CHECK(b.phi == 0.0);
  CHECK(AttitudeError(QuatFromEuler321(b), QuatFromEuler321(lock)) <= 1e-7);
}

TEST_CASE("quaternion from matrix inverts ToMatrix for every branch") {
  const Quatd qs[] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1},
                      Normalized(Quatd{0.9, 0.1, -0.3, 0.2}), Normalized(Quatd{0.1, 0.9, -0.3, 0.2}),
                      Normalized(Quatd{0.1, -0.3, 0.9, 0.2}), Normalized(Quatd{0.1, 0.2, -0.3, 0.9})};
  for (const Quatd& q : qs) CHECK(AttitudeError(QuatFromMatrix(ToMatrix(q)), q) <= 1e-15);
}

TEST_CASE("level frame of a tilted gravity vector") {
  const Vec3d g_W{1.0, 0.0, -9.0};
  const Mat3d R_WL = ToMatrix(LevelFrameFromGravity(g_W));
  const Vec3d z_L = Rotate(R_WL, Vec3d{0, 0, 1}), x_L = Rotate(R_WL, Vec3d{1, 0, 0});
  CHECK(Norm(z_L - (1.0 / Norm(g_W)) * g_W) <= 1e-15);
  CHECK(std::fabs(Dot(x_L, z_L)) <= 1e-15);
  CHECK(x_L.x > 0.0);  // x_L is the horizontal projection of x_W
  CHECK(std::fabs(x_L.y) <= 1e-15);
}

}  // namespace dtraj::test
