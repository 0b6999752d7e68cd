// A result folder's provenance (run/provenance.hpp): SHA-256 against the
// FIPS 180-2 test vectors, every input hashed, a run id that changes with
// any input byte, the seed or the size and not with threads or batches, and
// a manifest.json whose every field is there; every statistics file names
// the run.
#include <doctest/doctest.h>
#include <hdf5.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "io/case_reader.hpp"
#include "run/provenance.hpp"
#include "run/shards.hpp"
#include "run/run_folder.hpp"
#include "support/cli.hpp"
#include "support/errors.hpp"
#include "support/h5_strings.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::test {
namespace {

namespace fs = std::filesystem;

TEST_CASE("provenance: SHA-256 of the FIPS 180-2 vectors, of a file, and a refused unreadable one") {
  CHECK(Sha256Hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(Sha256Hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  TempDir tmp("dtraj-provenance");
  const std::string big(200000, 'a');  // more than one read buffer
  std::ofstream(tmp / "a.txt", std::ios::binary) << big;
  CHECK(Sha256OfFile(tmp / "a.txt") == Sha256Hex(big));
  CHECK(Has(ErrorOf([&] { Sha256OfFile(tmp / "none"); }), "none: cannot read this input"));
}

// The pad demo, `samples` of it
Case SmallCase(std::uint64_t samples) {
  const std::string src = std::string(DTRAJ_SOURCE_DIR) + "/examples/pad/case.toml";
  Case c = ReadCase(src);
  c.monte_carlo.samples = samples;
  return c;
}

TEST_CASE("provenance: the run id follows the flights: inputs, seed and size, not threads") {
  TempDir tmp("dtraj-provenance");
  const std::string sphere = std::string(DTRAJ_SOURCE_DIR) + "/examples/default/sphere.aero";
  fs::copy_file(sphere, tmp / "ball.aero");
  const std::string text = "name = \"drop\"\n[debris]\naero = \"ball.aero\"\nmass = 0.5\ninertia = [5e-4, 5e-4, 5e-4]\n"
                           "[integrator]\nmethod = \"rk4\"\ndt = 0.02\n[end]\nt_max = 3.0\n"
                           "[initial]\nposition = [0.0, 0.0, 5.0]\n[monte_carlo]\nsamples = 20\nseed = 3\n";
  std::ofstream(tmp / "case.toml") << text;
  const Case c = ReadCase(tmp / "case.toml");
  const std::vector<InputHash> inputs = HashInputs(c);
  REQUIRE(inputs.size() == 1);
  CHECK(inputs[0].path == tmp / "ball.aero");
  CHECK(inputs[0].bytes == fs::file_size(sphere));
  CHECK(inputs[0].sha256 == Sha256OfFile(sphere));
  const std::string id = RunId(c, 20);
  CHECK(id.size() == 16);
  CHECK(RunId(c, 20) == id);
  CHECK(RunId(c, 21) != id);
  Case seeded = c;
  seeded.monte_carlo.seed = 4;
  CHECK(RunId(seeded, 20) != id);
  // one byte of the table changed: another run
  std::ofstream(tmp / "ball.aero", std::ios::app) << "# edited\n";
  CHECK(RunId(c, 20) != id);
  // the same flights run twice, with other threads and batches: the same id, in the manifest and the statistics
  FolderRunOptions a, b;
  a.threads = 1, b.threads = 2, b.batch_samples = 3;
  const Case now = ReadCase(tmp / "case.toml");
  CHECK(RunIntoFolder(now, tmp / "a", a).run_id == RunIntoFolder(now, tmp / "b", b).run_id);
}

TEST_CASE("provenance: manifest.json holds the build, the case, every input, the stopping rule, time and machine") {
  TempDir tmp("dtraj-provenance");
  const Case c = SmallCase(30);
  FolderRunOptions o;
  o.threads = 2;
  o.history = false;
  const FolderRunReport r = RunIntoFolder(c, tmp / "out", o);
  REQUIRE(r.manifest == tmp / "out/manifest.json");
  const nlohmann::json m = nlohmann::json::parse(ReadText(r.manifest));
  CHECK(m["format"] == "dtraj-run 1");
  CHECK(m["run_id"] == r.run_id);
  CHECK(m["run_id"] == RunId(c, 30));
  CHECK(Has(m["dtraj"]["version"].get<std::string>(), CurrentVersion()));
  CHECK_FALSE(m["dtraj"]["simd_target"].get<std::string>().empty());
  CHECK_FALSE(m["dtraj"]["compiler"].get<std::string>().empty());
  CHECK(m["case"]["path"] == c.path);
  CHECK(m["case"]["sha256"] == Sha256Hex(c.text));
  const std::vector<InputHash> inputs = HashInputs(c);
  REQUIRE(m["inputs"].size() == inputs.size());
  REQUIRE(inputs.size() >= 5);  // the tables, releases, grid and solution, meshes
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    CHECK(m["inputs"][i]["path"] == inputs[i].path);
    CHECK(m["inputs"][i]["sha256"] == Sha256OfFile(inputs[i].path));
    CHECK(m["inputs"][i]["bytes"] == fs::file_size(inputs[i].path));
  }
  CHECK(m["seed"] == c.monte_carlo.seed);
  CHECK(m["samples"] == 30);
  CHECK(m["samples_finished"] == 30);
  CHECK(m["interrupted"] == false);
  CHECK(m["how"] == "run");
  CHECK(m["stopping"]["rule"] == "fixed");
  CHECK(m["stopping"]["met"] == true);
  CHECK(m["stopping"]["stopped_by"] == "samples");
  const std::string started = m["started_utc"];
  CHECK(started.size() == 20);
  CHECK(started.back() == 'Z');
  CHECK(m["wall_time_s"].get<double>() >= m["flight_s"].get<double>());
  CHECK(m["flight_s"].get<double>() > 0);
  CHECK(m["threads"] == 2);
  CHECK_FALSE(m["machine"]["cpu"].get<std::string>().empty());
  CHECK(m["machine"]["cores"].get<unsigned>() >= 1);
  // every statistics CSV names the run in its last column; statistics.h5 on its root, with the manifest
  int csvs = 0;
  for (const auto& e : fs::directory_iterator(r.statistics_dir)) {
    if (e.path().extension() != ".csv") continue;
    ++csvs;
    CAPTURE(e.path().string());
    const std::vector<std::string> lines = Lines(ReadText(e.path().string()));
    REQUIRE(lines.size() >= 1);
    CHECK(Split(lines[0]).back() == "run_id");
    for (std::size_t i = 1; i < lines.size(); ++i) CHECK(Split(lines[i]).back() == r.run_id);
  }
  CHECK(csvs >= 6);
  const hid_t h5 = H5Fopen((r.statistics_dir + "/statistics.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(h5 >= 0);
  CHECK(ReadStrings(h5, "/", "run_id") == std::vector<std::string>{r.run_id});
  CHECK(ReadStrings(h5, "/", "manifest") == std::vector<std::string>{"../manifest.json"});
  H5Fclose(h5);
}

TEST_CASE("provenance: an interrupted run's manifest says so") {
  TempDir tmp("dtraj-provenance");
  std::atomic<bool> cancel{true};
  FolderRunOptions o;
  o.cancel = &cancel;
  const FolderRunReport r = RunIntoFolder(SmallCase(30), tmp / "out", o);
  const nlohmann::json m = nlohmann::json::parse(ReadText(r.manifest));
  CHECK(m["interrupted"] == true);
  CHECK(m["samples_finished"] == 0);
  CHECK(m["stopping"]["met"] == false);
  CHECK(m["stopping"]["stopped_by"] == "interrupted");
}

}  // namespace
}  // namespace dtraj::test
