// The paired comparison of two modes (analysis/paired.hpp): McNemar's exact
// p-value and Newcombe's hybrid score interval against values worked by
// hand, and the comparison of two event matrices row by row.
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>

#include "analysis/paired.hpp"
#include "analysis/statistics.hpp"

namespace dtraj {

TEST_CASE("McNemar exact: the binomial test of b against b + c at 1/2, two-sided") {
  CHECK(McNemarExactP(0, 0) == 1.0);
  CHECK(McNemarExactP(7, 7) == 1.0);
  CHECK(McNemarExactP(1, 0) == 1.0);                          // 2 x 1/2
  CHECK(McNemarExactP(10, 0) == doctest::Approx(2 * std::pow(0.5, 10)).epsilon(1e-12));
  CHECK(McNemarExactP(0, 10) == doctest::Approx(2 * std::pow(0.5, 10)).epsilon(1e-12));
  CHECK(McNemarExactP(5, 1) == doctest::Approx(14.0 / 64.0).epsilon(1e-12));  // 2 (1 + 6) / 2^6
  CHECK(McNemarExactP(12, 3) == doctest::Approx(2 * (1 + 15 + 105 + 455) / 32768.0).epsilon(1e-12));
  // many pairs: no underflow, and near the normal approximation (z = 100 / sqrt(3900))
  const double p = McNemarExactP(2000, 1900);
  CHECK(p > 0.10);
  CHECK(p < 0.12);
  CHECK(McNemarExactP(100000, 0) == 0.0);  // 2^-99999 underflows to 0, not NaN
}

TEST_CASE("Newcombe hybrid score interval: hand values and its properties") {
  const double z = 1.959963984540054, z2 = z * z;
  // no sample had the event in either mode: phi = 0, the Wilson upper limits z^2 / (n + z^2) on both sides
  const PairedProportions none = ComparePaired(100, 0, 0, 0);
  CHECK(none.difference == 0.0);
  CHECK(none.lo == doctest::Approx(-z2 / (100 + z2)).epsilon(1e-12));
  CHECK(none.hi == doctest::Approx(z2 / (100 + z2)).epsilon(1e-12));
  CHECK(none.p_value == 1.0);
  // every sample in both modes: the mirror image
  const PairedProportions all = ComparePaired(100, 100, 0, 0);
  CHECK(all.lo == doctest::Approx(-z2 / (100 + z2)).epsilon(1e-12));
  CHECK(all.hi == doctest::Approx(z2 / (100 + z2)).epsilon(1e-12));
  // a = 20, b = 10, c = 0, d = 70: phi = 20 * 70 / sqrt(30 * 70 * 20 * 80)
  const PairedProportions x = ComparePaired(100, 20, 10, 0);
  CHECK(x.k_a == 30);
  CHECK(x.k_b == 20);
  CHECK(x.difference == doctest::Approx(0.1));
  const Proportion a = WilsonInterval(30, 100), b = WilsonInterval(20, 100);
  const double phi = 1400.0 / std::sqrt(30.0 * 70 * 20 * 80);
  const double da = 0.3 - a.lo, ua = a.hi - 0.3, db = 0.2 - b.lo, ub = b.hi - 0.2;
  CHECK(x.lo == doctest::Approx(0.1 - std::sqrt(da * da - 2 * phi * da * ub + ub * ub)).epsilon(1e-12));
  CHECK(x.hi == doctest::Approx(0.1 + std::sqrt(ua * ua - 2 * phi * ua * db + db * db)).epsilon(1e-12));
  CHECK(x.lo > 0.0);  // ten discordant pairs all one way: the interval leaves 0 ...
  CHECK(x.p_value == doctest::Approx(2 * std::pow(0.5, 10)));  // ... and the test rejects
  // swapping the modes mirrors the interval
  const PairedProportions y = ComparePaired(100, 20, 0, 10);
  CHECK(y.lo == doctest::Approx(-x.hi));
  CHECK(y.hi == doctest::Approx(-x.lo));
  // inside [-1, 1] at the extremes
  const PairedProportions far = ComparePaired(5, 0, 5, 0);
  CHECK(far.hi == 1.0);
  CHECK(far.lo > 0.0);
  CHECK(std::isnan(ComparePaired(0, 0, 0, 0).difference));
  CHECK_THROWS_AS(ComparePaired(3, 2, 1, 1), std::invalid_argument);
}

TEST_CASE("CompareShadow: the two modes' event matrices row by row") {
  EventMatrix six, three;
  six.event = three.event = {"hit", "end"};
  six.name = three.name = {"vehicle", "ground"};
  six.records = three.records = 4;
  six.flags = {1, 0, 1, 1, 0, 1, 1, 0};
  three.flags = {0, 0, 1, 1, 0, 1, 0, 1};
  // record 3 not finished by the shadow: left out of the pairs
  const ShadowComparison c = CompareShadow(six, three, {10, 11, 12, 13}, {1, 1, 1, 0});
  CHECK(c.enabled);
  CHECK(c.pairs == 3);
  REQUIRE(c.rows.size() == 2);
  CHECK(c.rows[0].name == "vehicle");
  CHECK(c.rows[0].test.k_a == 2);
  CHECK(c.rows[0].test.k_b == 1);
  CHECK(c.rows[0].test.only_a == 1);
  CHECK(c.rows[0].test.only_b == 0);
  CHECK(c.rows[1].test.only_a + c.rows[1].test.only_b == 0);
  REQUIRE(c.samples.size() == 1);
  CHECK(c.samples[0].sample == 10);
  CHECK(c.samples[0].event == "hit");
  CHECK(c.samples[0].in_6dof);
  three.name[0] = "tower";
  CHECK_THROWS_AS(CompareShadow(six, three, {10, 11, 12, 13}, {1, 1, 1, 0}), std::invalid_argument);
}

}  // namespace dtraj
