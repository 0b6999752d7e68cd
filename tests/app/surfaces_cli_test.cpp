// Cases with [[surfaces]]: a drop onto a deck read from STL, a Loci grid's
// boundary as a surface, the events table, and located errors.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "geometry/rebound.hpp"
#include "support/cli.hpp"
#include "support/grids.hpp"
#include "support/loci_fixture.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::test {
namespace {

namespace fs = std::filesystem;

const std::string kSourceDir = DTRAJ_SOURCE_DIR;

bool Has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

// A 100 m square deck at z = 0 as ASCII STL (two facets, normals up).
const char* kDeckStl = R"(solid deck
facet normal 0 0 1
 outer loop
  vertex -50 -50 0
  vertex 50 -50 0
  vertex 50 50 0
 endloop
endfacet
facet normal 0 0 1
 outer loop
  vertex -50 -50 0
  vertex 50 50 0
  vertex -50 50 0
 endloop
endfacet
endsolid deck
)";

std::string BallCase(const std::string& extra, const std::string& position = "[0.0, 0.0, 5.0]") {
  const std::string ex = kSourceDir + "/examples/default/";
  return "name = \"surf\"\n"
         "[debris]\nname = \"ball\"\naero = \"" + ex + "sphere.aero\"\nmass = 0.5\ninertia = [5e-4, 5e-4, 5e-4]\n"
         "[environment]\natmosphere = \"uniform\"\n"
         "[integrator]\nmethod = \"rk4\"\ndt = 1e-3\n"
         "[end]\nt_max = 20.0\nground = false\n"
         "[initial]\nposition = " + position + "\nvelocity = [1.0, 0, 0]\n" + extra;
}

// Field c (0-based) of a CSV line, as a string and as a number.
std::string Field(const std::string& line, std::size_t c) {
  std::size_t at = 0;
  for (std::size_t k = 0; k < c; ++k) at = line.find(',', at) + 1;
  return line.substr(at, line.find(',', at) - at);
}
double Column(const std::string& line, std::size_t c) { return std::stod(Field(line, c)); }

TEST_CASE("app run: a ball dropped on an STL deck bounces, comes to rest, and every contact is an event") {
  TempDir tmp("dtraj-surf");
  tmp.Write("deck.stl", kDeckStl);
  const std::string surf = "[[surfaces]]\nname = \"deck\"\nmesh = \"deck.stl\"\nrole = \"rebound\"\n"
                           "[surfaces.rebound]\nmodel = \"generic\"\ne = 0.7\nv_rest = 0.1\n";
  const std::string path = tmp.Write("case.toml", BallCase(surf));
  const Result r = Dtraj(tmp, "run " + Quote(path) + " --out " + Quote(tmp / "out"));
  INFO("stdout: " << r.out << "\nstderr: " << r.err);
  REQUIRE(r.status == 0);
  CHECK(Has(r.out, "at_rest: 1"));
  const std::vector<std::string> summary = Lines(ReadText(tmp / "out/summary.csv"));
  REQUIRE(summary.size() == 2);
  CHECK(Has(summary[1], ",at_rest,"));
  const std::vector<std::string> events = Lines(ReadText(tmp / "out/events.csv"));
  REQUIRE(events.size() > 10);
  CHECK(events[0].rfind("sample,id,t_s,surface,kind,", 0) == 0);
  CHECK(Has(events[1], ",deck,rebound,"));
  CHECK(Has(events.back(), ",deck,at_rest,"));
  CHECK(fs::exists(tmp / "out/events.h5"));
}

TEST_CASE("app run: --sample K of a huge ensemble with surfaces writes its events without naming every sample") {
  // the events table once held an id for every sample of the ensemble (1e9 strings here)
  TempDir tmp("dtraj-surf");
  tmp.Write("deck.stl", kDeckStl);
  const std::string surf = "[[surfaces]]\nname = \"deck\"\nmesh = \"deck.stl\"\nrole = \"rebound\"\n"
                           "[surfaces.rebound]\nmodel = \"generic\"\ne = 0.7\nv_rest = 0.1\n"
                           "[monte_carlo]\nsamples = 1000000000\nseed = 1\n";
  const std::string path = tmp.Write("case.toml", BallCase(surf));
  const Result r = Dtraj(tmp, "run " + Quote(path) + " --sample 7 --no-history --out " + Quote(tmp / "out"));
  INFO("stdout: " << r.out << "\nstderr: " << r.err);
  REQUIRE(r.status == 0);
  const std::vector<std::string> events = Lines(ReadText(tmp / "out/events_sample_7.csv"));
  REQUIRE(events.size() > 10);
  for (std::size_t i = 1; i < events.size(); ++i) CHECK(events[i].rfind("7,sample_7,", 0) == 0);
}

