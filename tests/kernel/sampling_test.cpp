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

// The integral of exp(LogDensity) over [a, b] by the composite Simpson rule on n panels.
double Mass(const Distribution& d, double a, double b, int n = 20000) {
  const double h = (b - a) / n;
  double s = 0;
  for (int i = 0; i <= n; ++i) {
    const double w = i == 0 || i == n ? 1 : i % 2 ? 4 : 2;
    s += w * std::exp(d.LogDensity(a + i * h));
  }
  return s * h / 3;
}

TEST_CASE("importance sampling: each density integrates to one, matches its closed form, and is 0 outside") {
  CHECK(Normal(1.0, 2.0).LogDensity(1.0) == doctest::Approx(-std::log(2.0 * std::sqrt(2 * kPi))).epsilon(1e-14));
  CHECK(Uniform(-1.0, 3.0).LogDensity(0.5) == doctest::Approx(-std::log(4.0)));
  CHECK(std::isinf(Uniform(-1.0, 3.0).LogDensity(3.5)));
  CHECK(Lognormal(0.0, 1.0).LogDensity(1.0) == doctest::Approx(-0.5 * std::log(2 * kPi)).epsilon(1e-14));
  CHECK(std::isinf(Lognormal(0.0, 1.0).LogDensity(-1.0)));
  // truncated: the normal's density over its mass; far in the tail (40 to 41 sd) still a density that integrates to 1
  CHECK(TruncatedNormal(0.0, 1.0, 0.0, 50.0).LogDensity(0.0) ==
        doctest::Approx(std::log(2.0) - 0.5 * std::log(2 * kPi)).epsilon(1e-13));
  CHECK(Mass(TruncatedNormal(0.0, 1.0, -1.0, 2.0), -1.0, 2.0) == doctest::Approx(1.0).epsilon(1e-9));
  CHECK(Mass(TruncatedNormal(0.0, 1.0, 40.0, 41.0), 40.0, 41.0) == doctest::Approx(1.0).epsilon(1e-3));
  CHECK(Mass(TruncatedNormal(0.0, 1.0, -41.0, -40.0), -41.0, -40.0) == doctest::Approx(1.0).epsilon(1e-3));
  CHECK(Mass(TruncatedNormal(5.0, 1e-3, 5.0, 5.0 + 1e-9), 5.0, 5.0 + 1e-9) == doctest::Approx(1.0).epsilon(1e-6));
  CHECK(Mass(Normal(-3.0, 0.5), -10.0, 4.0) == doctest::Approx(1.0).epsilon(1e-9));
  CHECK(Mass(Lognormal(0.3, 0.4), 1e-9, 40.0) == doctest::Approx(1.0).epsilon(1e-7));
  // discrete: the probability of each value, repeated values summed
  const Distribution d = Discrete({1.0, 2.0, 1.0}, {1.0, 2.0, 1.0});
  CHECK(std::exp(d.LogDensity(1.0)) == doctest::Approx(0.5));
  CHECK(std::exp(d.LogDensity(2.0)) == doctest::Approx(0.5));
  CHECK(std::isinf(d.LogDensity(3.0)));
}

TEST_CASE("importance sampling: what may propose for what (supports), and the proposal survives scaling") {
  CHECK(Normal(0, 5).Covers(Uniform(-1, 1)));
  CHECK(Uniform(-2, 2).Covers(Uniform(-1, 1)));
  CHECK_FALSE(Uniform(0, 2).Covers(Uniform(-1, 1)));  // the nominal's [-1, 0) is never drawn: biased
  CHECK_FALSE(Uniform(-1, 1).Covers(Normal(0, 1)));
  CHECK_FALSE(Lognormal(0, 1).Covers(Normal(3, 1)));
  CHECK(Lognormal(0, 1).Covers(TruncatedNormal(1, 1, 0.5, 3)));
  CHECK_FALSE(Fixed(1).Covers(Fixed(1)));
  CHECK_FALSE(Normal(0, 1).Covers(Discrete({1.0, 2.0}, {})));
  CHECK(Discrete({1.0, 2.0, 3.0}, {1, 1, 1}).Covers(Discrete({1.0, 2.0}, {1, 3})));
  CHECK_FALSE(Discrete({1.0, 2.0, 3.0}, {1, 0, 1}).Covers(Discrete({1.0, 2.0}, {1, 3})));
  CHECK(Discrete({1.0, 3.0}, {}).Covers(Discrete({1.0, 2.0}, {1, 0})));  // a value of weight 0 is never drawn
  // the ft-to-m scaling of an offset scales its proposal alike: the same likelihood ratio at the same draw
  const Distribution ft = Normal(0.0, 3.0).WithProposal(Normal(4.0, 2.0));
  const Distribution m = Scaled(ft, 0.3048);
  REQUIRE(m.proposal);
  CHECK(m.proposal->mean == doctest::Approx(4.0 * 0.3048));
  double lw_ft = 0, lw_m = 0;
  SampleRng a(7, 3, 2), b(7, 3, 2);
  const double x_ft = ft.SampleWeighted(&a, &lw_ft), x_m = m.SampleWeighted(&b, &lw_m);
  CHECK(x_m == doctest::Approx(0.3048 * x_ft).epsilon(1e-14));
  CHECK(lw_m == doctest::Approx(lw_ft).epsilon(1e-12));
}

TEST_CASE("importance sampling: draws from the proposal, weighted, give the nominal's expectations") {
  // E_q[w] = 1 and E_q[w x^2] = E_p[x^2] = sd^2 + mean^2, within four standard errors
  const Distribution nominal = Normal(1.0, 2.0).WithProposal(Normal(3.0, 3.0));
  const int n = 200000;
  double sw = 0, swx2 = 0, sw2 = 0, swx2_2 = 0;
  for (int k = 0; k < n; ++k) {
    SampleRng rng(5, static_cast<std::uint64_t>(k), 4);
    double lw = 0;
    const double x = nominal.SampleWeighted(&rng, &lw);
    const double w = std::exp(lw);
    sw += w, sw2 += w * w, swx2 += w * x * x, swx2_2 += w * w * x * x * x * x;
  }
  const double mw = sw / n, se_w = std::sqrt((sw2 / n - mw * mw) / n);
  const double m2 = swx2 / n, se_2 = std::sqrt((swx2_2 / n - m2 * m2) / n);
  CHECK(std::fabs(mw - 1.0) < 4 * se_w);
  CHECK(std::fabs(m2 - 5.0) < 4 * se_2);
  CHECK(se_w < 0.01);
  // without a proposal: the plain draw, the weight untouched
  double lw = 0.25;
  SampleRng r1(5, 1, 4), r2(5, 1, 4);
  CHECK(Normal(1.0, 2.0).SampleWeighted(&r1, &lw) == Normal(1.0, 2.0).Sample(&r2));
  CHECK(lw == 0.25);
}

}  // namespace
}  // namespace dtraj::test
