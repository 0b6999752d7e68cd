// The facility scene: segment crossings located exactly, no tunnelling
// through thin walls at any speed, nearest-point queries.
#include "geometry/embree_scene.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "support/meshes.hpp"

namespace dtraj {
namespace {

using test::Box;
using test::Square;

TEST_CASE("embree scene: a segment through a plane is located exactly, the normal faces the segment's side") {
  const EmbreeScene s({Square(0, 0, 0, 50)});
  SurfaceHit h;
  REQUIRE(s.FirstHit({1, 2, 1}, {3, 2, -3}, &h));
  CHECK(h.t == doctest::Approx(0.25).epsilon(1e-15));
  CHECK(h.p_W.x == doctest::Approx(1.5).epsilon(1e-15));
  CHECK(std::abs(h.p_W.z) < 1e-15);
  CHECK(h.n_W.z == 1.0);
  CHECK(h.surface == 0);
  REQUIRE(s.FirstHit({1, 2, -1}, {1, 2, 1}, &h));
  CHECK(h.n_W.z == -1.0);
  CHECK_FALSE(s.FirstHit({1, 2, 1}, {1, 2, 0.5}, &h));    // stops short
  CHECK_FALSE(s.FirstHit({60, 2, 1}, {60, 2, -1}, &h));   // misses the edge
}

TEST_CASE("embree scene: an oblique segment ending inside the clearance band is found on that step") {
  // a body held a clearance in front of a surface must be caught when its
  // step ends in the band, whatever its angle to the normal (up to 80 deg);
  // found one step late it would be located from inside the band
  const EmbreeScene s({Square(0, 0, 0, 50)});
  const double c = s.Clearance();
  for (double angle_deg : {0.0, 30.0, 60.0, 75.0, 80.0}) {
    for (double depth : {0.999 * c, 0.9 * c, 0.5 * c, 0.1 * c}) {
      CAPTURE(angle_deg);
      CAPTURE(depth / c);
      const double a = angle_deg * kDegToRad;
      const Vec3d end{1.0, 2.0, depth};
      const Vec3d start = end + 0.01 * Vec3d{std::sin(a), 0.0, std::cos(a)};
      SurfaceHit h;
      CHECK(s.FirstHit(start, end, &h));
    }
  }
}

TEST_CASE("embree scene: no tunnelling through a 1 mm plate at any speed") {
  const EmbreeScene s({Box({-5, -5, 0}, {5, 5, 0.001}, "plate")});
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  for (double len : {1e-4, 1e-2, 1.0, 100.0, 1e4}) {
    for (int n = 0; n < 200; ++n) {
      // a segment that starts above the plate and ends below it, at any angle
      const Vec3d dir = Vec3d{0.5 * u(rng), 0.5 * u(rng), -1.0};
      const Vec3d hit_at{3 * u(rng), 3 * u(rng), 0.001};
      const double before = len * (0.05 + 0.9 * (u(rng) + 1) / 2);
      const Vec3d a = hit_at - dir * (before / Norm(dir)), b = a + dir * (len / Norm(dir));
      if (b.z > 0) continue;  // a short segment that does not reach through
      SurfaceHit h;
      REQUIRE(s.FirstHit(a, b, &h));
      CHECK(h.n_W.z == 1.0);                        // the top face, first
      CHECK(std::abs(h.p_W.z - 0.001) < 1e-12 * std::max(1.0, len));
    }
  }
}

TEST_CASE("embree scene: a chain of steps ending on, near or just past a surface never passes it unseen") {
  // the clearance is 16 float ulps of the scene's extent: under 1 mm for 500 m
  const EmbreeScene s({Square(1e4, -3e4, 250, 500)});  // far from the origin: float coordinates are coarse
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0, 1);
  int crossings = 0;
  for (int n = 0; n < 2000; ++n) {
    // steps that end at tiny heights above or below the plane, then continue down
    Vec3d p{1e4 + 100 * u(rng), -3e4 + 100 * u(rng), 250 + 1.0};
    const double end_height = std::ldexp(u(rng) - 0.5, -static_cast<int>(10 + 30 * u(rng)));  // +-2^-10 .. 2^-40 m
    const Vec3d mid{p.x + 0.1, p.y, 250 + end_height}, end{p.x + 0.2, p.y, 249.0};
    SurfaceHit h;
    const bool first = s.FirstHit(p, mid, &h);
    const bool second = !first && s.FirstHit(mid, end, &h);
    CHECK((first || second));
    if (first || second) {
      ++crossings;
      // on the plane, or at a segment end that lies within the scene's float
      // precision in front of it (the contact is taken there), never behind
      CHECK(h.p_W.z >= 250 - 1e-9);
      CHECK(h.p_W.z - 250 <= s.Clearance());
    }
  }
  CHECK(crossings == 2000);
}

TEST_CASE("embree scene: the first of several surfaces along a segment is reported") {
  const EmbreeScene s({Square(0, 0, 0, 10, "deck"), Box({-1, -1, 2}, {1, 1, 3}, "vehicle")});
  SurfaceHit h;
  REQUIRE(s.FirstHit({0, 0, 5}, {0, 0, -1}, &h));
  CHECK(h.surface == 1);
  CHECK(h.p_W.z == doctest::Approx(3.0).epsilon(1e-15));
  REQUIRE(s.FirstHit({5, 0, 5}, {5, 0, -1}, &h));
  CHECK(h.surface == 0);
}

TEST_CASE("embree scene: nearest point and wall distance, within the radius only") {
  const EmbreeScene s({Box({0, 0, 0}, {2, 2, 2}, "block")});
  SurfaceHit h;
  REQUIRE(s.Nearest({1, 1, 2.3}, 1.0, &h));
  CHECK(h.distance_m == doctest::Approx(0.3).epsilon(1e-12));
  CHECK(h.n_W.z == doctest::Approx(1.0));
  REQUIRE(s.Nearest({3, 3, 1}, 2.0, &h));  // nearest is the vertical edge x = y = 2
  CHECK(h.distance_m == doctest::Approx(std::sqrt(2.0)).epsilon(1e-12));
  CHECK(h.p_W.x == doctest::Approx(2.0));
  CHECK(h.p_W.y == doctest::Approx(2.0));
  CHECK_FALSE(s.Nearest({1, 1, 2.3}, 0.2, &h));
}

TEST_CASE("embree scene: points beyond the local frame's float range are out of range, never passed to Embree") {
  // Embree aborts (Assertion 'ray.valid()') on coordinates beyond its float
  // range; such queries answer "nothing there", and Range() says where they start
  const EmbreeScene s({Square(0, 0, 0, 50)});
  const SceneRange r = s.Range();
  CHECK(r.half_width_m == EmbreeScene::kMaxRange_m);
  const double inf = std::numeric_limits<double>::infinity(), nan = std::nan("");
  SurfaceHit h;
  for (const Vec3d far : {Vec3d{0, 0, -1e80}, Vec3d{0, 0, -1e39}, Vec3d{-2e12, 0, -1}, Vec3d{0, 0, -inf}, Vec3d{nan, 0, -1}}) {
    CAPTURE(far.x);
    CAPTURE(far.z);
    CHECK_FALSE(s.FirstHit({1, 2, 5}, far, &h));
    CHECK_FALSE(s.FirstHit(far, {1, 2, 5}, &h));
    CHECK_FALSE(s.Nearest(far, 1e300, &h));
  }
  // a segment just inside the range is still tested, and a huge radius is capped
  REQUIRE(s.FirstHit({1, 2, 5}, {1, 2, -0.9e12}, &h));
  CHECK(h.n_W.z == 1.0);
  REQUIRE(s.Nearest({1, 2, 5}, inf, &h));
  CHECK(h.distance_m == doctest::Approx(5.0));
}

TEST_CASE("embree scene: empty, non-finite or badly indexed meshes are refused") {
  TriangleMesh empty;
  empty.name = "empty";
  CHECK_THROWS_AS(EmbreeScene({empty}), std::invalid_argument);
  TriangleMesh nan = Square(0, 0, 0, 1, "nan");
  nan.vertices[2].y = std::nan("");
  CHECK_THROWS_WITH_AS(EmbreeScene({nan}), doctest::Contains("non-finite"), std::invalid_argument);
  TriangleMesh bad = Square(0, 0, 0, 1, "bad");
  bad.triangles[1][2] = 7;
  CHECK_THROWS_WITH_AS(EmbreeScene({bad}), doctest::Contains("vertex index 7"), std::invalid_argument);
}

}  // namespace
}  // namespace dtraj
