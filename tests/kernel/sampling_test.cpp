// kernel/sampling.hpp: each distribution's draws against its analytic
// moments and distribution function, the truncated normal far in its tails
// and at the edges of its transform, weighted choices, and uniform rotations
// and directions. (Their parsing from a case file: tests/io/dispersions_test.cpp.)
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "kernel/euler.hpp"
#include "kernel/sampling.hpp"
#include "support/sample_statistics.hpp"

namespace dtraj::test {
namespace {

constexpr auto Fixed = Distribution::Fixed;
constexpr auto Uniform = Distribution::Uniform;
constexpr auto Normal = Distribution::Normal;
constexpr auto TruncatedNormal = Distribution::TruncatedNormal;
constexpr auto Lognormal = Distribution::Lognormal;
constexpr auto Discrete = Distribution::Discrete;

TEST_CASE("sampling: each distribution's moments and bounds match the analytic ones") {
  const int n = 200000;
  SUBCASE("fixed") {
    const std::vector<double> x = Draws(Fixed(-2.5), 1000);
    CHECK(std::all_of(x.begin(), x.end(), [](double v) { return v == -2.5; }));
  }
  SUBCASE("uniform") {
    const std::vector<double> x = Draws(Uniform(2, 5), n);
    CheckMoments(x, 3.5, 9.0 / 12.0);
    const Moments m = MomentsOf(x);
    CHECK(m.min >= 2.0);
    CHECK(m.max < 5.0);
    CHECK(KsDistance(x, [](double v) { return (v - 2.0) / 3.0; }) < KsLimit(x.size()));
  }
  SUBCASE("normal") {
    const std::vector<double> x = Draws(Normal(1.5, 0.3), n);
    CheckMoments(x, 1.5, 0.09);
    CHECK(KsDistance(x, [](double v) { return Phi((v - 1.5) / 0.3); }) < KsLimit(x.size()));
  }
  SUBCASE("truncated_normal") {
    struct TN {
      double mean, sd, min, max;
    };
    // straddling the mean, in the upper tail, in the lower tail, narrow, one-sided wide
    for (const TN& t : {TN{0, 1, -1, 2}, TN{0, 1, 2.5, 4}, TN{10, 2, -100, 4}, TN{3, 0.5, 2.99999, 3.00002},
                        TN{-1, 2, -1, 1e6}, TN{5, 1, 5 - 6, 5 - 5.5}}) {
      CAPTURE(t.mean);
      CAPTURE(t.min);
      CAPTURE(t.max);
      const Distribution d = TruncatedNormal(t.mean, t.sd, t.min, t.max);
      const std::vector<double> x = Draws(d, n);
      const double a = (d.min - d.mean) / d.sd, b = (d.max - d.mean) / d.sd;
      const double Z = Phi(b) - Phi(a);
      const double r = (phi(a) - phi(b)) / Z;
      const double mean = d.mean + d.sd * r;
      const double var = d.sd * d.sd * (1.0 + (a * phi(a) - b * phi(b)) / Z - r * r);
      CheckMoments(x, mean, var);
      const Moments m = MomentsOf(x);
      CHECK(m.min >= d.min);
      CHECK(m.max <= d.max);
      CHECK(KsDistance(x, [&](double v) { return (Phi((v - d.mean) / d.sd) - Phi(a)) / Z; }) < KsLimit(x.size()));
    }
    // an interval of 1e-7 sd: the density is flat to 1e-12 across it, so the draws are uniform
    const Distribution d = TruncatedNormal(0, 1e7, 20, 21);
    const std::vector<double> x = Draws(d, n);
    CheckMoments(x, 20.5, 1.0 / 12.0);
    CHECK(MomentsOf(x).min >= 20.0);
    CHECK(MomentsOf(x).max <= 21.0);
    CHECK(KsDistance(x, [](double v) { return v - 20.0; }) < KsLimit(x.size()));
  }
  SUBCASE("truncated_normal far in the tails stays in bounds, in bounded work") {
    // asymptotic tail beyond 30 sd: E[X | X > t] = t + 1/t - 2/t^3 + ..., and the
    // sampler's y exp(-y^2/2) shape differs from it by about 1/t^3
    for (double t : {31.0, 40.0, 1e3}) {
      CAPTURE(t);
      Distribution d;
      d.kind = DistKind::kTruncatedNormal;
      d.mean = 0.0;
      d.sd = 1.0;
      d.min = t;
      d.max = t + 1.0;
      const std::vector<double> x = Draws(d, 20000);
      const Moments m = MomentsOf(x);
      CHECK(m.min >= t);
      CHECK(m.max <= t + 1.0);
      const double se = (1.0 / t) / std::sqrt(20000.0);
      CHECK(std::fabs(m.mean - (t + 1.0 / t - 2.0 / (t * t * t))) < 5.0 * se + 1.0 / (t * t * t));
      // mirrored into the lower tail
      d.min = -t - 1.0;
      d.max = -t;
      const Moments l = MomentsOf(Draws(d, 20000));
      CHECK(l.min >= -t - 1.0);
      CHECK(l.max <= -t);
      CHECK(std::fabs(l.mean + (t + 1.0 / t - 2.0 / (t * t * t))) < 5.0 * se + 1.0 / (t * t * t));
    }
    // the transform is monotone in u and maps [0, 1) onto [a, b] for any valid bounds
    for (const auto& [a, b] : std::vector<std::pair<double, double>>{
             {-1, 1}, {0, 1e-300}, {-1e-12, 1e-12}, {5, 5.0000001}, {-3.0000002, -3}, {-1e9 - 1e-6, -1e9},
             {2, 2}, {36, 39}, {-40, -37}, {-1e300, 1e300}, {1e10, 1e300}, {-1e300, -1e299}}) {
      CAPTURE(a);
      CAPTURE(b);
      double prev = -INFINITY;
      for (int i = 0; i <= 1000; ++i) {
        const double u = i == 1000 ? 1.0 - 0x1.0p-53 : i / 1000.0;
        const double x = TruncatedStandardNormal(a, b, u);
        CHECK(x >= a);
        CHECK(x <= b);
        CHECK(x >= prev);
        prev = x;
      }
    }
  }
  SUBCASE("lognormal") {
    const double mu = 0.2, sigma = 0.25;
    const Distribution d = Lognormal(0.2, 0.25);
    const std::vector<double> x = Draws(d, n);
    CheckMoments(x, std::exp(mu + 0.5 * sigma * sigma), (std::exp(sigma * sigma) - 1.0) * std::exp(2 * mu + sigma * sigma));
    CHECK(MomentsOf(x).min > 0.0);
  }
  SUBCASE("discrete") {
    const Distribution d = Discrete({1, 2, 5, 7}, {0.1, 0, 0.6, 0.3});
    const std::vector<double> x = Draws(d, n);
    const double p[4] = {0.1, 0.0, 0.6, 0.3}, v[4] = {1, 2, 5, 7};
    double mean = 0, m2 = 0;
    for (int i = 0; i < 4; ++i) {
      mean += p[i] * v[i];
      m2 += p[i] * v[i] * v[i];
      const double freq = static_cast<double>(std::count(x.begin(), x.end(), v[i])) / n;
      CHECK(std::fabs(freq - p[i]) <= 5.0 * std::sqrt(p[i] * (1 - p[i]) / n));  // exact 0 for weight 0
    }
    CheckMoments(x, mean, m2 - mean * mean);
    // equal weights when they are left out
    CHECK(Distribution::Discrete({-1, 1}).cumulative == std::vector<double>{1, 2});
    const Distribution e = Distribution::Discrete({-1, 1});
    CheckMoments(Draws(e, n), 0.0, 1.0);
    // u just below 1 picks the last value of nonzero weight
    CHECK(DiscreteIndex({1.0, 1.0, 2.0, 2.0}, 1.0 - 0x1.0p-53) == 2);
    CHECK(DiscreteIndex({1.0, 1.0, 2.0, 2.0}, 0.0) == 0);
    CHECK(DiscreteIndex({0.0, 1.0}, 0.0) == 1);
  }
}


TEST_CASE("sampling: UniformRotation is uniform on SO(3), UniformUnitVector on the sphere") {
  const int n = 40000;
  std::vector<double> R[9], angle, u[3];
  for (int k = 0; k < n; ++k) {
    SampleRng rng(7, static_cast<std::uint64_t>(k), 1);
    const Quatd q = UniformRotation(&rng);
    CHECK(std::fabs(NormSq(q) - 1.0) < 1e-15);
    const Mat3d M = ToMatrix(q);
    for (int i = 0; i < 9; ++i) R[i].push_back(M.m[i]);
    angle.push_back(2.0 * std::acos(std::min(1.0, std::fabs(q.w))));
    const Vec3d v = UniformUnitVector(&rng);
    CHECK(std::fabs(Dot(v, v) - 1.0) < 1e-15);
    u[0].push_back(v.x);
    u[1].push_back(v.y);
    u[2].push_back(v.z);
  }
  // E[R] = 0 entry by entry, with variance 1/3 (the columns are uniform unit vectors)
  for (int i = 0; i < 9; ++i) {
    CAPTURE(i);
    CheckMoments(R[i], 0.0, 1.0 / 3.0);
  }
  // rotation angle t in [0, pi] with density (1 - cos t) / pi: F(t) = (t - sin t) / pi
  CHECK(KsDistance(angle, [](double t) { return (t - std::sin(t)) / kPi; }) < KsLimit(angle.size()));
  // each coordinate of a uniform direction is uniform on [-1, 1] (Archimedes)
  for (const std::vector<double>& c : u) {
    CheckMoments(c, 0.0, 1.0 / 3.0);
    CHECK(KsDistance(c, [](double v) { return 0.5 * (v + 1.0); }) < KsLimit(c.size()));
  }
}

}  // namespace
}  // namespace dtraj::test
