// Distributed and resumed runs through the CLI (README, "Distributed runs"):
// shards merged with `dtraj merge`, and a run killed with SIGKILL then
// resumed, give the one-process run's output folder byte for byte (every
// file: CSV, HDF5, statistics, histories, ParaView); merge refuses shards
// that miss samples, overlap or belong to another case; a damaged part is
// detected and flown again, not trusted.
#include <doctest/doctest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "support/cli.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::test {
namespace {

namespace fs = std::filesystem;

const std::string kPad = std::string(DTRAJ_SOURCE_DIR) + "/examples/pad/case.toml";
// the pad demo cut to 1200 samples (a second of flight on 2 cores; histories
// of its first 30, statistics, ParaView files), without its progress line
const std::string kRunOn = "run " + Quote(kPad) + " --samples 1200";
const std::string kRun = kRunOn + " --threads 2";

// Every file under `dir` (but the lock) by relative path, with its bytes.
std::map<std::string, std::string> Files(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file() || e.path().filename() == ".dtraj.lock") continue;
    files[fs::relative(e.path(), dir).string()] = ReadText(e.path().string());
  }
  return files;
}

void CheckSameFolder(const fs::path& a, const fs::path& b) {
  const std::map<std::string, std::string> fa = Files(a), fb = Files(b);
  std::vector<std::string> na, nb;
  for (const auto& [name, bytes] : fa) na.push_back(name);
  for (const auto& [name, bytes] : fb) nb.push_back(name);
  REQUIRE(na == nb);
  CHECK(fa.count("summary.h5") == 1);
  CHECK(fa.count("paraview/impacts.vtp") == 1);
  CHECK(fa.count("trajectories/sample_29.csv") == 1);
  for (const auto& [name, bytes] : fa) {
    CAPTURE(name);
    if (name == "manifest.json") {  // when, where and how long differ; the flights' id may not
      CHECK(ManifestRunId(bytes).size() == 16);
      CHECK(ManifestRunId(bytes) == ManifestRunId(fb.at(name)));
      continue;
    }
    CHECK(bytes == fb.at(name));  // HDF5 files too: no time stamps, rows written a chunk at a time
  }
}

TEST_CASE("app distributed: three shards merged give the single run's folder byte for byte") {
  TempDir tmp("dtraj-shards");
  REQUIRE(Dtraj(tmp, kRun + " --out " + Quote(tmp / "single")).status == 0);
  CHECK_FALSE(fs::exists(tmp.path() / "single/checkpoint"));  // a run that ends whole keeps no checkpoint
  // each shard with its own batches and threads: the parts differ, the result does not
  const Result s0 = Dtraj(tmp, kRun + " --shard 0/3 --batch 150 --out " + Quote(tmp / "s0"));
  REQUIRE(s0.status == 0);
  CHECK(s0.out.find("shard: samples 0 to 399 of 1200") != std::string::npos);
  REQUIRE(Dtraj(tmp, kRunOn + " --shard 1/3 --threads 1 --out " + Quote(tmp / "s1")).status == 0);
  REQUIRE(Dtraj(tmp, kRun + " --range 800:1200 --batch 64 --out " + Quote(tmp / "s2")).status == 0);
  CHECK(fs::exists(tmp.path() / "s0/manifest.json"));
  CHECK(fs::exists(tmp.path() / "s0/part_300_400.bin"));
  const Result m = Dtraj(tmp, "merge " + Quote(tmp / "merged") + " " + Quote(tmp / "s2") + " " + Quote(tmp / "s0") +
                                  " " + Quote(tmp / "s1") + " --threads 2");
  INFO(m.err);
  REQUIRE(m.status == 0);
  CHECK(m.out.find("merged 3 shards") != std::string::npos);
  CHECK(m.out.find("finished: 1200 of 1200") != std::string::npos);
  CheckSameFolder(tmp.path() / "single", tmp.path() / "merged");

  // a shard run again keeps its parts: nothing is flown
  const Result again = Dtraj(tmp, kRun + " --shard 0/3 --batch 150 --out " + Quote(tmp / "s0"));
  CHECK(again.status == 0);
  CHECK(again.out.find("0 flown now") != std::string::npos);
}

