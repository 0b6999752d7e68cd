// Gravity and wind models (docs/physics.md §4-5).
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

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
    for (bool table : {false, true}) {
      if (table) PrepareWind(w);
      INFO("table: " << table);
      CHECK(WindAt(w, 12.0).x == doctest::Approx(6.0).epsilon(1e-15));
      CHECK(WindAt(w, 42.0).y == doctest::Approx(-2.0 * std::pow(4.0, 1.0 / 7.0)).epsilon(1e-15));
      CHECK(WindAt(w, 1.0).x == 0.0);  // below the surface
      CHECK(WindAt(w, 2.0).x == 0.0);
    }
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

TEST_CASE("power-law wind from its table: within 5e-13 of the formula, exactly 0 at and below the surface") {
  // Heights above the surface log-uniform from 1 nm to 100 km and uniform
  // over 0..100 km, the reference height, and every binade's and piece's
  // ends; exponents from 0.01 to the largest tabulated, two reference heights.
  // The reference: (h_s / h_ref)^e in long double. Measured max 3.2e-13
  // (e near 0.5; integer exponents ~1e-15); required 1e-10.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> lg(std::log2(1e-9), std::log2(1e5)), lin(0.0, 1e5);
  std::vector<double> hs;
  for (int i = 0; i < 40000; ++i) hs.push_back(std::exp2(lg(rng)));
  for (int i = 0; i < 20000; ++i) hs.push_back(lin(rng));
  for (int k = -30; k <= 17; ++k)
    for (int j = 0; j <= kPowerLawPieces; ++j) hs.push_back(std::ldexp(1.0 + j / double(kPowerLawPieces), k));
  double worst = 0.0;
  for (double e : {0.01, 1.0 / 7.0, 0.25, 0.4, 0.5, 1.0, 1.7, 2.5, 4.5, kPowerLawMaxExponent}) {
    for (double ref : {10.0, 3.75}) {  // 2 + ref - 2 == ref exactly
      WindModel w;
      w.kind = WindKind::kPowerLaw;
      w.v_ref_W = {1.0, 0.0, 0.0};
      w.exponent = e;
      w.ref_height_m = ref;
      w.surface_altitude_m = 2.0;
      PrepareWind(w);
      REQUIRE(w.power_law != nullptr);
      for (double x : hs) {
        const long double exact = std::pow(static_cast<long double>(x) / ref, static_cast<long double>(e));
        const double got = PowerLawFactor(w.power_law.get(), e, ref, x);
        const double err = static_cast<double>(std::fabs(got / exact - 1.0L));
        if (err > worst) worst = err;
      }
      const double ref_h = 2.0 + ref;
      CHECK(WindAt(w, ref_h).x == doctest::Approx(1.0).epsilon(1e-15));
      // at and below the surface, and NaN: exactly 0, as the formula gives
      for (double h : {2.0, 1.999, -1e6, -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()})
        CHECK(WindAt(w, h).x == 0.0);
    }
  }
  MESSAGE("power-law table: max relative error " << worst);
  CHECK(worst <= kPowerLawMaxRelErr);
  CHECK(kPowerLawMaxRelErr <= 1e-10);
}

TEST_CASE("power-law wind: the formula where there is no table or it is stale, or outside its binades") {
  WindModel w;
  w.kind = WindKind::kPowerLaw;
  w.v_ref_W = {3.0, 1.0, 0.0};
  w.exponent = 0.3;
  auto formula = [&](double h) { return PowerLawFactorExact(w.exponent, w.ref_height_m, h - w.surface_altitude_m) * 3.0; };
  auto same = [](double a, double b) { return a == b || (a != a && b != b); };
  const double heights[] = {0.5, 10.0, 1234.5, 8e4};
  for (double h : heights) CHECK(WindAt(w, h).x == formula(h));  // not prepared
  PrepareWind(w);
  REQUIRE(w.power_law != nullptr);
  w.exponent = 0.35;  // changed after PrepareWind: the table is for 0.3
  for (double h : heights) CHECK(WindAt(w, h).x == formula(h));
  PrepareWind(w);
  w.ref_height_m = 12.0;  // likewise
  for (double h : heights) CHECK(WindAt(w, h).x == formula(h));
  PrepareWind(w);
  // outside the binades (h_s < 2^-64 m or >= 2^64 m, +inf): the formula, lane by lane
  for (double h : {1e-25, 1e-300, 4.9e-324, 1e20, 1e300, std::numeric_limits<double>::infinity()})
    CHECK(same(WindAt(w, h).x, formula(h)));
  // exponents beyond the tabulated range are not tabulated
  CHECK(MakePowerLawTable(kPowerLawMaxExponent * 1.01, 10.0) == nullptr);
  CHECK(MakePowerLawTable(0.0, 10.0) == nullptr);
  w.kind = WindKind::kConstant;
  PrepareWind(w);
  CHECK(w.power_law == nullptr);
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
