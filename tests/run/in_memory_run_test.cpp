// InMemoryRun (run/in_memory_run.hpp): the column tables of a run kept in
// memory are the files `dtraj run` writes, text for text, for a whole
// ensemble and for a range; a replay is the sample's history file.
#include <doctest/doctest.h>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "io/statistics_writers.hpp"
#include "run/in_memory_run.hpp"
#include "run/run_folder.hpp"
#include "support/temp_dir.hpp"

namespace dtraj {
namespace {

std::string Csv(const ColumnTable& t) {
  std::ostringstream os;
  WriteCsv(os, t);
  return os.str();
}

std::string FileText(const std::string& path) {
  std::ifstream is(path, std::ios::binary);
  std::ostringstream os;
  os << is.rdbuf();
  return os.str();
}

TEST_CASE("InMemoryRun: summary, events and probabilities are the CLI folder's files, text for text") {
  Case c = ReadCase(std::string(DTRAJ_SOURCE_DIR) + "/examples/pad/case.toml");
  c.monte_carlo.samples = 60;
  const test::TempDir tmp("dtraj-in-memory");
  FolderRunOptions fo;
  fo.history = false;
  const FolderRunReport folder = RunIntoFolder(c, tmp / "out", fo);

  RunScenarioOptions opt;
  opt.threads = 2;
  opt.batch_samples = 16;
  const InMemoryRun run(c, opt);
  CHECK(run.report().finished == 60);
  CHECK_FALSE(run.interrupted());
  CHECK(Csv(run.Summary()) == FileText(folder.summary_csv));
  CHECK(Csv(run.Events()) == FileText(folder.events_csv));
  REQUIRE(run.Statistics().has_value());
  CHECK(Csv(ProbabilityTable(*run.Statistics())) == FileText(folder.statistics_dir + "/probabilities.csv"));
  CHECK(run.result().outcomes.size() == 60);
}

TEST_CASE("InMemoryRun: a range's rows are the whole run's; a replay ends at the outcome; past the end is refused") {
  Case c = ReadCase(std::string(DTRAJ_SOURCE_DIR) + "/examples/monte_carlo/case.toml");
  c.monte_carlo.samples = 50;
  RunScenarioOptions all;
  const InMemoryRun whole(c, all);
  RunScenarioOptions part;
  part.begin = 20;
  part.end = 30;
  const InMemoryRun range(c, part);
  CHECK(range.report().begin == 20);
  CHECK(range.report().finished == 10);
  const ColumnTable a = whole.Summary(), b = range.Summary();
  REQUIRE(b.rows() == 10);
  std::istringstream wa(Csv(a)), wb(Csv(b));
  std::string header_a, header_b, line;
  std::getline(wa, header_a);
  std::getline(wb, header_b);
  CHECK(header_a == header_b);
  std::vector<std::string> rows_a;
  while (std::getline(wa, line)) rows_a.push_back(line);
  for (std::size_t i = 0; std::getline(wb, line); ++i) CHECK(line == rows_a[20 + i]);

  const ColumnTable h = range.Replay(25);
  CHECK(h.rows() > 10);
  CHECK_THROWS_AS(range.Replay(50), std::out_of_range);
}

}  // namespace
}  // namespace dtraj
