// Release times (docs/case_format.md, [initial] time, the release CSV's t
// column, [dispersions] release_time): each body starts at its own absolute
// time, end.t_max is absolute too, the batch engine equals the scalar path bit
// for bit with lanes of different start times, a shift of the start time in a
// time-invariant world shifts the flight and nothing else, and the statistics
// count hits by release-time bin.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <string>
#include <vector>

#include "io/case_reader.hpp"
#include "kernel/trajectory.hpp"
#include "run/run_scenario.hpp"
#include "run/statistics.hpp"
#include "support/errors.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::test {
namespace {

const std::string kSphere = std::string(DTRAJ_SOURCE_DIR) + "/examples/default/sphere.aero";

// A 2 m/s wind and a ball thrown from 30 m; `extra` adds sections or keys.
std::string CaseText(const std::string& initial_extra, const std::string& extra = "") {
  return "[debris]\naero = \"" + kSphere +
         "\"\nmass = 0.5\ninertia = [5e-4, 5e-4, 5e-4]\n"
         "[environment.wind]\nmodel = \"constant\"\nvelocity = [2.0, 0.0, 0.0]\n"
         "[integrator]\nmethod = \"rk4\"\ndt = 0.01\n[end]\nt_max = 30.0\n"
         "[initial]\nposition = [0.0, 0.0, 30.0]\nvelocity = [3.0, 1.0, 4.0]\nbody_rates_deg = [10.0, 40.0, -5.0]\n" +
         initial_extra + extra;
}

bool Bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

int LineOf(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  return at == std::string::npos ? 0 : 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

TEST_CASE("release time: [initial] time and the CSV's t column start the bodies; end.t_max is absolute") {
  TempDir tmp("dtraj-release-time");
  const Case one = ParseCase(CaseText("time = 2.5\n"), tmp / "case.toml");
  CHECK(one.releases[0].init.t0_s == 2.5);
  const TrajectoryResult r = SimulateTrajectory(one.model, CaseSampleSource(one).Make(0), HistoryOptions{true, 1});
  REQUIRE(!r.history.empty());
  CHECK(r.status == LaneStatus::kGround);
  CHECK(r.history.front().t_s == 2.5);   // the first row is the release
  CHECK(r.lane.t_s > 2.5);
  // the parameter column of the summary
  CHECK(CaseSampleSource(one).ParameterNames() == std::vector<std::string>{"t_release_s"});
  std::vector<double> params;
  BodyInit init;
  CaseSampleSource(one).Draw(0, &init, &params, nullptr, nullptr);
  CHECK(params == std::vector<double>{2.5});

  tmp.Write("releases.csv", "id,t,x\nearly,0,0\nlate,7.25,1\nfallback,,2\n");
  const Case csv = ParseCase(CaseText("releases = \"releases.csv\"\ntime = 1.0\n"), tmp / "case.toml");
  REQUIRE(csv.releases.size() == 3);
  CHECK(csv.releases[0].init.t0_s == 0.0);
  CHECK(csv.releases[1].init.t0_s == 7.25);
  CHECK(csv.releases[2].init.t0_s == 1.0);  // an empty t takes [initial]'s

  // without any release time the summary has no such column (files as before)
  CHECK(CaseSampleSource(ParseCase(CaseText(""), tmp / "case.toml")).ParameterNames().empty());

  const std::string text = CaseText("time = 30.0\n");
  const std::string e = ErrorOf([&] { ParseCase(text, tmp / "case.toml"); });
  CHECK(Has(e, "case.toml:" + std::to_string(LineOf(text, "time = 30.0")) + ": initial.time: release '1' at t = 30 s is not "
                                                                            "before end.t_max = 30 s"));
  tmp.Write("bad.csv", "id,t\na,31\n");
  CHECK(Has(ErrorOf([&] { ParseCase(CaseText("releases = \"bad.csv\"\n"), tmp / "case.toml"); }),
            "bad.csv:2: column 't': release 'a' at t = 31 s"));
}

TEST_CASE("release time: a later start in a time-invariant world is the same flight, later") {
  TempDir tmp("dtraj-release-time");
  const Case a = ParseCase(CaseText(""), tmp / "case.toml");
  const Case b = ParseCase(CaseText("time = 4.0\n"), tmp / "case.toml");
  const TrajectoryResult ra = SimulateTrajectory(a.model, CaseSampleSource(a).Make(0));
  const TrajectoryResult rb = SimulateTrajectory(b.model, CaseSampleSource(b).Make(0), HistoryOptions{true, 1});
  REQUIRE(rb.history.size() > 100);
  REQUIRE(ra.status == LaneStatus::kGround);
  REQUIRE(rb.status == LaneStatus::kGround);
  CHECK(rb.lane.steps == ra.lane.steps);
  // the steps are the same lengths to the round-off of t0 + k dt against k dt
  CHECK(rb.lane.t_s - 4.0 == doctest::Approx(ra.lane.t_s).epsilon(1e-12));
  for (int i = 0; i < BodyState<double>::kSize; ++i)
    CHECK(rb.lane.x.s[i] == doctest::Approx(ra.lane.x.s[i]).epsilon(1e-9).scale(1.0));
  // the history's times are on the release's grid t0 + k dt
  for (std::size_t k = 0; k + 1 < rb.history.size(); ++k)
    CHECK(rb.history[k].t_s == doctest::Approx(4.0 + 0.01 * static_cast<double>(k)).epsilon(1e-14));
}

TEST_CASE("release time: dispersed start times; batch equals the scalar path bit for bit; statistics by bin") {
  TempDir tmp("dtraj-release-time");
  const std::string mc =
      "[monte_carlo]\nsamples = 300\nseed = 5\n"
      "[dispersions]\nrelease_time = { dist = \"uniform\", min = 0.0, max = 6.0 }\n"
      "position = { x = { dist = \"normal\", mean = 0.0, sd = 1.0 } }\n"
      "[statistics]\nenvelope = false\nrelease_time_bin = 2.0\n";
  const Case c = ParseCase(CaseText("time = 1.0\n", mc), tmp / "case.toml");
  const CaseSampleSource source(c);
  CHECK(source.ParameterNames() == std::vector<std::string>{"t_release_s", "dx_m"});
  ResultCollector all;
  RunScenarioOptions ro;
  ro.threads = 2;
  ro.sink = &all;
  RunScenario(c, source, ro);
  double t_min = 1e9, t_max = -1e9;
  for (std::size_t k = 0; k < 300; k += 7) {
    CAPTURE(k);
    const BodyInit init = source.Make(k);
    t_min = std::min(t_min, init.t0_s);
    t_max = std::max(t_max, init.t0_s);
    CHECK(init.t0_s >= 1.0);
    CHECK(init.t0_s < 7.0);
    const TrajectoryResult ref = SimulateTrajectory(c.model, init);
    const SampleOutcome& o = all.result().outcomes[k];
    CHECK(o.status == ref.status);
    bool same = Bits(o.t_s, ref.lane.t_s) && Bits(o.steps, ref.lane.steps);
    for (int i = 0; i < BodyState<double>::kSize; ++i) same = same && Bits(o.x.s[i], ref.lane.x.s[i]);
    CHECK(same);
  }
  CHECK(t_max - t_min > 4.0);

  const EnsembleStatistics st = RunStatistics(c, source, all.result(), {});
  std::vector<std::string> bins;
  std::uint64_t counted = 0;
  for (const ProbabilityRow& p : st.probabilities) {
    if (p.group != "release_time" || p.event != "hit" || p.name != "ground") continue;
    bins.push_back(p.group_name);
    counted += p.prob.n;
    CHECK(p.prob.k == p.prob.n);  // every ball lands
  }
  CHECK(bins == std::vector<std::string>{"0:2", "2:4", "4:6", "6:8"});
  CHECK(counted == 300);
}

}  // namespace
}  // namespace dtraj::test
