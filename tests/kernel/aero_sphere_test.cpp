// Sphere database builder and the closed-form sphere drag correlation.
#include "kernel/aero_sphere.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "kernel/config.hpp"

namespace dtraj {

TEST_CASE("sphere db: grid, exact nodes and C = -CD x_w") {
  const std::vector<double> mach = {0.2, 0.8, 2.0};
  const std::vector<double> cd = {0.442, 0.739, 0.995};
  const AeroDatabase db = MakeSphereDatabase(mach, cd, 0.0314, 0.2, 7.5, 15.0, "test");
  CHECK(db.shape == "sphere");
  CHECK(db.provenance == "test");
  CHECK_FALSE(db.approximate);
  CHECK(db.ref_area_m2 == 0.0314);
  CHECK(db.ref_length_m == 0.2);
  REQUIRE(db.alpha_rad.size() == 49);  // 360 / 7.5 + 1
  REQUIRE(db.beta_rad.size() == 13);   // 180 / 15 + 1
  CHECK(db.mach == mach);
  // Node angles are deg * kDegToRad, as the file reader computes them, and
  // the multiples of 90 deg are nodes.
  CHECK(db.alpha_rad.front() == -180.0 * kDegToRad);
  CHECK(db.alpha_rad[12] == -90.0 * kDegToRad);
  CHECK(db.alpha_rad[24] == 0.0);
  CHECK(db.alpha_rad[36] == 90.0 * kDegToRad);
  CHECK(db.alpha_rad.back() == 180.0 * kDegToRad);
  CHECK(db.alpha_rad[1] == -172.5 * kDegToRad);
  CHECK(db.beta_rad.front() == -90.0 * kDegToRad);
  CHECK(db.beta_rad[6] == 0.0);
  CHECK(db.beta_rad.back() == 90.0 * kDegToRad);
  for (std::size_t i = 1; i < db.alpha_rad.size(); ++i) CHECK(db.alpha_rad[i] > db.alpha_rad[i - 1]);

  const CoefficientData& cx = db.statics[kCX];
  const CoefficientData& cy = db.statics[kCY];
  const CoefficientData& cz = db.statics[kCZ];
  for (const CoefficientData* c : {&cx, &cy, &cz}) {
    CHECK(c->present);
    CHECK_FALSE(c->constant);
    CHECK(c->table.size() == db.NumNodes());
  }
  for (int i : {kCl, kCm, kCn}) {
    const CoefficientData& c = db.statics[static_cast<std::size_t>(i)];
    CHECK(c.present);
    CHECK(c.constant);
    CHECK(c.value == 0.0);
  }
  for (const CoefficientData& c : db.damping) CHECK_FALSE(c.present);

  for (std::size_t im = 0; im < mach.size(); ++im) {
    for (std::size_t ib = 0; ib < db.beta_rad.size(); ++ib) {
      for (std::size_t ia = 0; ia < db.alpha_rad.size(); ++ia) {
        const std::size_t n = db.NodeIndex(ia, ib, im);
        const double x = cx.table[n], y = cy.table[n], z = cz.table[n];
        // |C| = CD at every node, to round-off.
        CHECK(std::sqrt(x * x + y * y + z * z) == doctest::Approx(cd[im]).epsilon(1e-15));
        // Along -x_w of docs/conventions.md §7 (std::sin/cos of the node angle).
        const double a = db.alpha_rad[ia], b = db.beta_rad[ib];
        CHECK(x == doctest::Approx(-cd[im] * std::cos(a) * std::cos(b)).epsilon(1e-14));
        CHECK(y == doctest::Approx(-cd[im] * std::sin(b)).epsilon(1e-14));
        CHECK(z == doctest::Approx(-cd[im] * std::sin(a) * std::cos(b)).epsilon(1e-14));
        CHECK(std::fabs(x - -cd[im] * std::cos(a) * std::cos(b)) < 1e-15);
        CHECK(std::fabs(z - -cd[im] * std::sin(a) * std::cos(b)) < 1e-15);
        // No -0 in the tables: zeros are +0 (they print as "0").
        for (double v : {x, y, z}) CHECK_FALSE((std::signbit(v) && v == 0.0));
      }
      // beta = +-90 deg: exactly 0, +-CD, for every alpha (alpha-independent).
      if (ib == 0 || ib + 1 == db.beta_rad.size()) {
        for (std::size_t ia = 0; ia < db.alpha_rad.size(); ++ia) {
          const std::size_t n = db.NodeIndex(ia, ib, im);
          CHECK(cx.table[n] == 0.0);
          CHECK(cz.table[n] == 0.0);
          CHECK(cy.table[n] == (ib == 0 ? cd[im] : -cd[im]));
        }
      }
    }
    // beta = 0 at the quarter points of alpha: exactly (-+CD, 0, -+CD).
    const std::size_t b0 = 6;
    const double c = cd[im];
    struct Expect { std::size_t ia; double x, z; };
    for (const Expect& e : {Expect{0, c, 0.0}, Expect{12, 0.0, c}, Expect{24, -c, 0.0}, Expect{36, 0.0, -c},
                            Expect{48, c, 0.0}}) {
      const std::size_t n = db.NodeIndex(e.ia, b0, im);
      CHECK(cx.table[n] == e.x);
      CHECK(cy.table[n] == 0.0);
      CHECK(cz.table[n] == e.z);
    }
    // Symmetry is exact: CX even and CZ odd in alpha, CY odd in beta.
    for (std::size_t ib = 0; ib < db.beta_rad.size(); ++ib) {
      for (std::size_t ia = 0; ia < db.alpha_rad.size(); ++ia) {
        const std::size_t n = db.NodeIndex(ia, ib, im);
        const std::size_t m = db.NodeIndex(db.alpha_rad.size() - 1 - ia, ib, im);
        CHECK(cx.table[n] == cx.table[m]);
        CHECK(cz.table[n] == -cz.table[m] + 0.0);
        const std::size_t k = db.NodeIndex(ia, db.beta_rad.size() - 1 - ib, im);
        CHECK(cy.table[n] == -cy.table[k] + 0.0);
        // X mirror (docs/physics.md §10.1): alpha -> 180 deg - alpha flips CX only.
        if (ia >= 24) {
          const std::size_t x = db.NodeIndex(72 - ia, ib, im);  // alpha index of 180 deg - alpha
          CHECK(cx.table[n] == -cx.table[x] + 0.0);
          CHECK(cz.table[n] == cz.table[x]);
        }
      }
    }
  }
}

TEST_CASE("sphere db: constant CD is the single-Mach case, decimal steps") {
  const AeroDatabase db = MakeSphereDatabase({0.0}, {0.47}, 1.0, 1.0, 0.1, 90.0, "");
  REQUIRE(db.alpha_rad.size() == 3601);
  REQUIRE(db.beta_rad.size() == 3);
  CHECK(db.mach == std::vector<double>{0.0});
  CHECK(db.alpha_rad[2700] == 90.0 * kDegToRad);  // a node although 0.1 is not exact in binary
  CHECK(db.alpha_rad[1801] == 0.1 * kDegToRad);
  CHECK(db.statics[kCZ].table[db.NodeIndex(2700, 1, 0)] == -0.47);
  CHECK(db.statics[kCX].table[db.NodeIndex(2700, 1, 0)] == 0.0);
  CHECK(db.statics[kCX].table[db.NodeIndex(1800, 1, 0)] == -0.47);
}

TEST_CASE("sphere db: invalid arguments throw") {
  const std::vector<double> m = {0.0, 1.0}, c = {0.5, 0.9};
  CHECK_NOTHROW(MakeSphereDatabase(m, c, 1.0, 1.0, 10.0, 10.0, ""));
  CHECK_THROWS_AS(MakeSphereDatabase(m, c, 1.0, 1.0, 7.0, 10.0, ""), std::invalid_argument);  // 90/7
  CHECK_THROWS_AS(MakeSphereDatabase(m, c, 1.0, 1.0, 10.0, 20.0, ""), std::invalid_argument);  // 90/20
  CHECK_THROWS_AS(MakeSphereDatabase(m, c, 1.0, 1.0, 180.0, 10.0, ""), std::invalid_argument);  // 90 not a node
  CHECK_THROWS_AS(MakeSphereDatabase(m, c, 1.0, 1.0, 0.0, 10.0, ""), std::invalid_argument);
  CHECK_THROWS_AS(MakeSphereDatabase(m, c, 1.0, 1.0, -10.0, 10.0, ""), std::invalid_argument);
  CHECK_THROWS_AS(MakeSphereDatabase(m, c, 1.0, 1.0, std::nan(""), 10.0, ""), std::invalid_argument);
  CHECK_THROWS_AS(MakeSphereDatabase({1.0, 0.0}, c, 1.0, 1.0, 10.0, 10.0, ""), std::invalid_argument);
  CHECK_THROWS_AS(MakeSphereDatabase({1.0, 1.0}, c, 1.0, 1.0, 10.0, 10.0, ""), std::invalid_argument);
  CHECK_THROWS_AS(MakeSphereDatabase({-0.5, 1.0}, c, 1.0, 1.0, 10.0, 10.0, ""), std::invalid_argument);
  CHECK_THROWS_AS(MakeSphereDatabase(m, {0.5}, 1.0, 1.0, 10.0, 10.0, ""), std::invalid_argument);
  CHECK_THROWS_AS(MakeSphereDatabase({}, {}, 1.0, 1.0, 10.0, 10.0, ""), std::invalid_argument);
  CHECK_THROWS_AS(MakeSphereDatabase(m, {0.5, -0.1}, 1.0, 1.0, 10.0, 10.0, ""), std::invalid_argument);
  CHECK_THROWS_AS(MakeSphereDatabase(m, {0.5, std::numeric_limits<double>::infinity()}, 1.0, 1.0, 10.0, 10.0, ""),
                  std::invalid_argument);
  CHECK_THROWS_AS(MakeSphereDatabase(m, c, 0.0, 1.0, 10.0, 10.0, ""), std::invalid_argument);
  CHECK_THROWS_AS(MakeSphereDatabase(m, c, 1.0, -1.0, 10.0, 10.0, ""), std::invalid_argument);
}

TEST_CASE("sphere CD correlation matches the docs/physics.md §10.4 correlation row") {
  const double mach[] = {0.2, 0.3, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.4, 1.8, 2.0, 2.5, 3.0};
  const double row[] = {0.442, 0.464, 0.586, 0.644, 0.739, 0.820, 0.879,
                        0.922, 0.953, 0.988, 1.001, 0.995, 0.972, 0.952};
  for (std::size_t i = 0; i < std::size(mach); ++i) {
    INFO("M = " << mach[i]);
    CHECK(std::fabs(SphereCdCorrelation(mach[i]) - row[i]) <= 1e-3);
  }
  // docs/physics.md §10.4: the two branches meet at M = 0.722 (0.6586 vs 0.6585).
  CHECK(std::fabs(SphereCdCorrelation(0.722) - SphereCdCorrelation(std::nextafter(0.722, 1.0))) < 2e-4);
  CHECK(SphereCdCorrelation(0.0) == 0.424);
}

}  // namespace dtraj