TEST_CASE("app distributed: with the 3-DOF shadow, shards merged give the single run's folder byte for byte") {
  TempDir tmp("dtraj-shadow-shards");
  const std::string run = "run " + Quote(ShadowPadCase(tmp)) + " --samples 600";
  const Result single = Dtraj(tmp, run + " --threads 2 --out " + Quote(tmp / "single"));
  INFO(single.err);
  REQUIRE(single.status == 0);
  CHECK(single.out.find("6-DOF against its 3-DOF shadow (600 paired samples") != std::string::npos);
  CHECK(single.out.find("  hit    vehicle ") != std::string::npos);
  CHECK(fs::exists(tmp.path() / "single/statistics/shadow.csv"));
  CHECK(fs::exists(tmp.path() / "single/statistics/shadow_samples.csv"));
  CHECK(ReadText(tmp / "single/summary.csv").find(",shadow_end_reason,shadow_t_end_s,shadow_x_m,shadow_y_m,shadow_z_m\n") !=
        std::string::npos);
  REQUIRE(Dtraj(tmp, run + " --range 0:250 --batch 37 --threads 1 --out " + Quote(tmp / "s0")).status == 0);
  REQUIRE(Dtraj(tmp, run + " --range 250:600 --batch 100 --threads 2 --out " + Quote(tmp / "s1")).status == 0);
  const Result m = Dtraj(tmp, "merge " + Quote(tmp / "merged") + " " + Quote(tmp / "s1") + " " + Quote(tmp / "s0"));
  INFO(m.err);
  REQUIRE(m.status == 0);
  CheckSameFolder(tmp.path() / "single", tmp.path() / "merged");
}

TEST_CASE("app distributed: merge names missing samples, overlapping parts and shards of another case") {
  TempDir tmp("dtraj-shards");
  REQUIRE(Dtraj(tmp, kRun + " --range 0:400 --out " + Quote(tmp / "a")).status == 0);
  REQUIRE(Dtraj(tmp, kRun + " --range 700:1200 --out " + Quote(tmp / "c")).status == 0);
  const Result gap = Dtraj(tmp, "merge " + Quote(tmp / "out") + " " + Quote(tmp / "a") + " " + Quote(tmp / "c"));
  CHECK(gap.status == 1);
  CHECK(gap.err.find("missing 400:700") != std::string::npos);
  CHECK_FALSE(fs::exists(tmp.path() / "out/summary.csv"));

  REQUIRE(Dtraj(tmp, kRun + " --range 300:800 --out " + Quote(tmp / "b")).status == 0);
  const Result overlap = Dtraj(tmp, "merge " + Quote(tmp / "out") + " " + Quote(tmp / "a") + " " + Quote(tmp / "b") +
                                        " " + Quote(tmp / "c"));
  CHECK(overlap.status == 1);
  CHECK(overlap.err.find("overlap") != std::string::npos);

  // another ensemble size is another case: its digest differs
  REQUIRE(Dtraj(tmp, "run " + Quote(kPad) + " --samples 1000 --range 400:700 --out " + Quote(tmp / "other")).status == 0);
  const Result foreign = Dtraj(tmp, "merge " + Quote(tmp / "out") + " " + Quote(tmp / "a") + " " + Quote(tmp / "other") +
                                        " " + Quote(tmp / "c"));
  CHECK(foreign.status == 1);
  CHECK(foreign.err.find("digest") != std::string::npos);

  const Result usage = Dtraj(tmp, kRun + " --range 5:5 --out " + Quote(tmp / "e"));
  CHECK(usage.status == 1);
  CHECK(usage.err.find("--range 5:5") != std::string::npos);
  CHECK(Dtraj(tmp, kRun + " --shard 3/3").status == 1);
  CHECK(Dtraj(tmp, kRun + " --shard 0/2 --range 0:5").status == 2);
}

