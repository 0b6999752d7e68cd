// `dtraj run` on Monte Carlo ensembles (app/cmd_run.cpp): the bundled
// example runs and writes its summary, histories of the first samples only,
// the same numbers whatever the thread count; `--sample K` replays sample K
// with the very numbers of its ensemble row; and a run stopped by SIGINT
// exits with status 130 after writing a valid summary of the samples that
// finished.
#include <doctest/doctest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "io/case_reader.hpp"
#include "io/csv_table.hpp"
#include "io/dispersions.hpp"
#include "io/ensemble_writers.hpp"
#include "support/cli.hpp"
#include "support/temp_dir.hpp"

extern char** environ;

namespace dtraj::test {
namespace {

namespace fs = std::filesystem;

const std::string kSourceDir = DTRAJ_SOURCE_DIR;
const std::string kExample = kSourceDir + "/examples/monte_carlo/case.toml";


bool IsHdf5(const std::string& path) {
  // the HDF5 signature, at offset 0 for files written from the start
  return ReadText(path).rfind("\x89HDF\r\n\x1a\n", 0) == 0;
}

// CPU seconds a child has used so far (Linux /proc), or -1 if unknown.
double CpuSeconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t close = text.rfind(')');
  if (close == std::string::npos) return -1.0;
  std::istringstream fields(text.substr(close + 2));
  std::string f;
  double utime = 0, stime = 0;
  for (int i = 3; i <= 15 && fields >> f; ++i) {
    if (i == 14) utime = std::stod(f);
    if (i == 15) stime = std::stod(f);
  }
  return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

}  // namespace

TEST_CASE("app ensemble: the Monte Carlo example runs, the same whatever the thread count") {
  TempDir tmp("dtraj-mc");
  const std::string out1 = tmp / "one", out2 = tmp / "two";
  const Result r1 = Dtraj(tmp, "run " + Quote(kExample) + " --out " + Quote(out1) + " --threads 1");
  INFO("stdout: " << r1.out << "\nstderr: " << r1.err);
  REQUIRE(r1.status == 0);
  CHECK(r1.out.find("Monte Carlo, 200 samples of 1 release, seed 20240611") != std::string::npos);
  CHECK(r1.out.find("finished: 200 of 200") != std::string::npos);
  CHECK(r1.err.empty());  // no progress display when stderr is not a terminal

  const Case c = ReadCase(kExample);
  const CaseSampleSource src(c);
  const std::vector<std::string> summary = Lines(ReadText(out1 + "/summary.csv"));
  REQUIRE(summary.size() == 201);
  CHECK(summary[0] == Join(EnsembleSummaryColumns(src.ParameterNames())));
  const CsvTable t = CsvTable::Read(out1 + "/summary.csv");
  int steel = 0;
  for (std::size_t k = 0; k < t.rows().size(); ++k) {
    const CsvTable::Row& row = t.rows()[k];
    CHECK(row.fields[0] == "sample_" + std::to_string(k));
    CHECK(*t.Number(row, t.Find("sample")) == static_cast<double>(k));
    CHECK(row.fields[static_cast<std::size_t>(t.Find("release"))] == "tower_top");
    CHECK(row.fields[static_cast<std::size_t>(t.Find("end_reason"))] == "ground");
    steel += row.fields[1] == "steel_ball";
  }
  CHECK(steel > 20);  // weight 0.2 of 200: 40 +- 5.7
  CHECK(steel < 60);
  CHECK(IsHdf5(out1 + "/summary.h5"));

  // histories of the first history_samples = 3 samples only
  for (int k = 0; k < 3; ++k) CHECK(fs::exists(out1 + "/trajectories/sample_" + std::to_string(k) + ".csv"));
  CHECK_FALSE(fs::exists(out1 + "/trajectories/sample_3.csv"));

  // the same numbers with two threads; --no-history writes no trajectories
  const Result r2 = Dtraj(tmp, "run " + Quote(kExample) + " --out " + Quote(out2) + " --threads 2 --no-history");
  REQUIRE(r2.status == 0);
  CHECK(ReadText(out2 + "/summary.csv") == ReadText(out1 + "/summary.csv"));
  CHECK_FALSE(fs::exists(out2 + "/trajectories"));

  for (const auto& e : fs::recursive_directory_iterator(tmp.path())) CHECK(e.path().extension() != ".tmp");
}

TEST_CASE("app ensemble: --sample K replays sample K with the numbers of its ensemble row") {
  TempDir tmp("dtraj-mc");
  const std::string all = tmp / "all", one = tmp / "one";
  REQUIRE(Dtraj(tmp, "run " + Quote(kExample) + " --out " + Quote(all) + " --no-history").status == 0);
  const std::vector<std::string> ensemble = Lines(ReadText(all + "/summary.csv"));
  REQUIRE(ensemble.size() == 201);
  for (int k : {0, 17, 199}) {
    CAPTURE(k);
    const std::string id = "sample_" + std::to_string(k);
    const Result r = Dtraj(tmp, "run " + Quote(kExample) + " --out " + Quote(one) + " --sample " + std::to_string(k));
    INFO("stdout: " << r.out << "\nstderr: " << r.err);
    REQUIRE(r.status == 0);
    // numbers are written in their shortest exact form: equal text is equal bits
    const std::vector<std::string> replay = Lines(ReadText(one + "/summary_" + id + ".csv"));
    REQUIRE(replay.size() == 2);
    CHECK(replay[0] == ensemble[0]);
    CHECK(replay[1] == ensemble[static_cast<std::size_t>(k) + 1]);

    // and the full history, which ends where the summary says (the history is the
    // scalar reference path; the summary is the engine's)
    const CsvTable h = CsvTable::Read(one + "/trajectories/" + id + ".csv");
    const CsvTable s = CsvTable::Read(one + "/summary_" + id + ".csv");
    REQUIRE(h.rows().size() >= 3);
    for (const char* col : {"t_s", "x_m", "y_m", "z_m", "vx_mps"}) {
      const std::string scol = std::string(col) == "t_s" ? "t_end_s" : col;
      CHECK(*h.Number(h.rows().back(), h.Find(col)) ==
            doctest::Approx(*s.Number(s.rows()[0], s.Find(scol))).epsilon(1e-9).scale(1.0));
    }
  }
  CHECK_FALSE(fs::exists(one + "/summary.csv"));  // the ensemble summary is not touched

  const Result bad = Dtraj(tmp, "run " + Quote(kExample) + " --out " + Quote(one) + " --sample 200");
  CHECK(bad.status == 1);
  CHECK(bad.err == "dtraj: error: --sample 200: the case has 200 samples, numbered 0 to 199\n");
  CHECK(Dtraj(tmp, "run " + Quote(kExample) + " --sample -1").status == 2);
  CHECK(Dtraj(tmp, "run " + Quote(kExample) + " --threads 0").status == 2);
}

TEST_CASE("app ensemble: SIGINT stops the run, writes the finished samples and exits with 130") {
  TempDir tmp("dtraj-mc");
  // the example's case with a far larger ensemble (some 20 CPU seconds of work in a
  // Release build, far more under sanitizers)
  std::string text = ReadText(kExample);
  const std::string from = "samples = 200 ";
  REQUIRE(text.find(from) != std::string::npos);
  text.replace(text.find(from), from.size(), "samples = 200000 ");
  text.replace(text.find("../default/sphere.aero"), 22, "sphere.aero");
  text.replace(text.find("../default/sphere.aero"), 22, "sphere.aero");
  tmp.Write("sphere.aero", ReadText(kSourceDir + "/examples/default/sphere.aero"));
  const std::string case_path = tmp.Write("big.toml", text);
  const std::string out = tmp / "out";

  const pid_t pid = SpawnDtraj(tmp, {"run", case_path, "--out", out});
  REQUIRE(pid > 0);

  // let it fly for a while: 4 s of its CPU time (reading the case takes milliseconds;
  // CPU time, not wall time, so that a busy machine does not matter; 1.5 s, over two
  // threads, once ended before an ASan build under load had finished a sample), or 3 s
  // of wall time where /proc cannot tell
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  while (Clock::now() - start < std::chrono::seconds(60)) {
    const double cpu = CpuSeconds(pid);
    if (cpu >= 4.0 || (cpu < 0.0 && Clock::now() - start > std::chrono::seconds(3))) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  REQUIRE(kill(pid, SIGINT) == 0);
  int raw = 0;
  pid_t done = 0;
  const auto stop = Clock::now();
  while ((done = waitpid(pid, &raw, WNOHANG)) == 0 && Clock::now() - stop < std::chrono::seconds(60)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (done == 0) {
    kill(pid, SIGKILL);
    waitpid(pid, &raw, 0);
    FAIL("dtraj did not stop within 60 s of SIGINT");
  }
  const std::string err = ReadText(tmp / "stderr.txt");
  INFO("stderr: " << err << "\nstdout: " << ReadText(tmp / "stdout.txt"));
  REQUIRE(WIFEXITED(raw));
  CHECK(WEXITSTATUS(raw) == 130);
  CHECK(err.find("dtraj: interrupted: ") != std::string::npos);
  CHECK(err.find(" of 200000 samples finished") != std::string::npos);

  // a valid summary of the finished samples, fewer than the ensemble, in sample order
  const CsvTable t = CsvTable::Read(out + "/summary.csv");
  const Case c = ReadCase(case_path);
  CHECK(t.columns() == EnsembleSummaryColumns(CaseSampleSource(c).ParameterNames()));
  CHECK(t.rows().size() >= 1);
  CHECK(t.rows().size() < 200000);
  double last = -1.0;
  for (const CsvTable::Row& row : t.rows()) {
    const double k = *t.Number(row, t.Find("sample"));
    CHECK(k > last);
    last = k;
    CHECK(row.fields[static_cast<std::size_t>(t.Find("end_reason"))] != "running");
  }
  CHECK(IsHdf5(out + "/summary.h5"));
  CHECK(err.find(std::to_string(t.rows().size()) + " of 200000") != std::string::npos);
  for (const auto& e : fs::recursive_directory_iterator(out)) CHECK(e.path().extension() != ".tmp");
}

}  // namespace dtraj::test
