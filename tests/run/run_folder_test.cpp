// `dtraj run` as a library call (run/run_folder.hpp): the folder and report
// of RunIntoFolder agree with RunScenario's outcomes, a replayed sample is
// its ensemble row, and what cannot run is refused before any file exists.
#include <doctest/doctest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <stdexcept>
#include <string>

#include "run/run_folder.hpp"
#include "run/run_scenario.hpp"
#include "support/temp_dir.hpp"

namespace dtraj {
namespace {

namespace fs = std::filesystem;

Case PadCase(std::uint64_t samples) {
  Case c = ReadCase(std::string(DTRAJ_SOURCE_DIR) + "/examples/pad/case.toml");
  c.monte_carlo.samples = samples;
  return c;
}

std::size_t Lines(const std::string& path) {
  std::ifstream is(path);
  std::size_t n = 0;
  for (std::string line; std::getline(is, line);) n += !line.empty();
  return n;
}

TEST_CASE("RunIntoFolder: the report and files count what RunScenario flies") {
  const Case c = PadCase(40);
  const test::TempDir tmp("dtraj-run-folder");
  FolderRunOptions opt;
  opt.threads = 2;
  opt.history = false;
  const FolderRunReport r = RunIntoFolder(c, tmp / "out", opt);

  ResultCollector all;
  RunScenarioOptions ro;
  ro.sink = &all;
  RunScenario(c, CaseSampleSource(c), ro);
  std::size_t ground = 0;
  for (const SampleOutcome& o : all.result().outcomes) ground += o.status == LaneStatus::kGround;

  CHECK(r.samples == 40);
  CHECK(r.finished == 40);
  CHECK_FALSE(r.cancelled);
  CHECK(std::accumulate(r.by_status.begin(), r.by_status.end(), std::uint64_t{0}) == 40);
  CHECK(r.by_status[static_cast<std::size_t>(LaneStatus::kGround)] == ground);
  CHECK(r.contacts == all.result().contacts.size());
  CHECK(r.contacts > 0);  // the pad's deck, tower and vehicle are hit
  CHECK(Lines(r.summary_csv) == 41);         // header and a row per sample
  CHECK(Lines(r.events_csv) == r.contacts + 1);
  CHECK(fs::exists(r.summary_h5));
  CHECK(r.statistics.has_value());
  CHECK(fs::exists(r.statistics_dir + "/probabilities.csv"));
  CHECK(r.histories == 0);
  CHECK(r.trajectories_dir.empty());
  CHECK(fs::exists(r.paraview_dir + "/impacts.vtp"));
}

TEST_CASE("RunIntoFolder: cancelled before the start, the folder holds an empty summary and the report says so") {
  const Case c = PadCase(40);
  const test::TempDir tmp("dtraj-run-folder");
  std::atomic<bool> cancel{true};
  FolderRunOptions opt;
  opt.cancel = &cancel;
  const FolderRunReport r = RunIntoFolder(c, tmp / "out", opt);
  CHECK(r.cancelled);
  CHECK(r.finished == 0);
  CHECK(Lines(r.summary_csv) == 1);
  CHECK(r.histories_wanted == 30);  // the case's history_samples
  CHECK(r.histories == 0);          // none replayed once cancelled
  CHECK(r.trajectories_dir.empty());
}

TEST_CASE("RunIntoFolder: a run that cannot fit in memory is refused before the folder is made") {
  const Case c = PadCase(1000000);
  const test::TempDir tmp("dtraj-run-folder");
  FolderRunOptions opt;
  opt.memory_bytes = 1u << 20;  // 1 MB
  CHECK_THROWS_WITH_AS(RunIntoFolder(c, tmp / "out", opt), doctest::Contains("samples fit in one run"),
                       std::runtime_error);
  CHECK_FALSE(fs::exists(tmp / "out"));
}

TEST_CASE("RunSampleIntoFolder: sample k's outcome is its ensemble outcome, bit for bit; k past the end is refused") {
  const Case c = PadCase(30);
  const CaseSampleSource source(c);
  ResultCollector all;
  RunScenarioOptions ro;
  ro.sink = &all;
  RunScenario(c, source, ro);
  const test::TempDir tmp("dtraj-run-folder");
  for (std::size_t k : {0u, 17u, 29u}) {
    CAPTURE(k);
    const SampleRunReport r = RunSampleIntoFolder(c, k, tmp / "out", true);
    const SampleOutcome& o = all.result().outcomes[k];
    CHECK(r.outcome.status == o.status);
    CHECK(std::memcmp(&r.outcome.t_s, &o.t_s, sizeof o.t_s) == 0);
    for (int i = 0; i < BodyState<double>::kSize; ++i)
      CHECK(std::memcmp(&r.outcome.x.s[i], &o.x.s[i], sizeof(double)) == 0);
    CHECK(r.id == source.SampleId(k));
    CHECK(Lines(r.summary_csv) == 2);
    CHECK(fs::exists(r.events_csv));
    CHECK(Lines(r.history_csv) > 10);
  }
  bool refused = false;
  try {
    RunSampleIntoFolder(c, 30, tmp / "out", false);
  } catch (const std::out_of_range& e) {
    refused = true;
    CHECK(std::string(e.what()) == "sample 30: the case has 30 samples, numbered 0 to 29");
  }
  CHECK(refused);
}

}  // namespace
}  // namespace dtraj
