// `dtraj report OUTDIR` (app/cmd_report.cpp, report/dtraj_report.py): a Monte
// Carlo run onto a deck beside a tower, then its plots and its self-contained
// HTML page; and a folder that is not a run's output is refused by name.
#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "support/cli.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::test {
namespace {

namespace fs = std::filesystem;

const std::string kSourceDir = DTRAJ_SOURCE_DIR;

bool Has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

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