TEST_CASE("app run: a steel ball on a steel deck rebounds with Thornton's e(V) of its materials") {
  TempDir tmp("dtraj-surf");
  tmp.Write("deck.stl", kDeckStl);
  const std::string surf = "[[surfaces]]\nname = \"deck\"\nmesh = \"deck.stl\"\n"
                           "[surfaces.rebound]\nmodel = \"thornton\"\nbody_modulus = 210e9\nbody_poisson = 0.3\n"
                           "body_density = 7850.0\nsurface_modulus = 210e9\nsurface_poisson = 0.3\nyield_stress = 1e9\n";
  const std::string path = tmp.Write("case.toml", BallCase(surf, "[0.0, 0.0, 1.0]"));
  const Result r = Dtraj(tmp, "run " + Quote(path) + " --out " + Quote(tmp / "out"));
  INFO("stdout: " << r.out << "\nstderr: " << r.err);
  REQUIRE(r.status == 0);
  const std::vector<std::string> events = Lines(ReadText(tmp / "out/events.csv"));
  REQUIRE(events.size() >= 3);
  // columns: ... vz_in_mps (13), ..., vz_out_mps (16)
  const double v_in = -Column(events[1], 13), v_out = Column(events[1], 16);
  const double V_y = ThorntonYieldVelocity(210e9, 0.3, 210e9, 0.3, 7850.0, 1.6e9);
  CHECK(v_out / v_in == doctest::Approx(ThorntonRestitution(v_in, V_y)).epsilon(1e-12));
  CHECK(v_out / v_in < 0.8);  // plastic at 4.4 m/s: well below 1
}

TEST_CASE("app run: a boundary of the case's Loci grid is a surface") {
  TempDir tmp("dtraj-surf");
  const PolyMesh mesh = MixedMesh(4, 5.0, false, 10.0);  // a 20 m box, every boundary face tag 1
  loci::WriteVog(tmp / "box.vog", mesh);
  loci::WriteLociOutput(tmp / "output", "box", "0", UniformGas(mesh.num_nodes(), 1.2, 101325, 294, 343.7, {0, 0, 0}),
                        101325, 0.0);
  const std::string extra = "[field]\nformat = \"loci\"\ngrid = \"box.vog\"\noutput = \"output\"\n"
                            "[[surfaces]]\nname = \"walls\"\ngrid_boundary = \"BC_1\"\nrole = \"absorb\"\n";
  const std::string path = tmp.Write("case.toml", BallCase(extra, "[10.0, 10.0, 10.0]"));
  const Result r = Dtraj(tmp, "run " + Quote(path) + " --out " + Quote(tmp / "out"));
  INFO("stdout: " << r.out << "\nstderr: " << r.err);
  REQUIRE(r.status == 0);
  CHECK(Has(r.out, "impact: 1"));
  const std::vector<std::string> events = Lines(ReadText(tmp / "out/events.csv"));
  REQUIRE(events.size() == 2);
  CHECK(Has(events[1], ",walls,impact,"));
}

// The sphere of examples/default over the deck, with a fixed RK4 step dt;
// max_steps stops a run that makes no progress (a regression ends, not hangs).
std::string DeckCase(const std::string& dt, const std::string& position, const std::string& velocity,
                     const std::string& debris_extra = "") {
  const std::string ex = kSourceDir + "/examples/default/";
  return "name = \"deck\"\n"
         "[debris]\nname = \"ball\"\naero = \"" + ex + "sphere.aero\"\nmass = 0.5\ninertia = [5e-4, 5e-4, 5e-4]\n" +
         debris_extra +
         "[environment]\natmosphere = \"uniform\"\n"
         "[integrator]\nmethod = \"rk4\"\ndt = " + dt + "\n"
         "[end]\nt_max = 60.0\nground = false\nmax_steps = 100000\n"
         "[initial]\nposition = " + position + "\nvelocity = " + velocity + "\n"
         "[[surfaces]]\nname = \"deck\"\nmesh = \"deck.stl\"\n";
}

TEST_CASE("app run: extreme states over a deck end with a status, never an abort or a hang") {
  // these aborted in Embree (Assertion 'ray.valid()': a segment beyond the
  // float range) or never ended (dt = 1e9: one 60 s step, a departure
  // 'contact' at every step)
  TempDir tmp("dtraj-surf");
  tmp.Write("deck.stl", kDeckStl);
  struct Extreme {
    std::string dt, velocity, debris_extra, end_reason;
  };
  const Extreme cases[] = {
      {"0.01", "[1e5, 0, 0]", "", "out_of_range"},
      {"0.01", "[0, 0, 1e10]", "", "out_of_range"},
      {"0.01", "[1, 0, 0]", "cm_offset = [0, 0, 1e12]\n", "out_of_range"},
      {"1e9", "[1, 0, 0]", "", "at_rest"},
  };
  for (const Extreme& c : cases) {
    CAPTURE(c.dt);
    CAPTURE(c.velocity);
    CAPTURE(c.debris_extra);
    const std::string path = tmp.Write("case.toml", DeckCase(c.dt, "[0.0, 0.0, 5.0]", c.velocity, c.debris_extra));
    fs::remove_all(tmp / "out");
    const Result r = Dtraj(tmp, "run " + Quote(path) + " --out " + Quote(tmp / "out"));
    INFO("stdout: " << r.out << "\nstderr: " << r.err);
    REQUIRE(r.status == 0);
    const std::vector<std::string> summary = Lines(ReadText(tmp / "out/summary.csv"));
    REQUIRE(summary.size() == 2);
    CHECK(Field(summary[1], 2) == c.end_reason);
    CHECK(Has(r.out, c.end_reason + ": 1"));
    const std::size_t contacts = Lines(ReadText(tmp / "out/events.csv")).size() - 1;  // less the header
    const std::string extra = c.debris_extra.empty() ? "" : ", " + c.debris_extra.substr(0, c.debris_extra.size() - 1);
    MESSAGE("dt " << c.dt << " s, velocity " << c.velocity << extra << ": " << c.end_reason << " after " << contacts
                  << " contacts");
  }
}