TEST_CASE("app distributed: a run killed with SIGKILL resumes to the uninterrupted run's folder; a damaged part is flown again") {
  TempDir tmp("dtraj-resume");
  REQUIRE(Dtraj(tmp, kRun + " --batch 100 --out " + Quote(tmp / "whole")).status == 0);

  const std::string out = tmp / "killed";
  const pid_t pid = SpawnDtraj(tmp, {"run", kPad, "--samples", "1200", "--threads", "2", "--batch", "100", "--out", out});
  REQUIRE(pid > 0);
  // kill it once three of its twelve parts are on disk
  const auto parts = [&] {
    std::size_t n = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(out + "/checkpoint", ec))
      n += e.path().filename().string().rfind("part_", 0) == 0;
    return n;
  };
  const auto start = std::chrono::steady_clock::now();
  while (parts() < 3 && std::chrono::steady_clock::now() - start < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  REQUIRE(kill(pid, SIGKILL) == 0);
  int raw = 0;
  waitpid(pid, &raw, 0);
  REQUIRE(WIFSIGNALED(raw));
  const std::size_t left = parts();
  INFO("parts left by the killed run: " << left);
  REQUIRE(left >= 3);
  REQUIRE(left < 12);
  CHECK_FALSE(fs::exists(out + "/summary.csv"));  // never renamed into place

  // damage the last part written: a resume must not trust it
  std::string last;
  std::size_t last_begin = 0;
  for (const auto& e : fs::directory_iterator(out + "/checkpoint")) {
    const std::string name = e.path().filename().string();
    if (name.rfind("part_", 0) != 0) continue;
    const std::size_t b = std::stoul(name.substr(5));
    if (last.empty() || b > last_begin) last = e.path().string(), last_begin = b;
  }
  std::string bytes = ReadText(last);
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x40);
  tmp.Write(fs::relative(last, tmp.path()).string(), bytes);

  const Result r = Dtraj(tmp, "run " + Quote(kPad) + " --resume " + Quote(out) + " --threads 2");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.err.find("damaged part file") != std::string::npos);
  CHECK(r.err.find("are flown again") != std::string::npos);
  CHECK(r.out.find("finished: 1200 of 1200") != std::string::npos);
  CheckSameFolder(tmp.path() / "whole", out);  // the killed run's half-written temporaries are gone too
  CHECK_FALSE(fs::exists(out + "/checkpoint"));

  // nothing left to resume
  const Result none = Dtraj(tmp, "run " + Quote(kPad) + " --resume " + Quote(out));
  CHECK(none.status == 1);
  CHECK(none.err.find("no manifest here") != std::string::npos);
}

TEST_CASE("app distributed: --no-checkpoint keeps none, so a killed run has nothing to resume") {
  TempDir tmp("dtraj-resume");
  const std::string out = tmp / "nocp";
  const pid_t pid = SpawnDtraj(tmp, {"run", kPad, "--samples", "40000", "--threads", "2", "--batch", "100",
                                     "--no-checkpoint", "--out", out});
  REQUIRE(pid > 0);
  // a few batches' worth of flight (a part would be on disk after the first), then SIGKILL
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  REQUIRE(kill(pid, SIGKILL) == 0);
  int raw = 0;
  waitpid(pid, &raw, 0);
  REQUIRE(WIFSIGNALED(raw));  // still flying: 40000 samples take far longer
  CHECK_FALSE(fs::exists(out + "/checkpoint"));
  CHECK(Dtraj(tmp, "run " + Quote(kPad) + " --resume " + Quote(out)).err.find("no manifest here") != std::string::npos);
}

TEST_CASE("app distributed: a resume of a case whose inputs changed is refused") {
  TempDir tmp("dtraj-resume");
  // a copy of the pad case beside copies of its files, so that one can change
  const std::string pad = std::string(DTRAJ_SOURCE_DIR) + "/examples/pad/";
  for (const char* f : {"deck.obj", "tower.obj", "vehicle.obj", "flow.xyz", "flow.q", "foam_plate.aero", "releases.csv"})
    fs::copy_file(pad + f, tmp / f);
  fs::copy_file(std::string(DTRAJ_SOURCE_DIR) + "/examples/default/sphere.aero", tmp / "sphere.aero");
  std::string text = ReadText(pad + "case.toml");
  for (std::size_t at; (at = text.find("../default/sphere.aero")) != std::string::npos;) text.replace(at, 22, "sphere.aero");
  const std::string case_path = tmp.Write("case.toml", text);
  // a checkpoint as an interrupted run leaves it: a shard folder's manifest and parts
  REQUIRE(Dtraj(tmp, "run " + Quote(case_path) + " --samples 300 --range 0:300 --out " + Quote(tmp / "out/checkpoint"))
              .status == 0);
  tmp.Write("deck.obj", ReadText(pad + "deck.obj") + "# changed\n");
  const Result r = Dtraj(tmp, "run " + Quote(case_path) + " --resume " + Quote(tmp / "out"));
  CHECK(r.status == 1);
  CHECK(r.err.find("the case or a file it reads has changed") != std::string::npos);
}

}  // namespace
}  // namespace dtraj::test
