// Ensemble statistics on constructed ensembles whose answers are known:
// Wilson intervals against published values, quantiles against numpy's
// default rule, probabilities, zone counts, densities and envelopes by count.
#include "analysis/statistics.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>

namespace dtraj {
namespace {

const ProbabilityRow& Find(const EnsembleStatistics& s, const std::string& group, const std::string& event,
                           const std::string& name) {
  for (const ProbabilityRow& r : s.probabilities)
    if (r.group_name == group && r.event == event && r.name == name) return r;
  throw std::runtime_error("no row " + group + "/" + event + "/" + name);
}

// Ten samples of two releases and two classes: samples 0-3 hit the tower
// (sample 0 twice), 4-6 end on the ground, 7 leaves the domain, 8-9 reach the
// time limit, sample 9 with an out-of-table excursion.
StatisticsInput TenSamples() {
  StatisticsInput in;
  in.release_names = {"low", "high"};
  in.debris_names = {"bolt", "foam"};
  in.surface_names = {"deck", "tower"};
  in.samples = 10;
  for (int k = 0; k < 10; ++k) {
    SampleRecord r;
    r.sample = k;
    r.release = k % 2;
    r.debris = k < 5 ? 0 : 1;
    r.status = k < 4 ? LaneStatus::kImpact : k < 7 ? LaneStatus::kGround : k == 7 ? LaneStatus::kExitedDomain
                                                                                     : LaneStatus::kTimeLimit;
    r.p_end_W = {double(k), 0.5 * k, 0.0};
    r.out_of_table = k == 9;
    in.records.push_back(r);
  }
  for (int k = 0; k < 4; ++k) in.contacts.push_back({k, 1, ContactKind::kImpact, {0.0, -3.0, 10.0 + k}, {0, -1, 0}});
  in.contacts.push_back({0, 1, ContactKind::kRebound, {0.5, -3.0, 20.0}, {0, -1, 0}});
  in.zones.push_back({"near_ground", kGroundSurface, {3.5, -1, -1}, {5.5, 10, 1}});  // samples 4, 5
  in.zones.push_back({"tower_low", 1, {-1, -4, 9}, {1, -2, 11.5}});                // samples 0, 1
  return in;
}

TEST_CASE("Wilson score interval: published values and limits") {
  // Newcombe (1998), Table I: 81/263 -> 0.2553 .. 0.3662 (method 3, without continuity correction)
  const Proportion a = WilsonInterval(81, 263);
  CHECK(a.lo == doctest::Approx(0.2553).epsilon(2e-4));
  CHECK(a.hi == doctest::Approx(0.3662).epsilon(2e-4));
  // 15/148 -> 0.0624 .. 0.1605; 0/20 -> 0 .. 0.1611; 1/29 -> 0.0061 .. 0.1718
  CHECK(WilsonInterval(15, 148).lo == doctest::Approx(0.0624).epsilon(1e-3));
  CHECK(WilsonInterval(15, 148).hi == doctest::Approx(0.1605).epsilon(1e-3));
  const Proportion z = WilsonInterval(0, 20);
  CHECK(z.p == 0.0);
  CHECK(z.lo == 0.0);
  CHECK(z.hi == doctest::Approx(0.1611).epsilon(1e-3));
  CHECK(WilsonInterval(1, 29).lo == doctest::Approx(0.0061).epsilon(1e-2));
  CHECK(WilsonInterval(1, 29).hi == doctest::Approx(0.1718).epsilon(1e-3));
  // symmetric: k of n and n - k of n mirror about 1/2
  const Proportion b = WilsonInterval(7, 50), c = WilsonInterval(43, 50);
  CHECK(b.lo == doctest::Approx(1.0 - c.hi).epsilon(1e-14));
  CHECK(WilsonInterval(20, 20).hi == 1.0);
  CHECK(std::isnan(WilsonInterval(0, 0).p));
}

TEST_CASE("Quantiles interpolate between order statistics (numpy's default)") {
  const std::vector<double> x = {1, 2, 4, 8, 16};
  CHECK(Quantile(x, 0.0) == 1.0);
  CHECK(Quantile(x, 1.0) == 16.0);
  CHECK(Quantile(x, 0.5) == 4.0);
  CHECK(Quantile(x, 0.3) == doctest::Approx(2.4));   // numpy.percentile(x, 30)
  CHECK(Quantile(x, 0.95) == doctest::Approx(14.4));  // numpy.percentile(x, 95)
  CHECK(Quantile({5.0}, 0.99) == 5.0);
  CHECK(std::isnan(Quantile({}, 0.5)));
}

TEST_CASE("Probabilities per surface, zone and end reason, for all samples and per group") {
  const EnsembleStatistics s = ComputeStatistics(TenSamples());
  CHECK(s.finished == 10);
  const ProbabilityRow& tower = Find(s, "all", "hit", "tower");
  CHECK(tower.prob.k == 4);  // sample 0's two contacts count once
  CHECK(tower.prob.n == 10);
  CHECK(tower.prob.p == 0.4);
  CHECK(tower.prob.lo == doctest::Approx(WilsonInterval(4, 10).lo));
  CHECK(Find(s, "all", "hit", "deck").prob.k == 0);
  CHECK(Find(s, "all", "hit", "ground").prob.k == 3);
  CHECK(Find(s, "all", "zone", "near_ground").prob.k == 2);
  CHECK(Find(s, "all", "zone", "tower_low").prob.k == 2);
  CHECK(Find(s, "all", "end", "exited_domain").prob.k == 1);
  CHECK(Find(s, "all", "end", "time_limit").prob.k == 2);
  CHECK(Find(s, "all", "end", "out_of_table_excursion").prob.k == 1);
  // per class: bolts are samples 0-4 (4 tower hits), foam 5-9 (none)
  CHECK(Find(s, "bolt", "hit", "tower").prob.k == 4);
  CHECK(Find(s, "bolt", "hit", "tower").prob.n == 5);
  CHECK(Find(s, "foam", "hit", "tower").prob.k == 0);
  // per release: even samples are "low" (0, 2 hit the tower), odd are "high" (1, 3)
  CHECK(Find(s, "low", "hit", "tower").prob.k == 2);
  CHECK(Find(s, "high", "hit", "ground").prob.k == 1);  // sample 5
  CHECK(Find(s, "low", "hit", "ground").prob.k == 2);   // samples 4, 6
}

TEST_CASE("An interrupted run counts its finished samples only") {
  StatisticsInput in = TenSamples();
  in.records.resize(6);  // samples 6-9 never finished; their contacts (none) would be dropped
  in.contacts.push_back({8, 0, ContactKind::kImpact, {0, 0, 0}, {0, 0, 1}});
  const EnsembleStatistics s = ComputeStatistics(in);
  CHECK(s.samples == 10);
  CHECK(s.finished == 6);
  CHECK(Find(s, "all", "hit", "deck").prob.k == 0);
  CHECK(Find(s, "all", "hit", "tower").prob.n == 6);
}

TEST_CASE("Impact densities: the ground in plan view, a wall in its own plane, counts per bin") {
  StatisticsInput in = TenSamples();
  in.bin_m = 1.0;
  const EnsembleStatistics s = ComputeStatistics(in);
  REQUIRE(s.densities.size() == 2);  // ground, tower (the deck has no impacts)
  const ImpactDensity& g = s.densities[0];
  CHECK(g.surface == "ground");
  CHECK(g.impacts == 3);  // ends at (4, 2), (5, 2.5), (6, 3)
  CHECK(g.u0_m == 4.0);
  CHECK(g.v0_m == 2.0);
  CHECK(g.nu == 3);
  CHECK(g.nv == 2);
  CHECK(g.counts[0] == 1);   // (4, 2)
  CHECK(g.counts[1] == 1);   // (5, 2.5): iu 1, iv 0
  CHECK(g.counts[5] == 1);   // (6, 3): iu 2, iv 1 -> 1 * nu + 2
  CHECK(g.Density(0, 0) == doctest::Approx(0.1));  // one impact per 10 bodies per m^2
  const ImpactDensity& t = s.densities[1];
  CHECK(t.surface == "tower");
  // normals (0, -1, 0): the plane is the wall's, u = up x n = (1, 0, 0), v = n x u = (0, 0, 1)
  CHECK(t.u_W.x == doctest::Approx(1.0));
  CHECK(t.v_W.z == doctest::Approx(1.0));
  CHECK(t.impacts == 5);
  std::uint64_t total = 0;
  for (std::uint64_t c : t.counts) total += c;
  CHECK(total == 5);
  // an automatic bin is a nice number covering the spread in about 40 bins
  in.bin_m = 0.0;
  const ImpactDensity a = ComputeStatistics(in).densities[1];
  CHECK(a.bin_m == doctest::Approx(0.5));  // extent 10 m / 40 = 0.25, rounded up to 0.5
}

TEST_CASE("Impact densities: a moving surface is binned in its own frame, unrolled about its axis") {
  // the tower "moves": its contacts, wherever they were in W, are mapped by
  // their points in its own frame, on a 2 m cylinder at azimuths 90 and 180 deg
  StatisticsInput in = TenSamples();
  in.surface_moves = {false, true};
  in.bin_m = 0.5;
  const double r = 2.0;
  in.contacts[0].p_S = {0, r, 10.2}, in.contacts[1].p_S = {0, r, 10.3};  // 90 deg: u = pi r
  in.contacts[2].p_S = {-r, 0, 11.7}, in.contacts[3].p_S = {-r, 1e-12, 11.6};  // 180 deg: u = 2 pi r
  in.contacts[4].p_S = {0, r, 12.1};
  const EnsembleStatistics s = ComputeStatistics(in);
  const ImpactDensity* tower = nullptr;
  for (const ImpactDensity& d : s.densities) tower = d.surface == "tower" ? &d : tower;
  REQUIRE(tower);
  CHECK(tower->unrolled);
  CHECK(tower->radius_m == doctest::Approx(r));
  CHECK(tower->impacts == 5);
  auto count_at = [&](double u, double v) {
    const int iu = static_cast<int>(std::floor((u - tower->u0_m) / tower->bin_m));
    const int iv = static_cast<int>(std::floor((v - tower->v0_m) / tower->bin_m));
    return tower->counts[static_cast<std::size_t>(iv * tower->nu + iu)];
  };
  CHECK(count_at(kPi * r / 2, 10.25) == 2);  // 90 deg is a quarter of the circumference
  CHECK(count_at(kPi * r, 11.65) == 2);
  CHECK(count_at(kPi * r / 2, 12.1) == 1);
  // the fixed deck stays in W's plan view
  for (const ImpactDensity& d : s.densities) CHECK(d.unrolled == (d.surface == "tower"));
}

TEST_CASE("Cross-range envelopes: percentiles of the deviation from the held reference") {
  StatisticsInput in;
  in.release_names = {"r0"};
  in.debris_names = {"d"};
  in.surface_names = {};
  in.samples = 101;
  in.station_step_m = 10.0;
  in.station_count = 3;
  // the reference drifts 1 m per station and stops after station 1
  in.reference_stations = {{1.0, 2.0, std::nan("")}};
  std::vector<float> rows(101 * 3);
  for (int k = 0; k <= 100; ++k) {
    // sample k deviates by (k - 50) / 10 m at every station; samples >= 90 stop before station 2
    for (int j = 0; j < 3; ++j)
      rows[static_cast<std::size_t>(k * 3 + j)] =
          (j == 2 && k >= 90) ? std::nanf("") : static_cast<float>((j + 1) + (k - 50) / 10.0);
    SampleRecord r;
    r.sample = k;
    r.stations = &rows[static_cast<std::size_t>(k * 3)];
    in.records.push_back(r);
  }
  const EnsembleStatistics s = ComputeStatistics(in);
  REQUIRE(s.envelopes.size() == 3);  // one release: no pooled rows
  const EnvelopeRow& e0 = s.envelopes[0];
  CHECK(e0.downrange_m == 10.0);
  CHECK(e0.reference_m == 1.0);
  CHECK(e0.reached == 101);
  CHECK(e0.q[3] == doctest::Approx(0.0).epsilon(1e-6));   // median deviation
  CHECK(e0.q[1] == doctest::Approx(-4.5).epsilon(1e-6));  // 5 %: -50 + 5 = sample 5 -> -4.5
  CHECK(e0.q[5] == doctest::Approx(4.5).epsilon(1e-6));
  const EnvelopeRow& e2 = s.envelopes[2];
  CHECK(e2.reference_m == 2.0);  // held past the reference's end
  CHECK(e2.reached == 90);
  // deviations at station 2: (3 + (k - 50)/10) - 2 for k < 90: median at k = 44.5 -> 1 - 0.55
  CHECK(e2.q[3] == doctest::Approx(1.0 - 0.55).epsilon(1e-5));
  CHECK(HeldReference({std::nan(""), 3.0, std::nan(""), 5.0}) == std::vector<double>{0.0, 3.0, 3.0, 5.0});
}

TEST_CASE("Contact energies: percentiles per surface and class, and P(a contact above the damage threshold)") {
  StatisticsInput in = TenSamples();
  // the tower's contacts: samples 0 (twice), 1, 2, 3 (bolts) with 10, 40, 20, 30, 50 J
  const double energy[5] = {10, 20, 30, 50, 40};
  for (std::size_t i = 0; i < in.contacts.size(); ++i) in.contacts[i].kinetic_energy_J = energy[i];
  in.energy_threshold_J = 25.0;
  const EnsembleStatistics st = ComputeStatistics(in);
  CHECK(st.energy_threshold_J == 25.0);
  REQUIRE(st.energies.size() == 2);  // the tower: all classes, and the bolts (the foam never hits it)
  const EnergyRow& all = st.energies[0];
  CHECK((all.surface == "tower" && all.debris == "all" && all.impacts == 5 && all.above == 3));
  CHECK(all.q[2] == 30.0);  // the median of 10 20 30 40 50
  CHECK(all.q[0] == doctest::Approx(12.0));  // 5 %: 10 + 0.2 (20 - 10)
  CHECK(all.q[5] == 50.0);
  CHECK(st.energies[1].debris == "bolt");
  // P(a sample's contact with the tower is above 25 J): samples 0 (40 J), 2 (30), 3 (50) of 10
  int found = 0;
  for (const ProbabilityRow& p : st.probabilities) {
    if (p.event != "energy" || p.name != "tower") continue;
    if (p.group == "all") {
      CHECK((p.prob.k == 3 && p.prob.n == 10));
      ++found;
    }
    if (p.group == "debris" && p.group_name == "foam") CHECK(p.prob.k == 0);
  }
  CHECK(found == 1);
  // no threshold: no energy events, the percentiles still
  in.energy_threshold_J = 0.0;
  const EnsembleStatistics none = ComputeStatistics(in);
  for (const ProbabilityRow& p : none.probabilities) CHECK(p.event != "energy");
  CHECK(none.energies[0].above == 0);
}

TEST_CASE("Records naming what does not exist are refused") {
  StatisticsInput in = TenSamples();
  in.records[3].release = 5;
  CHECK_THROWS_AS(ComputeStatistics(in), std::invalid_argument);
  in = TenSamples();
  in.zones[0].surface = 7;
  CHECK_THROWS_AS(ComputeStatistics(in), std::invalid_argument);
  in = TenSamples();
  in.contacts[0].surface = 2;
  CHECK_THROWS_AS(ComputeStatistics(in), std::invalid_argument);
}

}  // namespace
}  // namespace dtraj
