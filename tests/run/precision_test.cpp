// Precision-driven runs through the engine (run/precision.hpp) on a case
// whose probability is known: a sphere dropped from rest in still air falls
// straight down, so it lands at its dispersed x offset, uniform on [-1, 1] m,
// and lands in the ground zone x in [0.5, 2] m with probability 1/4 exactly.
// The run stops at the first planned look whose interval meets the goal, its
// folder is a fixed-size run of the samples flown, an interrupted one
// resumes to the same stop, and what cannot be sharded is refused.
#include <doctest/doctest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <map>
#include <stdexcept>
#include <string>

#include "analysis/sequential.hpp"
#include "io/case_reader.hpp"
#include "io/statistics_writers.hpp"
#include "run/in_memory_run.hpp"
#include "run/precision.hpp"
#include "run/run_folder.hpp"
#include "support/cli.hpp"
#include "support/errors.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::test {
namespace {

namespace fs = std::filesystem;

const std::string kTarget = "max_samples = 100000\ntarget = { event = \"east\", rel_half_width = 0.1 }";

Case DropIn(const TempDir& tmp, const std::string& name, const std::string& size) {
  const std::string path = tmp / name;
  std::ofstream(path) << QuarterDropCase(size);
  return ReadCase(path);
}

FolderRunOptions Quiet() {
  FolderRunOptions o;
  o.threads = 2;
  o.batch_samples = 400;
  return o;
}

// Every file of a result folder by relative path (statistics CSVs without
// their run_id column), leaving out the manifest and the targets table.
std::map<std::string, std::string> ResultFiles(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(e.path(), dir).string();
    // the manifest and statistics.h5 name the run (whose id is the case's); its CSVs hold the same tables
    if (!e.is_regular_file() || rel == ".dtraj.lock" || rel == "manifest.json" || rel == "statistics/targets.csv" ||
        rel == "statistics/statistics.h5")
      continue;
    files[rel] = WithoutRunId(ReadText(e.path().string()));
  }
  return files;
}

// How many samples below n landed in the zone, from the summary's end points
std::uint64_t InZone(const std::string& summary_csv, std::uint64_t n) {
  const std::vector<std::string> lines = Lines(ReadText(summary_csv));
  const std::vector<std::string> head = Split(lines[0]);
  std::size_t ix = 0, isample = 0;
  for (std::size_t i = 0; i < head.size(); ++i) {
    if (head[i] == "x_m") ix = i;
    if (head[i] == "sample") isample = i;
  }
  std::uint64_t k = 0;
  for (std::size_t r = 1; r < lines.size(); ++r) {
    const std::vector<std::string> f = Split(lines[r]);
    if (std::stoull(f[isample]) >= n) continue;
    const double x = std::stod(f[ix]);
    k += x >= 0.5 && x <= 2.0;
  }
  return k;
}

TEST_CASE("precision-driven run: stops at the first look that meets the goal, covering the known 1/4") {
  TempDir tmp("dtraj-precision");
  const Case c = DropIn(tmp, "case.toml", kTarget);
  const FolderRunReport r = RunIntoFolder(c, tmp / "out", Quiet());
  REQUIRE(r.precision.has_value());
  const PrecisionReport& p = *r.precision;
  CHECK(p.stopped_by == "targets");
  CHECK(p.met);
  CHECK_FALSE(r.cancelled);
  REQUIRE(p.looks >= 2);
  const LookPlan plan = PlanLooks(100000);
  CHECK(p.samples == plan.looks[p.looks - 1]);
  CHECK(r.samples == p.samples);
  CHECK(r.finished == p.samples);
  CHECK(Lines(ReadText(r.summary_csv)).size() == p.samples + 1);
  // the interval at the stop: the look's exact one, narrow enough, around the true 1/4
  const TargetStatus& t = p.targets.at(0);
  CHECK(t.target.event == "zone");
  CHECK(t.target.name == "east");
  CHECK(t.k == InZone(r.summary_csv, p.samples));
  CHECK(t.interval.lo == ClopperPearson(t.k, t.n, plan.look_alpha()).lo);
  CHECK((t.interval.hi - t.interval.lo) / 2 <= 0.1 * t.interval.p);
  CHECK(t.interval.lo <= 0.25);
  CHECK(t.interval.hi >= 0.25);
  // ... and the look before did not meet it: the run stopped at the first that did
  const std::uint64_t before = plan.looks[p.looks - 2];
  CHECK_FALSE(GoalMet(t.target.goal, ClopperPearson(InZone(r.summary_csv, before), before, plan.look_alpha())));
  // the console's and the files' record of it
  const std::vector<std::string> targets = Lines(ReadText(r.statistics_dir + "/targets.csv"));
  REQUIRE(targets.size() == 2);
  CHECK(targets[0] == "event,name,goal,goal_value,count,samples,p,lo,hi,confidence_per_look,confidence,met,run_id");
  CHECK(Has(targets[1], "zone,east,rel_half_width,0.1," + std::to_string(t.k) + "," + std::to_string(t.n) + ","));
  CHECK(Has(targets[1], ",0.95,1," + r.run_id));
  const std::string manifest = ReadText(r.manifest);
  CHECK(Has(manifest, "\"rule\": \"precision\""));
  CHECK(Has(manifest, "\"stopped_by\": \"targets\""));
  CHECK(Has(manifest, "\"samples\": " + std::to_string(p.samples)));
}