TEST_CASE("app run: a 60 m drop on a deck at dt 0.01, 0.1, 0.2: approach contacts only, the same bounces, and it ends") {
  // dt = 0.1 gave 77 contacts, most of them 'rebounds' of a body already
  // moving away nanoseconds after the last; dt = 0.2 never ended
  TempDir tmp("dtraj-surf");
  tmp.Write("deck.stl", kDeckStl);
  std::vector<std::string> fine;
  for (const std::string dt : {"0.01", "0.1", "0.2"}) {
    CAPTURE(dt);
    const std::string path = tmp.Write("case.toml", DeckCase(dt, "[0.0, 0.0, 60.0]", "[0, 0, 0]"));
    fs::remove_all(tmp / "out");
    const Result r = Dtraj(tmp, "run " + Quote(path) + " --out " + Quote(tmp / "out"));
    INFO("stdout: " << r.out << "\nstderr: " << r.err);
    REQUIRE(r.status == 0);
    CHECK(Has(r.out, "at_rest: 1"));
    std::vector<std::string> events = Lines(ReadText(tmp / "out/events.csv"));
    REQUIRE(events.size() > 1);
    events.erase(events.begin());
    // e = 0.5 from 34.3 m/s to below v_rest / e = 0.1 m/s: 10 contacts
    CHECK(events.size() == 10);
    for (const std::string& e : events) {
      CHECK(Column(e, 17) > 0);   // normal_speed_mps: inbound
      CHECK(Column(e, 13) < 0);   // vz_in_mps: falling
      CHECK(Column(e, 16) > 0);   // vz_out_mps: rising
    }
    if (fine.empty()) fine = events;
    REQUIRE(events.size() == fine.size());
    double worst = 0;
    for (std::size_t k = 0; k < events.size(); ++k) {
      CHECK(Column(events[k], 2) == doctest::Approx(Column(fine[k], 2)).epsilon(1e-5));  // t_s, to the drag's step error
      worst = std::max(worst, std::abs(Column(events[k], 2) - Column(fine[k], 2)));
    }
    MESSAGE("60 m drop, dt " << dt << " s: " << events.size() << " contacts, all on approach; contact times within "
                             << worst << " s of dt 0.01");
  }
}

TEST_CASE("app run: bad [[surfaces]] entries are located errors") {
  TempDir tmp("dtraj-surf");
  tmp.Write("deck.stl", kDeckStl);
  struct Bad {
    std::string toml, what;
  };
  const Bad cases[] = {
      {"[[surfaces]]\nmesh = \"deck.stl\"\ngrid_boundary = \"wall\"\n", "expected exactly one of mesh, grid_boundary, grid_wall"},
      {"[[surfaces]]\nmesh = \"nothere.stl\"\n", "surfaces[1].mesh: file \"nothere.stl\" not found"},
      {"[[surfaces]]\nmesh = \"deck.stl\"\nrole = \"absorb\"\n[surfaces.rebound]\ne = 0.5\n", "only used with role = \"rebound\""},
      {"[[surfaces]]\nmesh = \"deck.stl\"\n[surfaces.rebound]\ne = 1.5\n", "e_n"},
      {"[[surfaces]]\nmesh = \"deck.stl\"\n[surfaces.rebound]\nmodel = \"thornton\"\nbody_modulus = 2e11\n", "body_poisson"},
      {"[[surfaces]]\ngrid_boundary = \"wall\"\n", "the case has no [field]"},
      {"[[surfaces]]\nname = \"a\"\nmesh = \"deck.stl\"\n[[surfaces]]\nname = \"a\"\nmesh = \"deck.stl\"\n", "used twice"},
  };
  for (const Bad& b : cases) {
    CAPTURE(b.toml);
    const std::string path = tmp.Write("bad.toml", BallCase(b.toml));
    const Result r = Dtraj(tmp, "run " + Quote(path) + " --out " + Quote(tmp / "out-bad"));
    CHECK(r.status == 1);
    CHECK(Has(r.err, "dtraj: error: " + path + ":"));
    CHECK(Has(r.err, b.what));
    CHECK_FALSE(fs::exists(tmp / "out-bad"));
  }
}

}  // namespace
}  // namespace dtraj::test
