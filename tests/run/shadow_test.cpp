// The paired 3-DOF shadow run ([statistics] shadow_3dof): a sphere, whose
// 6-DOF drag is its 3-DOF drag, has the same events in both modes; a
// lifting plate does not; each sample's shadow is that sample flown alone
// with dof = 3, bit for bit; a part file carries it back bit for bit and a
// part of the older format is refused.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "io/ensemble_writers.hpp"
#include "io/statistics_writers.hpp"
#include "run/in_memory_run.hpp"
#include "run/run_scenario.hpp"
#include "run/shards.hpp"
#include "run/statistics.hpp"
#include "support/errors.hpp"
#include "support/temp_dir.hpp"

namespace dtraj {
namespace {

const std::string kSource = DTRAJ_SOURCE_DIR;

// Bodies released from 60 m into a ground wind with dispersed velocity,
// attitude and rates; `debris` its [[debris]] table, `aero` its [aero] table.
Case ShadowCase(const test::TempDir& tmp, const std::string& debris, const std::string& aero) {
  const std::string text = debris + aero +
                           "[environment]\natmosphere = \"us76\"\n"
                           "[environment.wind]\nmodel = \"power_law\"\nvelocity = [10.0, 0.0, 0.0]\nref_height = 10.0\n"
                           "exponent = 0.142857\n"
                           "[integrator]\nmethod = \"rk4_doubling\"\ndt = 0.01\ndt_min = 1e-5\ndt_max = 0.1\n"
                           "[end]\nt_max = 30.0\nground = true\n"
                           "[initial]\nposition = [0.0, 0.0, 60.0]\nvelocity = [2.0, 0.0, 1.0]\n"
                           "body_rates_deg = [0.0, 90.0, 0.0]\n"
                           "[monte_carlo]\nsamples = 200\nseed = 77\n"
                           "[dispersions]\nvelocity = { x = { dist = \"normal\", mean = 0.0, sd = 3.0 }, "
                           "y = { dist = \"normal\", mean = 0.0, sd = 3.0 } }\nattitude = \"uniform\"\n"
                           "rate_magnitude = { dist = \"uniform\", min = 0.0, max = 360.0 }\nrate_direction = \"uniform\"\n"
                           "[statistics]\nshadow_3dof = true\n";
  return ReadCase(tmp.Write("case.toml", "name = \"shadow\"\n" + text));
}

const std::string kBall = "[[debris]]\nname = \"ball\"\naero = \"" + kSource +
                          "/examples/default/sphere.aero\"\nmass = 0.5\ninertia = [5e-4, 5e-4, 5e-4]\n";
const std::string kPlate = "[[debris]]\nname = \"plate\"\naero = \"" + kSource +
                           "/examples/aero/plate.aero\"\nmass = 0.3\ninertia = [2.25e-3, 2.25e-3, 4.5e-3]\n";

// A ground zone downrange of the median 6-DOF end point, its edge half way
// between two samples' (so that about half end in it, none on its edge).
void AddMedianZone(Case* c) {
  std::vector<double> x;
  {
    ResultCollector all;
    RunScenarioOptions ro;
    ro.sink = &all;
    RunScenario(*c, CaseSampleSource(*c), ro);
    for (const SampleOutcome& o : all.result().outcomes) x.push_back(o.x.p_W().x);
  }
  std::sort(x.begin(), x.end());
  const double edge = 0.5 * (x[x.size() / 2 - 1] + x[x.size() / 2]);
  c->statistics.zones.push_back({"far", -1, {edge, -1e4, -1}, {1e4, 1e4, 1}});
}

// AddMedianZone, then the statistics of the run.
EnsembleStatistics Statistics(Case* c) {
  AddMedianZone(c);
  const CaseSampleSource source(*c);
  StatisticsCollector stats(*c, source, source.size());
  RunScenarioOptions ro;
  ro.batch_samples = 64;
  ro.sink = &stats;
  RunScenario(*c, source, ro);
  return stats.Compute({});
}

const ShadowRow& Row(const EnsembleStatistics& st, const std::string& event, const std::string& name) {
  for (const ShadowRow& r : st.shadow.rows)
    if (r.event == event && r.name == name) return r;
  FAIL("no shadow row " << event << " " << name);
  return st.shadow.rows.front();
}

bool Bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST_CASE("shadow: a sphere (6-DOF drag = 3-DOF drag) has the same events in both modes") {
  const test::TempDir tmp("dtraj-shadow");
  Case c = ShadowCase(tmp, kBall, "[aero]\nforces = \"drag\"\n");
  const EnsembleStatistics st = Statistics(&c);
  REQUIRE(st.shadow.enabled);
  CHECK(st.shadow.pairs == 200);
  CHECK(st.shadow.samples.empty());
  const ShadowRow& far = Row(st, "zone", "far");
  CHECK(far.test.k_a > 50);
  CHECK(far.test.k_a < 150);
  for (const ShadowRow& r : st.shadow.rows) {
    CAPTURE(r.name);
    CHECK(r.test.k_a == r.test.k_b);
    CHECK(r.test.only_a + r.test.only_b == 0);
    CHECK(r.test.p_value == 1.0);
    CHECK(r.test.lo <= 0.0);
    CHECK(r.test.hi >= 0.0);
  }
}

TEST_CASE("shadow: a lifting plate's events differ between the modes, and the differing samples are listed") {
  const test::TempDir tmp("dtraj-shadow");
  Case c = ShadowCase(tmp, kPlate, "");
  const EnsembleStatistics st = Statistics(&c);
  REQUIRE(st.shadow.enabled);
  const ShadowRow& far = Row(st, "zone", "far");
  CHECK(far.test.only_a + far.test.only_b > 20);
  CHECK(far.test.p_value < 0.05);
  CHECK((far.test.lo > 0.0 || far.test.hi < 0.0));  // the interval leaves 0 with the test
  std::size_t listed = 0;
  for (const ShadowSample& s : st.shadow.samples) listed += s.event == "zone" && s.name == "far";
  CHECK(listed == far.test.only_a + far.test.only_b);
  // the tables: a row per event, a row per differing sample and event
  CHECK(ShadowTable(st).rows() == st.shadow.rows.size());
  CHECK(ShadowSampleTable(st).rows() == st.shadow.samples.size());
  CHECK(ShadowTable(st).names() == std::vector<std::string>{"event", "name", "samples", "k_6dof", "p_6dof", "k_3dof",
                                                            "p_3dof", "only_6dof", "only_3dof", "difference", "lo95",
                                                            "hi95", "mcnemar_p"});
  // the 6-DOF side is the run's own probabilities, which the shadow leaves as they are
  Case plain = c;
  plain.statistics.shadow_3dof = false;
  plain.statistics.zones.clear();
  const EnsembleStatistics without = Statistics(&plain);
  CHECK_FALSE(without.shadow.enabled);
  REQUIRE(without.probabilities.size() == st.probabilities.size());
  for (std::size_t i = 0; i < st.probabilities.size(); ++i) CHECK(without.probabilities[i].prob.k == st.probabilities[i].prob.k);
  for (const ShadowRow& r : st.shadow.rows) {
    const auto it = std::find_if(st.probabilities.begin(), st.probabilities.end(), [&](const ProbabilityRow& p) {
      return p.group == "all" && p.event == r.event && p.name == r.name;
    });
    REQUIRE(it != st.probabilities.end());
    CHECK(it->prob.k == r.test.k_a);
  }
}

TEST_CASE("shadow: each sample's shadow is the sample flown alone at dof = 3, bit for bit, in the summary too") {
  const test::TempDir tmp("dtraj-shadow");
  Case c = ShadowCase(tmp, kPlate, "");
  AddMedianZone(&c);
  RunScenarioOptions ro;
  ro.batch_samples = 13;
  ro.threads = 2;
  const InMemoryRun run(c, ro);
  REQUIRE(run.Statistics().has_value());
  CHECK(run.Statistics()->shadow.pairs == 200);
  const ColumnTable summary = run.Summary();
  const std::vector<std::string> names = summary.names();
  const auto column = [&](const std::string& name) -> const ColumnTable::Column& {
    const auto it = std::find(names.begin(), names.end(), name);
    REQUIRE(it != names.end());
    return summary.columns()[static_cast<std::size_t>(it - names.begin())];
  };
  CHECK(names.back() == "shadow_z_m");
  Case c3 = c;
  c3.model.dynamics.dof = Dof::k3;
  c3.statistics.shadow_3dof = false;
  const CaseSampleSource source3(c3);
  for (std::size_t k : {0u, 57u, 199u}) {
    CAPTURE(k);
    ResultCollector alone;
    RunScenarioOptions one;
    one.begin = k;
    one.end = k + 1;
    one.threads = 1;
    one.sink = &alone;
    RunScenario(c3, source3, one);
    const SampleOutcome& o = alone.result().outcomes[0];
    CHECK(column("shadow_end_reason").text[k] == LaneStatusName(o.status));
    CHECK(Bits(column("shadow_t_end_s").numbers[k], o.t_s));
    CHECK(Bits(column("shadow_x_m").numbers[k], o.x.p_W().x));
    CHECK(Bits(column("shadow_y_m").numbers[k], o.x.p_W().y));
    CHECK(Bits(column("shadow_z_m").numbers[k], o.x.p_W().z));
  }
  // a range's differing samples are named by their sample numbers in the ensemble (the summary's)
  RunScenarioOptions part;
  part.begin = 120;
  part.end = 200;
  const InMemoryRun ranged(c, part);
  REQUIRE(ranged.Statistics().has_value());
  CHECK(ranged.Statistics()->shadow.pairs == 80);
  REQUIRE_FALSE(ranged.Statistics()->shadow.samples.empty());
  std::size_t same = 0, listed = 0;
  for (const ShadowSample& x : run.Statistics()->shadow.samples) same += x.sample >= 120;
  for (const ShadowSample& x : ranged.Statistics()->shadow.samples) {
    CHECK(x.sample >= 120);
    CHECK(x.sample < 200);
    ++listed;
  }
  CHECK(listed == same);  // the same samples differ whether flown in the whole run or the range
}

TEST_CASE("shadow: progress counts both flights of a batch, never going back, and ends at the samples flown") {
  const test::TempDir tmp("dtraj-shadow");
  const Case c = ShadowCase(tmp, kPlate, "");
  std::vector<std::size_t> done;
  RunScenarioOptions ro;
  ro.batch_samples = 90;
  ro.threads = 1;
  ro.progress_interval_s = 0;
  ro.progress = [&](const RunProgress& p) {
    CHECK(p.total == 200);
    done.push_back(p.done);
  };
  RunScenario(c, CaseSampleSource(c), ro);
  REQUIRE(done.size() > 3);
  CHECK(std::is_sorted(done.begin(), done.end()));
  CHECK(done.back() == 200);
  // the first batch's 6-DOF flight counts up to half of it, then its shadow the rest
  CHECK(std::any_of(done.begin(), done.end(), [](std::size_t d) { return d > 0 && d <= 45; }));
}

TEST_CASE("shadow: a part file carries the shadow back bit for bit; a part of format 2 is refused by name") {
  const test::TempDir tmp("dtraj-shadow");
  const Case c = ShadowCase(tmp, kPlate, "");
  struct Keep final : SampleSink {
    void Consume(const SampleBatch& b) override { batch = b; }
    SampleBatch batch;
  } keep;
  RunScenarioOptions ro;
  ro.begin = 10;
  ro.end = 40;
  ro.batch_samples = 30;
  ro.sink = &keep;
  RunScenario(c, CaseSampleSource(c), ro);
  const SampleBatch& b = keep.batch;
  REQUIRE(b.shadow);
  REQUIRE(b.shadow_outcomes.size() == 30);
  const std::string path = tmp / "part_10_40.bin";
  WritePartFile(path, b, 99);
  const PartFile p = ReadPartFile(path);
  REQUIRE(p.batch.shadow);
  REQUIRE(p.batch.shadow_outcomes.size() == 30);
  for (std::size_t i = 0; i < 30; ++i) {
    const SampleOutcome &x = b.shadow_outcomes[i], &y = p.batch.shadow_outcomes[i];
    bool same = x.status == y.status && Bits(x.t_s, y.t_s);
    for (int j = 0; j < BodyState<double>::kSize; ++j) same = same && Bits(x.x.s[j], y.x.s[j]);
    CHECK(same);
  }
  CHECK(p.batch.shadow_contacts.size() == b.shadow_contacts.size());
  // without the shadow: none comes back
  SampleBatch plain = b;
  plain.shadow = false;
  plain.shadow_outcomes.clear();
  plain.shadow_contacts.clear();
  WritePartFile(path, plain, 99);
  CHECK_FALSE(ReadPartFile(path).batch.shadow);
  // an older part (format 2, its checksum sound) is refused, saying why
  std::string bytes = EncodePart(plain, 99);
  const std::uint32_t v2 = 2;
  std::memcpy(bytes.data() + 8, &v2, sizeof v2);
  const std::uint64_t sum = PartChecksum(std::string_view(bytes).substr(0, bytes.size() - 8));
  std::memcpy(bytes.data() + bytes.size() - 8, &sum, sizeof sum);
  const std::string msg = test::ErrorOf([&] { DecodePart(bytes, "old.bin"); });
  CHECK(test::Has(msg, "old.bin"));
  CHECK(test::Has(msg, "format version 2, this build reads 3: written by an older dtraj"));
}

}  // namespace dtraj