TEST_CASE("precision-driven run: its folder is the fixed-size run of the samples it flew") {
  TempDir tmp("dtraj-precision");
  const FolderRunReport stopped = RunIntoFolder(DropIn(tmp, "target.toml", kTarget), tmp / "stopped", Quiet());
  REQUIRE(stopped.precision.has_value());
  const std::uint64_t n = stopped.precision->samples;
  FolderRunOptions other = Quiet();
  other.batch_samples = 977;  // batching does not matter either
  const FolderRunReport fixed =
      RunIntoFolder(DropIn(tmp, "fixed.toml", "samples = " + std::to_string(n)), tmp / "fixed", other);
  CHECK_FALSE(fixed.precision.has_value());
  const std::map<std::string, std::string> a = ResultFiles(tmp / "stopped"), b = ResultFiles(tmp / "fixed");
  CHECK(a.count("summary.h5") == 1);
  CHECK(a.count("statistics/probabilities.csv") == 1);
  REQUIRE(a.size() == b.size());
  for (const auto& [name, bytes] : a) {
    CAPTURE(name);
    REQUIRE(b.count(name) == 1);
    CHECK(bytes == b.at(name));
  }
  // their ids differ (the case files do); each folder's statistics carry its own
  CHECK(stopped.run_id != fixed.run_id);
  CHECK(Has(ReadText(stopped.statistics_dir + "/probabilities.csv"), "," + stopped.run_id + "\n"));
  CHECK(ManifestRunId(ReadText(stopped.manifest)) == stopped.run_id);
}

TEST_CASE("precision-driven run: a goal out of reach stops at max_samples, not met") {
  TempDir tmp("dtraj-precision");
  const Case c =
      DropIn(tmp, "case.toml", "max_samples = 2600\ntarget = [{ event = \"east\", rel_half_width = 0.01 },\n"
                               "  { event = \"hit\", name = \"ground\", half_width = 0.2 }]");
  const FolderRunReport r = RunIntoFolder(c, tmp / "out", Quiet());
  REQUIRE(r.precision.has_value());
  CHECK(r.precision->stopped_by == "max_samples");
  CHECK_FALSE(r.precision->met);
  CHECK(r.samples == 2600);
  CHECK(r.precision->plan.looks == std::vector<std::uint64_t>{1000, 1500, 2250, 2600});
  CHECK(r.precision->looks == 4);
  CHECK_FALSE(r.precision->targets[0].met);
  CHECK(r.precision->targets[1].met);  // every sample hits the ground: [0.99.., 1]
  CHECK(Has(ReadText(r.manifest), "\"stopped_by\": \"max_samples\""));
}

TEST_CASE("precision-driven run: interrupted, --resume goes on to the same stop and the same folder") {
  TempDir tmp("dtraj-precision");
  const Case c = DropIn(tmp, "case.toml", kTarget);
  const FolderRunReport whole = RunIntoFolder(c, tmp / "whole", Quiet());
  // stopped by a cancel in the second look's flight: its checkpoint holds what finished
  std::atomic<bool> cancel{false};
  FolderRunOptions o = Quiet();
  o.cancel = &cancel;
  o.progress = [&](const RunProgress& p) {
    if (p.done >= 1200) cancel = true;
  };
  const FolderRunReport cut = RunIntoFolder(c, tmp / "cut", o);
  CHECK(cut.cancelled);
  REQUIRE(cut.precision.has_value());
  CHECK(cut.precision->stopped_by == "interrupted");
  CHECK(fs::exists(tmp / "cut/checkpoint"));
  const FolderRunReport resumed = ResumeIntoFolder(c, tmp / "cut", Quiet());
  CHECK_FALSE(resumed.cancelled);
  REQUIRE(resumed.precision.has_value());
  CHECK(resumed.precision->samples == whole.precision->samples);
  CHECK(resumed.run_id == whole.run_id);
  CHECK_FALSE(fs::exists(tmp / "cut/checkpoint"));
  const std::map<std::string, std::string> a = ResultFiles(tmp / "whole"), b = ResultFiles(tmp / "cut");
  REQUIRE(a.size() == b.size());
  for (const auto& [name, bytes] : a) {
    CAPTURE(name);
    CHECK(bytes == b.at(name));
  }
  CHECK(ReadText(tmp / "whole/statistics/targets.csv") ==
        ReadText(tmp / "cut/statistics/targets.csv"));
  CHECK(Has(ReadText(resumed.manifest), "\"how\": \"resume\""));
}

