// CGNS fields from the command line: `dtraj field info FILE.cgns`, and a case
// with [field] format = "cgns" run as the same case reading the Plot3D files.
#include <doctest/doctest.h>

#include <filesystem>
#include <string>

#include "support/cgns_convert.hpp"
#include "support/cli.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::test {
namespace {

namespace fs = std::filesystem;

const std::string kData = DTRAJ_TEST_DATA_DIR;
const std::string kXyz = kData + "/plot3d/vtkdata_multi-bin.xyz", kQ = kData + "/plot3d/vtkdata_multi-bin.q";

bool Has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

// The Plot3D sample as multi.cgns in `tmp`, with block 1's k = 0 face as patch "floor".
std::string MultiCgns(const TempDir& tmp) {
  ReferenceState ref;
  ref.p_inf_Pa = 101325.0;
  ref.T_inf_K = 288.15;
  cgns::Plot3dToCgns(tmp / "multi.cgns", kXyz, {kQ}, ref, {}, {{0, "floor", {0, 0, 0}, {7, 11, 0}, "deck"}});
  return tmp / "multi.cgns";
}

// A ball dropped onto block 1's floor (z = 0, x < 4 m at 10 m per grid unit) through its Mach 3 flow.
std::string DropCase(const std::string& field, const std::string& surface) {
  const std::string ex = std::string(DTRAJ_SOURCE_DIR) + "/examples/default/";
  return "name = \"drop\"\n"
         "[debris]\nname = \"ball\"\naero = \"" + ex + "sphere.aero\"\nmass = 0.5\ninertia = [5e-4, 5e-4, 5e-4]\n"
         "[integrator]\nmethod = \"rk4_doubling\"\ndt = 1e-3\nsteps_per_cell = 2\n"
         "[end]\nt_max = 0.3\nground = false\n"
         "[initial]\nposition = [-30.0, 40.0, 1.5]\nvelocity = [0, 0, -30]\n" + field +
         "[[surfaces]]\nname = \"floor\"\n" + surface + "role = \"rebound\"\n";
}

TEST_CASE("app field info: a CGNS file's zones, solutions and patches") {
  TempDir tmp("dtraj-cgns-cli");
  const std::string path = MultiCgns(tmp);
  const Result r = Dtraj(tmp, "field info " + Quote(path));
  INFO("stdout: " << r.out << "\nstderr: " << r.err);
  REQUIRE(r.status == 0);
  CHECK(Has(r.out, "Zone1"));
  CHECK(Has(r.out, "Zone2"));
  CHECK(Has(r.out, "floor"));
  CHECK(Has(r.out, "deck"));
  CHECK(Has(r.out, "HDF5"));
  // a CGNS file holds its solutions
  const Result two = Dtraj(tmp, "field info " + Quote(path) + " " + Quote(kQ));
  CHECK(two.status == 1);
  CHECK(Has(two.err, "give it alone"));
}

TEST_CASE("app run: a case with format = \"cgns\" gives the Plot3D case's trajectory and bounces off its ZoneBC wall") {
  TempDir tmp("dtraj-cgns-cli");
  MultiCgns(tmp);
  const std::string p3d = "[field]\nformat = \"plot3d\"\ngrid = \"" + kXyz + "\"\nsolutions = [\"" + kQ + "\"]\n"
                          "length_unit = 10.0\n[field.reference]\npressure = 101325.0\ntemperature = 288.15\n";
  const std::string cg = "[field]\nformat = \"cgns\"\ngrid = \"multi.cgns\"\nlength_unit = 10.0\n";
  const std::string a = tmp.Write("p3d.toml", DropCase(p3d, "grid_wall = { block = 1, axis = \"k\", index = 0 }\n"));
  const std::string b = tmp.Write("cgns.toml", DropCase(cg, "grid_boundary = \"deck\"\n"));
  const Result ra = Dtraj(tmp, "run " + Quote(a) + " --out " + Quote(tmp / "p3d"));
  const Result rb = Dtraj(tmp, "run " + Quote(b) + " --out " + Quote(tmp / "cgns"));
  INFO("stdout: " << rb.out << "\nstderr: " << rb.err);
  REQUIRE(ra.status == 0);
  REQUIRE(rb.status == 0);
  const std::string events = ReadText(tmp / "cgns/events.csv");
  CHECK(Lines(events).size() >= 2);  // the ball hit the floor
  CHECK(events == ReadText(tmp / "p3d/events.csv"));
  CHECK(ReadText(tmp / "cgns/trajectories/1.csv") == ReadText(tmp / "p3d/trajectories/1.csv"));
  CHECK(ReadText(tmp / "cgns/summary.csv") == ReadText(tmp / "p3d/summary.csv"));
}

TEST_CASE("app run: a damaged CGNS file is one located error and writes nothing") {
  TempDir tmp("dtraj-cgns-cli");
  const std::string path = MultiCgns(tmp);
  const std::string cut = tmp / "cut.cgns";
  fs::copy_file(path, cut);
  fs::resize_file(cut, fs::file_size(cut) / 2);
  const std::string c = tmp.Write("case.toml", DropCase("[field]\nformat = \"cgns\"\ngrid = \"cut.cgns\"\n",
                                                        "grid_boundary = \"floor\"\n"));
  const Result r = Dtraj(tmp, "run " + Quote(c) + " --out " + Quote(tmp / "out"));
  INFO("stderr: " << r.err);
  CHECK(r.status == 1);
  CHECK(Lines(r.err).size() == 1);
  CHECK(r.err.rfind("dtraj: error: " + cut + ": ", 0) == 0);
  CHECK_FALSE(fs::exists(tmp / "out"));
  const Result info = Dtraj(tmp, "field info " + Quote(cut));
  CHECK(info.status == 1);
  CHECK(Lines(info.err).size() == 1);
}

}  // namespace
}  // namespace dtraj::test
