// US customary units through every section (issue 14 item 6): a case written
// in US units and the same case in SI fly the same physics. The SI case is the
// US one with every dimensional value multiplied by its factor of
// io/units.hpp (the product the reader forms), so both read to the same SI
// doubles; the summaries then agree after conversion, and the SI outputs
// (events, statistics) are identical.
#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "io/output_writers.hpp"
#include "io/units.hpp"
#include "support/cli.hpp"
#include "support/errors.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::test {
namespace {

const std::string kSource = DTRAJ_SOURCE_DIR;
const std::string kData = DTRAJ_TEST_DATA_DIR;

// Shortest text that reads back to exactly x.
std::string Num(double x) { return FormatNumber(x); }

// A value of the case in `u`'s system: the US number as written, or its SI product.
struct Writer {
  bool us_case = true;
  Units u = UnitsOf(UnitSystem::kUS);  // the factors
  bool us() const { return us_case; }
  std::string v(double x, double Units::*unit) const { return Num(us() ? x : x * (u.*unit)); }
  std::string vec(double a, double b, double c, double Units::*unit) const {
    // appends only: GCC 12 at -O3 gives a false -Wrestrict on "..." + string&&
    std::string s = "[";
    s += v(a, unit);
    s += ", ";
    s += v(b, unit);
    s += ", ";
    s += v(c, unit);
    s += "]";
    return s;
  }
};

// A 60 ft square deck at z = 0 in feet (scale = 1 ft per mesh unit).
const char* kDeckStl = R"(solid deck
facet normal 0 0 1
 outer loop
  vertex -30 -30 0
  vertex 30 -30 0
  vertex 30 30 0
 endloop
endfacet
facet normal 0 0 1
 outer loop
  vertex -30 -30 0
  vertex 30 30 0
  vertex -30 30 0
 endloop
endfacet
endsolid deck
)";

std::string MonteCarloCase(const Writer& w) {
  double Units::*const L = &Units::length;
  double Units::*const V = &Units::velocity;
  const std::string mesh_scale = w.us() ? "1" : Num(w.u.length);  // mesh ft -> case units
  return std::string(w.us() ? "units = \"US\"\n" : "") + "name = \"u\"\n"
         "[debris]\naero = \"" + kSource + "/examples/default/sphere.aero\"\nmass = " + w.v(0.005, &Units::mass) +
         "\ninertia = " + w.vec(2e-5, 2e-5, 2e-5, &Units::inertia) + "\n"
         "[integrator]\nmethod = \"rk4\"\ndt = 0.002\n"
         "[end]\nt_max = 3\n"
         "[initial]\nposition = " + w.vec(0, 0, 20, L) + "\nvelocity = " + w.vec(15, 0, 0, V) + "\n"
         "[monte_carlo]\nsamples = 24\nseed = 7\n"
         "[dispersions]\nposition = { x = { dist = \"normal\", mean = " + w.v(0.5, L) + ", sd = " + w.v(2, L) +
         " }, z = { dist = \"truncated_normal\", mean = 0, sd = " + w.v(1, L) + ", min = " + w.v(-2, L) +
         ", max = " + w.v(2, L) + " } }\n"
         "velocity = { y = { dist = \"uniform\", min = " + w.v(-4, V) + ", max = " + w.v(4, V) +
         " }, x = { dist = \"discrete\", values = [" + w.v(-1, V) + ", " + w.v(2, V) + "] } }\n"
         "mass_scale = { dist = \"uniform\", min = 0.8, max = 1.2 }\n"
         "[[surfaces]]\nname = \"deck\"\nmesh = \"deck.stl\"\nscale = " + mesh_scale + "\ntranslate = " +
         w.vec(0, 0, 3, L) + "\n[surfaces.rebound]\ne = 0.6\nv_rest = " + w.v(0.5, V) + "\n"
         "[statistics]\nbin = " + w.v(2, L) + "\nenvelope_step = " + w.v(3, L) + "\nenvelope_stations = 20\n"
         "[[statistics.zones]]\nname = \"centre\"\nsurface = \"deck\"\nmin = " + w.vec(-10, -10, 0, L) +
         "\nmax = " + w.vec(10, 10, 5, L) + "\n"
         "[output]\nhistory_samples = 2\n";
}

std::string FieldCase(const Writer& w) {
  double Units::*const L = &Units::length;
  return std::string(w.us() ? "units = \"US\"\n" : "") + "name = \"f\"\n"
         "[debris]\naero = \"" + kSource + "/examples/default/sphere.aero\"\nmass = " + w.v(0.03, &Units::mass) +
         "\ninertia = " + w.vec(3e-5, 3e-5, 3e-5, &Units::inertia) + "\n"
         "[integrator]\nmethod = \"rk4_doubling\"\ndt = 1e-3\nsteps_per_cell = 2\n"
         "[end]\nt_max = 0.5\nground = false\n"
         "[initial]\nposition = " + w.vec(66, 130, 100, L) + "\nvelocity = [0, 0, 0]\n"
         "[field]\nformat = \"plot3d\"\ngrid = \"" + kData + "/plot3d/vtkdata_multi-bin.xyz\"\n"
         "solutions = [\"" + kData + "/plot3d/vtkdata_multi-bin.q\"]\n"
         "length_unit = " + w.v(30, L) + "\norigin = " + w.vec(1, 2, 3, L) + "\n"
         "[field.reference]\npressure = " + w.v(2116.2, &Units::pressure) + "\ntemperature = " +
         w.v(518.67, &Units::temperature) + "\n";
}

