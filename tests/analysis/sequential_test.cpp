// Precision-driven stopping (analysis/sequential.hpp): the exact binomial
// interval against closed forms, published values and its exact coverage;
// the look schedule; and, over many seeded repetitions of a stopped run on
// a problem with a known probability, the coverage of the interval it
// reports at least nominal, where a naive interval's is not.
#include "analysis/sequential.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>

namespace dtraj {
namespace {

// P(K = k), K ~ Binomial(n, p), through logs (n up to thousands)
double BinomialPmf(std::uint64_t k, std::uint64_t n, double p) {
  const double kk = static_cast<double>(k), nn = static_cast<double>(n);
  return std::exp(std::lgamma(nn + 1) - std::lgamma(kk + 1) - std::lgamma(nn - kk + 1) + kk * std::log(p) +
                  (nn - kk) * std::log1p(-p));
}

TEST_CASE("Clopper-Pearson: closed forms at k = 0 and n, a published value, symmetry") {
  const double a = 0.05;
  for (std::uint64_t n : {1u, 7u, 100u, 100000u}) {
    const Proportion z = ClopperPearson(0, n, a);
    CHECK(z.lo == 0.0);
    CHECK(z.hi == doctest::Approx(1.0 - std::pow(a / 2, 1.0 / static_cast<double>(n))).epsilon(1e-12));
    const Proportion all = ClopperPearson(n, n, a);
    CHECK(all.hi == 1.0);
    CHECK(all.lo == doctest::Approx(std::pow(a / 2, 1.0 / static_cast<double>(n))).epsilon(1e-12));
  }
  // 3 of 10 at 95 %: [0.0667, 0.6525] (Clopper and Pearson's chart; Agresti and Coull 1998, Table 1)
  const Proportion p = ClopperPearson(3, 10, a);
  CHECK(p.p == doctest::Approx(0.3));
  CHECK(p.lo == doctest::Approx(0.066739).epsilon(1e-5));
  CHECK(p.hi == doctest::Approx(0.652453).epsilon(1e-5));
  // the lower end of k of n is one minus the upper end of n - k of n
  for (std::uint64_t k : {1u, 13u, 250u}) {
    CHECK(ClopperPearson(k, 500, 1e-3).lo == doctest::Approx(1.0 - ClopperPearson(500 - k, 500, 1e-3).hi).epsilon(1e-12));
  }
  CHECK(std::isnan(ClopperPearson(0, 0, a).p));
}

TEST_CASE("Clopper-Pearson: the exact coverage is at least the level at every probability") {
  // sum over k of P(K = k) for the k whose interval holds p: exact, no simulation
  for (const std::uint64_t n : {20u, 200u}) {
    for (const double alpha : {0.05, 0.004}) {
      double worst = 1.0;
      for (int i = 1; i < 400; ++i) {
        const double p = i / 400.0;
        double cover = 0.0;
        for (std::uint64_t k = 0; k <= n; ++k) {
          const Proportion ci = ClopperPearson(k, n, alpha);
          if (ci.lo <= p && p <= ci.hi) cover += BinomialPmf(k, n, p);
        }
        worst = std::min(worst, cover);
      }
      INFO("n = " << n << ", alpha = " << alpha);
      CHECK(worst >= 1.0 - alpha - 1e-12);
      CHECK(worst < 1.0 - alpha / 4);  // and not the trivial [0, 1]
    }
  }
}

TEST_CASE("look plan: geometric from the first look, the last at the largest ensemble") {
  const LookPlan plan = PlanLooks(100000);
  REQUIRE(plan.looks.size() == 13);
  CHECK(plan.looks[0] == 1000);
  CHECK(plan.looks[1] == 1500);
  CHECK(plan.looks[2] == 2250);
  CHECK(plan.looks[3] == 3375);
  CHECK(plan.looks[4] == 5063);
  CHECK(plan.looks.back() == 100000);
  for (std::size_t j = 1; j < plan.looks.size(); ++j) CHECK(plan.looks[j] > plan.looks[j - 1]);
  CHECK(plan.look_alpha() == doctest::Approx(0.05 / 13));
  CHECK(PlanLooks(400).looks == std::vector<std::uint64_t>{400});
  CHECK(PlanLooks(1000).looks == std::vector<std::uint64_t>{1000});
  CHECK(PlanLooks(1001).looks == std::vector<std::uint64_t>{1000, 1001});
  CHECK_THROWS_AS(PlanLooks(0), std::invalid_argument);
  CHECK_THROWS_AS(PlanLooks(10, 1, 1.0), std::invalid_argument);
}

TEST_CASE("precision rule: counts, looks, goals, and refuses a step past a look") {
  PrecisionRule rule({{"hit", "vehicle", {0.0, 0.1}}, {"hit", "ground", {0.02, 0.0}}}, PlanLooks(3000));  // 1000, 1500, 2250, 3000
  CHECK(rule.next_look() == 1000);
  rule.Add(600, {10, 500});
  CHECK_FALSE(rule.AtLook());
  CHECK_FALSE(rule.AllMet());
  CHECK_THROWS_AS(rule.Add(401, {0, 0}), std::logic_error);
  rule.Add(400, {5, 400});
  CHECK(rule.AtLook());
  CHECK(rule.status()[0].k == 15);
  CHECK(rule.status()[0].n == 1000);
  CHECK(rule.status()[0].interval.lo == doctest::Approx(ClopperPearson(15, 1000, 0.05 / 4).lo));
  CHECK_FALSE(rule.status()[0].met);  // 15 of 1000 is far from +-10 %
  CHECK(rule.status()[1].met == (ClopperPearson(900, 1000, 0.05 / 4).hi - ClopperPearson(900, 1000, 0.05 / 4).lo <= 0.04));
  CHECK(rule.next_look() == 1500);
  rule.Add(500, {0, 0});
  rule.Add(750, {0, 0});
  rule.Add(750, {0, 0});
  CHECK(rule.Exhausted());
  CHECK_THROWS_AS(rule.Add(1, {0, 0}), std::logic_error);
  // a relative goal is never met without an event
  CHECK_FALSE(GoalMet({0.0, 0.5}, ClopperPearson(0, 1000000, 0.05)));
  CHECK(GoalMet({1e-5, 0.0}, ClopperPearson(0, 1000000, 0.05)));
}

// Runs a precision-driven "ensemble" of Bernoulli(p) samples to its stop,
// `reps` times, and returns the fraction of runs whose reported interval
// holds p. `interval(k, n)` is the interval each look computes.
struct Coverage {
  double covered = 0, mean_samples = 0, met = 0;
};
Coverage StoppedCoverage(double p, PrecisionGoal goal, std::uint64_t max_samples, int reps,
                         const std::function<Proportion(std::uint64_t, std::uint64_t)>& interval) {
  std::mt19937_64 rng(20261224);
  const LookPlan plan = PlanLooks(max_samples);
  Coverage c;
  for (int r = 0; r < reps; ++r) {
    std::uint64_t k = 0, n = 0;
    Proportion ci;
    bool met = false;
    for (const std::uint64_t look : plan.looks) {
      k += std::binomial_distribution<std::uint64_t>(look - n, p)(rng);
      n = look;
      ci = interval(k, n);
      if ((met = GoalMet(goal, ci))) break;
    }
    c.covered += ci.lo <= p && p <= ci.hi;
    c.mean_samples += static_cast<double>(n);
    c.met += met;
  }
  c.covered /= reps, c.mean_samples /= reps, c.met /= reps;
  return c;
}

TEST_CASE("precision-driven stopping: the reported interval covers at least 95 % over seeded repetitions") {
  struct Problem {
    double p;
    PrecisionGoal goal;
    std::uint64_t max_samples;
  };
  // common to rare events; relative and absolute goals; every run stops on its goal, not its cap
  const Problem problems[] = {
      {0.3, {0.0, 0.05}, 1000000}, {0.02, {0.0, 0.2}, 1000000}, {1e-3, {0.0, 0.3}, 10000000}, {0.5, {0.01, 0.0}, 1000000}};
  constexpr int kReps = 2000;  // the coverage's standard error ~0.005 near 0.95
  for (const Problem& pr : problems) {
    const LookPlan plan = PlanLooks(pr.max_samples);
    const Coverage exact = StoppedCoverage(pr.p, pr.goal, pr.max_samples, kReps, [&](std::uint64_t k, std::uint64_t n) {
      return ClopperPearson(k, n, plan.look_alpha());
    });
    INFO("p = " << pr.p << ": coverage " << exact.covered << ", mean samples " << exact.mean_samples);
    CHECK(exact.met == 1.0);
    CHECK(exact.covered >= 0.95);
    // the same stopping with a too-narrow interval (one standard error, 68 % at a fixed size) is caught
    const Coverage narrow = StoppedCoverage(pr.p, pr.goal, pr.max_samples, kReps,
                                            [](std::uint64_t k, std::uint64_t n) { return WilsonInterval(k, n, 1.0); });
    CHECK(narrow.covered < 0.8);
  }
}

}  // namespace
}  // namespace dtraj
