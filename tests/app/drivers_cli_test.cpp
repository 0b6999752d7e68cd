// What drives a hit, through the engine: a ball dropped from 2 m beside a
// wall reaches the wall (x = 1 m) before the ground only when its drawn
// velocity toward it is large enough, whatever its drawn cross-range offset;
// drivers.csv and the console must rank the velocity first, with an index
// near 1, and the offset last, near 0.
#include <doctest/doctest.h>

#include <string>

#include "io/csv_table.hpp"
#include "support/cli.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::test {
namespace {

bool Has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

const std::string kSource = DTRAJ_SOURCE_DIR;

// a wall at x = 1 m, 200 m wide and 10 m high, facing -x
const std::string kWallStl =
    "solid wall\nfacet normal 0 0 0\n outer loop\n  vertex 1 -100 0\n  vertex 1 100 0\n  vertex 1 100 10\n"
    " endloop\nendfacet\nfacet normal 0 0 0\n outer loop\n  vertex 1 -100 0\n  vertex 1 100 10\n"
    "  vertex 1 -100 10\n endloop\nendfacet\nendsolid wall\n";

std::string WallCase() {
  return "name = \"drivers\"\n[debris]\naero = \"" + kSource + "/examples/default/sphere.aero\"\nmass = 0.1\n"
         "inertia = [1e-4, 1e-4, 1e-4]\n[end]\nt_max = 5\n[initial]\nposition = [0, 0, 2]\n"
         "[monte_carlo]\nsamples = 1000\nseed = 3\n"
         "[dispersions]\nposition = { y = { dist = \"uniform\", min = -5, max = 5 } }\n"
         "velocity = { x = { dist = \"normal\", mean = 0, sd = 2 } }\n"
         "[[surfaces]]\nname = \"wall\"\nmesh = \"wall.stl\"\nrole = \"target\"\n"
         "[[statistics.zones]]\nname = \"west\"\nsurface = \"ground\"\nmin = [-100, -100, -1]\nmax = [-0.5, 100, 1]\n"
         "[output]\nhistory = false\n";
}

TEST_CASE("app drivers: the input that decides a wall hit ranks first, the one that does nothing last") {
  TempDir tmp("dtraj-drivers");
  tmp.Write("wall.stl", kWallStl);
  const std::string out = tmp / "out";
  const Result r = Dtraj(tmp, "run " + Quote(tmp.Write("case.toml", WallCase())) + " --out " + Quote(out));
  REQUIRE_MESSAGE(r.status == 0, r.err);
  CHECK_FALSE(Has(r.err, "warning"));
  CHECK(Has(r.out, "top driver per surface hit"));
  CHECK(Has(r.out, "  wall          dvx_mps"));

  const CsvTable t = CsvTable::Read(out + "/statistics/drivers.csv");
  const int event = t.Find("event"), name = t.Find("name"), parameter = t.Find("parameter"), rank = t.Find("rank");
  const int index = t.Find("first_order_index"), null_sd = t.Find("null_sd"), q5 = t.Find("q5_event");
  REQUIRE(index >= 0);
  int seen = 0;
  for (const CsvTable::Row& row : t.rows()) {
    const std::string ev = row.fields[static_cast<std::size_t>(event)], nm = row.fields[static_cast<std::size_t>(name)];
    if (!((ev == "hit" && nm == "wall") || (ev == "zone" && nm == "west"))) continue;
    const std::string p = row.fields[static_cast<std::size_t>(parameter)];
    const double s = *t.Number(row, index);
    INFO(ev << " " << nm << " " << p << " S = " << s);
    if (p == "dvx_mps") {
      ++seen;
      CHECK(*t.Number(row, rank) == 1);
      CHECK(s > 0.85);  // a threshold on vx: only the bin holding it mixes (10 bins)
      if (ev == "hit") CHECK(*t.Number(row, q5) > 0);  // every wall hit flew toward it
    } else {
      CHECK(p == "dy_m");
      CHECK(*t.Number(row, rank) == 2);
      CHECK(s < 5 * *t.Number(row, null_sd));
    }
  }
  CHECK(seen == 2);
}

}  // namespace
}  // namespace dtraj::test
