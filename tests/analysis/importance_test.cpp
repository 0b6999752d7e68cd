// Weighted (importance-sampled) statistics (analysis/statistics.hpp): unit
// weights give the unweighted answers, hand-computed values, and over many
// seeded repetitions of an importance-sampled estimate of a known tail
// probability the interval covers at nominal rate.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "analysis/statistics.hpp"

namespace dtraj {
namespace {

TEST_CASE("weighted proportion: unit weights are the Wilson interval; hand values; Kish's size") {
  for (const bool ratio : {false, true}) {
    for (const std::uint64_t k : {0u, 1u, 7u, 40u, 40u}) {
      std::vector<double> w(40, 1.0);
      std::vector<char> y(40, 0);
      for (std::uint64_t i = 0; i < k; ++i) y[i] = 1;
      const Proportion a = WeightedProportion(w, y, ratio), b = WilsonInterval(k, 40);
      CHECK(a.k == k);
      CHECK(a.n == 40);
      CHECK(a.p == doctest::Approx(b.p).epsilon(1e-14));
      CHECK(a.lo == doctest::Approx(b.lo).epsilon(1e-12));
      CHECK(a.hi == doctest::Approx(b.hi).epsilon(1e-12));
      CHECK(a.ess == doctest::Approx(40.0).epsilon(1e-12));
    }
  }
  // four samples, weights 0.5, 1, 2, 0.5, the first two with the event:
  // unbiased p = (0.5 + 1) / 4; ratio p = 1.5 / 4 (the weights sum to 4) as well here
  const std::vector<double> w = {0.5, 1.0, 2.0, 0.5};
  const std::vector<char> y = {1, 1, 0, 0};
  const Proportion u = WeightedProportion(w, y, false);
  CHECK(u.p == doctest::Approx(0.375));
  // v = sum((w y - p)^2) / n^2 = (0.125^2 + 0.625^2 + 0.375^2 + 0.375^2) / 16
  const double v = (0.125 * 0.125 + 0.625 * 0.625 + 2 * 0.375 * 0.375) / 16;
  CHECK(u.ess == doctest::Approx(0.375 * 0.625 / v));
  const Proportion r = WeightedProportion(w, y, true);
  CHECK(r.p == doctest::Approx(0.375));
  // v = sum(w^2 (y - p)^2) / (sum w)^2
  const double vr = (0.25 * 0.625 * 0.625 + 1.0 * 0.625 * 0.625 + 4.0 * 0.375 * 0.375 + 0.25 * 0.375 * 0.375) / 16;
  CHECK(r.ess == doctest::Approx(0.375 * 0.625 / vr));
  CHECK(r.lo >= 0.0);
  CHECK(r.hi <= 1.0);
  // no event: the interval from 0 at Kish's size (sum w)^2 / sum w^2
  const Proportion none = WeightedProportion(w, {0, 0, 0, 0}, false);
  CHECK(none.p == 0.0);
  CHECK(none.lo == 0.0);
  CHECK(none.ess == doctest::Approx(KishEss(w)));
  CHECK(KishEss(w) == doctest::Approx(16.0 / 5.5));
  CHECK_THROWS_AS(WeightedProportion(w, {1}, false), std::invalid_argument);
  // hostile weights: an overflowed likelihood ratio, or none that counts, give no estimate (NaN), not a wrong one
  const double inf = std::numeric_limits<double>::infinity();
  for (const bool ratio : {false, true}) {
    const Proportion bad = WeightedProportion({1.0, inf, 2.0}, {1, 0, 1}, ratio);
    CHECK(std::isnan(bad.p));
    CHECK(std::isnan(bad.lo));
    CHECK(std::isnan(bad.hi));
    CHECK(std::isnan(bad.ess));
    CHECK(std::isnan(WeightedProportion({0.0, 0.0}, {1, 0}, ratio).p));
    CHECK(bad.k == 2);
  }
}

TEST_CASE("weighted quantile: unit weights are Quantile's values; weights move it") {
  std::vector<double> v = {3.0, -1.0, 2.5, 8.0, 0.0, 4.5, 7.25};
  std::sort(v.begin(), v.end());
  std::vector<std::pair<double, double>> vw;
  for (double x : v) vw.emplace_back(x, 1.0);
  for (double q : {0.0, 0.005, 0.05, 0.25, 0.5, 0.75, 0.95, 0.995, 1.0})
    CHECK(WeightedQuantile(vw, q) == doctest::Approx(Quantile(v, q)).epsilon(1e-14));
  // two values: the first at 0, the second at 1 whatever the weights; three: the middle at w1 / (w1 + w2)
  CHECK(WeightedQuantile({{1.0, 5.0}, {2.0, 1.0}}, 0.5) == doctest::Approx(1.5));
  CHECK(WeightedQuantile({{1.0, 3.0}, {2.0, 1.0}, {4.0, 9.0}}, 0.75) == doctest::Approx(2.0));
  CHECK(WeightedQuantile({{1.0, 3.0}, {2.0, 1.0}, {4.0, 9.0}}, 0.875) == doctest::Approx(3.0));
  CHECK(WeightedQuantile({{1.0, 3.0}, {2.0, 0.0}, {4.0, 9.0}}, 0.5) == doctest::Approx(2.5));  // weight 0 skipped
  CHECK(std::isnan(WeightedQuantile({}, 0.5)));
}

TEST_CASE("weighted proportion: importance-sampled tail probabilities covered at nominal rate over seeded runs") {
  // P(3 <= X <= 5), X ~ N(0, 1), from draws of a proposal N(mu, sd): 2000 runs each
  const double exact = 0.5 * (std::erfc(3 / std::sqrt(2.0)) - std::erfc(5 / std::sqrt(2.0)));
  struct Proposal {
    double mu, sd;
    int n;
  };
  for (const Proposal q : {Proposal{3.0, 1.5, 2000}, Proposal{4.0, 1.0, 500}, Proposal{3.5, 2.0, 1000}}) {
    std::mt19937_64 rng(20261224);
    std::normal_distribution<double> draw(q.mu, q.sd);
    int covered = 0;
    double width = 0;
    constexpr int kReps = 2000;
    for (int r = 0; r < kReps; ++r) {
      std::vector<double> w(static_cast<std::size_t>(q.n));
      std::vector<char> y(static_cast<std::size_t>(q.n));
      for (int i = 0; i < q.n; ++i) {
        const double x = draw(rng), z = (x - q.mu) / q.sd;
        w[static_cast<std::size_t>(i)] = q.sd * std::exp(-0.5 * x * x + 0.5 * z * z);  // phi(x) / (phi(z) / sd)
        y[static_cast<std::size_t>(i)] = x >= 3.0 && x <= 5.0;
      }
      const Proportion p = WeightedProportion(w, y, false);
      covered += p.lo <= exact && exact <= p.hi;
      width += (p.hi - p.lo) / 2;
    }
    const double coverage = static_cast<double>(covered) / kReps;
    INFO("proposal N(" << q.mu << ", " << q.sd << "), n = " << q.n << ": coverage " << coverage << ", mean half width "
                       << width / kReps << " (p = " << exact << ")");
    CHECK(coverage >= 0.93);  // nominal 0.95; the standard error of the coverage is 0.005
    CHECK(coverage <= 0.97);  // and not trivially wide
    // plain sampling would need z^2 p (1 - p) / h^2 samples for the same half width: more than 10 times as many
    const double h = width / kReps;
    CHECK(kZ95 * kZ95 * exact * (1 - exact) / (h * h) > 10.0 * q.n);
  }
}

}  // namespace
}  // namespace dtraj
