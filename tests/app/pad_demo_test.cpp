// The launch-pad demo (examples/pad, what scripts/run.sh runs) at reduced
// size: the run, its statistics and ParaView files; and its generator
// reproduces the bundled files byte for byte.
#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "io/csv_table.hpp"
#include "support/cli.hpp"
#include "support/temp_dir.hpp"
#include "support/vtp.hpp"

namespace dtraj::test {
namespace {

namespace fs = std::filesystem;

const std::string kPad = std::string(DTRAJ_SOURCE_DIR) + "/examples/pad";

bool Has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

TEST_CASE("app pad demo: 300 samples give statistics, events and ParaView files that read back") {
  TempDir dir;
  const Result r = Dtraj(dir, "run " + Quote(kPad + "/case.toml") + " --samples 300 --out " + Quote(dir / "out"));
  REQUIRE_MESSAGE(r.status == 0, r.err);
  CHECK_FALSE(Has(r.err, "warning"));  // the generated field passes the free-stream check
  CHECK(Has(r.out, "300 samples of 3 releases"));
  CHECK(Has(r.out, "probabilities (95 % Wilson intervals, 300 samples)"));
  CHECK(Has(r.out, "zone   launch_mount"));
  CHECK(Has(r.out, "top driver per surface hit"));  // statistics/drivers.csv's rank 1 of each surface hit
  CHECK(Has(r.out, "  deck          "));

  // every sample is accounted for once in the end reasons, and the vehicle
  // strikes of the probabilities are the target ends of the summary
  const CsvTable summary = CsvTable::Read(dir / "out/summary.csv");
  CHECK(summary.rows().size() == 300);
  const int reason = summary.Find("end_reason");
  std::size_t strikes = 0;
  for (const CsvTable::Row& row : summary.rows()) strikes += row.fields[static_cast<std::size_t>(reason)] == "target";
  const CsvTable p = CsvTable::Read(dir / "out/statistics/probabilities.csv");
  bool found = false;
  for (const CsvTable::Row& row : p.rows()) {
    if (row.fields[0] == "all" && row.fields[2] == "hit" && row.fields[3] == "vehicle") {
      found = true;
      CHECK(*p.Number(row, 4) == static_cast<double>(strikes));
      CHECK(*p.Number(row, 7) <= *p.Number(row, 6));
      CHECK(*p.Number(row, 6) <= *p.Number(row, 8));
    }
  }
  CHECK(found);
  for (const char* f : {"envelope.csv", "impact_planes.csv", "impacts_ground.csv", "impacts_deck.csv", "statistics.h5"})
    CHECK_MESSAGE(fs::exists(dir / (std::string("out/statistics/") + f)), f);

  const Vtp scene = ParseVtp(ReadText(dir / "out/paraview/scene.vtp"));
  CHECK(scene.polys > 100);
  const Vtp tracks = ParseVtp(ReadText(dir / "out/paraview/trajectories.vtp"));
  CHECK(tracks.lines == 30);  // [output] history_samples
  CHECK(tracks.at("Points/Points").size() == static_cast<std::size_t>(3 * tracks.points));
  for (double i : tracks.at("Lines/connectivity")) CHECK(i < static_cast<double>(tracks.points));
  const Vtp impacts = ParseVtp(ReadText(dir / "out/paraview/impacts.vtp"));
  CHECK(impacts.verts > 0);
  CHECK(Has(ReadText(dir / "out/paraview/bodies.pvd"), "bodies/bodies_0000.vtp"));
}

TEST_CASE("app pad demo: the importance-sampled case runs with a weight column and effective sample sizes") {
  TempDir dir;
  const Result r = Dtraj(dir, "run " + Quote(kPad + "/importance.toml") + " --samples 300 --no-history --out " +
                                  Quote(dir / "out"));
  REQUIRE_MESSAGE(r.status == 0, r.err);
  CHECK(Has(r.out, "probabilities (importance-sampled: weighted estimates"));
  const CsvTable summary = CsvTable::Read(dir / "out/summary.csv");
  CHECK(summary.rows().size() == 300);
  const int weight = summary.Find("weight");
  REQUIRE(weight >= 0);
  for (const CsvTable::Row& row : summary.rows()) CHECK(*summary.Number(row, weight) > 0.0);
  const CsvTable p = CsvTable::Read(dir / "out/statistics/probabilities.csv");
  const int ess = p.Find("ess"), prob = p.Find("p"), lo = p.Find("lo95"), hi = p.Find("hi95");
  REQUIRE(ess >= 0);
  bool found = false;
  for (const CsvTable::Row& row : p.rows()) {
    if (row.fields[0] == "all" && row.fields[2] == "hit" && row.fields[3] == "vehicle") {
      found = true;
      const auto at = [&](int c) { return *p.Number(row, c); };
      CHECK(at(ess) > 0.0);
      CHECK(at(lo) <= at(prob));
      CHECK(at(prob) <= at(hi));
    }
  }
  CHECK(found);
  // the report says it is weighted and lists the proposals (the manifest's)
  const Result rep = Dtraj(dir, "report " + Quote(dir / "out"));
  REQUIRE_MESSAGE(rep.status == 0, rep.err);
  const std::string html = ReadText(dir / "out/report/report.html");
  CHECK(Has(html, "Importance-sampled: every statistic is weighted"));
  CHECK(Has(html, "dispersions.velocity.y: truncated_normal(mean 2.5"));
}

TEST_CASE("app pad demo: the precision-driven case stops at a planned look and says why") {
  TempDir dir;
  // --samples caps it at 1500: looks at 1000 and 1500, far too few for +-20 %, so the cap stops it
  const Result r = Dtraj(dir, "run " + Quote(kPad + "/precision.toml") + " --samples 1500 --no-history --out " +
                                  Quote(dir / "out"));
  REQUIRE_MESSAGE(r.status == 0, r.err);
  CHECK(Has(r.out, "precision: 1500 of at most 1500 samples (look 2 of 2): max_samples reached, not every target met"));
  CHECK(Has(r.out, "hit vehicle: "));
  CHECK(Has(ReadText(dir / "out/statistics/targets.csv"), "hit,vehicle,rel_half_width,0.2,"));
  CHECK(Has(ReadText(dir / "out/manifest.json"), "\"stopped_by\": \"max_samples\""));
}

TEST_CASE("app pad demo: make_pad.py reproduces the bundled scene, field and aero files") {
  if (!fs::exists("/usr/bin/python3")) {
    MESSAGE("no /usr/bin/python3: skipped (scripts/setup.sh installs it)");
    return;
  }
  TempDir dir;
  const std::string cmd = "/usr/bin/python3 " + Quote(kPad + "/make_pad.py") + " " + Quote(dir.path().string()) +
                          " >" + Quote(dir / "log.txt") + " 2>&1";
  REQUIRE_MESSAGE(std::system(cmd.c_str()) == 0, ReadText(dir / "log.txt"));
  for (const char* f : {"deck.obj", "tower.obj", "vehicle.obj", "flow.xyz", "flow.q", "foam_plate.aero"}) {
    CAPTURE(f);
    CHECK(ReadText(dir / f) == ReadText(kPad + "/" + f));
  }
}

}  // namespace
}  // namespace dtraj::test
