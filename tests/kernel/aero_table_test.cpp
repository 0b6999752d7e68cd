// Trilinear lookup: exact on trilinear functions over non-uniform ordinates,
// clamped with a count outside, single-ordinate axes, several tables.
#include <doctest/doctest.h>

#include <cstring>
#include <random>
#include <vector>

#include "kernel/interp.hpp"
#include "support/native_lanes.hpp"
#include "support/models.hpp"

namespace dtraj::test {
namespace {

double Trilinear(int c, double a, double b, double M) {
  return 0.3 * c + 0.7 * a - 1.1 * b + 0.25 * M + 0.4 * a * b - 0.2 * b * M + 0.15 * a * M + 0.05 * c * a * b * M;
}

}  // namespace

TEST_CASE("lookup is exact on trilinear functions over non-uniform ordinates") {
  const std::vector<double> alpha = {-3.0, -2.2, -0.5, 0.0, 0.1, 1.7, 3.1};
  const std::vector<double> beta = {-1.5, -0.3, 0.4, 1.5};
  const std::vector<double> mach = {0.0, 0.6, 0.95, 1.2, 3.0};
  AeroTableSet set;
  set.Add(ZeroAero());  // table 0: another table first, so offsets are exercised
  const int id = set.Add(SampledAero(alpha, beta, mach, Trilinear));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ua(-3.0, 3.1), ub(-1.5, 1.5), um(0.0, 3.0);
  double worst = 0;
  for (int n = 0; n < 2000; ++n) {
    const double a = ua(rng), b = ub(rng), M = um(rng);
    const AeroCoefs<double> c = LookupAero(set, double(id), a, b, M);
    CHECK_FALSE(c.out_of_table);
    for (int k = 0; k < kNumStaticCoefs; ++k) {
      // a few roundings of O(1) terms
      worst = std::max(worst, std::fabs(c.c[k] - Trilinear(k, a, b, M)));
      CHECK(std::fabs(c.c[k] - Trilinear(k, a, b, M)) <= 1e-13);
    }
    for (int k = kNumStaticCoefs; k < kAeroValuesPerNode; ++k) CHECK(c.c[k] == 0.0);  // absent damping
  }
  MESSAGE("trilinear lookup, max error on trilinear data: " << worst);
  // at the nodes, the stored values exactly
  const AeroCoefs<double> c = LookupAero(set, double(id), alpha[2], beta[1], mach[3]);
  for (int k = 0; k < kNumStaticCoefs; ++k) CHECK(c.c[k] == Trilinear(k, alpha[2], beta[1], mach[3]));
}

TEST_CASE("outside the table the value is clamped and out_of_table is set") {
  AeroTableSet set;
  const int id = set.Add(SampledAero({0.0, 1.0}, {-0.5, 0.5}, {0.5, 2.0}, Trilinear));
  const AeroCoefs<double> in = LookupAero(set, double(id), 1.0, 0.5, 2.0);
  CHECK_FALSE(in.out_of_table);
  const AeroCoefs<double> out = LookupAero(set, double(id), 1.5, 0.5, 3.0);
  CHECK(out.out_of_table);
  for (int k = 0; k < kNumStaticCoefs; ++k) CHECK(out.c[k] == in.c[k]);
  CHECK(LookupAero(set, double(id), 0.5, 0.0, 0.1).out_of_table);   // Mach below
  CHECK(LookupAero(set, double(id), 0.5, -0.6, 1.0).out_of_table);  // beta below
  // within the edge slack (round-off of atan2 against a node at 180 deg): not counted
  CHECK_FALSE(LookupAero(set, double(id), 1.0 + 1e-13, 0.0, 1.0).out_of_table);
}

TEST_CASE("single-ordinate axes hold the coefficient constant along them") {
  AeroTableSet set;
  const int id = set.Add(SampledAero({-1.0, 2.0}, {0.25}, {0.8}, Trilinear));
  const AeroCoefs<double> c = LookupAero(set, double(id), 0.5, 0.25, 0.8);
  for (int k = 0; k < kNumStaticCoefs; ++k) CHECK(c.c[k] == doctest::Approx(Trilinear(k, 0.5, 0.25, 0.8)).epsilon(1e-14));
  // off a single ordinate the data do not change, and nothing is counted
  const AeroCoefs<double> d = LookupAero(set, double(id), 0.5, 0.0, 3.0);
  CHECK_FALSE(d.out_of_table);
  CHECK(d.c[0] == c.c[0]);
}

// Shared non-uniform ordinates of at most kSmallOrdinates values are located
// by counting (kernel/interp.hpp); the interval and weight must be the binary
// search's, bit for bit, for a single lane and a SIMD lane group, inside, at
// the ordinates and outside.
TEST_CASE("interval location: the small shared path equals the binary search") {
  std::mt19937_64 rng(11);
  for (const std::vector<double>& ord : {std::vector<double>{0.0, 0.3, 0.6, 0.9, 1.2, 2.0}, std::vector<double>{-1.0, 2.5},
                                         std::vector<double>{0, 0.1, 0.15, 0.4, 0.5, 0.9, 1.0, 1.3, 1.35, 1.7, 2.0, 2.2, 2.6,
                                                             3.0, 3.1, 4.0}}) {
    const double n = static_cast<double>(ord.size());
    std::uniform_real_distribution<double> u(ord.front() - 0.5, ord.back() + 0.5);
    std::vector<double> xs(ord.begin(), ord.end());
    for (int k = 0; k < 2000; ++k) xs.push_back(u(rng));
    using V = FixedLanes<4>;
    for (std::size_t k = 0; k + 4 <= xs.size(); k += 4) {
      const V x = LoadLanes<V>(&xs[k]);
      const Interval<V> small = Locate(ord.data(), V(0.0), V(n), x, 1e-12, V(0.0), nullptr, V(-1.0), true);
      const Interval<V> search = Locate(ord.data(), V(0.0), V(n), x, 1e-12, V(0.0), nullptr, V(-1.0), false);
      for (int l = 0; l < 4; ++l) {
        const Interval<double> one = Locate(ord.data(), 0.0, n, xs[k + l], 1e-12, 0.0, nullptr, -1.0, true);
        const Interval<double> ref = Locate(ord.data(), 0.0, n, xs[k + l], 1e-12, 0.0, nullptr, -1.0, false);
        CHECK(one.i == ref.i);
        CHECK(std::memcmp(&one.w, &ref.w, sizeof(double)) == 0);
        CHECK(one.outside == ref.outside);
        CHECK(GetLane(small.i, l) == ref.i);
        CHECK(GetLane(search.i, l) == ref.i);
        const double ws = GetLane(small.w, l);
        CHECK(std::memcmp(&ws, &ref.w, sizeof(double)) == 0);
        CHECK(GetLane(Select(small.outside, V(1.0), V(0.0)), l) == (ref.outside ? 1.0 : 0.0));
      }
    }
  }
}

}  // namespace dtraj::test