TEST_CASE("precision-driven run: in memory it stops where dtraj run does; shards and merges are refused") {
  TempDir tmp("dtraj-precision");
  const Case c = DropIn(tmp, "case.toml", kTarget);
  const FolderRunReport folder = RunIntoFolder(c, tmp / "out", Quiet());
  RunScenarioOptions ro;
  ro.threads = 2;
  ro.batch_samples = 333;
  const InMemoryRun run(c, ro);
  REQUIRE(run.Precision().has_value());
  CHECK(run.Precision()->samples == folder.precision->samples);
  CHECK(run.samples() == folder.samples);
  REQUIRE(run.Statistics().has_value());
  std::ostringstream csv;
  WriteCsv(csv, ProbabilityTable(*run.Statistics()));
  CHECK(csv.str() == ReadText(folder.statistics_dir + "/probabilities.csv"));
  std::ostringstream targets;
  WriteCsv(targets, TargetTable(*run.Precision(), run.Statistics()->run_id));
  CHECK(targets.str() == ReadText(folder.statistics_dir + "/targets.csv"));

  CHECK_THROWS_AS(RunShard(c, 0, 500, tmp / "shard", Quiet()), std::invalid_argument);
  CHECK_THROWS_AS(MergeIntoFolder(c, {tmp / "shard"}, tmp / "merged", Quiet()),
                  std::invalid_argument);
  CHECK_FALSE(fs::exists(tmp / "shard"));
}

TEST_CASE("precision-driven run: bad targets are refused at their line") {
  TempDir tmp("dtraj-precision");
  const auto error = [&](const std::string& size) {
    return ErrorOf([&] { ParseCase(QuarterDropCase(size), tmp / "case.toml"); });
  };
  const std::string both = error("samples = 10\nmax_samples = 10");
  CHECK(Has(both, "case.toml:"));
  CHECK(Has(both, "max_samples is the cap of a precision-driven run"));
  CHECK(Has(error("samples = 10\ntarget = { event = \"east\", rel_half_width = 0.1 }"),
            "with a target the run decides its size"));
  CHECK(Has(error("max_samples = 10\ntarget = { event = \"east\" }"),
            "expected one of half_width (of the probability) or rel_half_width"));
  CHECK(Has(error("max_samples = 10\ntarget = { event = \"east\", half_width = 0.1, rel_half_width = 0.1 }"),
            "expected one of half_width"));
  CHECK(Has(error("max_samples = 10\ntarget = { event = \"east\", rel_half_width = 1.5 }"), "expected a number in (0, 1)"));
  CHECK(Has(error("max_samples = 10\ntarget = \"east\""), "expected { event = ..., rel_half_width = ... }"));
  const std::string unknown = error("max_samples = 10\ntarget = { event = \"vehicle\", rel_half_width = 0.1 }");
  CHECK(Has(unknown, "case.toml:18: monte_carlo.target.event: unknown event \"vehicle\""));
  CHECK(Has(unknown, "\"ground\", \"east\""));
  CHECK(Has(error("max_samples = 10\ntarget = { event = \"energy\", name = \"ground\", rel_half_width = 0.1 }"),
            "an energy target needs [statistics] energy_threshold"));
  CHECK(Has(error("max_samples = 10\ntarget = { event = \"zone\", name = \"west\", rel_half_width = 0.1 }"),
            "no zone event named \"west\"; expected one of \"east\""));
  CHECK(Has(error("max_samples = 10\ntarget = { event = \"land\", name = \"west\", rel_half_width = 0.1 }"),
            "unknown event kind \"land\""));
  // an end reason is an event too
  const Case ok = ParseCase(QuarterDropCase("max_samples = 10\ntarget = { event = \"end\", name = \"ground\", half_width = 0.1 }"),
                            tmp / "case.toml");
  REQUIRE(ok.targets.size() == 1);
  CHECK(ok.targets[0].event == "end");
}

}  // namespace
}  // namespace dtraj::test