// The SI factor of a summary column by its name's unit suffix, in `u`.
double ColumnFactor(const std::string& name, const Units& u) {
  auto ends = [&](const std::string& suffix) {
    return name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (ends(std::string("_") + u.velocity_name)) return u.velocity;
  if (ends(std::string("_") + u.length_name)) return u.length;
  if (ends(std::string("_") + u.mass_name)) return u.mass;
  return 1.0;
}

// Runs `text` (as US, then SI) in folders us/ and si/; returns their output folders.
std::pair<std::string, std::string> RunBoth(const TempDir& tmp, const std::function<std::string(const Writer&)>& make) {
  std::string outs[2];
  for (int k = 0; k < 2; ++k) {
    const Writer w{k == 0};
    const std::string name = k == 0 ? "us" : "si";
    const std::string path = tmp.Write(name + ".toml", make(w));
    outs[k] = tmp / (name + "-out");
    const Result r = Dtraj(tmp, "run " + Quote(path) + " --out " + Quote(outs[k]) + " --threads 2");
    INFO(name << ": " << r.out << r.err);
    REQUIRE(r.status == 0);
  }
  return {outs[0], outs[1]};
}

// summary.csv of the US run equals the SI run's after conversion, column by column.
void CheckSummariesAgree(const std::string& us_dir, const std::string& si_dir) {
  const Units us = UnitsOf(UnitSystem::kUS), si = UnitsOf(UnitSystem::kSI);
  const std::vector<std::string> a = Lines(ReadText(us_dir + "/summary.csv"));
  const std::vector<std::string> b = Lines(ReadText(si_dir + "/summary.csv"));
  REQUIRE(a.size() == b.size());
  REQUIRE(a.size() > 1);
  const std::vector<std::string> ca = Split(a[0]), cb = Split(b[0]);
  REQUIRE(ca.size() == cb.size());
  for (std::size_t i = 1; i < a.size(); ++i) {
    const std::vector<std::string> fa = Split(a[i]), fb = Split(b[i]);
    REQUIRE(fa.size() == ca.size());
    for (std::size_t j = 0; j < ca.size(); ++j) {
      CAPTURE(ca[j]);
      CAPTURE(cb[j]);
      CAPTURE(i);
      const double f_us = ColumnFactor(ca[j], us);
      CHECK(ColumnFactor(cb[j], si) == 1.0);
      char* end = nullptr;
      const double x = std::strtod(fa[j].c_str(), &end);
      if (end == fa[j].c_str()) {  // text columns are equal
        CHECK(fa[j] == fb[j]);
        continue;
      }
      const double y = std::strtod(fb[j].c_str(), nullptr);
      // a US column is its SI value / factor, printed and read back: equal to round-off
      CHECK(std::fabs(x * f_us - y) <= 1e-12 * std::max(1.0, std::fabs(y)));
    }
  }
}

}  // namespace

TEST_CASE("app units: a US Monte Carlo case with dispersions, surfaces and statistics flies as its SI twin") {
  const TempDir tmp("dtraj-units");
  tmp.Write("deck.stl", kDeckStl);
  const auto [us, si] = RunBoth(tmp, MonteCarloCase);
  CheckSummariesAgree(us, si);
  const std::string header = Lines(ReadText(us + "/summary.csv"))[0];
  CHECK(header.find(",x_ft,") != std::string::npos);
  CHECK(header.find(",dx_ft,dz_ft,dvx_ftps,dvy_ftps,") != std::string::npos);
  CHECK(header.find(",mass_slug") != std::string::npos);
  // the samples hit the deck, some inside the zone: the SI outputs of both are the same files
  const std::string events = ReadText(us + "/events.csv");
  CHECK(Lines(events).size() > 10);
  CHECK(events == ReadText(si + "/events.csv"));
  for (const char* f : {"probabilities.csv", "envelope.csv", "zones.csv", "impact_planes.csv"}) {
    CAPTURE(f);
    CHECK(WithoutRunId(ReadText(us + "/statistics/" + f)) == WithoutRunId(ReadText(si + "/statistics/" + f)));
  }
  CHECK(ReadText(us + "/statistics/probabilities.csv").find("zone,centre") != std::string::npos);
  // the histories are in the case's units, as before
  CHECK(Lines(ReadText(us + "/trajectories/sample_0.csv"))[0].find("x_ft") != std::string::npos);
  // the report reads the US summary and histories in metres: the same plots as the SI twin's, none missing
  const Result ru = Dtraj(tmp, "report " + Quote(us)), rs = Dtraj(tmp, "report " + Quote(si));
  INFO(ru.out << ru.err);
  REQUIRE(ru.status == 0);
  REQUIRE(rs.status == 0);
  CHECK(Has(ru.out, "plots)"));
  CHECK(ru.out.substr(ru.out.rfind('(')) == rs.out.substr(rs.out.rfind('(')));  // "(N plots)"
  const std::string html = ReadText(us + "/report/report.html");
  CHECK_FALSE(Has(html, "lacks the column"));
}

TEST_CASE("app units: a US case through a Plot3D field flies as its SI twin") {
  const TempDir tmp("dtraj-units");
  const auto [us, si] = RunBoth(tmp, FieldCase);
  CheckSummariesAgree(us, si);
}

}  // namespace dtraj::test
