// Gravity and wind models (docs/physics.md §4-5).
#include <doctest/doctest.h>

#include "support/models.hpp"

namespace dtraj::test {

TEST_CASE("inverse-square gravity: g(1000 m) = 9.8035653 (docs/physics.md §4.1)") {
  Environment env;
  env.gravity.kind = GravityKind::kInverseSquare;
  const Vec3d g = GravityAt(env, Vec3d{0, 0, 1000.0});
  CHECK(std::fabs(-g.z - 9.8035653) <= 5e-8);  // printed digits
  env.origin_altitude_m = 500.0;
  CHECK(-GravityAt(env, Vec3d{3, 4, 500.0}).z == doctest::Approx(-g.z).epsilon(1e-15));
  env.gravity.kind = GravityKind::kConstant;
  CHECK(GravityAt(env, Vec3d{0, 0, 1e5}).z == -kStandardGravity);
}

TEST_CASE("altitude follows the gravity direction and the origin altitude") {
  Environment env;
  env.origin_altitude_m = 12.0;
  env.gravity.g_W = {0, -9.8, 0};  // y up
  CHECK(Altitude(env, Vec3d{5, 3, -7}) == doctest::Approx(15.0));
}

TEST_CASE("wind profiles") {
  WindModel w;
  w.v_ref_W = {6.0, -2.0, 0.0};
  w.ref_height_m = 10.0;
  w.surface_altitude_m = 2.0;
  w.kind = WindKind::kConstant;
  CHECK(WindAt(w, 500.0).x == 6.0);
  SUBCASE("power law") {
    w.kind = WindKind::kPowerLaw;
    w.exponent = 1.0 / 7.0;
    CHECK(WindAt(w, 12.0).x == doctest::Approx(6.0).epsilon(1e-15));
    CHECK(WindAt(w, 42.0).y == doctest::Approx(-2.0 * std::pow(4.0, 1.0 / 7.0)).epsilon(1e-15));
    CHECK(WindAt(w, 1.0).x == 0.0);  // below the surface
    CHECK(WindAt(w, 2.0).x == 0.0);
  }
  SUBCASE("linear shear") {
    w.kind = WindKind::kLinearShear;
    w.shear_W = {0.1, 0.0, 0.0};
    CHECK(WindAt(w, 12.0).x == doctest::Approx(6.0));
    CHECK(WindAt(w, 112.0).x == doctest::Approx(16.0));
  }
  SUBCASE("table: linear between rows, held beyond the ends") {
    w.kind = WindKind::kTable;
    w.table_h_m = {0.0, 100.0, 300.0};
    w.table_vx_W = {0.0, 10.0, 30.0};
    w.table_vy_W = {1.0, 1.0, -1.0};
    w.table_vz_W = {0.0, 0.0, 0.0};
    CHECK(WindAt(w, 50.0).x == doctest::Approx(5.0));
    CHECK(WindAt(w, 200.0).x == doctest::Approx(20.0));
    CHECK(WindAt(w, 200.0).y == doctest::Approx(0.0));
    CHECK(WindAt(w, -10.0).x == 0.0);
    CHECK(WindAt(w, 1000.0).x == 30.0);
  }
}

TEST_CASE("uniform and US76 ambient air") {
  Environment env;
  env.atmosphere = AtmosphereKind::kUniform;
  env.uniform.rho_kgpm3 = 0.9;
  CHECK(SampleAmbient(env, Vec3d{0, 0, 1e4}).air.rho == 0.9);
  env.atmosphere = AtmosphereKind::kUs76;
  const Ambient<double> a = SampleAmbient(env, Vec3d{0, 0, 0});
  CHECK(a.air.rho == doctest::Approx(1.225).epsilon(1e-5));
  CHECK_FALSE(a.atmosphere_clamped);
  CHECK(SampleAmbient(env, Vec3d{0, 0, 9e4}).atmosphere_clamped);
}

}  // namespace dtraj::test
