// What drives an event, on ensembles whose answers are known analytically:
// Y = 1{X1 + X2 > 0} with X1, X2, X3 independent N(0, 1) has first-order
// indices S1 = S2 = 1/3 and S3 = 0 (E[Y | X1] = Phi(X1), which is uniform:
// Var = 1/12, over Var(Y) = 1/4), and X1 among the hits has the distribution
// function Phi(x)^2 (density 2 phi(x) Phi(x)); Y = 1{X1 > c} has S1 = 1; a
// category that decides the event has index 1.
#include "analysis/drivers.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>

#include "analysis/statistics.hpp"
#include "kernel/config.hpp"
#include "kernel/random.hpp"

namespace dtraj {
namespace {

// N records of `np` independent standard normal parameters (sample k's
// values from its own random stream) and one event column decided by `hit`.
template <class Hit>
void Ensemble(std::size_t n, std::size_t np, Hit hit, DriverInput* in, EventMatrix* m) {
  in->names.clear();
  for (std::size_t p = 0; p < np; ++p) in->names.push_back(std::string(1, 'x') += std::to_string(p + 1));
  in->categories.assign(np, {});
  in->values.resize(n * np);
  m->event = {"hit"};
  m->name = {"target"};
  m->records = n;
  m->flags.assign(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    SampleRng rng(7, k);
    for (std::size_t p = 0; p < np; ++p) in->values[k * np + p] = rng.Normal();
    m->flags[k] = hit(&in->values[k * np]) ? 1 : 0;
  }
}

const DriverRow& Row(const std::vector<DriverRow>& rows, const std::string& parameter) {
  for (const DriverRow& r : rows)
    if (r.parameter == parameter) return r;
  throw std::runtime_error("no row for " + parameter);
}

// 20,000 samples: 27 bins. Over 200 seeded repetitions (numpy, the same
// estimator) the index of an input with S = 1/3 has mean 0.3327 and standard
// deviation 0.0058 (binning loses 1/(3 B^2) = 0.0005); an irrelevant input's
// has mean 0.00014 and deviation 0.00022 (clamped at 0).
constexpr std::size_t kN = 20000;

TEST_CASE("first-order index: Y = 1{X1 + X2 > 0} gives S1 = S2 = 1/3, S3 = 0") {
  DriverInput in;
  EventMatrix m;
  Ensemble(kN, 3, [](const double* x) { return x[0] + x[1] > 0; }, &in, &m);
  const std::vector<DriverRow> rows = ComputeDrivers(in, m);
  REQUIRE(rows.size() == 3);
  const DriverRow &x1 = Row(rows, "x1"), &x2 = Row(rows, "x2"), &x3 = Row(rows, "x3");
  MESSAGE("S1 " << x1.first_order_index << " S2 " << x2.first_order_index << " S3 " << x3.first_order_index
                << " (exact 1/3, 1/3, 0); null sd " << x3.null_sd);
  CHECK(x1.bins == 27);
  CHECK(std::fabs(x1.first_order_index - 1.0 / 3.0) < 4 * 0.0058);
  CHECK(std::fabs(x2.first_order_index - 1.0 / 3.0) < 4 * 0.0058);
  CHECK(x3.first_order_index < 5 * x3.null_sd);
  CHECK(x3.rank == 3);
  CHECK(rows.back().parameter == "x3");  // rows in rank order
  CHECK(x1.samples == kN);
  CHECK(x1.samples_with_event > 9800);
  CHECK(x1.samples_with_event < 10200);

  // X1 among the hits: F(x) = Phi(x)^2, so its q-quantile is Phi^-1(sqrt q);
  // among all, Phi^-1(q). Tolerance: 4 standard errors of a sample quantile,
  // sqrt(q (1 - q) / n) / f(x_q).
  for (int i = 0; i < 5; ++i) {
    const double q = kDriverQuantiles[i];
    const double xe = StandardNormalQuantile(std::sqrt(q)), xa = StandardNormalQuantile(q);
    const double phi_e = std::exp(-0.5 * xe * xe) / std::sqrt(2 * kPi), phi_a = std::exp(-0.5 * xa * xa) / std::sqrt(2 * kPi);
    const double fe = 2 * phi_e * std::sqrt(q);
    const double se_e = std::sqrt(q * (1 - q) / static_cast<double>(x1.samples_with_event)) / fe;
    const double se_a = std::sqrt(q * (1 - q) / static_cast<double>(kN)) / phi_a;
    CHECK(std::fabs(x1.q_event[i] - xe) < 4 * se_e);
    CHECK(std::fabs(x1.q_all[i] - xa) < 4 * se_a);
    CHECK(std::fabs(x3.q_event[i] - xa) < 4 * std::sqrt(q * (1 - q) / static_cast<double>(x3.samples_with_event)) / phi_a);
  }
  CHECK(x1.q_event[2] == doctest::Approx(0.5449).epsilon(0.08));  // Phi^-1(sqrt 0.5) = 0.5449
}

TEST_CASE("first-order index: Y = 1{X1 > c} gives S1 = 1, the other input 0") {
  DriverInput in;
  EventMatrix m;
  Ensemble(kN, 2, [](const double* x) { return x[0] > 0.5; }, &in, &m);
  const std::vector<DriverRow> rows = ComputeDrivers(in, m);
  REQUIRE(rows.size() == 2);
  CHECK(rows[0].parameter == "x1");
  CHECK(rows[0].rank == 1);
  // only the bin that holds c mixes hits and misses: it loses at most
  // (n_b / N) (1/4) / (p (1 - p)) of the variance (n_b <= N/B + 1), here 0.043
  const double p = static_cast<double>(rows[0].samples_with_event) / kN;
  const double bound = 1 - 0.25 * (1.0 / 27 + 1.0 / kN) / (p * (1 - p)) - 26.0 / (kN - 1);
  MESSAGE("S1 " << rows[0].first_order_index << " (exact 1, bound " << bound << ") S2 " << rows[1].first_order_index);
  CHECK(rows[0].first_order_index >= bound);
  CHECK(rows[0].first_order_index <= 1.0);
  CHECK(rows[1].first_order_index < 5 * rows[1].null_sd);
  CHECK(rows[0].q_event[0] > 0.5);  // every hit has X1 > c
}

TEST_CASE("first-order index: a category that decides the event, another that does nothing") {
  const std::size_t n = 3000;
  DriverInput in;
  in.names = {"release", "debris", "t_release_s"};
  in.categories = {{"low", "mid", "high"}, {"bolt", "foam"}, {}};
  EventMatrix m;
  m.event = {"hit"};
  m.name = {"vehicle"};
  m.records = n;
  for (std::size_t k = 0; k < n; ++k) {
    SampleRng rng(3, k);
    const double release = static_cast<double>(k % 3), debris = rng.Uniform01() < 0.5 ? 0 : 1;
    in.values.insert(in.values.end(), {release, debris, 0.5 * static_cast<double>(k % 4)});  // four release times
    m.flags.push_back(release == 1 ? 1 : 0);
  }
  const std::vector<DriverRow> rows = ComputeDrivers(in, m);
  REQUIRE(rows.size() == 3);
  const DriverRow &rel = Row(rows, "release"), &deb = Row(rows, "debris"), &t = Row(rows, "t_release_s");
  // pure bins: S = 1 - (bins - 1) / (N - 1)
  CHECK(rel.first_order_index == doctest::Approx(1 - 2.0 / (n - 1)));
  CHECK(rel.rank == 1);
  CHECK(rel.bins == 3);
  CHECK(rel.category == "mid");
  CHECK(rel.category_share_event == 1.0);
  CHECK(rel.category_share_all == doctest::Approx(1.0 / 3));
  CHECK(std::isnan(rel.q_event[2]));
  CHECK(deb.first_order_index < 5 * deb.null_sd);
  // a number with four values: ties never split, one bin per value (k % 4
  // and k % 3 are independent over 12 consecutive samples: index ~0)
  CHECK(t.bins == 4);
  CHECK(t.first_order_index < 5 * t.null_sd);
  CHECK(t.q_all[0] == 0.0);
  CHECK(t.q_all[4] == 1.5);
}

TEST_CASE("first-order index by hand, and the events left out") {
  // y = 1 1 0 0 in bins 0 0 1 1: between = Var(Y) = 1/4, S = 1 - 1/3
  CHECK(FirstOrderIndex({1, 1, 0, 0}, {0, 0, 1, 1}, 2) == doctest::Approx(2.0 / 3.0));
  CHECK(FirstOrderIndex({1, 0, 1, 0}, {0, 0, 1, 1}, 2) == 0.0);  // -1/3 clamped
  CHECK(FirstOrderIndex({1, 1, 1, 1}, {0, 0, 1, 1}, 2) == 0.0);  // no variance
  CHECK(DriverBins(1) == 2);
  CHECK(DriverBins(1000) == 10);

  DriverInput in;
  in.names = {"x"};
  in.categories = {{}};
  EventMatrix m;
  m.event = {"hit", "hit", "zone", "end", "end"};
  m.name = {"ground", "deck", "pad", "ground", "time_limit"};
  m.records = 4;
  //            ground deck pad  end:ground time_limit
  m.flags = {1, 0, 0, 1, 0,  //
             1, 0, 0, 1, 0,  //
             0, 0, 1, 0, 1,  //
             0, 0, 1, 0, 1};
  in.values = {1, 2, 3, 4};
  const std::vector<DriverRow> rows = ComputeDrivers(in, m);
  // deck: no sample; end ground repeats hit ground; time_limit repeats zone pad
  REQUIRE(rows.size() == 2);
  CHECK(rows[0].event == "hit");
  CHECK(rows[0].name == "ground");
  CHECK(rows[1].event == "zone");
  CHECK(rows[0].q_event[0] == doctest::Approx(1.05));
  CHECK(rows[0].q_event[4] == doctest::Approx(1.95));

  in.values.pop_back();
  CHECK_THROWS_AS(ComputeDrivers(in, m), std::invalid_argument);
  in.values = {0, 1, 2, 5};
  in.categories = {{"a", "b", "c"}};
  CHECK_THROWS_AS(ComputeDrivers(in, m), std::invalid_argument);  // 5 is no category
}

}  // namespace
}  // namespace dtraj
