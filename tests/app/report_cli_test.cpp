// `dtraj report OUTDIR` (app/cmd_report.cpp, report/dtraj_report.py): a Monte
// Carlo run onto a deck beside a tower, then its plots and its self-contained
// HTML page with the run's provenance (manifest.json); a precision-driven
// run's targets; a folder of an older run without a manifest still reports;
// and a folder that is not a run's output is refused by name.
#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "run/provenance.hpp"
#include "support/cli.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::test {
namespace {

namespace fs = std::filesystem;

const std::string kSourceDir = DTRAJ_SOURCE_DIR;

bool Has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

// The string value of "key": "..." in a JSON text (the first one), or "".
std::string JsonString(const std::string& json, const std::string& key) {
  const std::string open = "\"" + key + "\": \"";
  const std::size_t at = json.find(open);
  if (at == std::string::npos) return "";
  const std::size_t from = at + open.size();
  return json.substr(from, json.find('"', from) - from);
}

bool IsPng(const std::string& path) { return ReadText(path).rfind("\x89PNG\r\n\x1a\n", 0) == 0; }

// Facets of the quad a b c d (counter-clockwise seen from its front) in ASCII STL.
std::string Quad(const std::string& a, const std::string& b, const std::string& c, const std::string& d) {
  auto facet = [](const std::string& p, const std::string& q, const std::string& r) {
    return "facet normal 0 0 0\n outer loop\n  vertex " + p + "\n  vertex " + q + "\n  vertex " + r +
           "\n endloop\nendfacet\n";
  };
  return facet(a, b, c) + facet(a, c, d);
}

// A 300 m x 200 m deck at z = 0, and a 10 m x 10 m x 60 m tower on it at the origin.
const std::string kDeckStl =
    "solid deck\n" + Quad("-50 -100 0", "250 -100 0", "250 100 0", "-50 100 0") + "endsolid deck\n";
const std::string kTowerStl = "solid tower\n" + Quad("5 -5 0", "5 5 0", "5 5 60", "5 -5 60") +
                              Quad("-5 5 0", "-5 -5 0", "-5 -5 60", "-5 5 60") +
                              Quad("-5 -5 0", "5 -5 0", "5 -5 60", "-5 -5 60") +
                              Quad("5 5 0", "-5 5 0", "-5 5 60", "5 5 60") +
                              Quad("-5 -5 60", "5 -5 60", "5 5 60", "-5 5 60") + "endsolid tower\n";

// 48 spheres of two classes, from two levels of the tower's downwind face, into
// a crosswind: every one lands on the (absorbing) deck, some first strike the tower.
std::string ReportCase() {
  const std::string aero = kSourceDir + "/examples/default/sphere.aero";
  return "name = \"report_demo\"\n"
         "[[debris]]\nname = \"ball\"\naero = \"" + aero + "\"\nmass = 0.5\ninertia = [5e-4, 5e-4, 5e-4]\n"
         "[[debris]]\nname = \"heavy\"\naero = \"" + aero + "\"\nmass = 4.0\ninertia = [4e-3, 4e-3, 4e-3]\n"
         "[environment]\natmosphere = \"us76\"\n"
         "[environment.wind]\nmodel = \"power_law\"\nvelocity = [10.0, 3.0, 0.0]\n"
         "[integrator]\nmethod = \"rk4\"\ndt = 2e-3\n"
         "[end]\nt_max = 30.0\nground = false\n"
         "[initial]\nreleases = \"releases.csv\"\n"
         "[monte_carlo]\nsamples = 48\nseed = 5\n"
         "[dispersions]\n"
         "velocity = { x = { dist = \"normal\", mean = 0.0, sd = 3.0 }, y = { dist = \"normal\", mean = 0.0, sd = 3.0 } }\n"
         "debris = { names = [\"ball\", \"heavy\"], weights = [0.7, 0.3] }\n"
         "[[surfaces]]\nname = \"deck\"\nmesh = \"deck.stl\"\nrole = \"absorb\"\n"
         "[[surfaces]]\nname = \"tower\"\nmesh = \"tower.stl\"\nrole = \"rebound\"\n[surfaces.rebound]\ne = 0.5\n"
         "[statistics]\nbin = 5.0\n"
         "[[statistics.zones]]\nname = \"pad_east\"\nsurface = \"deck\"\nmin = [20, -30, -1]\nmax = [80, 30, 1]\n"
         "[output]\nhistory_samples = 4\n";
}

bool ReportPythonWorks() {
  const std::string cmd = "/usr/bin/python3 -c 'import matplotlib, numpy' >/dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

TEST_CASE("app report: a Monte Carlo run onto a deck and a tower gets its plots and one self-contained page") {
  REQUIRE_MESSAGE(ReportPythonWorks(), "/usr/bin/python3 with matplotlib and numpy is needed "
                                       "(scripts/setup.sh installs python3-matplotlib)");
  TempDir tmp("dtraj-report");
  tmp.Write("deck.stl", kDeckStl);
  tmp.Write("tower.stl", kTowerStl);
  tmp.Write("releases.csv", "id,x,y,z,vx,vy,vz\ntop,6,0,55,5,0,2\nmid,6,0,30,8,2,0\n");
  const std::string path = tmp.Write("case.toml", ReportCase());
  const std::string out = tmp / "out";
  const Result run = Dtraj(tmp, "run " + Quote(path) + " --out " + Quote(out));
  INFO("run stdout: " << run.out << "\nrun stderr: " << run.err);
  REQUIRE(run.status == 0);
  REQUIRE(fs::exists(out + "/statistics/probabilities.csv"));
  REQUIRE(fs::exists(out + "/paraview/scene.vtp"));

  const Result r = Dtraj(tmp, "report " + Quote(out));
  INFO("report stdout: " << r.out << "\nreport stderr: " << r.err);
  REQUIRE(r.status == 0);
  CHECK(Has(r.out, "dtraj report: " + out + "/report/report.html ("));
  CHECK(Has(r.out, " plots)"));
  CHECK_FALSE(Has(r.err, "warning"));  // no plot failed

  const std::vector<std::string> pngs = {"end_reasons.png",   "probabilities.png", "probabilities_groups.png",
                                         "impact_deck.png",   "envelope.png",      "trajectories.png"};
  for (const std::string& name : pngs) {
    CAPTURE(name);
    CHECK(IsPng(out + "/report/" + name));
  }
  const std::string page = ReadText(out + "/report/report.html");
  REQUIRE(!page.empty());
  CHECK(page.rfind("<!DOCTYPE html>", 0) == 0);
  CHECK(Has(page, "<title>dtraj report: out</title>"));
  CHECK(Has(page, "data:image/png;base64,"));
  // every PNG of the folder is embedded, and nothing is fetched from elsewhere
  std::size_t embedded = 0;
  for (std::size_t at = page.find("data:image/png;base64,"); at != std::string::npos;
       at = page.find("data:image/png;base64,", at + 1))
    ++embedded;
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(out + "/report")) files += e.path().extension() == ".png";
  CHECK(embedded == files);
  CHECK(embedded >= pngs.size());
  CHECK_FALSE(Has(page, "<script"));
  CHECK_FALSE(Has(page, "<link"));
  CHECK_FALSE(Has(page, "http://"));
  CHECK_FALSE(Has(page, "https://"));
  // the probability table and the list of files
  CHECK(Has(page, "pad_east"));
  // what drives the zone (every sample hits the deck, none the tower: no hit
  // some but not all samples had, so no drivers.png; the table has the zone)
  CHECK(Has(page, "DRIVERS: what drives each event"));
  CHECK(Has(page, "<td class=l>zone</td><td class=l>pad_east</td>"));
  CHECK(Has(page, "No hit event some but not all samples had."));
  CHECK_FALSE(fs::exists(out + "/report/drivers.png"));
  CHECK(Has(page, "statistics/probabilities.csv"));
  CHECK(Has(page, "events.csv"));
  // the provenance: the manifest's run id and every input with its bytes and full SHA-256
  const std::string manifest = ReadText(out + "/manifest.json");
  const std::string run_id = JsonString(manifest, "run_id");
  REQUIRE(run_id.size() == 16);
  CHECK(Has(page, "<h2 id='s0'>Provenance</h2>"));
  CHECK(Has(page, "<code>" + run_id + "</code>"));
  CHECK(Has(page, "run " + run_id + " · written"));  // and in the header line
  const std::string deck_sha = Sha256OfFile(tmp / "deck.stl");
  CHECK(Has(page, "deck.stl</td><td>" + std::to_string(kDeckStl.size()) + "</td><td class=l><code>" + deck_sha +
                      "</code></td>"));
  CHECK(Has(page, "<code>" + Sha256Hex(ReadText(path)) + "</code>"));  // the case file's
  CHECK(Has(page, "<th class=l>seed</th><td class=l>5</td>"));
  CHECK(Has(page, "<th class=l>samples</th><td class=l>48 flown, 48 finished</td>"));
  CHECK(Has(page, "fixed size: every sample of the ensemble"));
  CHECK(Has(page, "met: every sample flown"));
  CHECK(Has(page, JsonString(manifest, "started_utc")));
  CHECK(Has(page, JsonString(manifest, "simd_target")));
  CHECK(Has(page, JsonString(manifest, "cpu")));
  CHECK_FALSE(Has(page, ">Precision</a>"));  // no targets: no precision section
  CHECK_FALSE(fs::exists(out + "/report/precision.png"));
  // no temporary file is left behind
  for (const auto& e : fs::directory_iterator(out + "/report")) CHECK(e.path().extension() != ".tmp");

  // a second report over the first replaces its files
  const Result again = Dtraj(tmp, "report " + Quote(out));
  CHECK(again.status == 0);
  CHECK(IsPng(out + "/report/impact_deck.png"));
}

TEST_CASE("app report: with the 3-DOF shadow, a section of both modes' probabilities, end points and table") {
  TempDir tmp("dtraj-report-shadow");
  const Result run = Dtraj(tmp, "run " + Quote(ShadowPadCase(tmp)) + " --samples 400 --threads 2 --out " + Quote(tmp / "out"));
  INFO(run.err);
  REQUIRE(run.status == 0);
  const Result rep = Dtraj(tmp, "report " + Quote(tmp / "out"));
  INFO(rep.err);
  REQUIRE(rep.status == 0);
  CHECK(std::filesystem::exists(tmp.path() / "out/report/shadow.png"));
  CHECK(std::filesystem::exists(tmp.path() / "out/report/shadow_ends.png"));
  const std::string html = ReadText(tmp / "out/report/report.html");
  CHECK(html.find("6-DOF against 3-DOF") != std::string::npos);
  CHECK(html.find("<th>McNemar p</th>") != std::string::npos);
  CHECK(html.find("Newcombe") != std::string::npos);
}

TEST_CASE("app report: a precision-driven run gets its targets table, look schedule and precision.png") {
  REQUIRE(ReportPythonWorks());
  TempDir tmp("dtraj-report-precision");
  // the zone to +-10 % of its estimate (met at a look), the ground to +-0.01; and one out of reach
  const std::string path = tmp.Write(
      "drop.toml", QuarterDropCase("max_samples = 5000\ntarget = [{ event = \"east\", rel_half_width = 0.1 }, "
                            "{ event = \"hit\", name = \"ground\", half_width = 0.01 }]"));
  const Result run = Dtraj(tmp, "run " + Quote(path) + " --threads 2 --out " + Quote(tmp / "out"));
  INFO(run.out << run.err);
  REQUIRE(run.status == 0);
  const std::string targets = ReadText(tmp / "out/statistics/targets.csv");
  REQUIRE(Lines(targets).size() == 3);
  const std::string manifest = ReadText(tmp / "out/manifest.json");
  const Result rep = Dtraj(tmp, "report " + Quote(tmp / "out"));
  INFO(rep.out << rep.err);
  REQUIRE(rep.status == 0);
  CHECK_FALSE(Has(rep.err, "warning"));
  CHECK(IsPng(tmp / "out/report/precision.png"));
  const std::string page = ReadText(tmp / "out/report/report.html");
  CHECK(Has(page, "<h2 id='s1'>Precision</h2>"));
  CHECK(Has(page, "<th class=l>goal</th>"));
  // the run stopped at the first look where both were met: 2250 samples (look 3 of 5: 1000, 1500, 2250, 3375, 5000)
  CHECK(Has(page, "Stopped after look 3 of 5 at 2250 samples: every target met."));
  CHECK(Has(page, "1000, 1500, <b>2250</b>, 3375, 5000"));
  CHECK(Has(page, "<td class=l>zone</td><td class=l>east</td><td class=l>±10 % of the estimate</td><td>583</td>"
                  "<td>2250</td>"));
  CHECK(Has(page, "<td class=l>hit</td><td class=l>ground</td><td class=l>±0.01</td><td>2250</td><td>2250</td>"));
  CHECK(Has(page, "<td class=l>yes</td>"));
  CHECK(Has(page, "at 99 % (1 − α/J, J = 5 looks)"));
  CHECK(Has(page, "precision-driven: looks until the interval of every target meets its goal, at most 5000 samples"));
  CHECK(Has(page, "<th class=l>samples</th><td class=l>2250 flown, 2250 finished</td>"));
  CHECK(Has(page, "<code>" + JsonString(manifest, "run_id") + "</code>"));
  CHECK(Has(page, "sphere.aero</td>"));
  CHECK(Has(page, "report/precision.png"));

  // a goal out of reach: the run flies max_samples and the page says so
  const std::string far = tmp.Write(
      "far.toml", QuarterDropCase("max_samples = 1500\ntarget = { event = \"east\", rel_half_width = 0.01 }"));
  REQUIRE(Dtraj(tmp, "run " + Quote(far) + " --threads 2 --out " + Quote(tmp / "far")).status == 0);
  const Result rep_far = Dtraj(tmp, "report " + Quote(tmp / "far"));
  REQUIRE(rep_far.status == 0);
  const std::string far_page = ReadText(tmp / "far/report/report.html");
  CHECK(Has(far_page, "Stopped after look 2 of 2 at 1500 samples: max_samples reached before every target was met."));
  CHECK(Has(far_page, "<td class=l>no</td>"));
  CHECK(Has(far_page, "not met: max_samples reached"));
}

TEST_CASE("app report: a folder without manifest.json (an older run) still reports, saying it has none") {
  REQUIRE(ReportPythonWorks());
  TempDir tmp("dtraj-report-old");
  const std::string path = tmp.Write("drop.toml", QuarterDropCase("samples = 200"));
  REQUIRE(Dtraj(tmp, "run " + Quote(path) + " --threads 2 --out " + Quote(tmp / "out")).status == 0);
  REQUIRE(fs::remove(tmp.path() / "out/manifest.json"));
  const Result rep = Dtraj(tmp, "report " + Quote(tmp / "out"));
  INFO(rep.out << rep.err);
  REQUIRE(rep.status == 0);
  CHECK_FALSE(Has(rep.err, "warning"));
  const std::string page = ReadText(tmp / "out/report/report.html");
  CHECK(Has(page, "<h2 id='s0'>Provenance</h2>"));
  CHECK(Has(page, "This folder has no manifest.json"));
  CHECK(Has(page, "<td class=l>zone</td><td class=l>east</td>"));  // the rest of the report is there
  CHECK(IsPng(tmp / "out/report/probabilities.png"));
  CHECK_FALSE(Has(page, ">Precision</a>"));

  // a manifest that is not a run's (a shard's, or damaged): reported, not trusted, not fatal
  tmp.Write("out/manifest.json", "{\"format\": \"dtraj-parts 1\"}\n");
  const Result shard = Dtraj(tmp, "report " + Quote(tmp / "out"));
  REQUIRE(shard.status == 0);
  CHECK(Has(ReadText(tmp / "out/report/report.html"), "manifest.json is not a run manifest"));
  tmp.Write("out/manifest.json", "{ not json");
  const Result bad = Dtraj(tmp, "report " + Quote(tmp / "out"));
  REQUIRE(bad.status == 0);
  CHECK(Has(ReadText(tmp / "out/report/report.html"), "manifest.json is unreadable"));
}

TEST_CASE("app report: a folder that is not a run's output is refused, naming it") {
  TempDir tmp("dtraj-report");
  const std::string empty = tmp / "empty";
  fs::create_directories(empty);
  const Result r = Dtraj(tmp, "report " + Quote(empty));
  CHECK(r.status == 1);
  CHECK(Has(r.err, "error"));
  CHECK(Has(r.err, empty));
  CHECK_FALSE(fs::exists(empty + "/report"));

  const Result missing = Dtraj(tmp, "report " + Quote(tmp / "nothere"));
  CHECK(missing.status == 1);
  CHECK(Has(missing.err, tmp / "nothere"));

  // a summary.csv that is not dtraj's: the script itself refuses the folder
  if (ReportPythonWorks()) {
    const std::string odd = tmp / "odd";
    fs::create_directories(odd);
    tmp.Write("odd/summary.csv", "hello,world\n1,2\n");
    const Result o = Dtraj(tmp, "report " + Quote(odd));
    CHECK(o.status == 1);
    // the form of every dtraj error (README, "Command line"), one line
    CHECK(o.err.rfind("dtraj: error: " + odd + ": ", 0) == 0);
    CHECK(Lines(o.err).size() == 1);
    CHECK_FALSE(fs::exists(odd + "/report/report.html"));

    // control bytes of a path are shown as \xNN, never sent to the terminal
    const std::string ctl = tmp / "odd\x01\x1b[2J";
    fs::create_directories(ctl);
    tmp.Write("odd\x01\x1b[2J/summary.csv", "hello,world\n1,2\n");
    const Result c = Dtraj(tmp, "report " + Quote(ctl));
    CHECK(c.status == 1);
    CHECK(c.err.rfind("dtraj: error: " + (tmp / "odd\\x01\\x1b[2J") + ": ", 0) == 0);
    CHECK(c.err.find('\x01') == std::string::npos);
    CHECK(c.err.find('\x1b') == std::string::npos);
  }
  // the C++ side's refusals too
  const std::string ctl_missing = tmp / "gone\x02";
  const Result g = Dtraj(tmp, "report " + Quote(ctl_missing));
  CHECK(g.status == 1);
  CHECK(g.err.rfind("dtraj: error: " + (tmp / "gone\\x02") + ": not a folder", 0) == 0);
}

}  // namespace
}  // namespace dtraj::test
